#include "compiler/motion/costmap.hpp"

namespace rsc {

void Costmap::allocate(std::size_t num_objects) {
  const std::size_t flags = num_objects * num_positions * num_grasps;
  grasp_ok.assign(flags, 0);
  place_ok.assign(flags, 0);
  pregrasp.assign(static_cast<std::size_t>(num_positions) * num_grasps, std::nullopt);
  rules.assign(roadmaps.size() * endpoints() * endpoints(), {});
  endpoint_blockers.assign(endpoints(), {});
  paths.clear();
}

}  // namespace rsc
