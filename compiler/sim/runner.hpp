// Internals of the closed-loop simulation shared by the files of compiler/sim (not a public
// header; the API is compiler/sim/sim.hpp). One Runner per worker thread plays runs: the
// closed loop (runner.cpp), the human models (human.cpp) and run-time planning through the
// planning library, as a controller plans (online.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "compiler/motion/motion.hpp"
#include "compiler/motion/online_world.hpp"
#include "compiler/sim/record.hpp"
#include "compiler/sim/sim.hpp"
#include "lang/rng.hpp"
#include "rsc/executive.hpp"
#include "rsc/planning.hpp"
#include "rsc/rules.hpp"

namespace rsc::sim {

inline constexpr double kExact = 1e-6;       // m / rad: "the same pose / configuration"
inline constexpr double kCostSlack = 1e-6;   // cost over E_p tolerated (rounding)

/// `v` with `prec` decimals ("inf"; no "-0.000").
std::string fmt(double v, int prec = 3);
/// The runtime's pose of an object frame (quaternion normalised, w >= 0).
rt::ObjPose obj_pose(const Eigen::Isometry3d& t);
/// Equal to kExact (position and angle).
bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
/// Max-norm of a - b (infinite if the sizes differ).
double max_norm(const std::vector<double>& a, const std::vector<double>& b);
/// "(x, y)" of a frame's origin.
std::string xy_text(const Eigen::Isometry3d& t);

// ---------------------------------------------------------------------------------------
// Values for the adversarial human: from the solved game, or recomputed from the table by
// the runtime's table-level rules (rsc/rules.hpp), which also give the human moves.

class ValueOracle {
 public:
  /// `ex` must outlive the oracle; `sol` may be null.
  ValueOracle(const rt::Executive& ex, const GameSolution* sol) : ex_(ex), values_(ex), sol_(sol) {}

  /// The abstract human moves from v in the game's order (rt::human_moves).
  [[nodiscard]] std::vector<rt::HumanMove> moves(const rt::AbstractState& v) const {
    return rt::human_moves(ex_.table(), v);
  }
  /// ROBOT(v, q, h) and HUMAN(v, q, h) (docs/semantics.md "The game"), h >= 0.
  [[nodiscard]] double robot(const rt::AbstractState& v, std::uint32_t q, int h);
  [[nodiscard]] double human(const rt::AbstractState& v, std::uint32_t q, int h);
  [[nodiscard]] bool accepting(std::uint32_t q) const { return values_.accepting(q); }

 private:
  [[nodiscard]] StateId encode(const rt::AbstractState& v) const;

  const rt::Executive& ex_;
  rt::Values values_;
  const GameSolution* sol_;
};

// ---------------------------------------------------------------------------------------
// One worker: a collision checker, an executive and the oracle, reused across its runs.

using Rng = SplitMix64;

class Runner {
 public:
  Runner(const Scene& scene, const World& world, std::shared_ptr<const rt::StrategyTable> table,
         const GameSolution* sol, const SimOptions& opts);

  SimRun run(int index, bool keep_trace);

 private:
  /// Tick mode (tick.cpp; docs/simulate.md "Tick mode"): the run at the control rate.
  SimRun run_tick();
  /// The world at the start of run `index` (objects at their places, hand empty at home)
  /// and the run's generator.
  void start_run(int index, bool keep_trace);
  /// The checks of a run's outcome (not completed, cost over E_p, guarantee lost within k);
  /// `stopped`: ended by an issue.
  SimRun end_run(bool stopped);
  // --- the continuous world
  struct WorldState {
    std::vector<Eigen::Isometry3d> frame;  // object frames (the held one follows the TCP)
    Config q;
    int held = -1, grasp = -1;
  };
  /// The hand stands at the run-time pre-grasp of `object` (at `frame`, an off-sample Else
  /// pose) with `grasp`, reached by a run-time planned transit.
  struct RuntimeTarget {
    int object = -1, grasp = -1;
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    Config q;
  };

