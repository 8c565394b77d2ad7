// Geometry warnings (compiler/motion/lint.hpp).
#include "compiler/motion/lint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lang/text.hpp"

namespace rsc {

namespace {

// World-frame bounds of shape s with its centre at `pose` (a box around cylinders and spheres).
struct Extent {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
};
// Horizontal distance between two extents' footprints (0 when they overlap).
double xy_gap(const Extent& a, const Extent& b) {
  const double dx = std::max({0.0, a.lo.x() - b.hi.x(), b.lo.x() - a.hi.x()});
  const double dy = std::max({0.0, a.lo.y() - b.hi.y(), b.lo.y() - a.hi.y()});
  return std::hypot(dx, dy);
}
Extent extent(const World& world, int s, const Eigen::Isometry3d& pose) {
  const Shape& sh = world.shapes()[static_cast<std::size_t>(s)];
  std::vector<Eigen::Vector3d> pts;
  auto box = [&](double x, double y, double z) {
    for (int c = 0; c < 8; ++c) pts.emplace_back((c & 1) ? x / 2 : -x / 2, (c & 2) ? y / 2 : -y / 2, (c & 4) ? z / 2 : -z / 2);
  };
  switch (sh.kind) {
    case Shape::Kind::Box: box(sh.size[0], sh.size[1], sh.size[2]); break;
    case Shape::Kind::Cylinder: box(2 * sh.radius, 2 * sh.radius, sh.length); break;
    case Shape::Kind::Sphere: box(2 * sh.radius, 2 * sh.radius, 2 * sh.radius); break;
    case Shape::Kind::Capsule: box(2 * sh.radius, 2 * sh.radius, sh.length + 2 * sh.radius); break;
    case Shape::Kind::Mesh: pts = world.shape_mesh_vertices(s); break;
  }
  Extent e;
  e.lo = e.hi = pose.translation();
  if (pts.empty()) return e;
  e.lo.setConstant(std::numeric_limits<double>::infinity());
  e.hi = -e.lo;
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d w = pose * p;
    e.lo = e.lo.cwiseMin(w);
    e.hi = e.hi.cwiseMax(w);
  }
  return e;
}

}  // namespace

void lint_geometry(const Scene& scene, const World& world, const Costmap& cm, Diagnostics& diags) {
  const std::uint32_t m = cm.num_locations;
  const std::uint32_t G = cm.num_grasps;
  const auto n = static_cast<int>(scene.objects.size());
  // 1. Pre-places overlapping objects at locations.
  // overlap[(l*G + g)*m + q]: the objects that pre-place overlaps standing at q (reported here).
  std::vector<std::uint64_t> overlap(static_cast<std::size_t>(m) * G * m, 0);
  for (std::uint32_t l = 0; l < m; ++l)
    for (std::uint32_t g = 0; g < G; ++g) {
      const std::uint32_t e = cm.endpoint(l, g);
      std::string what;
      for (std::size_t r = 1; r < cm.roadmaps.size(); ++r) {
        if (cm.roadmaps[r].grasp != static_cast<int>(g) || cm.at(r, e, e).empty()) continue;
        for (std::uint32_t q = 0; q < m; ++q) {
          const std::uint64_t hit = cm.end_hit(r, e, q);
          if (hit == 0) continue;
          overlap[(static_cast<std::size_t>(l) * G + g) * m + q] |= hit;
          int held_i = -1;
          for (int i = 0; i < n && held_i < 0; ++i)
            if (cm.object_shape[static_cast<std::size_t>(i)] == cm.roadmaps[r].shape && world.grasp_ok(i, l, static_cast<int>(g)))
              held_i = i;
          if (held_i < 0) continue;
          const std::string held = scene.objects[static_cast<std::size_t>(held_i)].name;
          std::string objs;
          for (int i = 0; i < n; ++i)
            if (i != held_i && ((hit >> i) & 1u))
              objs += (objs.empty() ? "" : ", ") + scene.objects[static_cast<std::size_t>(i)].name;
          if (objs.empty()) continue;
          const std::string entry = "holding " + held + " it overlaps " + objs + " standing at " +
                                    (q == l ? "`" + scene.locations[l].name + "` itself" : "`" + scene.locations[q].name + "`");
          if (what.find(entry) == std::string::npos) what += (what.empty() ? "" : "; ") + entry;
        }
      }
      if (!what.empty())
        diags.warning(scene.locations[l].loc,
                      "the pre-place of `" + scene.locations[l].name + "` with grasp `" + scene.grasps[g].name +
                          "` is low: " + what + ". A transfer through it needs those locations empty, and one to the location "
                          "itself while it is occupied is impossible",
                      "raise the grasp's approach `distance` (the held object must clear the tallest object nearby) "
                      "or move the locations apart");
    }
  // 2. Pre-places lower than a neighbour (and not overlapping it, which 1. reports): holding object i at the pre-place of (l, g), its
  // bottom is below the top of an object j that can stand at a location q next to l (their
  // footprints within 3 cm). Motions from or to the pre-place must then rise first or go
  // around j. Reported once per (l, g), with the tallest such neighbour; pre-places that
  // overlap j outright are lint_geometry's.
  constexpr double kNear = 0.03;
  for (std::uint32_t l = 0; l < m; ++l)
    for (std::uint32_t g = 0; g < G; ++g) {
      const Eigen::Isometry3d tcp = world.pregrasp_tcp(l, static_cast<int>(g));
      const Eigen::Isometry3d frame_inv = to_iso(scene.grasps[g].frame).inverse();
      double worst = 0;
      std::string text;
      for (int i = 0; i < n; ++i) {
        if (!world.grasp_applies(i, static_cast<int>(g))) continue;
        const Extent held = extent(world, world.object_shape(i), tcp * frame_inv);
        for (std::uint32_t q = 0; q < m; ++q) {
          if (q == l) continue;
          for (int j = 0; j < n; ++j) {
            if (j == i || ((overlap[(static_cast<std::size_t>(l) * G + g) * m + q] >> j) & 1u) != 0) continue;
            const Eigen::Isometry3d at_q = world.object_shape_pose(j, world.position_pose(q));
            const Extent nb = extent(world, world.object_shape(j), at_q);
            const double gap = xy_gap(held, nb);
            const double below = nb.hi.z() - held.lo.z();
            if (gap > kNear || below <= 1e-3 || below <= worst) continue;
            worst = below;
            text = "holding `" + scene.objects[static_cast<std::size_t>(i)].name + "` there its bottom is " +
                   format_fixed(100 * below, 1) + " cm below the top of `" + scene.objects[static_cast<std::size_t>(j)].name +
                   "` standing at the neighbouring `" + scene.locations[q].name + "` (" + format_fixed(100 * gap, 1) +
                   " cm apart, footprints)";
          }
        }
      }
      if (text.empty()) continue;
      diags.warning(scene.locations[l].loc,
                    "the pre-place of `" + scene.locations[l].name + "` with grasp `" + scene.grasps[g].name +
                        "` is lower than a neighbour: " + text +
                        ". A motion from or to it must rise first or pass around that object",
                    "raise the grasp's approach `distance` by at least " + format_fixed(worst, 3) +
                        " m, or move the locations apart");
    }
}

