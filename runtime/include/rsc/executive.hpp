// The executive: what a robot controller calls in its loop (docs/runtime.md).
// It maps observations to abstract states (γ, docs/semantics.md "Abstract states"), tracks the DFA
// state along the trace of abstract states (docs/semantics.md "The game": every abstract state the
// play passes through is one letter), counts human moves, and answers the strategy row.
// C++ standard library only; never throws on bad observations (they return an error).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rsc/strategy_table.hpp"
#include "rsc/symmetry.hpp"

namespace rsc::rt {

/// Symbolic end-effector observation (same meaning as `Ee`).
using EeObs = Ee;

/// A rigid pose: position (m) and unit quaternion [x, y, z, w].
struct ObjPose {
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quat{0, 0, 0, 1};
};

/// A continuous observation, mapped to an abstract state by γ.
struct ContinuousObs {
  std::vector<ObjPose> objects;  ///< one pose (of the object's frame) per object
  std::vector<double> joints;    ///< dof values
  int held_object = -1;          ///< the object in the gripper, or -1
  int held_grasp = -1;           ///< its grasp, or -1: the grasp of the robot's last grab of it
  /// If non-zero: the `fingerprint()` of the scene the perception is configured for; an
  /// observation of another scene than the table's is refused.
  std::uint64_t scene_fingerprint = 0;
};

/// Settings of γ and of the executive's safeguards (docs/runtime.md "Settings").
struct ExecutiveOptions {
  /// Hysteresis of γ on object positions (m): an object the executive has at location l
  /// stays there while within `tolerance + position_hysteresis` of it; an object elsewhere
  /// enters l only within `tolerance`. The same for Else samples (AT(i,g) on a sample).
  double position_hysteresis = 0.005;
  /// The same for the rotation about the vertical (rad), when the location checks it.
  double angle_hysteresis = 0.05;
  /// The same for the joints (rad, max-norm): the hand stays at its configuration (HOME,
  /// AT, LOCATION) while within `joint_tolerance + joint_hysteresis` of it. The default is
  /// from a measured noise test (docs/runtime.md "Hysteresis").
  double joint_hysteresis = 0.01;
  /// Observed quaternions must have norm 1 within this (a zero or unnormalised quaternion
  /// is refused: the typical output of a perception system that is not ready).
  double quaternion_norm_tolerance = 1e-3;
  /// A transit's witness assumes the object at its place's pose: an object farther than
  /// this rotation (rad, full angle) from the place's orientation needs a planned motion
  /// (status NeedsPlanning). +inf: never.
  double grasp_angle_tolerance = 0.2;
  /// The same for the position (m): an object farther than this from its place's position
  /// (e.g. near an Else sample, within the sample's wider γ tolerance) needs a planned motion.
  double grasp_position_tolerance = 0.02;
  /// The same decision at the same (state, DFA state), repeated by `next()` after
  /// observations that did not confirm it (and counted no human move, or the guarantee is
  /// lost), more than this many times gives NoProgress. `tick()` does not count calls: it
  /// uses the timeouts below.
  std::uint32_t max_repeats = 3;
  /// Physically impossible observations are refused (docs/runtime.md "Refused
  /// observations"): two objects whose frames are closer than this (m) ...
  double min_object_separation = 0.01;
  /// ... an object farther than this (m) outside the box of the table's locations and Else
  /// samples ...
  double workspace_margin = 2.0;
  /// ... or higher than this (m) above the highest location or Else sample (nothing it could
  /// stand on). The held object is not checked.
  double max_height_above_support = 0.3;
  /// tick(): the arm is on its motion while its joints are within this max-norm distance
  /// (rad) of the commanded witness motion (the polyline of its waypoints); farther is
  /// Diverged.
  double tube_radius = 0.1;
  /// tick(): a transit / transfer whose progress along its motion has not grown by 1 % for
  /// this long (s) after the arm left the start is Stalled.
  double stall_timeout = 1.0;
  /// tick(): a grab / drop not confirmed this long (s) after the arm reached its pre-grasp
  /// (pre-place) is Stalled. A run-time planned motion has no fixed timer: it is tracked like
  /// a witness once reported (`Executive::set_planned_motion`), and otherwise Stalled when the
  /// joints have not moved by `max(0.01, 2 joint_hysteresis)` rad for `stall_timeout` s
  /// (docs/runtime.md "The tick model").
  double action_timeout = 5.0;
};

/// Result of one observation.
struct ObserveResult {
  bool ok = false;
  std::string error;              ///< why the observation was refused (state unchanged)
  AbstractState state;            ///< the abstract state it was mapped to
  bool robot_action_confirmed = false;  ///< the pending action's successor was reached
  std::uint32_t human_moves = 0;  ///< human moves detected in this observation
  /// An object change neither the robot's action nor a human move of the game explains (an
  /// object entering or leaving the hand without grab / drop): the guarantee is void from
  /// here on (`Executive::guarantee_lost()`, `void_reason()`). A hand seen somewhere else
  /// than the action led is the robot's own doing: the state becomes the observed one and
  /// the bound of its row still holds (it is not `unexplained`).
  bool unexplained = false;
};

enum class DecisionStatus : std::uint8_t {
  Ok = 0,             ///< a row of the strategy: the bound `value` is guaranteed
  Done = 1,           ///< the DFA state is accepting: the task is complete
  NotGuaranteed = 2,  ///< humans exceeded k, or no exact row: best available row, no guarantee
  NoAction = 3,       ///< no row applies (e.g. the task can no longer be completed)
  /// The row's action is right, but the table has no witness motion for it from the arm's
  /// joints to the target the observation asks for: `Decision::plan` says what to plan.
  NeedsPlanning = 4,
  /// The same decision was returned over and over with no change in the state: the motion
  /// does not have the effect the table expects (stop and check execution / perception).
  NoProgress = 5,
  /// tick(): the action of the last new decision is in progress and the arm is within
  /// `tube_radius` of its motion (`Decision::progress`): keep executing it.
  Executing = 6,
  /// tick(): the action in progress stopped advancing (`stall_timeout`, `action_timeout`):
  /// stop and check the execution.
  Stalled = 7,
  /// tick(): the arm is farther than `tube_radius` from the commanded motion
  /// (`Decision::tube_distance`): stop, or bring it back.
  Diverged = 8,
  /// No observation has been accepted since the executive was made or reset: observe first.
  NotObserved = 9,
  /// The last observation was refused (`reason` says why): the state is not known to be
  /// the current one; fix the sensor data and observe again.
  ObservationRefused = 10,
};

/// Readable status ("ok", "done", "not guaranteed", "no action", "needs planning", "no progress",
/// "executing", "stalled", "diverged", "not observed", "observation refused").
const char* to_string(DecisionStatus s);

/// Why the row was chosen.
enum class RowMatch : std::uint8_t {
  None = 0,      ///< no row (Done / NoAction)
  Exact = 1,     ///< (state, q, h) with h = k - human moves
  HigherH = 2,   ///< (state, q, h') with the least h' > h: still guaranteed (values grow with h)
  LowerH = 3,    ///< (state, q, h') with the greatest h' < h (or humans exceeded k): not guaranteed
  Nearest = 4,   ///< state not in the table: the nearest state with the same q whose action is enabled
};

/// What must be planned at run time when the status is NeedsPlanning (paper Sec. V-B).
enum class PlanKind : std::uint8_t {
  None = 0,
  /// No witness of the row ends at the target: the object is at an Else pose that is no
  /// sample, or rotated. Plan from the joints to a pre-grasp of `object` at `pose` with
  /// `grasp` (`target` is empty: it depends on the object's actual pose).
  Target = 1,
  /// A witness ends at the target but none starts at the arm's joints (the arm is off the
  /// table's configurations, e.g. not quite at home): plan a connecting motion from the
  /// joints to the start of `motion` (or directly to `target`), then follow `motion`.
  /// For a grab / drop (no witness: `motion` is empty): the arm is not at the pre-grasp
  /// (pre-place) the action needs, e.g. a motion replaced part-way by a human move — plan a
  /// motion from the joints to `target` (that configuration), then grab / drop there.
  Connect = 2,
};

/// The planning request of a NeedsPlanning decision.
struct PlanRequest {
  PlanKind kind = PlanKind::None;
  std::uint32_t object = 0;     ///< the action's object
  std::uint32_t grasp = 0;      ///< the action's grasp
  ObjPose pose;                 ///< the object's observed pose (Target)
  /// The configuration wanted at the end (the canonical pre-grasp / pre-place), empty if
  /// it depends on the pose (Target). A view into the table.
  std::span<const double> target;
  double start_gap = 0;         ///< max-norm distance (rad) from the joints to `motion`'s start (Connect)
};

/// The executive's answer.
struct Decision {
  DecisionStatus status = DecisionStatus::NoAction;
  RowMatch match = RowMatch::None;
  /// The bound `value` holds (Exact / HigherH row, humans within k, DFA tracked). Also
  /// meaningful when the status is NeedsPlanning.
  bool guaranteed = false;
  Action action;
  std::string name;              ///< readable action, e.g. "transit(w1,top)"
  int row = -1;                  ///< index into StrategyTable::rows, or -1
  int path = -1;                 ///< witness path index, or -1 if the row has none / none fits
  /// That path's joint waypoints: a view into the table, valid while the table lives.
  std::span<const std::vector<double>> motion;
  PlanRequest plan;              ///< what to plan (status NeedsPlanning)
  double cost = 0;               ///< the action's cost F(v, a)
  double value = 0;              ///< remaining guaranteed bound (the row's value)
  std::uint32_t human_moves = 0; ///< human moves counted since reset
  std::uint32_t q = 0;           ///< current DFA state
  std::string reason;            ///< why not Ok (empty when Ok)
  // --- what the observations since the previous decision did (C: the same fields)
  bool confirmed = false;           ///< the previous decision's action was confirmed
  std::uint32_t new_human_moves = 0;  ///< human moves counted (included in human_moves)
  /// An unexplained change voided the guarantee (ObserveResult::unexplained;
  /// Executive::void_reason() says what it was); `guaranteed` is false from then on.
  bool guarantee_voided = false;
  // --- tick(): the action in progress
  double progress = 0;       ///< 0..1 along `motion` (grab / drop: 0, 0.5 once the gripper changed)
  double elapsed = 0;        ///< s since the action's decision
  double tube_distance = 0;  ///< max-norm distance (rad) of the joints from `motion`
};

/// Runs one strategy table. Per control cycle: tick(observation, time), execute what the
/// decision says (docs/runtime.md "The tick model"). At rest, without a time: observe_*(),
/// next(), execute the action's motion, then action_done() or observe again. Threading:
/// non-const members from one thread at a time; const members write nothing.
class Executive {
 public:
  /// Checks the table with `validate_table` and throws std::invalid_argument (with the
  /// validator's reason) if it is null or invalid: there is no executive on a bad table.
  explicit Executive(std::shared_ptr<const StrategyTable> table, ExecutiveOptions options = {});
  explicit Executive(StrategyTable table, ExecutiveOptions options = {});
  /// The same without exceptions: nullopt and the reason in `*error` if the table is bad.
  static std::optional<Executive> create(std::shared_ptr<const StrategyTable> table, std::string* error,
                                         ExecutiveOptions options = {});

