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
#include <string>
#include <vector>

#include "rsc/strategy_table.hpp"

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
};

/// Readable status ("ok", "done", "not guaranteed", "no action").
const char* to_string(DecisionStatus s);

/// Why the row was chosen.
enum class RowMatch : std::uint8_t {
  None = 0,      ///< no row (Done / NoAction)
  Exact = 1,     ///< (state, q, h) with h = k - human moves
  HigherH = 2,   ///< (state, q, h') with the least h' > h: still guaranteed (values grow with h)
  LowerH = 3,    ///< (state, q, h') with the greatest h' < h (or humans exceeded k): not guaranteed
  Nearest = 4,   ///< state not in the table: the nearest state with the same q whose action is enabled
};

/// The executive's answer.
struct Decision {
  DecisionStatus status = DecisionStatus::NoAction;
  RowMatch match = RowMatch::None;
  Action action;
  std::string name;              ///< readable action, e.g. "transit(w1,top)"
  int row = -1;                  ///< index into StrategyTable::rows, or -1
  int path = -1;                 ///< witness path index, or -1 if the row has none
  std::vector<std::vector<double>> motion;  ///< that path's joint waypoints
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
  /// The table must have passed `validate_table` (every loaded table has).
  explicit Executive(std::shared_ptr<const StrategyTable> table);
  explicit Executive(StrategyTable table);

  /// Back to the start: v0, DFA state δ(q0, ρ(v0)), no human moves, no pending action.
  void reset();

  /// Symbolic observation: `object_locs` per object in the `LocCode` encoding and the ee.
  ObserveResult observe_symbolic(const std::vector<int>& object_locs, EeObs ee);
  /// The same for an already built abstract state.
  ObserveResult observe_state(const AbstractState& v);
  /// Continuous observation, mapped by γ (see `classify`).
  ObserveResult observe_continuous(const ContinuousObs& obs);

  /// γ: the abstract state of a continuous observation, without changing the executive.
  /// An object within a location's tolerance (and angle tolerance) is there (the nearest if
  /// several), otherwise ELSE; the held object is HAND(g). The ee is the configuration (home
  /// or a pre-grasp) nearest the joints in max-norm within `joint_tolerance`, else ELSE.
  [[nodiscard]] std::optional<AbstractState> classify(const ContinuousObs& obs, std::string* error) const;

  /// The next robot action from the current (state, q, human moves left).
  Decision next();

  /// The robot finished the action of the last `next()`: move to its successor.
  /// Returns false if no action is pending.
  bool action_done();

  [[nodiscard]] const AbstractState& state() const { return cur_; }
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
  /// Index of v in the table's states, or -1.
  [[nodiscard]] int state_index(const AbstractState& v) const;

 private:
  void feed(const AbstractState& v);
  ObserveResult observe(const AbstractState& v);

  std::shared_ptr<const StrategyTable> t_;
  std::uint32_t L_ = 0, G_ = 0, n_ = 0;
  std::vector<std::pair<AbstractState, std::uint32_t>> index_;  ///< sorted by state
  AbstractState cur_;
  std::uint32_t q_ = 0;
  std::uint32_t moves_ = 0;
  bool lost_ = false;
  std::optional<Action> pending_;
  std::vector<std::size_t> edge_begin_;    ///< DFA edges of q: [edge_begin_[q], edge_begin_[q+1])
  std::vector<double> joints_;             ///< last continuous joints (empty if none)
};

}  // namespace rsc::rt
