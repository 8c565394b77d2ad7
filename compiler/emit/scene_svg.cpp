// Top and side views of a workcell as SVG (compiler/emit/scene_svg.hpp).
#include "compiler/emit/scene_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "compiler/world/world_impl.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

using P2 = std::array<double, 2>;

std::string num(double v) { return format_fixed(std::abs(v) < 0.05 ? 0.0 : v, 1); }

// The 8 world corners of a geometry's local bounding box at `pose`.
std::array<Eigen::Vector3d, 8> corners(const Geometry& g, const Eigen::Isometry3d& pose) {
  g->computeLocalAABB();
  const auto& lo = g->aabb_local.min_;
  const auto& hi = g->aabb_local.max_;
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    out[static_cast<std::size_t>(i)] = pose * c;
  }
  return out;
}

// One view: world (a, b) coordinates -> pixels.
struct View {
  double x0 = 0, y0 = 0;          // pixel origin of the panel
  double amin = 0, bmin = 0;      // world minimum shown
  double scale = 1;               // pixels per metre
  double height = 0;              // panel height in pixels
  int a = 0, b = 1;               // world axes shown (0 x, 1 y, 2 z)
  [[nodiscard]] P2 px(const Eigen::Vector3d& w) const {
    return {x0 + (w[a] - amin) * scale, y0 + height - (w[b] - bmin) * scale};
  }
};

std::string polygon(const View& v, const std::array<Eigen::Vector3d, 8>& c, const std::string& style) {
  std::vector<P2> pts;
  for (const auto& w : c) pts.push_back(v.px(w));
  std::string out = "<polygon points=\"";
  for (const P2& p : convex_hull(pts)) out += num(p[0]) + "," + num(p[1]) + " ";
  out += "\" " + style + "/>\n";
  return out;
}

}  // namespace