  [[nodiscard]] const ExecutiveOptions& options() const { return opt_; }
  /// Changes the settings (negative or NaN values are refused: returns false).
  bool set_options(const ExecutiveOptions& options);

  /// Back to the start: v0, DFA state δ(q0, ρ(v0)), no human moves, no pending action.
  void reset();

  /// Symbolic observation: `object_locs` per object in the `LocCode` encoding and the ee.
  /// The result is a reference to the executive's own, valid until the next observation.
  const ObserveResult& observe_symbolic(const std::vector<int>& object_locs, EeObs ee);
  /// The same for an already built abstract state.
  const ObserveResult& observe_state(const AbstractState& v);
  /// Continuous observation, mapped by γ (see `classify`). In the steady state (nothing
  /// changed) it allocates nothing.
  const ObserveResult& observe_continuous(const ContinuousObs& obs);
  /// The same with the end-effector value given by the caller instead of γ's: for a hand
  /// at a pre-grasp planned at run time (rsc/planning.hpp, a Target request), which no
  /// configuration of the table describes, pass `Ee::at(object, grasp)`. The objects are
  /// mapped by γ and the joints and poses kept for choosing motions, as observe_continuous
  /// does (observe_state forgets them). Refused like observe_continuous, and when the
  /// resulting state is invalid.
  const ObserveResult& observe_continuous(const ContinuousObs& obs, EeObs ee);

