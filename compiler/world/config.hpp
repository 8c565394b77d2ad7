// A joint configuration: one value per planning joint, in the scene's joint order (rad; m for
// prismatic joints). The world model and every later stage share this type.
#pragma once

#include <vector>

namespace rsc {

using Config = std::vector<double>;

}  // namespace rsc
