// The static core of the planning library (runtime/planning/CMakeLists.txt): what
// `rsc simulate` (compiler/sim) needs on top of rsc/planning.hpp to plan through the same
// code a controller links. Internal: not installed, not part of rsc_planning.so's API (its
// symbols are outside rsc::planning, so the version script keeps them local).
#pragma once

#include <memory>

#include <Eigen/Geometry>

#include "compiler/world/world.hpp"
#include "lang/scene.hpp"
#include "rsc/planning.hpp"

namespace rsc::planning_core {

/// The runtime's pose of a frame: translation, unit quaternion [x, y, z, w] with w >= 0.
[[nodiscard]] rt::ObjPose pose_of(const Eigen::Isometry3d& t);

struct Access {
  /// A Planner over a scene and World already built for `table` (as `rsc simulate` has
  /// them): no loading and no identity checks — the caller built both for this table. Both
  /// must outlive the planner. nullptr if the table is null or invalid, or the options bad.
  static std::unique_ptr<planning::Planner> over(const Scene& scene, const World& world,
                                                 std::shared_ptr<const rt::StrategyTable> table,
                                                 const planning::PlannerOptions& options);
};

}  // namespace rsc::planning_core
