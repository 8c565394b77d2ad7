// Closed-loop simulation of a compiled strategy (`rsc simulate`; docs/simulate.md).
//
// Each run plays the runtime Executive (runtime/include/rsc/executive.hpp) exactly as a
// controller would: it is fed CONTINUOUS observations (object frame poses, joints, the held
// object) and decides each robot action; the simulated robot follows the decision's witness
// motion (joint waypoints) in the continuous world, every executed segment is
// collision-checked against the ACTUAL object poses (CollisionChecker::set_objects, the held
// object attached), and its cost is measured with the scene's metric. A human model moves
// objects between the robot's actions (docs/semantics.md "Human actions"; paper Sec. V).
// Motions no compiled witness serves (an object at an Else pose that is not a sample, a hand
// where no witness starts after such a motion, a witness blocked only by off-sample objects)
// are planned at run time (paper Sec. V-B) over a seeded PRM of the static world, lazily
// checked against the actual world (compiler/motion/online_planner.hpp); runs that used them
// are counted apart, since E_p holds for the sampled abstraction only (docs/simulate.md).
//
// Consumes: the Scene and its World (geometry, FK, collision), the strategy table the
// runtime runs, and optionally the solved game (for the adversarial human's values; without
// it they are recomputed from the table's rows). Produces: SimReport (text + SVG figures).
// Never prints, never exits. Deterministic: same inputs and seed, same report and figures.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

#include "compiler/game/game.hpp"
#include "compiler/world/world.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {

struct RunRecord;  // compiler/sim/record.hpp

/// One line of a scripted human: `before N: move OBJ TARGET` (docs/simulate.md). Before the
/// N-th robot action of a run (N >= 1), move object `object` to `target`.
struct ScriptedMove {
  int before = 1;        ///< robot action index (1-based) the move happens before
  int object = 0;        ///< scene object index
  int target = -1;       ///< scene location index, or -1 for Else
  /// Else only: an explicit object-frame position (x, y) in the world; unset = the first
  /// Else sample not occupied by another object.
  std::optional<std::array<double, 2>> else_xy;
  int line = 0;          ///< line in the script file (for messages)
};

/// Parses a script; unknown objects/targets and syntax errors go to `diags` (with `name` and
/// the line) and give nullopt.
std::optional<std::vector<ScriptedMove>> parse_human_script(const std::string& text, const std::string& name,
                                                            const Scene& scene, Diagnostics& diags);

/// The human model of a simulation.
struct HumanModel {
  enum class Kind : std::uint8_t {
    Random,       ///< before each robot action, with `move_probability`, one uniformly random move
    Adversarial,  ///< the game's spoiling strategy: maximises the human value of the next node
    Scripted,     ///< the moves of `script` (may exceed k)
  };
  Kind kind = Kind::Random;
  double move_probability = 0.3;  ///< Random: chance of a move before each robot action
  std::vector<ScriptedMove> script;  ///< Scripted
};

/// Name of a human model kind: "random", "adversarial" or "scripted" (as `--human` says it).
const char* to_string(HumanModel::Kind k);

/// Tick mode of the closed loop (`rsc simulate --tick-rate HZ`; docs/simulate.md "Tick
/// mode"): the arm follows each commanded motion at the control rate and the executive is
/// ticked every cycle with a (noisy) observation, as a controller drives it.
struct TickOptions {
  double rate = 0;                 ///< control rate (Hz); 0: the default step mode (one decision per step)
  /// rad/s of the joint that moves most (max-norm), along the waypoints (planned motions are
  /// reported to the executive and tracked like witnesses: no fixed timer).
  double joint_speed = 2.0;
  double primitive_duration = 0.5; ///< s of a grab / drop at the pre-grasp; the gripper changes at its end
  double noise = 0;                ///< m: uniform noise in [-noise, noise] on each coordinate of every object position
  double joint_noise = 0;          ///< rad: uniform noise in [-joint_noise, joint_noise] on every observed joint
  double time_limit = 600;         ///< s of simulated time: no Done by then is "task not completed"
  int samples_per_action = 50;     ///< tick samples kept per action in the run record (evenly subsampled)
  /// The human's turn of an action comes at a random cycle of its motion (true), or at its
  /// first cycle, before the arm moves (false: `--human-at-rest`).
  bool human_mid_motion = true;
  /// Test hook (no CLI option): from robot action `fault_action` (1-based) on, once half of
  /// its motion is done, the arm stops (StopArm) or drifts off it at `joint_speed` in
  /// joint 0 (LeaveTube); the executive must say Stalled / Diverged.
  enum class Fault : std::uint8_t { None, StopArm, LeaveTube };
  Fault fault = Fault::None;
  int fault_action = 1;
};