  /// γ: the abstract state of a continuous observation, without changing the executive.
  /// An object within a location's tolerance (and angle tolerance) is there (the nearest if
  /// several), otherwise ELSE; the held object is HAND(g). The ee is the configuration (home
  /// or a pre-grasp) nearest the joints in max-norm within `joint_tolerance`, else ELSE.
  /// Hysteresis (ExecutiveOptions) widens the tolerances for what the current state has.
  [[nodiscard]] std::optional<AbstractState> classify(const ContinuousObs& obs, std::string* error) const;
  /// The same into `out`; false and `*error` if refused. Writes nothing of the executive (safe
  /// from another thread alongside other const calls, docs/runtime.md "Threading"), so it
  /// uses scratch of its own (it allocates; observe_continuous and tick do not).
  bool classify_into(const ContinuousObs& obs, AbstractState& out, std::string* error) const;

  /// The next robot action from the current (state, q, human moves left). The result is a
  /// reference to the executive's own, valid until the next call; in the steady state it
  /// allocates nothing.
  const Decision& next();

  /// The robot finished the action of the last `next()`: move to its successor and keep
  /// the joints (and poses) of the last observation only where the successor says the arm is
  /// (at a configuration of the table: its joints): the next motion is chosen from there.
  /// Returns false if no action is pending.
  bool action_done();

