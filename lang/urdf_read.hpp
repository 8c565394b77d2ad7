// Reading a URDF with urdfdom without letting it print (libraries never print): its
// console_bridge log is captured while it parses. Used by the scene loader's checks of
// `robot:` and by the world model (compiler/world/robot_model.cpp).
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <string>

namespace rsc {

/// The URDF at `path` as urdfdom parses it; nullptr when it cannot, with `error` set to
/// urdfdom's first error message or exception text (empty when it gave none).
[[nodiscard]] urdf::ModelInterfaceSharedPtr parse_urdf_quietly(const std::string& path, std::string& error);

}  // namespace rsc
