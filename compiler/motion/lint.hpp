// Geometry warnings (lint): scene geometry that is legal but limits what the robot can do,
// found from the world model and the costmap's overlap tables. Each warning names the
// location or grasp in the scene file and says what to change.
#pragma once

#include "compiler/motion/costmap.hpp"
#include "compiler/world/world.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"

namespace rsc {

/// Adds warnings to `diags` from the costmap: a pre-place (holding an object with a grasp)
/// that overlaps an object that can stand at another location, or at the location itself:
/// every transfer through it needs that location empty, and a transfer to the occupied
/// location is impossible (a longer approach `distance` or more space between the locations
/// avoids it). Deterministic; one warning per (location, grasp) at most.
void lint_geometry(const Scene& scene, const World& world, const Costmap& cm, Diagnostics& diags);

/// Adds warnings to `diags` from the world alone (so also before a costmap that fails):
/// * a side approach whose pre-grasp lies beyond the object, seen from the robot's base: the
///   hand reaches around the object (a location yaw that faces the robot avoids it), judged
///   from the grasp geometry whether or not the location is reachable;
/// * a grasp that puts the fingertips (World::gripper_reach beyond the TCP) below the surface
///   an object stands on: GRASP and PLACE go into the support (one warning per grasp).
/// Deterministic.
void lint_world(const Scene& scene, const World& world, Diagnostics& diags);

}  // namespace rsc