struct SimOptions {
  HumanModel human;
  int runs = 100;
  /// Index of the first run (0-based; `--first-run N` is N - 1): run i plays as run
  /// first_run + i of a longer campaign with the same seed, to reproduce one run alone.
  int first_run = 0;
  std::uint64_t seed = 1;
  int max_steps = 200;          ///< robot actions per run at most
  int threads = 1;              ///< worker threads (results do not depend on it)
  int max_violations_shown = 20;  ///< plays printed in the report (all are counted)
  /// Milestones of the run-time roadmaps (paper Sec. V-B; one per held object shape and
  /// grasp, and the free hand); 0 = min(planner.milestones, 1000).
  int online_milestones = 0;
  /// Runs kept in the run record (SimReport::runs_json, docs/simulate.md "Run record"):
  /// run 1 and the violating runs, at most this many; 0 = no record.
  int record_runs = 20;
  TickOptions tick;  ///< tick mode when tick.rate > 0
};

/// A motion planned at run time (the abstraction had no witness for it), with the world it
/// was planned in: for tests and reports.
struct PlannedMotion {
  std::string action;      ///< "transit(w1,top)"
  std::string reason;      ///< why it was planned ("w1 is at an off-sample Else pose", ...)
  std::vector<std::vector<double>> path;  ///< joint waypoints, current joints first
  double cost = 0;         ///< costs.per_radian x the metric along the path
  /// The objects not in the hand as they stood: (object index, shape index, shape-centre pose).
  std::vector<std::tuple<int, int, Eigen::Isometry3d>> objects;
  int held_shape = -1, held_grasp = -1;  ///< the attached object, or -1
  /// Transit to an object at an off-sample Else pose: that object, the grasp and its frame.
  int target_object = -1, target_grasp = -1;
  Eigen::Isometry3d target_frame = Eigen::Isometry3d::Identity();
};

/// One event of a run's play, in order.
struct SimEvent {
  enum class Kind : std::uint8_t { Human, Robot, Note };
  Kind kind = Kind::Note;
  std::string text;  ///< "human moves w1 to else (0.112, -0.43)", "robot transit(w1,side) cost 1.234"
};

/// Why a run is flagged. UnreachableElse, PlanFailed and PlannedOverBound are outcomes of
/// objects at off-sample Else poses (docs/simulate.md), not violations.
enum class SimIssue : std::uint8_t {
  Collision,          ///< an executed segment collides (robot or held object)
  CostOverBound,      ///< total executed cost > E_p + 1e-6 (guaranteed runs without run-time planned motions)
  NotCompleted,       ///< no Done (NoAction, step limit) in a guaranteed run
  NoWitness,          ///< the decision has no witness motion from the current joints to the target
  ObservationMismatch,  ///< after a robot action γ did not confirm the action's successor
  Unguaranteed,       ///< the executive said NotGuaranteed although the human made <= k moves
  UnreachableElse,    ///< an object to fetch lies at an Else pose where the strategy's grasp is infeasible
  PlanFailed,         ///< run-time planning found no collision-free path (paper Sec. V-B)
  PlannedOverBound,   ///< cost > E_p in a run that used run-time planned motions (E_p holds for the samples)
  TickStatus,         ///< tick mode: the executive said Stalled, Diverged or NoProgress while the arm followed its motion
};

/// Readable name of an issue ("collision", "cost over bound", ...).
const char* to_string(SimIssue i);
/// True for every issue that counts as a violation (all but UnreachableElse, PlanFailed and
/// PlannedOverBound).
bool is_violation(SimIssue i);