  [[nodiscard]] Eigen::Isometry3d held_frame(const Config& q, int i, int g) const {
    return world_.fk(q) * to_iso(scene_.grasps[static_cast<std::size_t>(g)].frame).inverse() *
           to_iso(scene_.objects[static_cast<std::size_t>(i)].shape_pose).inverse();
  }
  // How far from an Else sample an object may truly stand for a grab with the sample's
  // canonical pre-grasp to succeed: the executive's grasp_position_tolerance, which it
  // applies to the observed pose, plus the largest perception error (tick mode's uniform
  // noise on each coordinate: sqrt(3) times it). The gripper is modelled as capturing
  // that offset: a controller must choose the tolerance as its gripper's capture range
  // minus its perception error (docs/runtime.md "Else").
  [[nodiscard]] double else_capture() const {
    return ex_.options().grasp_position_tolerance + std::sqrt(3.0) * opts_.tick.noise;
  }
  // The run-time pre-grasp planned for object i with grasp g, while i stands where it was
  // planned for; nullptr otherwise.
  [[nodiscard]] const RuntimeTarget* runtime_target(int i, int g) const {
    return rt_target_ && rt_target_->object == i && rt_target_->grasp == g &&
                   same_pose(rt_target_->frame, w_.frame[static_cast<std::size_t>(i)])
               ? &*rt_target_
               : nullptr;
  }
  // Exact position of L+ an object frame stands at, or -1.
  [[nodiscard]] int position_of(const Eigen::Isometry3d& f) const {
    for (std::uint32_t p = 0; p < P_; ++p)
      if (same_pose(f, world_.position_pose(p))) return static_cast<int>(p);
    return -1;
  }
  [[nodiscard]] std::string where(int i) const {
    if (i == w_.held) return "the hand";
    const int p = position_of(w_.frame[static_cast<std::size_t>(i)]);
    if (p >= 0 && static_cast<std::uint32_t>(p) < L_) return scene_.locations[static_cast<std::size_t>(p)].name;
    if (p >= 0) return "else sample " + std::to_string(p - static_cast<int>(L_));
    return "else " + xy_text(w_.frame[static_cast<std::size_t>(i)]);
  }
  // An object other than `except` (not held) within the tolerance of location l.
  [[nodiscard]] bool location_occupied(std::uint32_t l, int except) const {
    const Eigen::Vector3d c = world_.position_pose(l).translation();
    for (int j = 0; j < n_; ++j)
      if (j != except && j != w_.held &&
          (w_.frame[static_cast<std::size_t>(j)].translation() - c).norm() <= scene_.locations[l].tolerance)
        return true;
    return false;
  }
  // Object i standing at `f` would intersect another object not in the hand (a human cannot
  // put it there).
  [[nodiscard]] bool overlaps_other(int i, const Eigen::Isometry3d& f) const {
    const int si = world_.object_shape(i);
    const Eigen::Isometry3d a = world_.object_shape_pose(i, f);
    for (int j = 0; j < n_; ++j) {
      if (j == i || j == w_.held) continue;
      if (world_.shapes_intersect(si, a, world_.object_shape(j),
                                  world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)])))
        return true;
    }
    return false;
  }
  [[nodiscard]] bool near_other(const Eigen::Vector3d& c, int except, double d) const {
    for (int j = 0; j < n_; ++j)
      if (j != except && j != w_.held && (w_.frame[static_cast<std::size_t>(j)].translation() - c).norm() < d) return true;
    return false;
  }
  void set_world_objects(int except) {
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (int j = 0; j < n_; ++j)
      if (j != except && j != w_.held)
        objs.emplace_back(world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
    checker_->set_objects(std::move(objs));
    if (w_.held >= 0) checker_->set_attached(world_.object_shape(w_.held), w_.grasp);
    else checker_->clear_attached();
  }
  // Object i could stand at `f` without touching the robot at its joints or another object.
  // Tick mode: nor the rest of the arm's commanded motion (a human does not put an object
  // in the way of an arm on its way).
  bool placement_ok(int i, const Eigen::Isometry3d& f) {
    const Eigen::Isometry3d keep = w_.frame[static_cast<std::size_t>(i)];
    w_.frame[static_cast<std::size_t>(i)] = f;
    set_world_objects(-1);
    bool ok = checker_->valid(w_.q);
    if (ok && ta_.on) ok = remaining_path_free();
    w_.frame[static_cast<std::size_t>(i)] = keep;
    return ok;
  }

  [[nodiscard]] rt::ContinuousObs observation() const {
    rt::ContinuousObs o;
    for (int i = 0; i < n_; ++i) o.objects.push_back(obj_pose(w_.frame[static_cast<std::size_t>(i)]));
    o.joints = w_.q;
    o.held_object = w_.held;
    o.held_grasp = w_.grasp;
    return o;
  }
  [[nodiscard]] const std::vector<double>* grasp_config(std::uint32_t p, std::uint32_t g, std::uint32_t i) const {
    for (const rt::GraspConfig& c : t_.grasp_configs)
      if (c.position == p && c.grasp == g && (c.object == rt::kAnyObject || c.object == i)) return &c.q;
    return nullptr;
  }

  // --- the run
  void event(SimEvent::Kind k, std::string text) {
    rec_.event(k == SimEvent::Kind::Human   ? RecordedEvent::Kind::Human
               : k == SimEvent::Kind::Robot ? RecordedEvent::Kind::Robot
                                            : RecordedEvent::Kind::Note,
               text);
    run_.play.push_back({k, std::move(text)});
  }
  void issue(SimIssue k, std::string detail) {
    if (run_.guarantee_lost && k != SimIssue::Unguaranteed) detail += " (the guarantee was already lost)";
    run_.issues.push_back({k, std::move(detail)});
  }
  bool observe(const std::string& after);
  bool human_move(int i, int target, const Eigen::Isometry3d& f, const std::string& how);
  void human_turn(int step);
  void random_turn();
  void adversarial_turn();
  void scripted_turn(int step);
  bool free_else_sample(int i, Eigen::Isometry3d& out) const;
  bool random_else_pose(int i, Eigen::Isometry3d& out);
  // Moving object i to location `tg` (-1: Else) leaves nothing resting on an empty location
  // (`supported_by`); otherwise false with `why`.
  bool supports_hold_after(int i, int tg, std::string* why) const;
  // Tick mode: the adversary's current node (the executive's, then the moves made).
  rt::AbstractState adv_v_;
  std::uint32_t adv_q_ = 0;
  int adv_h_ = 0;
  // The adversary's Else sample for object i (moving to abstract state `to`): the free
  // sample where the robot's answer costs most; false if none is free.
  bool worst_else_sample(int i, const rt::AbstractState& to, Eigen::Isometry3d& out);
  // The cost of the robot's answer to object i put on Else sample p (abstract state `to`).
  double else_answer_cost(int i, std::uint32_t p, const rt::AbstractState& to);
  // Executes the decision; false ends the run.
  bool execute(const rt::Decision& d);
  /// A NeedsPlanning decision the world does not explain: the table lacks a witness (a
  /// Target with the table's own target configuration, or a Connect from joints exactly at a
  /// configuration of the table). Records the issue (NoWitness, or PlanFailed without a
  /// planning library) and returns true when the run must stop.
  bool unplannable(const rt::Decision& d);
  // --- tick mode (tick.cpp)
  struct TickAction {  // the action the simulated controller executes
    bool on = false;
    rt::Decision d;             // its decision (a copy; `motion` views the table)
    bool primitive = false;     // grab / drop: `path` brings the arm exactly to the pre-grasp, then the gripper
    std::vector<Config> path;   // commanded joint path, the arm's joints at the start first
    std::size_t seg = 0;        // the arm is on path[seg] -> path[seg + 1]
    bool arrived = false;       // at path.back()
    double gripper = 0;         // s spent at the pre-grasp (primitive)
    bool gripper_done = false;  // the primitive was executed (execute())
    bool action_motion = false; // transit / transfer
    bool faulty = false;        // an injected fault acts on it
    double drift = 0;           // LeaveTube: rad drifted so far
    int drift_joint = -1;       // LeaveTube: the joint that drifts ...
    double drift_sign = 1;      // ... away from the middle of its range
    bool collided = false;      // its first collision is reported
    double t_now = 0;           // s: the time the arm's joints are at
    std::size_t costed_segments = 0;  // primitive: the first segments (a motion's rest) are costed
    Config retreat_to;          // primitive: where the approach started
    double length = 0;          // max-norm length of `path`
    double moved = 0;           // max-norm length travelled
    std::vector<Config> executed;  // the joints at each check point: the executed polyline
    double cost = 0;
    std::optional<RecordedCollision> hit;
    std::string planned;        // run-time planned: the reason
    long tick0 = 0;
    double t0 = 0;
    std::vector<RecordedTick> samples;
  };
  // The rest of the commanded motion is free with the world as it is (checker objects set).
  bool remaining_path_free();
  // The human's move of object i (in Else) to Else during a transit to it: the executive
  // cannot see a move within Else, so the tick-mode human does not make it.
  [[nodiscard]] bool hidden_else_move(int i, int target) const;
  // Starts the decision `d` at tick k, time t; false ends the run.
  bool tick_start(const rt::Decision& d, long k, double t);
  // Moves the simulated arm by one cycle; false ends the run.
  bool tick_advance(double dt, double t);
  // Collision-checks and costs the motion from the last check point to the joints.
  void tick_flush();
  // Ends the action in progress (confirmed, replaced or the run ended): its play line.
  void tick_finish(long k, double t, const char* how);
  bool tick_mode_ = false;
  TickAction ta_;
  std::vector<Config> rest_of_motion_;  // tick mode: the part of a confirmed motion not yet executed
  rt::ContinuousObs obs_;     // the observation of the current cycle (noisy), reused
  Rng noise_rng_;
  // tick mode: the time of the human turn and the action in progress then (the play's
  // "during ACTION at t = X s" and the run record's `t`, `during`); -1 outside a turn
  double human_t_ = -1;
  std::string human_during_;
  bool follow(const std::vector<std::vector<double>>& path, const std::string& what);
  std::string culprit(const double* a, const double* b);
  // --- run-time motion planning (paper Sec. V-B), through the planning library (online.cpp)
  static std::unique_ptr<planning::Planner> make_planner(const Scene& scene, const World& world,
                                                         std::shared_ptr<const rt::StrategyTable> table,
                                                         const SimOptions& opts);
  // The observation of the world, through γ extended by the run-time pre-grasp the hand
  // stands at (the executive's table only knows the canonical ones).
  rt::ObserveResult observe_world();
  [[nodiscard]] motion::ObservedObjects observed_objects() const;
  // The GRASP primitive of object i with grasp g from the joints, at the object's actual
  // pose against the other objects (motion::approach_ok); false with `why`.
  bool grasp_primitive_ok(int i, int g, std::string& why);
  // Some object not in the hand lies at no position of L+.
  [[nodiscard]] bool any_off_sample() const;
  // The witness collides (Planner::check) with objects at off-sample Else poses only: their
  // names, else empty (free, or something else is hit: executed and reported).
  std::string blocked_off_sample(std::span<const std::vector<double>> path);
  // Records the library's planned motion and follows it.
  bool follow_planned(const planning::PlanResult& r, const std::string& what, const std::string& reason,
                      int target_object, int target_grasp);
  // Counts and keeps the library's planned motion (SimRun::planned).
  void note_planned(const planning::PlanResult& r, const std::string& what, const std::string& reason,
                    int target_object, int target_grasp);
  // Reports a failed planning request (UnreachableElse or PlanFailed); returns false.
  bool plan_failed(const rt::Decision& d, const planning::PlanResult& r);

  const Scene& scene_;
  const World& world_;
  const rt::StrategyTable& t_;
  rt::Executive ex_;
  ValueOracle oracle_;
  const SimOptions& opts_;
  std::unique_ptr<CollisionChecker> checker_;
  motion::CostMetric metric_;
  std::uint32_t L_ = 0, P_ = 0;
  int n_ = 0;
  WorldState w_;
  std::optional<RuntimeTarget> rt_target_;
  // The planning library (its roadmaps: one per attachment, built on first use, seeded from
  // the simulation seed; the same in every worker). Null only if it refused the table.
  std::unique_ptr<planning::Planner> planner_;
  SimRun run_;
  Rng rng_;
  bool keep_trace_ = false;
  RunRecorder rec_;  // the run record (compiler/sim/record.hpp)
};

/// The report text, the scene figure (first run's TCP trace) and the cost figure of
/// simulate() (report.cpp, figures.cpp).
std::string report_text(const Scene& scene, const rt::StrategyTable& t, const SimOptions& o, const SimReport& rep);
std::string scene_svg(const Scene& scene, const World& world, const SimRun* first);
std::string cost_svg(const SimReport& rep, const std::string& title);

}  // namespace rsc::sim