std::vector<std::array<double, 2>> convex_hull(std::vector<std::array<double, 2>> pts) {
  using P2 = std::array<double, 2>;
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  auto cross = [](const P2& o, const P2& a, const P2& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<P2> h(2 * pts.size());
  std::size_t k = 0;
  for (const P2& p : pts) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

std::string scene_to_svg(const World& world, const SceneSvgMotion* motion) {
  const World::Impl& w = world.impl();
  const Scene& sc = w.scene;
  // Interpolated configurations of the motion (at most 0.05 rad apart).
  std::vector<Config> configs;
  if (motion != nullptr) {
    for (std::size_t i = 0; i + 1 < motion->path.size(); ++i) {
      const Config& a = motion->path[i];
      const Config& b = motion->path[i + 1];
      double d = 0;
      for (std::size_t j = 0; j < a.size(); ++j) d = std::max(d, std::abs(b[j] - a[j]));
      const int n = std::max(1, static_cast<int>(std::ceil(d / 0.05)));
      for (int k = 0; k < n; ++k) {
        Config q(a.size());
        for (std::size_t j = 0; j < a.size(); ++j) q[j] = a[j] + (b[j] - a[j]) * k / n;
        configs.push_back(q);
      }
    }
    if (!motion->path.empty()) configs.push_back(motion->path.back());
  }
  if (configs.empty()) configs.push_back(w.home);

  // Extent: positions, obstacles, the robot along the motion.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  auto grow = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Eigen::Isometry3d& p : w.positions) grow(p.translation());
  for (const Part& o : w.obstacles) {
    for (const auto& c : corners(o.geom, o.offset)) grow(c);
  }
  std::vector<Eigen::Isometry3d> poses;
  for (const Config& q : configs) {
    w.link_poses(q.data(), poses);
    for (std::size_t l = 0; l < w.links.size(); ++l) {
      for (const Part& part : w.links[l].parts) {
        for (const auto& c : corners(part.geom, poses[l] * part.offset)) grow(c);
      }
    }
  }
  lo -= Eigen::Vector3d::Constant(0.05);
  hi += Eigen::Vector3d::Constant(0.05);
  // Below the lowest position only the support matters (a table's legs would fill the side
  // view): the panels are clipped there.
  double zmin = std::numeric_limits<double>::infinity();
  for (const Eigen::Isometry3d& p : w.positions) zmin = std::min(zmin, p.translation().z());
  if (std::isfinite(zmin)) lo.z() = std::max(lo.z(), zmin - 0.08);
  const double panel = 460;  // pixels of the larger extent
  const double scale = panel / std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()});
  View top{20, 60, lo.x(), lo.y(), scale, (hi.y() - lo.y()) * scale, 0, 1};
  View side{40 + (hi.x() - lo.x()) * scale, 60, lo.x(), lo.z(), scale, (hi.z() - lo.z()) * scale, 0, 2};
  const double width = side.x0 + (hi.x() - lo.x()) * scale + 20;
  const double height = 60 + std::max(top.height, side.height) + 70;

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
    << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\" font-family=\"Helvetica, sans-serif\" font-size=\"11\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"20\" y=\"22\" font-size=\"15\">" << xml_escape(sc.name) << ": top view (x →, y ↑) and side view (x →, z ↑, seen along +y)"
    << "</text>\n";
  if (motion != nullptr) s << "<text x=\"20\" y=\"40\">swept volume of " << xml_escape(motion->caption) << "</text>\n";
  for (const View* v : {&top, &side}) {
    const bool is_top = v == &top;
    const double pw = (hi.x() - lo.x()) * scale;
    const char* clip = is_top ? "top" : "side";
    s << "<clipPath id=\"" << clip << "\"><rect x=\"" << num(v->x0) << "\" y=\"" << num(v->y0) << "\" width=\"" << num(pw)
      << "\" height=\"" << num(v->height) << "\"/></clipPath>\n";
    s << "<rect x=\"" << num(v->x0) << "\" y=\"" << num(v->y0) << "\" width=\"" << num(pw) << "\" height=\""
      << num(v->height) << "\" fill=\"#f7f8fa\" stroke=\"#bbbbbb\"/>\n";
    s << "<g clip-path=\"url(#" << clip << ")\">\n";
    // 10 cm grid.
    for (double g = std::ceil(lo.x() * 10) / 10; g <= hi.x(); g += 0.1) {
      const P2 a = v->px(Eigen::Vector3d(g, lo.y(), lo.z())), b = v->px(Eigen::Vector3d(g, hi.y(), hi.z()));
      s << "<line x1=\"" << num(a[0]) << "\" y1=\"" << num(v->y0) << "\" x2=\"" << num(b[0]) << "\" y2=\"" << num(v->y0 + v->height)
        << "\" stroke=\"#e6e8ec\"/>\n";
    }
    const double bmin = is_top ? lo.y() : lo.z(), bmax = is_top ? hi.y() : hi.z();
    for (double g = std::ceil(bmin * 10) / 10; g <= bmax; g += 0.1) {
      Eigen::Vector3d p(lo.x(), g, g);
      const P2 a = v->px(p);
      s << "<line x1=\"" << num(v->x0) << "\" y1=\"" << num(a[1]) << "\" x2=\"" << num(v->x0 + pw) << "\" y2=\"" << num(a[1])
        << "\" stroke=\"#e6e8ec\"/>\n";
    }
    // Static obstacles.
    for (const Part& o : w.obstacles) s << polygon(*v, corners(o.geom, o.offset), "fill=\"#d9ccb0\" stroke=\"#a89878\"");
    // Else region.
    if (sc.else_region && is_top) {
      const Eigen::Isometry3d ep = Eigen::Translation3d(sc.else_region->pose.xyz[0], sc.else_region->pose.xyz[1],
                                                        sc.else_region->pose.xyz[2]) *
                                   Eigen::Quaterniond(sc.else_region->pose.quat[3], sc.else_region->pose.quat[0],
                                                      sc.else_region->pose.quat[1], sc.else_region->pose.quat[2]);
      std::string pts;
      const double hx = sc.else_region->size[0] / 2, hy = sc.else_region->size[1] / 2;
      for (const auto& c : {Eigen::Vector3d(-hx, -hy, 0), Eigen::Vector3d(hx, -hy, 0), Eigen::Vector3d(hx, hy, 0),
                            Eigen::Vector3d(-hx, hy, 0)}) {
        const P2 p = v->px(ep * c);
        pts += num(p[0]) + "," + num(p[1]) + " ";
      }
      s << "<polygon points=\"" << pts << "\" fill=\"#f2b45c\" fill-opacity=\"0.2\" stroke=\"#e08a1e\" stroke-dasharray=\"5,3\"/>\n";
    }
    // Swept volume: every robot part (and the held object) at every configuration.
    if (motion != nullptr) {
      s << "<g fill=\"#c03030\" fill-opacity=\"0.035\" stroke=\"none\">\n";
      for (const Config& q : configs) {
        w.link_poses(q.data(), poses);
        for (std::size_t l = 0; l < w.links.size(); ++l) {
          for (const Part& part : w.links[l].parts) s << polygon(*v, corners(part.geom, poses[l] * part.offset), "");
        }
        if (motion->held_shape >= 0 && motion->grasp >= 0) {
          const Eigen::Isometry3d tcp = w.fk(q.data());
          const Eigen::Isometry3d centre = tcp * w.grasp_frame[static_cast<std::size_t>(motion->grasp)].inverse();
          s << polygon(*v, corners(w.shape_geoms[static_cast<std::size_t>(motion->held_shape)], centre), "");
        }
      }
      s << "</g>\n";
    }
    // The robot at the start of the motion (outline).
    w.link_poses(configs.front().data(), poses);
    for (std::size_t l = 0; l < w.links.size(); ++l) {
      for (const Part& part : w.links[l].parts) {
        s << polygon(*v, corners(part.geom, poses[l] * part.offset), "fill=\"none\" stroke=\"#5a6b85\" stroke-width=\"0.8\"");
      }
    }
    // Objects where they start.
    for (std::size_t i = 0; i < sc.objects.size(); ++i) {
      const Object& o = sc.objects[i];
      Eigen::Isometry3d frame;
      if (o.initial >= 0) frame = w.positions[static_cast<std::size_t>(o.initial)];
      else if (o.else_pose) {
        frame = Eigen::Translation3d(o.else_pose->xyz[0], o.else_pose->xyz[1], o.else_pose->xyz[2]) *
                Eigen::Quaterniond(o.else_pose->quat[3], o.else_pose->quat[0], o.else_pose->quat[1], o.else_pose->quat[2]);
      } else {
        continue;
      }
      const Eigen::Isometry3d centre = frame * w.object_shape_pose[i];
      const bool dark = std::find(o.classes.begin(), o.classes.end(), "black") != o.classes.end();
      s << polygon(*v, corners(w.shape_geoms[static_cast<std::size_t>(w.object_shape[i])], centre),
                   dark ? "fill=\"#333333\" stroke=\"#000000\"" : "fill=\"#fafaf5\" stroke=\"#555555\"");
    }
    // Locations, Else samples, pre-grasp heights.
    for (std::size_t p = 0; p < w.positions.size(); ++p) {
      const bool is_else = p >= w.num_locations;
      const P2 c = v->px(w.positions[p].translation());
      const char* colour = is_else ? "#e08a1e" : "#2a62c9";
      if (is_top) {
        s << "<circle cx=\"" << num(c[0]) << "\" cy=\"" << num(c[1]) << "\" r=\"4\" fill=\"none\" stroke=\"" << colour
          << "\" stroke-width=\"1.5\"/>\n";
      } else {
        s << "<line x1=\"" << num(c[0] - 5) << "\" y1=\"" << num(c[1]) << "\" x2=\"" << num(c[0] + 5) << "\" y2=\"" << num(c[1])
          << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
      }
      const std::string name = is_else ? "else " + std::to_string(p - w.num_locations + 1) : sc.locations[p].name;
      if (is_top) {
        s << "<text x=\"" << num(c[0] + 6) << "\" y=\"" << num(c[1] + 12) << "\" fill=\"" << colour << "\">" << xml_escape(name)
          << "</text>\n";
      }
      for (std::size_t g = 0; g < sc.grasps.size(); ++g) {
        if (!w.pregrasp[p * sc.grasps.size() + g]) continue;
        const Eigen::Isometry3d t = world.pregrasp_tcp(static_cast<std::uint32_t>(p), static_cast<int>(g));
        const P2 x = v->px(t.translation());
        s << "<path d=\"M" << num(x[0] - 3) << "," << num(x[1] - 3) << "l6,6m0,-6l-6,6\" stroke=\"" << colour
          << "\" stroke-width=\"1\"/>\n";
      }
    }
    // The TCP's trace along the motion.
    if (motion != nullptr) {
      s << "<polyline fill=\"none\" stroke=\"#c03030\" stroke-width=\"1.5\" points=\"";
      for (const Config& q : configs) {
        const P2 p = v->px(w.fk(q.data()).translation());
        s << num(p[0]) << "," << num(p[1]) << " ";
      }
      s << "\"/>\n";
    }
    s << "</g>\n";
    s << "<text x=\"" << num(v->x0) << "\" y=\"" << num(v->y0 + v->height + 16) << "\">" << (is_top ? "top view" : "side view")
      << ": grid 10 cm</text>\n";
  }
  const double ly = height - 28;
  s << "<text x=\"20\" y=\"" << num(ly) << "\"><tspan fill=\"#2a62c9\">○ location</tspan>   <tspan fill=\"#e08a1e\">○ Else sample"
    << "</tspan>   × pre-grasp TCP (side view: its height)   <tspan fill=\"#5a6b85\">□ robot at the motion's start</tspan>   "
    << "<tspan fill=\"#c03030\">▒ swept volume, — TCP trace</tspan></text>\n";
  s << "</svg>\n";
  return s.str();
}

}  // namespace rsc