  /// One control cycle (docs/runtime.md "The tick model"): the observation `obs` taken at
  /// time `t` (s, any monotonic clock; non-decreasing). Maps it by γ, confirms the action in
  /// progress when its successor is reached, counts human moves, and answers: a new action
  /// (Ok / NotGuaranteed / NeedsPlanning, the same decision again while the arm has not
  /// left its start: idempotent at rest), Executing (with `progress`) while the arm follows
  /// the motion, Stalled / Diverged, Done, NoAction, ObservationRefused. No call counting:
  /// timeouts are in seconds. The result is valid until the next call.
  const Decision& tick(const ContinuousObs& obs, double t);
  /// The same with the end-effector value given by the caller (see observe_continuous).
  const Decision& tick(const ContinuousObs& obs, EeObs ee, double t);
  /// tick(): the motion the controller executes for the action in progress when it was
  /// decided NeedsPlanning (e.g. `planning::PlanResult::path`: the joints first, the target
  /// last). From the next tick on the executive judges it as a witness motion: the tube,
  /// `progress`, `stall_timeout` (docs/runtime.md "The tick model"). The path is copied (no
  /// allocation for up to 256 waypoints). False, and nothing changes, if no NeedsPlanning
  /// action is in progress, the path is empty, or a waypoint has the wrong size or is not finite.
  bool set_planned_motion(std::span<const std::vector<double>> path);
  /// The same from `n` waypoints of `dof` values each, row after row (the C API's form).
  bool set_planned_motion(const double* waypoints, std::size_t n, std::size_t dof);

