// The motion stage (paper Sec. IV-C, Algorithms 2 and 3): World ─▶ roadmaps ─▶ Costmap.
// Consumes the scene and its world model (compiler/world/world.hpp); produces the
// Costmap of compiler/motion/costmap.hpp with a witness path for every stored cost.
// The algorithms themselves, over an abstract MotionSpace, are in roadmap.hpp.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/motion/costmap.hpp"
#include "compiler/motion/roadmap.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"

namespace rsc {

class World;

/// Figures of one build that the Costmap itself does not keep (for reports and benches).
struct CostmapStats {
  struct Roadmap {
    std::string name;
    std::size_t edges_checked = 0;    ///< roadmap edges validated (lazily, at the resolution)
    std::size_t edges_valid = 0;      ///< of those, collision-free
    std::size_t edges_rechecked = 0;  ///< edges of witnesses re-checked at resolution / 4
    std::size_t rounds = 0;           ///< lazy search rounds
    std::size_t pairs = 0;            ///< start-goal pairs planned (a < b)
    std::size_t searches = 0;         ///< best-path searches (Alg. 3: one per condition set)
    std::size_t dropped = 0;          ///< rules whose witness failed the dense re-check
    std::size_t truncated = 0;        ///< pairs where Alg. 3 hit its exploration cap
    std::vector<std::string> unreachable;  ///< endpoints with no path to any other
  };
  std::vector<Roadmap> roadmaps;
  double seconds = 0;  ///< wall time of build_costmap
};

/// Copies the world's parts into a Costmap: num_locations, num_positions, num_grasps, dof,
/// home, else_poses, shapes, object_shape, pregrasp, grasp_ok, place_ok (these tables are
/// (re)sized here; call Costmap::allocate BEFORE this, since allocate clears them). Other
/// fields are untouched. Adds to `diags` the warnings World::build found: unreachable
/// locations and infeasible grasps by name, and a short Else sampling. A world built
/// without grasps (WorldOptions::compute_grasps false) leaves those three tables empty.
void compute_grasps(const World& world, Costmap& cm, Diagnostics& diags);

/// The joint space of `world` for one roadmap: its joint limits, `num_positions` position
/// obstacles, and per-thread checkers over the world's CollisionChecker with the object of
/// shape `shape` held with `grasp` (both -1: the free hand). The costmap stage's roadmaps
/// and the simulator's run-time roadmaps are built over it.
[[nodiscard]] motion::MotionSpace world_motion_space(const World& world, int shape, int grasp,
                                                     std::uint32_t num_positions);

/// The scene's edge-checking step: planner.resolution, or 0.01 rad when it is not positive.
[[nodiscard]] double planner_resolution(const Scene& scene);

/// Roadmap parameters from the scene (planner.neighbors, planner_resolution, the costs'
/// metric) with the given size, sampler seed and worker threads.
[[nodiscard]] motion::RoadmapParams roadmap_params(const Scene& scene, std::size_t milestones, std::uint64_t seed,
                                                   int threads);

/// Knobs of the costmap stage that are not part of the scene.
struct CostmapOptions {
  /// Worker threads; 0 = use the scene's planner.threads (0 there = hardware concurrency).
  /// Results are identical for any thread count.
  int threads = 0;
  /// Called (from the calling thread only) as work advances: stage is "roadmap <name>"
  /// (done/total = milestones sampled) or "rules <name>" (done/total = endpoint pairs
  /// finished). May be empty.
  std::function<void(std::string_view stage, std::size_t done, std::size_t total)> progress;
  /// Roadmap size multiplier (the density check uses 2); 1 = the scene's planner.milestones.
  int milestone_factor = 1;
  /// If set, receives the figures of this build.
  CostmapStats* stats = nullptr;
};

/// Builds the costmap: grasp geometry (World::compute_grasps fills pregrasp / grasp_ok /
/// place_ok), one roadmap for the free hand and one per (object shape, grasp), then the
/// rules of Algorithm 2 or 3 (scene.planner.algorithm) for every endpoint pair, each with
/// a witness path re-checked at a quarter of the planner resolution. Fills RoadmapInfo.
/// Returns nullopt (with errors in `diags`) only when the world cannot be used at all;
/// unreachable endpoints are reported as warnings.
std::optional<Costmap> build_costmap(const Scene& scene, const World& world, Diagnostics& diags,
                                     const CostmapOptions& opts = {});

/// Deterministic JSON table of the costmap ("rsc-costmap/1"): positions by name
/// (locations, then "else#k"), grasps by name, roadmaps, pre-grasp configurations and
/// every rule with its condition by position name, cost and witness path index.
[[nodiscard]] std::string costmap_to_json(const Costmap& cm, const Scene& scene);

/// DOT graph: positions (and home) as nodes; on each edge the cheapest unconditional
/// free-hand cost between the two positions (over their grasps), and the conditions of
/// cheaper conditional rules as labels. With more than `max_edges` edges only `max_edges`
/// are drawn — every edge of home, then the cheapest (by their least cost) — and a note
/// node says how many of how many; `dropped` (if given) receives the number left out.
[[nodiscard]] std::string costmap_to_dot(const Costmap& cm, const Scene& scene,
                                         std::size_t max_edges = static_cast<std::size_t>(-1),
                                         std::size_t* dropped = nullptr);

/// Human-readable summary: per roadmap milestones, edges, collision checks, seconds;
/// unreachable endpoints; rule counts.
[[nodiscard]] std::string costmap_report(const Costmap& cm);
/// Same, with positions and grasps by name and the figures of `stats` if given.
[[nodiscard]] std::string costmap_report(const Costmap& cm, const Scene& scene, const CostmapStats* stats = nullptr);

/// Result of rebuilding the costmap with twice the milestones (costs should stop
/// improving noticeably when the roadmap doubles).
struct DensityCheck {
  std::size_t compared = 0;        ///< (roadmap, a, b) entries finite in both costmaps
  double mean_rel_change = 0;      ///< mean of (cost - cost2x) / cost over compared entries
  double max_rel_change = 0;       ///< largest such value (may be negative: got worse)
  std::size_t only_dense = 0;      ///< entries finite only in the 2x costmap
  std::size_t only_base = 0;       ///< entries finite only in the base costmap
  double seconds = 0;              ///< wall time of the 2x build
};

/// Compares, per (roadmap, a, b), the cheapest rule cost of `base` with that of a costmap
/// built with twice the milestones. Returns nullopt if the rebuild fails.
std::optional<DensityCheck> costmap_density_check(const Scene& scene, const World& world,
                                                  const Costmap& base, Diagnostics& diags,
                                                  const CostmapOptions& opts = {});

/// Compares the cheapest rule costs of two costmaps of the same scene (used by the above).
[[nodiscard]] DensityCheck compare_costmaps(const Costmap& base, const Costmap& dense);

}  // namespace rsc
