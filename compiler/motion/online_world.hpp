// The world side of run-time planning (paper Sec. V-B): the grasp geometry of an object at
// an arbitrary observed pose (not one of the positions L+), the GRASP primitive's check
// there against the other objects' actual poses, and the seeded static roadmaps the lazy
// query of online_planner.hpp runs on. Taken from `rsc simulate` (compiler/sim/sim.cpp:
// Runner::pregrasp_tcp_at, approach_ok, online_roadmap) for the companion planning library
// (runtime/planning, rsc/planning.hpp); compiler/sim will use these too once it plans
// through that library.
//
// Consumes: a World and the objects' observed frames. Produces: TCP poses, verdicts with a
// readable reason, roadmaps. Deterministic.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "compiler/motion/roadmap.hpp"
#include "compiler/world/world.hpp"

namespace rsc::motion {

/// The objects as observed: each object's frame (bottom centre), and the held object with
/// its grasp (-1 if none; its frame is ignored).
struct ObservedObjects {
  std::vector<Eigen::Isometry3d> frame;
  int held = -1;
  int grasp = -1;
};

/// The pre-grasp TCP of grasp g for an object whose frame is at `frame`:
/// World::pregrasp_tcp(p, g) = raise(p) * pose(p) * X_g with X_g shared by every position
/// (world.hpp); the same X_g at another frame, taken from position 0.
[[nodiscard]] Eigen::Isometry3d pregrasp_tcp_at(const World& world, const Eigen::Isometry3d& frame, int g);
/// The TCP holding object i (frame at `frame`) with grasp g.
[[nodiscard]] Eigen::Isometry3d grasp_tcp_at(const World& world, int i, const Eigen::Isometry3d& frame, int g);

/// Sets the checker's objects to every observed object but `except` and the held one, and
/// attaches the held one (or detaches).
void set_observed_objects(const World& world, CollisionChecker& checker, const ObservedObjects& obs, int except = -1);

/// "w1 at (0.30, 0.40)" for object i.
[[nodiscard]] std::string object_at(const World& world, const ObservedObjects& obs, int i);

/// What the straight motion a → b (a == b: the configuration) hits in the observed world,
/// checked at `resolution`: "a static obstacle or the robot itself", or the objects that
/// hit it alone (comma-separated), or "the objects together"; "" if it is free. Leaves the
/// checker with the observed objects set (set_observed_objects).
[[nodiscard]] std::string culprit(const World& world, CollisionChecker& checker, const ObservedObjects& obs,
                                  const double* a, const double* b, double resolution);

/// The GRASP primitive for object i at its observed frame with grasp g from the free hand
/// at `pre`, as World checks it at the positions of L+ (World::grasp_ok: the hand at the
/// pre-grasp clear of the object, the object held there clear, the straight TCP line
/// pre-grasp → grasp followed by IK at approach_step with joint jumps at most
/// max_joint_step, free hand and object lifted by place_lift collision-free), here against
/// the other objects' observed poses as well. False with `why` (and `*who`: what was hit,
/// when a collision) otherwise. Leaves the checker with the observed objects set.
bool approach_ok(const World& world, CollisionChecker& checker, const ObservedObjects& obs, int i, int g,
                 const Config& pre, std::string& why, std::string* who = nullptr);

/// The run-time pre-grasp of object i at its observed frame with grasp g: the canonical IK
/// of pregrasp_tcp_at (World::canonical_ik: collision-free against the static world, the
/// nearest home), its primitive checked by approach_ok. nullopt with `why` (and `*no_ik`
/// true when there is no IK solution at all, `*who` what a collision hit).
[[nodiscard]] std::optional<Config> runtime_pregrasp(const World& world, CollisionChecker& checker,
                                                     const ObservedObjects& obs, int i, int g, std::string& why,
                                                     bool* no_ik = nullptr, std::string* who = nullptr);

/// The seed of the run-time roadmap of attachment (shape, grasp) ((-1, -1): free hand):
/// from the caller's seed, the scene's planner.seed and the attachment only, so every query
/// and every thread sees the same roadmap (as `rsc simulate` seeds them).
[[nodiscard]] std::uint64_t online_roadmap_seed(std::uint64_t seed, std::uint64_t planner_seed, int shape, int grasp);

/// A roadmap valid against the static obstacles with object shape `shape` held with
/// `grasp` (both -1: the free hand): paper Alg. 2 line 2, no endpoints, one thread.
[[nodiscard]] Roadmap build_static_roadmap(const World& world, int shape, int grasp, std::size_t milestones,
                                           int neighbors, std::uint64_t seed, double resolution,
                                           const CostMetric& metric);

}  // namespace rsc::motion