  /// Whether an observation was accepted since construction / reset (next() says
  /// NotObserved before).
  [[nodiscard]] bool observed() const { return observed_; }
  /// Why the guarantee is void (an unexplained change, humans beyond k, an unmatched DFA
  /// letter), empty while it holds.
  [[nodiscard]] const std::string& void_reason() const { return void_reason_; }

  [[nodiscard]] const AbstractState& state() const { return cur_; }
  /// The result of the last observation (as returned by observe_*).
  [[nodiscard]] const ObserveResult& last_observation() const { return obs_result_; }
  [[nodiscard]] std::uint32_t dfa_state() const { return q_; }
  [[nodiscard]] std::uint32_t human_moves() const { return moves_; }
  /// True once the guarantee is void for the rest of the episode: humans exceeded k, or the
  /// DFA had no edge for an observed letter.
  [[nodiscard]] bool guarantee_lost() const { return lost_ || moves_ > t_->human_moves; }
  /// The row the executive answers from for state index `s` (or -1: not in the table), DFA
  /// state q, and h_left human moves left; -1 if none. The ONE row lookup of the executive
  /// (exact / higher h / lower h through rules.hpp `find_row`'s ranges, then the nearest
  /// state); `match` says which.
  [[nodiscard]] int lookup_row(int s, std::uint32_t q, long h_left, RowMatch* match) const;
  [[nodiscard]] const StrategyTable& table() const { return *t_; }

  /// The DFA letter ρ(v): bit i set iff proposition i holds in v.
  [[nodiscard]] std::uint64_t letter(const AbstractState& v) const;
  /// δ(q, letter); returns q itself if no edge matches (an incomplete DFA; flagged).
  [[nodiscard]] std::uint32_t step(std::uint32_t q, std::uint64_t letter, bool* matched = nullptr) const;
  /// The successor of v by robot action a (docs/semantics.md "Robot actions"); nullopt if not enabled.
  [[nodiscard]] std::optional<AbstractState> apply(const AbstractState& v, const Action& a) const;
  /// Index of v in the table's states, or -1. For a table with orbits (section SYMM), the
  /// index of v's canonical form (docs/semantics.md "Symmetry"), whose rows answer for v
  /// (this query allocates its scratch; the tick does not).
  [[nodiscard]] int state_index(const AbstractState& v) const;
  /// For a joint state in the controller's order (`names`): order[j] = the index in it of
  /// the table's joint j (map with `joints[j] = state[order[j]]`). nullopt and `*error` if a
  /// name is missing, repeated, or the table has no joint names.
  [[nodiscard]] std::optional<std::vector<std::uint32_t>> joint_order(const std::vector<std::string>& names,
                                                                      std::string* error) const;
  /// Max-norm distance between two configurations, continuous joints modulo 2π (as γ uses).
  [[nodiscard]] double jdist(const std::vector<double>& a, const std::vector<double>& b) const;
  [[nodiscard]] double jdist(std::span<const double> a, std::span<const double> b) const;
  /// The last continuous joints (empty after symbolic observations / reset).
  [[nodiscard]] const std::vector<double>& joints() const { return joints_; }

