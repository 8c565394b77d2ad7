// Run-time motion planning (paper Sec. V-B: "for Transit and Transfer actions ... a
// sampling-based motion planner is called at runtime"; used by `rsc simulate`,
// compiler/sim/sim.hpp, for motions the abstraction did not plan, e.g. to an object lying
// at an Else pose that is not one of the sampled Else positions).
//
// A base roadmap is the project's PRM (roadmap.hpp build_roadmap: OMPL's seeded sampler
// and nearest neighbours, milestones valid against the static obstacles with the roadmap's
// object attached). A query copies it, inserts the start and goal as milestones (joined to
// their 2k nearest and to each other) and searches it lazily (LazyPRM, Bohlin & Kavraki
// 2000) with the project's A* (best_path): milestones and edges on the current best path
// are checked with the caller's checks (the actual world: object poses, held object), an
// invalid one is excluded and the search repeated. The found path is shortcut greedily and
// re-checked at a finer step; a failed re-check excludes the edge and searches again.
//
// Consumes: a Roadmap and the caller's state/motion checks. Produces: joint waypoints.
// Deterministic: the result depends only on the roadmap, the query and the checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "compiler/motion/roadmap.hpp"

namespace rsc::motion {

/// Appends the configurations `qs` to `rm` as milestones: each joined to its `2*neighbors`
/// nearest vertices of `rm` (by `metric`; ties by vertex id) and to every other inserted one;
/// the adjacency is rebuilt. Existing vertex and edge ids are unchanged (new edges are
/// appended, so `rm.edges` is no longer sorted by (u, v)). Returns the new vertex ids.
std::vector<std::uint32_t> insert_milestones(Roadmap& rm, const std::vector<Config>& qs, int neighbors,
                                             const CostMetric& metric);

/// True iff a configuration (dof values) is free in the actual world.
using StateCheck = std::function<bool(const double* q)>;
/// True iff the straight joint motion a → b is free, checking states at most `step` apart
/// (max-norm of the joint differences), both ends included.
using MotionCheck = std::function<bool(const double* a, const double* b, double step)>;

struct OnlineParams {
  int neighbors = 12;              ///< k of the start/goal connection (2k nearest)
  double resolution = 0.01;        ///< rad: step of the lazy edge checks
  double recheck_resolution = 0.0025;  ///< rad: step of the final path re-check
  std::size_t max_searches = 400;  ///< A* searches at most (then: no path)
  std::size_t shortcut_tries = 64; ///< shortcut attempts at most
};

struct OnlineStats {
  std::size_t searches = 0;        ///< best_path calls
  std::size_t states_checked = 0;  ///< milestones checked
  std::size_t edges_checked = 0;   ///< edges (and shortcuts) checked at the resolution
  std::size_t rechecks_failed = 0; ///< path segments that failed the fine re-check
};

/// A run-time planned path from `from` to `to`: waypoints (from first, to last), collision
/// free by `state_ok` / `motion_ok` at params.recheck_resolution, or nullopt when the roadmap
/// has none (within params.max_searches). `base` is not modified.
std::optional<std::vector<Config>> plan_online(const Roadmap& base, const CostMetric& metric, const Config& from,
                                               const Config& to, const StateCheck& state_ok,
                                               const MotionCheck& motion_ok, const OnlineParams& params,
                                               OnlineStats* stats = nullptr);

}  // namespace rsc::motion
