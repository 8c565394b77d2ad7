#include "compiler/motion/costmap.hpp"

namespace rsc {

void Costmap::allocate(std::size_t num_objects) {
  const std::size_t flags = num_objects * num_positions * num_grasps;
  grasp_ok.assign(flags, 0);
  place_ok.assign(flags, 0);
  pregrasp.assign(static_cast<std::size_t>(num_positions) * num_grasps, std::nullopt);
  rules.assign(roadmaps.size() * endpoints() * endpoints(), {});
  end_hits.assign(roadmaps.size() * endpoints() * num_positions, 0);
  primitive_hits.assign(flags * num_positions, 0);
  paths.clear();
}

}  // namespace rsc