 private:
  struct Active {  ///< tick(): the action in progress
    bool on = false;
    Action action;
    DecisionStatus first = DecisionStatus::Ok;  ///< the status it was decided with
    bool moved = false;          ///< the arm left its rest since the decision
    double t0 = 0;               ///< time of the decision
    double t_moved = 0;          ///< time the arm left its rest
    double last_progress = 0;    ///< the progress of the last tick (locate() follows it)
    double best_progress = 0;    ///< stall detection: the progress reached ...
    double t_progress = 0;       ///< ... and when it last grew by 1 %
    int held_at_start = -1;      ///< the gripper's object at the decision
    std::size_t segment = 0;     ///< the motion's segment the arm was last nearest
    bool reported = false;       ///< a planned motion was reported (set_planned_motion)
    bool at_pre = false;         ///< grab / drop: the arm reached its pre-grasp (pre-place)
    double t_at_pre = 0;         ///< ... at this time (action_timeout counts from there)
    double t_anchor = 0;         ///< an unreported planned motion: when the arm last moved
    ObjPose pose;                ///< the action's object as observed at the decision (plan.pose)
  };
  void init();
  void feed(const AbstractState& v);
  const ObserveResult& observe(const AbstractState& v);
  const ObserveResult& refuse(const char* prefix, const std::string* why);
  bool apply_into(const AbstractState& v, const Action& a, AbstractState& out) const;
  void choose_motion(const Row& r, const Action& a, Decision& d);
  [[nodiscard]] int lookup(const AbstractState& v) const;
  // lookup_row with the state the nearest-row search compares (canonical for a table with orbits).
  [[nodiscard]] int lookup_row(int s, std::uint32_t q, long h_left, RowMatch* match, const AbstractState& look) const;
  void explain_else_hand(Decision& d) const;
  const Decision& decide(bool count_repeats);
  const Decision& tick_impl(const ContinuousObs& obs, const EeObs* ee, double t);
  void void_guarantee(const char* what, std::uint32_t object);
  bool gamma(const ContinuousObs& obs, AbstractState& v, std::string* error, std::vector<int>& owner,
             std::vector<double>& owner_d) const;
  const Decision& start_action(double t, int held);
  const Decision& begin(double t, int held);
  struct OnMotion {
    double distance = 0;
    double progress = 0;
  };
  OnMotion locate(std::span<const std::vector<double>> m);
  /// The motion tick() judges the active action by: the reported planned motion, the
  /// decision's witness (not for a NeedsPlanning decision), or none.
  [[nodiscard]] std::span<const std::vector<double>> tracked_motion() const;
  void measure(std::span<const std::vector<double>> m);  ///< cum_len_ of m
  void track_planned(std::size_t n);  ///< set_planned_motion: track planned_[0, n) from its start
  /// The pre-grasp (grab) / pre-place (drop) configuration of the table the action needs
  /// where the object is observed, or nullptr (e.g. a pre-grasp planned at run time).
  [[nodiscard]] const GraspConfig* gripper_config(const Action& a) const;
  /// The place an object with loc code `code` stands at where observed at `pose` (its
  /// location, or the Else sample it is within the tolerance of), its position index in p;
  /// nullptr off every sample or in the hand.
  [[nodiscard]] const PlaceGeom* standing_place(std::uint32_t code, const ObjPose& pose, std::uint32_t& p) const;
  void set_reason_not_guaranteed(Decision& d, long h_left) const;

