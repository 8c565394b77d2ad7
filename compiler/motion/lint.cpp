// Geometry warnings (compiler/motion/lint.hpp).
#include "compiler/motion/lint.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rsc {

void lint_geometry(const Scene& scene, const World& world, const Costmap& cm, Diagnostics& diags) {
  const std::uint32_t m = cm.num_locations;
  const std::uint32_t G = cm.num_grasps;
  const auto n = static_cast<int>(scene.objects.size());
  // 1. Pre-places overlapping objects at locations.
  for (std::uint32_t l = 0; l < m; ++l)
    for (std::uint32_t g = 0; g < G; ++g) {
      const std::uint32_t e = cm.endpoint(l, g);
      std::string what;
      for (std::size_t r = 1; r < cm.roadmaps.size(); ++r) {
        if (cm.roadmaps[r].grasp != static_cast<int>(g) || cm.at(r, e, e).empty()) continue;
        for (std::uint32_t q = 0; q < m; ++q) {
          const std::uint64_t hit = cm.end_hit(r, e, q);
          if (hit == 0) continue;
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
  // 2. Side approaches from beyond the object, judged from the grasp's geometry alone, so
  // that the warning also explains a location this approach leaves unreachable.
  const Eigen::Vector3d base(scene.robot.base.xyz[0], scene.robot.base.xyz[1], scene.robot.base.xyz[2]);
  auto applies = [&](std::uint32_t g) {
    const Grasp& gr = scene.grasps[g];
    if (gr.classes.empty()) return n > 0;
    for (const Object& o : scene.objects)
      for (const std::string& c : gr.classes)
        if (c == o.name || std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) return true;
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
}

}  // namespace rsc
