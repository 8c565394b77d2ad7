// rsc_planning: the optional companion of the runtime that plans, at run time, exactly the
// motion a NeedsPlanning decision asks for (docs/runtime.md "The planning library"; paper
// Sec. V-B: Transit and Transfer motions the abstraction has no witness for are planned
// online). A controller links it next to rsc_runtime when it wants the planning hook served.
//
// The API uses only the C++ standard library and the runtime's types (rsc/executive.hpp):
// the library is built from the compiler's world and motion stages (urdfdom, assimp, FCL,
// OMPL, Eigen) but exports none of them. It builds the World from the .rscene exactly as
// `rsc compile` did for the table (the table's `else_excluded` draws skipped), refuses a
// scene the table does not belong to, and plans over seeded roadmaps of the static world
// (one per attachment, built on first use and cached) with the lazy PRM query of
// compiler/motion/online_planner.hpp, checking the observed objects.
//
// Deterministic: the same scene, table, options, decision and observation give the same
// path, bit for bit. Not thread-safe: one Planner per thread (each builds its own world).
// Never prints, never exits, never throws on bad input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rsc/executive.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc::planning_core {
struct Access;  // the static core's constructor for `rsc simulate` (internal, not installed)
}  // namespace rsc::planning_core

namespace rsc::planning {

/// What the robot's world looks like now: the observation the controller also gives the
/// executive. `joints` in the table's joint order; one pose per object (of the object's
/// frame, the bottom centre); the held object and its grasp (-1: the grasp of the
/// decision's action). The held object's pose is not used; `scene_fingerprint` is ignored.
using WorldState = rt::ContinuousObs;

/// Settings of the planner. The defaults are what `rsc simulate` uses.
struct PlannerOptions {
  /// Milestones of each roadmap; 0: min(planner.milestones of the scene, 1000).
  int milestones = 0;
  /// Mixed into every roadmap's seed (with the scene's planner.seed and the attachment).
  std::uint64_t seed = 1;
  /// A* searches of one lazy query at most (then: no path).
  std::size_t max_searches = 400;
  /// A Target request is stale when the observed object is farther than this (m) from the
  /// request's `plan.pose`, or turned by more than `stale_angle` (rad): the object moved
  /// since the decision; observe and decide again (status BadRequest).
  double stale_distance = 0.02;
  double stale_angle = 0.2;
  /// An object observed below the surface it stands over by at most this much (m) is planned
  /// as resting on it: its frame (the bottom centre) is raised to the height of the nearest
  /// position's frame (a location's or an Else sample's, by horizontal distance). Perception
  /// noise then cannot sink an object into its support and make its grasp's lift collide
  /// with it; an object cannot physically be lower. 0 turns it off.
  double support_snap = 0.01;
  /// An object observed within a location's tolerance (the table's `location_geom`, as γ
  /// classifies it AT that location) is planned standing exactly at the location's
  /// position, as the table's compiled witnesses assume it: perception noise then cannot
  /// make a run-time plan graze an object the witnesses clear (found in tick mode with
  /// ±5 mm noise: a connecting motion that touched an object just put at a location).
  bool location_snap = true;
  /// m: how far an object may stand from its observed pose (the perception error). A
  /// pre-grasp planned at run time (a Target at an off-sample pose) must be reached
  /// without touching its object displaced by this much in any horizontal direction (the
  /// last segment of the path, checked at eight), else ApproachCollides. 0: off.
  double pose_uncertainty = 0;
};

/// The outcome of one planning request.
enum class PlanStatus : std::uint8_t {
  Ok = 0,
  /// The request or the observation does not fit the table: no NeedsPlanning decision, a
  /// wrong size, a non-finite value, a non-unit quaternion, a held object without a grasp,
  /// a Target request whose object has moved since the decision.
  BadRequest = 1,
  /// No collision-free inverse-kinematics solution for the pre-grasp at the object's pose.
  NoIk = 2,
  /// The pre-grasp is reachable but the GRASP primitive there is not: the hand or the held
  /// object collides at the pre-grasp, along the approach or the lift (`blocked_by` says with
  /// what), or the approach needs a joint jump / has no IK solution.
  ApproachCollides = 3,
  /// The arm's joints collide in the observed world (`blocked_by` says with what).
  StartCollides = 4,
  /// The target configuration collides in the observed world (`blocked_by`).
  TargetCollides = 5,
  /// The roadmap has no collision-free path from the joints to the target.
  NoPath = 6,
  /// A library underneath failed (e.g. out of memory): `reason` has its message.
  Internal = 7,
  /// Planner::check: a segment of the motion collides in the observed world.
  PathCollides = 8,
};

/// "ok", "bad request", "no IK", "approach collides", "start collides", "target collides",
/// "no path", "internal error", "path collides".
const char* to_string(PlanStatus s);

/// A planned motion.
struct PlanResult {
  PlanStatus status = PlanStatus::BadRequest;
  /// Joint waypoints to execute, the joints first: every straight segment collision-free
  /// with the objects at their observed poses (checked at a quarter of the scene's
  /// planner.resolution). For a Connect request it goes on with the decision's witness
  /// motion when that is free in the observed world (`connect_waypoints` says where the
  /// planned part ends), else it is planned directly to the target.
  std::vector<std::vector<double>> path;
  /// The configuration the path ends at: for a Target request the pre-grasp of the object
  /// at its observed pose (canonical IK: nearest home, collision-free), else the table's.
  std::vector<double> target;
  /// Number of leading waypoints of `path` that were planned (the rest is the witness).
  std::size_t connect_waypoints = 0;
  double cost = 0;             ///< the scene's joint metric summed over `path` (costs.per_radian)
  std::string reason;          ///< what was planned, or why not (empty never)
  std::string blocked_by;      ///< what a failed check hit ("black at (0.52, -0.40)", "a static obstacle or the robot")
  std::size_t roadmap_milestones = 0;  ///< of the roadmap used
  std::size_t searches = 0;            ///< A* searches of the lazy query
  [[nodiscard]] bool ok() const { return status == PlanStatus::Ok; }
};

/// The verdict of Planner::check on a motion (e.g. the witness of an Ok decision).
struct MotionCheck {
  /// Ok: every segment is collision-free in the observed world; PathCollides: some is not
  /// (the fields below say where and with what); BadRequest: the motion or the observation
  /// does not fit (wrong size, non-finite value, ...: `reason`); Internal.
  PlanStatus status = PlanStatus::BadRequest;
  /// The first colliding segment, 1-based (0 when the motion is one configuration or free).
  std::size_t segment = 0;
  /// The objects that, alone, make some segment of the motion collide (ascending). Empty
  /// with `static_world` false on a collision: only the objects together collide.
  std::vector<std::uint32_t> objects;
  /// Some segment collides with a static obstacle or the robot itself (the held object
  /// included).
  bool static_world = false;
  std::string blocked_by;  ///< readable: "black at (0.52, -0.40), a static obstacle or the robot itself"
  std::string reason;      ///< what was found (empty never)
  [[nodiscard]] bool ok() const { return status == PlanStatus::Ok; }
};

/// A TCP pose: position (m) and unit quaternion [x, y, z, w], in the world frame.
using Pose = rt::ObjPose;

/// Plans the motions of NeedsPlanning decisions for one scene and its compiled table.
class Planner {
 public:
  /// Loads the scene at `scene_path` and builds its World as the compiler did for `table`
  /// (the table's `else_excluded` parameter honoured), then checks that they belong
  /// together: the scene fingerprint (if the table has one), the robot (URDF fingerprint,
  /// dof, joint names, home), the objects, locations and grasps (names, in order), and the
  /// locations' and Else samples' poses. nullptr and readable diagnostics in `*diag_out`
  /// (`file:line:col: error: what`, with a hint) when the scene cannot be loaded or does not
  /// fit the table; warnings go there too.
  static std::unique_ptr<Planner> load(const std::string& scene_path, std::shared_ptr<const rt::StrategyTable> table,
                                       std::string* diag_out, const PlannerOptions& options = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans what `decision.plan` asks for (status NeedsPlanning), in the world `observed`:
  /// * Target (transit to an object off the table's places): the pre-grasp of
  ///   `plan.object` with `plan.grasp` at its observed pose (or `plan.target` when the
  ///   table has it), its GRASP primitive checked against the observed objects (the hand
  ///   and the held object at the pre-grasp, the straight approach, the lift), then a path
  ///   from the joints to it.
  /// * Connect (the arm is off the witness's start): a path to the start of
  ///   `decision.motion`, followed by it, or directly to `plan.target`. For a grab / drop
  ///   (the arm away from its pre-grasp / pre-place, docs/runtime.md "The tick model"): a
  ///   path to `plan.target`, then the controller grabs / drops there.
  PlanResult plan(const rt::Decision& decision, const WorldState& observed);

  /// A collision-free path from the joints of `observed` to `target` (dof values), with the
  /// objects at their observed poses and the held one attached.
  PlanResult plan_to(const std::vector<double>& target, const WorldState& observed);

  /// Checks a motion (joint waypoints, e.g. the `motion` of an Ok decision) against the
  /// world `observed`: every straight segment at the scene's planner.resolution, with the
  /// objects at their observed poses and the held one attached (give `held_grasp`). A
  /// witness of the table assumes the objects in ELSE stand on the Else samples; an object
  /// the human left at another Else pose can block it, which the table cannot know: when
  /// the check names only such objects, plan around them (plan_to the motion's last
  /// waypoint) instead of executing it. Cheap when the motion is free (one pass).
  MotionCheck check(std::span<const std::vector<double>> motion, const WorldState& observed);

  /// The TCP pose wanted at the pre-grasp of `object` standing at `pose` with `grasp`
  /// (the table's pre-grasp frame moved with the object). nullopt if out of range.
  [[nodiscard]] std::optional<Pose> pregrasp_tcp(std::uint32_t object, std::uint32_t grasp, const rt::ObjPose& pose) const;
  /// Forward kinematics: the TCP pose at `q` (dof values); nullopt on a wrong size.
  [[nodiscard]] std::optional<Pose> tcp(const std::vector<double>& q) const;

  [[nodiscard]] const rt::StrategyTable& table() const;
  [[nodiscard]] const PlannerOptions& options() const;
  /// Roadmaps built so far (one per attachment: free hand, or held shape and grasp).
  [[nodiscard]] std::size_t roadmaps_built() const;

  struct Impl;

 private:
  friend struct rsc::planning_core::Access;
  explicit Planner(std::unique_ptr<Impl> impl);
  PlanResult plan_impl(const rt::Decision& decision, const WorldState& observed);
  PlanResult plan_to_impl(const std::vector<double>& target, const WorldState& observed);
  MotionCheck check_impl(std::span<const std::vector<double>> motion, const WorldState& observed);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rsc::planning