struct SimIssueRecord {
  SimIssue kind = SimIssue::Collision;
  std::string detail;
};

/// Tick mode: what the executive said, per run.
struct TickStats {
  long ticks = 0;                 ///< calls of Executive::tick
  std::array<long, 11> by_status{};  ///< ticks per rt::DecisionStatus value
  /// Stalled / Diverged / NoProgress answers while the simulated arm followed its motion
  /// (without an injected fault): each is a failure of the tick model.
  long stalled = 0, diverged = 0, no_progress = 0;
  int human_mid_motion = 0;       ///< human moves made while the arm was on its way (a transit / transfer, or to a grab's pre-grasp)
  int human_at_gripper = 0;       ///< human moves made while a grab / drop was at its pre-grasp, before the gripper acted
  int human_between = 0;          ///< human moves made with no action under way, or after arrival
  int replaced = 0;               ///< actions the executive replaced before they were confirmed (all of them)
  int replaced_at_gripper = 0;    ///< ... of which grabs / drops whose gripper had not acted
  int gripper_connects = 0;       ///< grabs / drops decided away from their pre-grasp: a Connect there first
  int zero_motions = 0;           ///< transits / transfers of one waypoint, to where the arm already was
  double seconds = 0;             ///< simulated time of the run
  std::vector<std::uint32_t> tick_ns;  ///< wall time of each tick (ns); not deterministic, not in the report text
};

/// The outcome of one run.
struct SimRun {
  bool completed = false;       ///< the executive said Done
  bool guarantee_lost = false;  ///< the executive said NotGuaranteed at some decision
  double cost = 0;              ///< executed cost (motions + primitives)
  int human_moves = 0;          ///< moves the human model made
  int robot_actions = 0;
  int planned_motions = 0;      ///< motions planned at run time (PlannedMotion)
  std::vector<PlannedMotion> planned;
  std::vector<SimIssueRecord> issues;
  std::vector<SimEvent> play;
  /// TCP positions (world x, y, z) along every executed motion, in order; one polyline per
  /// motion. Kept for the first run only.
  std::vector<std::vector<std::array<double, 3>>> tcp_trace;
  /// The replayable record of the run (compiler/sim/record.hpp); kept for the runs the run
  /// record holds (run 1 and violating runs), null otherwise.
  std::shared_ptr<RunRecord> record;
  TickStats tick;  ///< tick mode only
};

struct SimReport {
  std::vector<SimRun> runs;
  double bound = 0;             ///< E_p of the table
  int violations = 0;           ///< number of runs with at least one violation
  int planned_runs = 0;         ///< runs with at least one run-time planned motion
  int planned_over_bound = 0;   ///< of those, runs whose cost exceeded E_p (not violations)
  int unreachable = 0;          ///< runs stopped at an UnreachableElse object (not violations)
  int plan_failed = 0;          ///< runs stopped by PlanFailed (not violations)
  std::string text;             ///< the report (deterministic)
  std::string scene_svg;        ///< the scene from above with the first run's TCP trace
  std::string cost_svg;         ///< cost per run against the E_p line
  std::string runs_json;        ///< the run record (rsc-runs/1); empty when record_runs is 0
  /// Tick mode: the executive's tick times (p50 / p99 / max in µs over all ticks). Wall-clock
  /// measurements, so NOT deterministic: kept out of `text` and the files that must be
  /// byte-identical (the tool prints it and writes NAME.sim.timing.txt). Empty otherwise.
  std::string timing_text;
  double tick_p50_us = 0, tick_p99_us = 0, tick_max_us = 0;
};

/// Runs the simulation. `table` is the strategy the Executive runs; `solution` (may be null)
/// gives the adversarial human's values (GameSolution::human_value / robot_value); without
/// it they are computed from the table's rows. Problems that prevent simulating (table and
/// scene disagree in sizes, no Else region for an Else script move) go to `diags` and give
/// nullopt.
std::optional<SimReport> simulate(const Scene& scene, const World& world,
                                  std::shared_ptr<const rt::StrategyTable> table, const GameSolution* solution,
                                  const SimOptions& opts, Diagnostics& diags);

}  // namespace rsc
