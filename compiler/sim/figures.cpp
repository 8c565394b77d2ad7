// The figures of `rsc simulate` (compiler/sim/runner.hpp; docs/simulate.md): the scene from
// above with the first run's TCP trace, and the cost of every run against E_p. Hand-written
// SVG with deterministic number formatting.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "compiler/emit/scene_svg.hpp"
#include "compiler/sim/runner.hpp"
#include "lang/text.hpp"

namespace rsc::sim {

namespace {

struct Xy {
  double x = 0, y = 0;
};

// The convex hull of the emitter's scene picture (compiler/emit/scene_svg.hpp).
std::vector<Xy> hull(const std::vector<Xy>& pts) {
  std::vector<std::array<double, 2>> a;
  a.reserve(pts.size());
  for (const Xy& p : pts) a.push_back({p.x, p.y});
  std::vector<Xy> h;
  for (const auto& p : convex_hull(std::move(a))) h.push_back({p[0], p[1]});
  return h;
}

// Points on the surface of a shape (enough for its footprint from above), in its frame; for a
// mesh, `mesh_vertices` (World::shape_mesh_vertices, World::obstacle_mesh_vertices).
std::vector<Eigen::Vector3d> shape_points(const Shape& s, const std::vector<Eigen::Vector3d>& mesh_vertices) {
  std::vector<Eigen::Vector3d> pts;
  auto ring = [&](double r, double z) {
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / 24;
      pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  };
  switch (s.kind) {
    case Shape::Kind::Box:
      for (int k = 0; k < 8; ++k)
        pts.emplace_back((k & 1 ? 0.5 : -0.5) * s.size[0], (k & 2 ? 0.5 : -0.5) * s.size[1], (k & 4 ? 0.5 : -0.5) * s.size[2]);
      break;
    case Shape::Kind::Cylinder:
      ring(s.radius, -s.length / 2);
      ring(s.radius, s.length / 2);
      break;
    case Shape::Kind::Capsule:
      for (double z : {-s.length / 2, s.length / 2})
        for (double dz : {-s.radius, 0.0, s.radius}) ring(s.radius, z + dz);
      break;
    case Shape::Kind::Sphere:
      ring(s.radius, 0);
      break;
    case Shape::Kind::Mesh:  // every vertex of the mesh as the world loaded it (the footprint is their hull)
      pts = mesh_vertices;
      break;
  }
  return pts;
}

class Svg {
 public:
  Svg(double w, double h) : w_(w), h_(h) {
    o_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(w, 0)
       << "\" height=\"" << fmt(h, 0) << "\" viewBox=\"0 0 " << fmt(w, 0) << " " << fmt(h, 0)
       << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  }
  void raw(const std::string& s) { o_ << s << "\n"; }
  void polygon(const std::vector<Xy>& p, const std::string& style) {
    o_ << "<polygon points=\"" << points(p) << "\" " << style << "/>\n";
  }
  void polyline(const std::vector<Xy>& p, const std::string& style) {
    o_ << "<polyline points=\"" << points(p) << "\" fill=\"none\" " << style << "/>\n";
  }
  void circle(Xy c, double r, const std::string& style) {
    o_ << "<circle cx=\"" << fmt(c.x, 1) << "\" cy=\"" << fmt(c.y, 1) << "\" r=\"" << fmt(r, 1) << "\" " << style << "/>\n";
  }
  void line(Xy a, Xy b, const std::string& style) {
    o_ << "<line x1=\"" << fmt(a.x, 1) << "\" y1=\"" << fmt(a.y, 1) << "\" x2=\"" << fmt(b.x, 1) << "\" y2=\"" << fmt(b.y, 1)
       << "\" " << style << "/>\n";
  }
  void text(Xy at, const std::string& s, const std::string& style = "") {
    o_ << "<text x=\"" << fmt(at.x, 1) << "\" y=\"" << fmt(at.y, 1) << "\" " << style << ">" << xml_escape(s) << "</text>\n";
  }
  std::string finish() {
    o_ << "</svg>\n";
    return o_.str();
  }

