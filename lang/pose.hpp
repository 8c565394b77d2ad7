// Rotation conventions of the .rscene language (docs/rscene.md): roll-pitch-yaw angles are
// fixed-axis X-Y-Z rotations as in ROS REP 103, i.e. R = Rz(yaw) * Ry(pitch) * Rx(roll).
#pragma once

#include <array>

namespace rsc {

/// Unit quaternion [x, y, z, w] of R = Rz(yaw) * Ry(pitch) * Rx(roll) (REP 103).
[[nodiscard]] std::array<double, 4> quat_from_rpy(double roll, double pitch, double yaw);

}  // namespace rsc