void lint_world(const Scene& scene, const World& world, Diagnostics& diags) {
  const auto m = static_cast<std::uint32_t>(scene.locations.size());
  const auto G = static_cast<std::uint32_t>(scene.grasps.size());
  const auto n = static_cast<int>(scene.objects.size());
  // 2. Side approaches from beyond the object, judged from the grasp's geometry alone, so
  // that the warning also explains a location this approach leaves unreachable.
  const Eigen::Vector3d base(scene.robot.base.xyz[0], scene.robot.base.xyz[1], scene.robot.base.xyz[2]);
  auto applies = [&](std::uint32_t g) {
    for (int i = 0; i < n; ++i)
      if (world.grasp_applies(i, static_cast<int>(g))) return true;
    return false;
  };
  for (std::uint32_t l = 0; l < m; ++l)
    for (std::uint32_t g = 0; g < G; ++g) {
      if (!applies(g)) continue;
      const Eigen::Vector3d pre = world.pregrasp_tcp(l, static_cast<int>(g)).translation();
      const Eigen::Vector3d at = world.position_pose(l).translation();
      Eigen::Vector3d d = at - pre;  // the approach, roughly
      const Eigen::Vector3d out(at.x() - base.x(), at.y() - base.y(), 0);
      const double horizontal = std::hypot(d.x(), d.y());
      if (horizontal < 0.5 * d.norm() || out.norm() < 1e-6) continue;  // a top approach
      const double along = (d.x() * out.x() + d.y() * out.y()) / (horizontal * out.norm());
      if (along < -0.5)
        diags.warning(scene.locations[l].loc,
                      "grasp `" + scene.grasps[g].name + "` approaches `" + scene.locations[l].name +
                          "` from beyond the object, towards the robot: the hand must reach around it",
                      "yaw the location to face the robot (rpy: [0, 0, atan2(y, x)]) so that side grasps come from "
                      "the robot's side");
    }
  // 3. Fingers below the support: the gripper reaches gripper_reach() beyond the TCP along the
  // TCP's z; at the grasp pose that point must not be below the location's surface (its
  // frame's xy plane, where the object stands). Once per (grasp, object), at the grasp.
  const double reach = world.gripper_reach();
  if (reach > 0)
    for (std::uint32_t g = 0; g < G; ++g) {
      const Grasp& gr = scene.grasps[g];
      std::string objs, first_loc;
      double worst = 0;
      for (int i = 0; i < n; ++i) {
        if (!world.grasp_applies(i, static_cast<int>(g))) continue;
        const Object& o = scene.objects[static_cast<std::size_t>(i)];
        for (std::uint32_t l = 0; l < m; ++l) {
          const Eigen::Isometry3d tcp = world.grasp_tcp(i, l, static_cast<int>(g));
          const Eigen::Vector3d tip = tcp * Eigen::Vector3d(0, 0, reach);
          const Eigen::Isometry3d& loc = world.position_pose(l);
          const double depth = -(loc.inverse() * tip).z();  // below the surface: > 0
          if (depth <= 1e-3) continue;
          objs += (objs.empty() ? "`" : ", `") + o.name + "`";
          if (first_loc.empty()) first_loc = scene.locations[l].name;
          worst = std::max(worst, depth);
          break;
        }
      }
      if (objs.empty()) continue;
      diags.warning(gr.loc,
                    "grasp `" + gr.name + "` puts the fingertips up to " + format_fixed(100 * worst, 1) +
                        " cm below the surface the object stands on (" + objs + ", e.g. at `" + first_loc +
                        "`): the gripper reaches " + format_fixed(reach, 3) +
                        " m beyond the TCP, so GRASP and PLACE go into the support",
                    "move the TCP back along the approach by at least " + format_fixed(worst, 3) +
                        " m (for a top grasp: frame z >= " + format_fixed(reach, 3) + " - height/2)");
    }
}

}  // namespace rsc
