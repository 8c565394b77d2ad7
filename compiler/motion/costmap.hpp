// The costmap (paper Sec. IV-C, Algorithms 2 and 3): for each roadmap and each pair of
// endpoint configurations, conditional costs with witness paths. This header is the data
// contract between the motion stage (producer) and the abstraction (consumer).
//
// Positions L+ are numbered 0..P-1: the scene's locations first (index = location index),
// then the Else samples. Endpoints of a roadmap are numbered 0 = home, then
// 1 + p*G + g for position p and grasp g (G = number of scene grasps): the canonical
// pre-grasp (= pre-place) configuration of grasp g at position p.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compiler/world/config.hpp"
#include "lang/scene.hpp"

namespace rsc {

/// A conditional cost (docs/semantics.md "Costmap conditions"): valid in a state where no object
/// other than the one acted on stands at any location in `cond`, and, if `cond` holds an
/// Else sample, no other object is in Else. An empty `cond` is unconditional.
struct CostRule {
  std::vector<std::uint32_t> cond;  ///< sorted positions of L+
  double cost = 0;
  std::uint32_t path = 0;           ///< index into Costmap::paths (the witness)
};

struct RoadmapInfo {
  std::string name;        ///< "free" or "hold:<shape>:<grasp>"
  int shape = -1;          ///< -1 for the free hand, else a Costmap shape index
  int grasp = -1;          ///< -1 for the free hand
  std::size_t milestones = 0;
  std::size_t edges = 0;
  std::size_t collision_checks = 0;
  double seconds = 0;
};

struct Costmap {
  PlannerSpec::Algorithm algorithm = PlannerSpec::Algorithm::Recursive;
  std::uint32_t num_locations = 0;  ///< |L|
  std::uint32_t num_positions = 0;  ///< |L+| = |L| + Else samples
  std::uint32_t num_grasps = 0;     ///< G
  std::uint32_t dof = 0;
  Config home;
  std::vector<Pose> else_poses;     ///< object-frame pose of each Else sample

  /// Distinct object shapes; object_shape[i] indexes this.
  std::vector<Shape> shapes;
  std::vector<int> object_shape;

  /// roadmaps[0] is the free hand.
  std::vector<RoadmapInfo> roadmaps;
  /// Holding roadmap of (shape s, grasp g) at [s*G + g], or -1 if the grasp does not apply.
  std::vector<int> holding_roadmap;

  /// Canonical pre-grasp configuration of (position p, grasp g) at [p*G + g]; nullopt when
  /// no collision-free IK solution exists.
  std::vector<std::optional<Config>> pregrasp;
  /// GRASP / PLACE feasible for object i at position p with grasp g, at [(i*P + p)*G + g].
  std::vector<std::uint8_t> grasp_ok;
  std::vector<std::uint8_t> place_ok;

  /// What the robot at an endpoint configuration collides with: at [(r*E + e)*P + p]
  /// (E = endpoints(), P = num_positions), the objects (bit i = object i) whose shape,
  /// standing at position p, collides with roadmap r's robot (free hand, or holding r's
  /// shape with r's grasp) at endpoint e's configuration. Such an object and the robot there
  /// exclude each other: the abstraction never uses a motion of r starting or ending at e
  /// while the object stands at e's own position, leaves e out of the free hand's ELSE start
  /// set while the object stands at p, and forbids a human move that would put the object at
  /// p while the robot is known to be at e (docs/semantics.md, "Obstacles at the ends").
  /// Empty: nothing collides (hand-made costmaps of tests).
  std::vector<std::uint64_t> end_hits;
  /// What the GRASP / PLACE primitive sweeps through: at [((i*P + p)*G + g)*P + q], the
  /// objects whose shape standing at position q (q != p) collides with the approach of
  /// object i at position p with grasp g — free hand or holding i. GRASP and PLACE need the
  /// same two sweeps; the abstraction enables grab and drop only while no such object stands
  /// at q. Empty: nothing collides.
  std::vector<std::uint64_t> primitive_hits;

  /// Rules of roadmap r from endpoint a to endpoint b at [(r*E + a)*E + b], E = endpoints();
  /// an empty list means no path.
  std::vector<std::vector<CostRule>> rules;
  /// Witness paths: joint waypoints, each of size dof.
  std::vector<std::vector<Config>> paths;

  [[nodiscard]] std::uint32_t endpoints() const { return 1 + num_positions * num_grasps; }
  [[nodiscard]] static std::uint32_t home_endpoint() { return 0; }
  [[nodiscard]] std::uint32_t endpoint(std::uint32_t p, std::uint32_t g) const { return 1 + p * num_grasps + g; }
  [[nodiscard]] bool is_else(std::uint32_t p) const { return p >= num_locations; }
  [[nodiscard]] const std::vector<CostRule>& at(std::size_t r, std::uint32_t a, std::uint32_t b) const {
    return rules[(r * endpoints() + a) * endpoints() + b];
  }
  [[nodiscard]] std::vector<CostRule>& at(std::size_t r, std::uint32_t a, std::uint32_t b) {
    return rules[(r * endpoints() + a) * endpoints() + b];
  }
  [[nodiscard]] bool grasp_feasible(std::uint32_t i, std::uint32_t p, std::uint32_t g) const {
    return grasp_ok[(static_cast<std::size_t>(i) * num_positions + p) * num_grasps + g] != 0;
  }
  [[nodiscard]] bool place_feasible(std::uint32_t i, std::uint32_t p, std::uint32_t g) const {
    return place_ok[(static_cast<std::size_t>(i) * num_positions + p) * num_grasps + g] != 0;
  }
  [[nodiscard]] std::uint64_t end_hit(std::size_t r, std::uint32_t e, std::uint32_t p) const {
    const std::size_t k = (r * endpoints() + e) * num_positions + p;
    return k < end_hits.size() ? end_hits[k] : 0;
  }
  [[nodiscard]] std::uint64_t primitive_hit(std::uint32_t i, std::uint32_t p, std::uint32_t g, std::uint32_t q) const {
    const std::size_t k = ((static_cast<std::size_t>(i) * num_positions + p) * num_grasps + g) * num_positions + q;
    return k < primitive_hits.size() ? primitive_hits[k] : 0;
  }
  /// Allocates every table for the sizes set above (rules empty, flags false).
  void allocate(std::size_t num_objects);
};

}  // namespace rsc