 private:
  static std::string points(const std::vector<Xy>& p) {
    std::string s;
    for (const Xy& q : p) s += (s.empty() ? "" : " ") + fmt(q.x, 1) + "," + fmt(q.y, 1);
    return s;
  }
  double w_, h_;
  std::ostringstream o_;
};

}  // namespace

std::string scene_svg(const Scene& scene, const World& world, const SimRun* first) {
  // World geometry projected on the xy plane.
  std::vector<std::pair<std::string, std::vector<Xy>>> obstacles;
  std::vector<std::pair<std::string, Xy>> markers;
  std::vector<Xy> all;
  for (std::size_t k = 0; k < scene.world.size(); ++k) {
    const Obstacle& ob = scene.world[k];
    const Eigen::Isometry3d t = to_iso(ob.pose);
    std::vector<Xy> pts;
    for (const Eigen::Vector3d& p : shape_points(ob.shape, world.obstacle_mesh_vertices(k))) {
      const Eigen::Vector3d w = t * p;
      pts.push_back({w.x(), w.y()});
    }
    if (pts.empty()) markers.emplace_back(ob.name, Xy{t.translation().x(), t.translation().y()});
    else obstacles.emplace_back(ob.name, hull(pts));
  }
  std::vector<Xy> region;
  if (scene.else_region) {
    const Eigen::Isometry3d c = to_iso(scene.else_region->pose);
    const double sx = scene.else_region->size[0] / 2, sy = scene.else_region->size[1] / 2;
    for (auto [x, y] : {std::pair(-sx, -sy), std::pair(sx, -sy), std::pair(sx, sy), std::pair(-sx, sy)}) {
      const Eigen::Vector3d w = c * Eigen::Vector3d(x, y, 0);
      region.push_back({w.x(), w.y()});
    }
  }
  std::vector<std::vector<Xy>> traces;
  if (first)
    for (const auto& tr : first->tcp_trace) {
      std::vector<Xy> pl;
      for (const auto& p : tr) pl.push_back({p[0], p[1]});
      traces.push_back(std::move(pl));
    }
  const Eigen::Vector3d base = to_iso(scene.robot.base).translation();
  all.push_back({base.x(), base.y()});
  for (std::uint32_t p = 0; p < world.num_positions(); ++p)
    all.push_back({world.position_pose(p).translation().x(), world.position_pose(p).translation().y()});
  for (const Xy& p : region) all.push_back(p);
  for (const auto& tr : traces) all.insert(all.end(), tr.begin(), tr.end());
  // Obstacles only widen the view moderately (a large table should not shrink everything).
  double x0 = all.front().x, x1 = x0, y0 = all.front().y, y1 = y0;
  for (const Xy& p : all) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  for (const auto& [n, h] : obstacles)
    for (const Xy& p : h) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double margin = 0.05 + 0.05 * std::max(x1 - x0, y1 - y0);
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const double span = std::max({x1 - x0, y1 - y0, 1e-3});
  const double scale = 640 / span;
  const double W = (x1 - x0) * scale, H = (y1 - y0) * scale + 40;
  auto px = [&](Xy p) { return Xy{(p.x - x0) * scale, 30 + (y1 - p.y) * scale}; };
  auto pxs = [&](const std::vector<Xy>& v) {
    std::vector<Xy> r;
    for (const Xy& p : v) r.push_back(px(p));
    return r;
  };

  Svg s(std::max(W, 320.0), H);
  s.text({8, 18}, scene.name + " from above (x right, y up; 1 m = " + fmt(scale, 0) + " px)" +
                      (first ? "; objects at their start, TCP trace of run 1" : ""), "font-size=\"13\"");
  for (const auto& [n, h] : obstacles) {
    s.polygon(pxs(h), "fill=\"#d9d9d9\" fill-opacity=\"0.6\" stroke=\"#888\"");
    Xy c{0, 0};
    for (const Xy& p : h) c.x += p.x / static_cast<double>(h.size()), c.y += p.y / static_cast<double>(h.size());
    s.text(px(c), n, "fill=\"#555\" text-anchor=\"middle\"");
  }
  for (const auto& [n, m] : markers) {
    s.circle(px(m), 4, "fill=\"#888\"");
    s.text(px(m), n + " (mesh)", "fill=\"#555\" dx=\"6\"");
  }
  if (!region.empty()) {
    s.polygon(pxs(region), "fill=\"#fff3cd\" stroke=\"#c9a227\" stroke-dasharray=\"6,3\"");
    s.text(px(region[3]), "Else", "fill=\"#8a6d00\" dy=\"-4\"");
  }
  for (std::uint32_t p = 0; p < world.num_positions(); ++p) {
    const Eigen::Vector3d c = world.position_pose(p).translation();
    if (p < world.num_locations()) {
      s.circle(px({c.x(), c.y()}), 7, "fill=\"#cfe2ff\" stroke=\"#0d6efd\"");
      s.text(px({c.x(), c.y()}), scene.locations[p].name, "fill=\"#0d3c91\" dx=\"9\" dy=\"4\"");
    } else {
      const Xy q = px({c.x(), c.y()});
      s.line({q.x - 4, q.y - 4}, {q.x + 4, q.y + 4}, "stroke=\"#c9a227\" stroke-width=\"2\"");
      s.line({q.x - 4, q.y + 4}, {q.x + 4, q.y - 4}, "stroke=\"#c9a227\" stroke-width=\"2\"");
      s.text(q, "s" + std::to_string(p - world.num_locations()), "fill=\"#8a6d00\" dx=\"6\" dy=\"-4\" font-size=\"9\"");
    }
  }
  // Objects at their initial poses.
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    Eigen::Isometry3d f;
    if (o.initial >= 0) f = world.position_pose(static_cast<std::uint32_t>(o.initial));
    else if (o.else_pose) f = to_iso(*o.else_pose);
    else continue;
    const Eigen::Isometry3d c = world.object_shape_pose(static_cast<int>(i), f);
    std::vector<Xy> pts;
    for (const Eigen::Vector3d& p : shape_points(o.shape, world.shape_mesh_vertices(world.object_shape(static_cast<int>(i))))) {
      const Eigen::Vector3d w = c * p;
      pts.push_back({w.x(), w.y()});
    }
    if (pts.size() < 3) continue;
    s.polygon(pxs(hull(pts)), "fill=\"#6c757d\" fill-opacity=\"0.35\" stroke=\"#343a40\"");
    s.text(px({c.translation().x(), c.translation().y()}), o.name, "fill=\"#343a40\" dx=\"-9\" dy=\"-9\" font-size=\"9\"");
  }
  s.circle(px({base.x(), base.y()}), 6, "fill=\"#333\"");
  s.text(px({base.x(), base.y()}), "robot base", "fill=\"#333\" dx=\"8\" dy=\"12\"");
  for (std::size_t k = 0; k < traces.size(); ++k) {
    s.polyline(pxs(traces[k]), "stroke=\"#d63384\" stroke-width=\"1.5\" stroke-opacity=\"0.8\"");
    if (!traces[k].empty()) s.circle(px(traces[k].back()), 2.5, "fill=\"#d63384\"");
  }
  return s.finish();
}

