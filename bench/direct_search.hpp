// An independent k = 0 oracle for the soundness campaign (docs/campaign.md): is there a
// plain collision-checked pick-and-place plan that reaches the goal? Written apart from
// the cost map and the game: a best-first search over arrangements of the objects on the
// locations (pick object i at its location with grasp g, place it at a free location whose
// supports are occupied), where every step is checked in the continuous world with the
// world's collision checker against the objects where they actually stand:
//   * transit: a path from the hand's configuration to the canonical pre-grasp, planned on
//     a PRM of the static world (compiler/motion/online_planner.hpp, lazily checked against
//     the actual objects);
//   * grasp: the world's GRASP primitive (World::grasp_ok) and its approach waypoints
//     collision-free against the other objects, free hand in and holding out;
//   * transfer: a path planned the same way with the object attached;
//   * place: World::place_ok and the approach against the other objects.
// A found plan is a witness that the scene is solvable at k = 0.
//
// Consumes: a Scene, its World, the goal (object, location) pairs. Produces: solvable or
// not, the plan, and whether the search was cut by its budget. Deterministic. Never prints.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "compiler/world/world.hpp"
#include "lang/scene.hpp"

namespace rsc::campaign {

struct DirectSearchOptions {
  std::size_t max_expansions = 60;   ///< arrangements expanded at most
  std::size_t max_plans = 400;       ///< motion plans at most
  int milestones = 1000;             ///< of each PRM (free hand, each held shape and grasp)
  std::uint64_t seed = 1;
};

struct DirectSearchResult {
  bool solvable = false;
  bool exhausted = false;            ///< the budget ended the search before it was decided
  std::vector<std::string> plan;     ///< "pick a at l1 with top", "place a at l3", ...
  std::size_t expansions = 0, plans = 0;
};

DirectSearchResult direct_search(const Scene& scene, const World& world, const std::vector<std::pair<int, int>>& goal,
                                 const DirectSearchOptions& opts = {});

}  // namespace rsc::campaign
