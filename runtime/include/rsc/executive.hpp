// The executive: what a robot controller calls in its loop (docs/runtime.md).
// It maps observations to abstract states (γ, docs/semantics.md "Abstract states"), tracks the DFA
// state along the trace of abstract states (docs/semantics.md "The game": every abstract state the
// play passes through is one letter), counts human moves, and answers the strategy row.
// C++ standard library only; never throws on bad observations (they return an error).
#pragma once

#include <array>
#include <cstdint>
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
  /// AT, LOCATION) while within `joint_tolerance + joint_hysteresis` of it.
  double joint_hysteresis = 0.0;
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
  /// The same decision at the same (state, DFA state), repeated after observations that
  /// did not confirm it (and counted no human move, or the guarantee is lost), more than
  /// this many times gives NoProgress.
  std::uint32_t max_repeats = 3;
};

/// Result of one observation.
struct ObserveResult {
  bool ok = false;
  std::string error;              ///< why the observation was refused (state unchanged)
  AbstractState state;            ///< the abstract state it was mapped to
  bool robot_action_confirmed = false;  ///< the pending action's successor was reached
  std::uint32_t human_moves = 0;  ///< human moves detected in this observation
  bool unexplained = false;       ///< a change neither the robot nor a human move explains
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
};

/// Readable status ("ok", "done", "not guaranteed", "no action", "needs planning", "no progress").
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
};

/// Runs one strategy table. Usage per control cycle: observe_*(), next(), execute the
/// action's motion, then action_done() (or simply observe again: an observation equal to
/// the expected successor confirms the action).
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
  /// The same into `out` (no allocation once `out` has its size); false and `*error` if refused.
  bool classify_into(const ContinuousObs& obs, AbstractState& out, std::string* error) const;

  /// The next robot action from the current (state, q, human moves left). The result is a
  /// reference to the executive's own, valid until the next call; in the steady state it
  /// allocates nothing.
  const Decision& next();

  /// The robot finished the action of the last `next()`: move to its successor.
  /// Returns false if no action is pending.
  bool action_done();

  [[nodiscard]] const AbstractState& state() const { return cur_; }
  /// The result of the last observation (as returned by observe_*).
  [[nodiscard]] const ObserveResult& last_observation() const { return obs_result_; }
  [[nodiscard]] std::uint32_t dfa_state() const { return q_; }
  [[nodiscard]] std::uint32_t human_moves() const { return moves_; }
  /// True once the guarantee is void for the rest of the episode: humans exceeded k, or the
  /// DFA had no edge for an observed letter.
  [[nodiscard]] bool guarantee_lost() const { return lost_ || moves_ > t_->human_moves; }
  [[nodiscard]] const StrategyTable& table() const { return *t_; }

  /// The DFA letter ρ(v): bit i set iff proposition i holds in v.
  [[nodiscard]] std::uint64_t letter(const AbstractState& v) const;
  /// δ(q, letter); returns q itself if no edge matches (an incomplete DFA; flagged).
  [[nodiscard]] std::uint32_t step(std::uint32_t q, std::uint64_t letter, bool* matched = nullptr) const;
  /// The successor of v by robot action a (docs/semantics.md "Robot actions"); nullopt if not enabled.
  [[nodiscard]] std::optional<AbstractState> apply(const AbstractState& v, const Action& a) const;
  /// Index of v in the table's states, or -1. For a table with orbits (section SYMM), the
  /// index of v's canonical form (docs/semantics.md "Symmetry"), whose rows answer for v.
  [[nodiscard]] int state_index(const AbstractState& v) const;
  /// For a joint state in the controller's order (`names`): order[j] = the index in it of
  /// the table's joint j (map with `joints[j] = state[order[j]]`). nullopt and `*error` if a
  /// name is missing, repeated, or the table has no joint names.
  [[nodiscard]] std::optional<std::vector<std::uint32_t>> joint_order(const std::vector<std::string>& names,
                                                                      std::string* error) const;
  /// Max-norm distance between two configurations, continuous joints modulo 2π (as γ uses).
  [[nodiscard]] double jdist(const std::vector<double>& a, const std::vector<double>& b) const;
  /// The last continuous joints (empty after symbolic observations / reset).
  [[nodiscard]] const std::vector<double>& joints() const { return joints_; }

 private:
  void init();
  void feed(const AbstractState& v);
  const ObserveResult& observe(const AbstractState& v);
  void choose_motion(const Row& r, const Action& a, Decision& d);
  [[nodiscard]] int lookup(const AbstractState& v) const;
  void explain_else_hand(Decision& d) const;

  std::shared_ptr<const StrategyTable> t_;
  ExecutiveOptions opt_;
  ObserveResult obs_result_;
  Decision decision_;
  AbstractState scratch_;
  mutable std::vector<int> owner_;           ///< γ scratch: object at each location
  mutable std::vector<double> owner_d_;      ///< γ scratch: its distance
  std::vector<std::string> row_names_;
  std::vector<char> wrap_;                   ///< per joint: continuous (distances modulo 2π)       ///< readable action of each row
  std::vector<ObjPose> poses_;               ///< last continuous object poses (empty if none)
  // no-progress detection: the last decision and what happened since
  int last_row_ = -1;
  Action last_action_;
  AbstractState last_state_;
  std::uint32_t last_q_ = 0;
  bool observed_since_next_ = false;
  bool progress_since_next_ = false;
  std::uint32_t repeats_ = 0;
  std::uint32_t L_ = 0, G_ = 0, n_ = 0;
  std::vector<std::pair<AbstractState, std::uint32_t>> index_;  ///< sorted by state
  // interchangeable objects (docs/semantics.md "Symmetry"): rows are canonical; the lookup
  // canonicalises the state and maps the row's action back to real objects
  Symmetry sym_;
  mutable AbstractState canon_;              ///< scratch: canonical form of the state looked up
  mutable std::vector<std::uint32_t> perm_;  ///< scratch: perm_[real] = canonical index
  std::vector<std::uint32_t> inv_;           ///< inv_[canonical] = real index (next())
  AbstractState cur_;
  std::uint32_t q_ = 0;
  std::uint32_t moves_ = 0;
  bool lost_ = false;
  std::optional<Action> pending_;
  std::vector<std::size_t> edge_begin_;    ///< DFA edges of q: [edge_begin_[q], edge_begin_[q+1])
  std::vector<double> joints_;             ///< last continuous joints (empty if none)
};

}  // namespace rsc::rt