  std::shared_ptr<const StrategyTable> t_;
  ExecutiveOptions opt_;
  ObserveResult obs_result_;
  Decision decision_;
  AbstractState scratch_, scratch2_, expected_, after_, target_, mid_, deferred_;
  std::string active_reason_;                ///< tick(): the reason of the active action's decision
  std::vector<double> cum_len_;              ///< tick(): cumulative lengths along the active motion
  std::vector<std::uint32_t> moved_, moved1_, todo_;  ///< observe scratch (object indices)
  std::vector<int> owner_;                   ///< γ scratch (observe paths only): object at each location
  std::vector<double> owner_d_;              ///< γ scratch: its distance
  // nearest-row cache: the last off-table lookup (state, q, h left) and its answer
  AbstractState near_state_;
  std::uint32_t near_q_ = 0;
  long near_h_ = 0;
  int near_row_ = -2;                        ///< -2: empty
  RowMatch near_match_ = RowMatch::None;
  std::span<const std::vector<double>> pending_motion_;  ///< the motion of the last decision
  std::vector<std::string> row_names_;       ///< readable action of each row
  std::vector<char> wrap_;                   ///< per joint: continuous (distances modulo 2π)
  std::vector<ObjPose> poses_;               ///< last continuous object poses (empty if none)
  // no-progress detection (next()): the last decision and what happened since
  int last_row_ = -1;
  Action last_action_;
  AbstractState last_state_;
  std::uint32_t last_q_ = 0;
  bool observed_since_next_ = false;
  bool progress_since_next_ = false;
  std::uint32_t repeats_ = 0;
  std::uint32_t L_ = 0, G_ = 0, n_ = 0;
  std::vector<std::pair<AbstractState, std::uint32_t>> index_;  ///< sorted by state
  std::vector<std::vector<std::uint32_t>> rows_by_q_;  ///< row indices per DFA state (nearest-row search)
  // interchangeable objects (docs/semantics.md "Symmetry"): rows are canonical; decide()
  // canonicalises the state and maps the row's action back to real objects
  Symmetry sym_;
  AbstractState canon_;              ///< decide()'s scratch: canonical form of the current state
  std::vector<std::uint32_t> perm_;  ///< decide()'s scratch: perm_[real] = canonical index
  std::vector<std::uint32_t> inv_;   ///< inv_[canonical] = real index
  AbstractState cur_;
  std::uint32_t q_ = 0;
  std::uint32_t moves_ = 0;
  bool lost_ = false;
  bool observed_ = false;        ///< an observation accepted since reset
  bool refused_ = false;         ///< the last observation was refused
  std::string refused_why_;
  std::string void_reason_;
  // what happened since the last decision (Decision::confirmed, new_human_moves, guarantee_voided)
  bool since_confirmed_ = false, since_voided_ = false;
  std::uint32_t since_moves_ = 0;
  std::optional<Action> pending_;
  std::vector<std::size_t> edge_begin_;    ///< DFA edges of q: [edge_begin_[q], edge_begin_[q+1])
  std::vector<double> joints_;             ///< last continuous joints (empty if none)
  std::vector<double> rest_joints_;        ///< tick(): where a grab / drop is confirmed (its pre-grasp)
  std::vector<double> start_joints_;       ///< tick(): the joints at the active action's decision
  std::vector<double> anchor_;             ///< tick(): an unreported planned motion's last moved joints
  std::vector<std::vector<double>> planned_;  ///< tick(): the reported planned motion (planned_n_ used)
  std::size_t planned_n_ = 0;
  const GraspConfig* pending_pre_ = nullptr;  ///< the last decision's grab / drop configuration
  std::span<const double> pending_pre_q_;     ///< ... its joints (the table's, or runtime_pre_)
  // tick(): the pre-grasp planned at run time that the last confirmed transit to an object
  // at an off-sample Else pose ended at, for a grab decided later away from it (a motion
  // elsewhere replaced before it was confirmed): a Connect back to it
  std::vector<double> runtime_pre_;
  std::uint32_t runtime_pre_object_ = ~0u, runtime_pre_grasp_ = 0;
  ObjPose runtime_pre_pose_{};
  [[nodiscard]] std::span<const double> runtime_pre_for(const Action& a) const;
  /// `pose` within grasp_position_tolerance and grasp_angle_tolerance of (xyz, quat).
  [[nodiscard]] bool within_grasp_tolerances(const std::array<double, 3>& xyz, const std::array<double, 4>& quat,
                                             const ObjPose& pose) const;
  /// The table's state index of v (of its canonical form for a table with orbits), -1 if none.
  int table_index(const AbstractState& v);
  std::span<const double> active_target_;      ///< tick(): plan.target of the active NeedsPlanning action
  Active active_;
  double last_t_ = -std::numeric_limits<double>::infinity();
  std::array<double, 3> ws_lo_{}, ws_hi_{};  ///< the box of the table's places
};

}  // namespace rsc::rt