std::string cost_svg(const SimReport& rep, const std::string& title) {
  const double W = 720, H = 360, l = 60, r = 20, t = 36, b = 44;
  double ymax = rep.bound;
  for (const SimRun& run : rep.runs) ymax = std::max(ymax, run.cost);
  if (!std::isfinite(ymax) || ymax <= 0) ymax = 1;
  ymax *= 1.1;
  const std::size_t n = rep.runs.size();
  auto X = [&](std::size_t i) { return l + (W - l - r) * (n <= 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(n - 1)); };
  auto Y = [&](double c) { return t + (H - t - b) * (1 - c / ymax); };
  Svg s(W, H);
  s.text({8, 18}, title, "font-size=\"13\"");
  s.line({l, t}, {l, H - b}, "stroke=\"#333\"");
  s.line({l, H - b}, {W - r, H - b}, "stroke=\"#333\"");
  for (int k = 0; k <= 4; ++k) {
    const double c = ymax * k / 4;
    s.line({l - 4, Y(c)}, {l, Y(c)}, "stroke=\"#333\"");
    s.text({l - 6, Y(c) + 4}, fmt(c, 1), "text-anchor=\"end\"");
  }
  s.text({l, H - b + 16}, "1", "text-anchor=\"middle\"");
  s.text({W - r, H - b + 16}, std::to_string(n), "text-anchor=\"middle\"");
  s.text({(l + W - r) / 2, H - 8}, "run", "text-anchor=\"middle\"");
  s.text({14, (t + H - b) / 2}, "cost", "text-anchor=\"middle\" transform=\"rotate(-90 14 " + fmt((t + H - b) / 2, 1) + ")\"");
  if (std::isfinite(rep.bound)) {
    s.line({l, Y(rep.bound)}, {W - r, Y(rep.bound)}, "stroke=\"#dc3545\" stroke-dasharray=\"6,4\"");
    s.text({W - r, Y(rep.bound) - 4}, "E_p = " + fmt(rep.bound), "fill=\"#dc3545\" text-anchor=\"end\"");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const SimRun& run = rep.runs[i];
    bool viol = false, off = false;
    for (const SimIssueRecord& is : run.issues)
      viol = viol || is_violation(is.kind), off = off || is.kind == SimIssue::UnreachableElse || is.kind == SimIssue::PlanFailed;
    const char* style = viol                ? "fill=\"#dc3545\""
                        : off               ? "fill=\"#c9a227\""
                        : !run.completed    ? "fill=\"#888\""
                        : run.planned_motions ? "fill=\"#198754\""
                                            : "fill=\"#0d6efd\"";
    s.circle({X(i), Y(run.cost)}, n > 300 ? 1.5 : 2.5, style);
  }
  s.text({l + 8, t + 12}, "blue: completed, green: with run-time motions, amber: unreachable / no plan, red: violation, grey: other", "fill=\"#555\"");
  return s.finish();
}

}  // namespace rsc::sim
