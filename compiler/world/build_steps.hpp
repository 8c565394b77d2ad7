// The steps of World::build (world.cpp), in the order it runs them, and the helpers they
// share (not a public header). Each step fills part of World::Impl:
//   robot_model.cpp    the URDF as links, joints and collision parts; planning joints, the
//                      kinematic chain, home; the link pairs checked for self-collision
//   scene_geometry.cpp static obstacles, object shapes and grasp frames of the scene
//   grasps.cpp         the positions L+, canonical pre-grasps and the GRASP/PLACE sweeps
//                      (paper Sec. IV-B), and why a location is unreachable
//   else_sampling.cpp  the Else samples (paper Alg. 1 line 4)
//   kinematics.cpp     forward and inverse kinematics used by all of them
// A step that returns false has put an error into `diags`: build() returns nullptr.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "compiler/world/world_impl.hpp"

namespace rsc::world_build {

inline constexpr double kTwoPi = 6.283185307179586476925;

/// Uniform double in [0, 1) from a 64-bit engine, identical on every platform.
inline double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// ---- kinematics.cpp ---------------------------------------------------------------------

/// A random restart of the IK solver: every joint uniform within its limits, clipped to
/// [-pi, pi] (draws one number per joint).
void random_config(const World::Impl& w, std::mt19937_64& rng, Config& q);
/// Any IK solution of `target` within the joint limits, collisions ignored, from the seeds
/// of World::canonical_ik (home, then canonical_restarts random restarts).
std::optional<Config> any_ik(const World::Impl& w, const Eigen::Isometry3d& target);

// ---- robot_model.cpp --------------------------------------------------------------------

/// Refuses a URDF over WorldOptions::max_urdf_bytes, parses it (urdfdom's log captured) and
/// fills links and joints depth-first from the root, children by name, with the collision
/// parts of every link. False if the URDF cannot be read; mesh errors go to `diags` only.
bool read_urdf(World::Impl& w, Diagnostics& diags, const MeshLimits& limits);
/// The scene's planning joints (limits), the end-effector link and the kinematic chain to
/// it, base, TCP, home and joint weights. False on the errors after which nothing else can
/// be checked (unknown joints or link, a home of the wrong size); a home outside the limits
/// is an error that does not stop the build here.
bool planning_joints(World::Impl& w, Diagnostics& diags, std::size_t errors_before);
/// Rigid bodies, then the link pairs checked for self-collision: not in one body, not joined
/// by a planning joint, not listed in `allowed_collisions` (warns on unknown link names).
void collision_pairs(World::Impl& w, Diagnostics& diags);
/// Warnings about the robot at home: base links overlapping an obstacle (ignored contacts)
/// and a home configuration in collision.
void check_home(World::Impl& w, Diagnostics& diags);

// ---- scene_geometry.cpp -----------------------------------------------------------------

/// FCL geometry of the scene's obstacles and distinct object shapes; grasp frames,
/// approach directions and which grasps apply to which object. Mesh errors go to `diags`.
void scene_geometry(World::Impl& w, Diagnostics& diags, const MeshLimits& limits);

// ---- grasps.cpp -------------------------------------------------------------------------

/// The locations as the first positions of L+, with empty grasp tables.
void place_locations(World::Impl& w);
/// Canonical pre-grasps and GRASP/PLACE flags at every location. False when the IK work
/// budget (WorldOptions::max_ik_iterations) is spent: a resource-limit error.
bool location_grasps(const World& world, World::Impl& w, Diagnostics& diags);
/// Warnings (World::grasp_diagnostics) saying why a location is unreachable with a grasp,
/// for an object, or at all.
void explain_unreachable(const World& world, World::Impl& w);

/// (Shared with else_sampling.cpp.) Pre-grasps and primitive flags of position p; false,
/// with `what` naming the query, when the IK work budget is spent before it.
bool compute_position(const World& world, World::Impl& w, CollisionChecker& checker, std::uint32_t p,
                      std::string& what);
/// The error of an exhausted IK work budget (compute_position returned false).
void ik_budget_error(const World::Impl& w, const SrcLoc& where, const std::string& what, Diagnostics& diags);
/// Every object could be grasped and placed at p with some grasp.
bool every_object_graspable(const World::Impl& w, std::uint32_t p);
/// Resizes the grasp tables to the positions, keeping the values of earlier positions.
void resize_grasp_tables(World::Impl& w);
/// The object shapes standing at each position (World::Impl::position_shapes).
void update_position_shapes(World::Impl& w);

// ---- else_sampling.cpp ------------------------------------------------------------------

/// Draws the Else samples of the scene's `else` region (nothing without one): seeded,
/// uniform on the region, kept when far enough from every position, clear of static
/// obstacles, graspable for every object and in the way of no other position. False when
/// the IK work budget is spent; fewer samples than asked is a warning.
bool sample_else(const World& world, World::Impl& w, Diagnostics& diags);

}  // namespace rsc::world_build
