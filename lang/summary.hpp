// A short, deterministic, human-readable summary of a resolved scene: what `rsc check`
// prints for a valid `.rscene` file.
#pragma once

#include <string>

#include "lang/scene.hpp"

namespace rsc {

/// Robot (URDF file name, end-effector link, joints, home), objects by class, locations,
/// Else region, grasps and the objects they apply to, the task (budget E, human moves k,
/// normalised formula, propositions), costs and planner parameters. Contains no absolute
/// paths, so it is the same on every machine. Ends with a newline.
[[nodiscard]] std::string describe_scene(const Scene& scene);

}  // namespace rsc
