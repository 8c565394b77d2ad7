// Geometry warnings (lint): scene geometry that is legal but limits what the robot can do,
// found from the world model and the costmap's overlap tables. Each warning names the
// location or grasp in the scene file and says what to change.
#pragma once

#include "compiler/motion/costmap.hpp"
#include "compiler/world/world.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"

namespace rsc {

/// Adds warnings to `diags`:
/// * a pre-place (holding an object with a grasp) that overlaps an object that can stand at
///   another location, or at the location itself: every transfer through it needs that
///   location empty, and a transfer to the occupied location is impossible (a longer
///   approach `distance` or more space between the locations avoids it);
/// * a side approach whose pre-grasp lies beyond the object, seen from the robot: the hand
///   reaches around the object (a location yaw that faces the robot avoids it).
/// Deterministic; one warning per (location, grasp) at most for each kind.
void lint_geometry(const Scene& scene, const World& world, const Costmap& cm, Diagnostics& diags);

}  // namespace rsc
