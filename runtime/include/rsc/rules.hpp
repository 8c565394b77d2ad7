// The table-level rules of the game, from the table alone (docs/semantics.md "Human
// actions", "The game"): the human moves over abstract states, the row lookup, and the values
// of ROBOT and HUMAN nodes recomputed from the rows. One copy, used by the executive, `rsc explain` on a
// .rstrat, and controllers that reason about what a human may do. C++ standard library only.
#pragma once

#include <cstdint>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "rsc/executive.hpp"
#include "rsc/strategy_table.hpp"
#include "rsc/symmetry.hpp"

namespace rsc::rt {

/// A human move: object `object` to `target` (a location 0..L-1, or L for Else), and the
/// abstract state it leads to (the hand, if it was at the object's pre-grasp, becomes ELSE).
struct HumanMove {
  std::uint32_t object = 0;
  std::uint32_t target = 0;
  AbstractState to;
};

/// Whether every occupied location's supports (the table's `supported_by`) are occupied.
[[nodiscard]] bool supports_hold(const StrategyTable& t, const AbstractState& v);

/// The objects (bit i = object i) a human cannot set down at location `target` in state v
/// because the robot, where v says it is, would overlap them there (`robot_blocks`). 0 when
/// v does not say where the robot is (holding at ELSE, aligned with an object in Else, or
/// hovering at an Else sample).
[[nodiscard]] std::uint64_t robot_in_the_way(const StrategyTable& t, const AbstractState& v, std::uint32_t target);

/// The end-effector value after a human moves `object`, which stood at location code `from`
/// (a location, or L for Else), with the hand at `ee`: HOVER(from, g) if the hand was AT(object,
/// g) — it stays where it was, aligned with nothing — else `ee` (docs/semantics.md "Human
/// actions"; the game's Abstraction::ee_after_move).
[[nodiscard]] inline Ee ee_after_move(const Ee& ee, std::uint32_t object, std::uint32_t from) {
  return ee.kind == EeKind::At && ee.object == object ? Ee::hover(from, ee.grasp) : ee;
}

/// The human moves from v, in the game's order: objects in index order, for each Else first
/// (also from Else: a move within Else), then the free locations in order. An object in the
/// hand never moves; a location target must be free; a move that leaves something resting
/// on an empty location (`supported_by`) or puts an object where the robot is in the way
/// (`robot_in_the_way`) is not a move of the game. Moving the object the hand is aligned
/// with (ee = AT(i, g)) leaves the hand hovering there: ee = HOVER(loc_i, g).
[[nodiscard]] std::vector<HumanMove> human_moves(const StrategyTable& t, const AbstractState& v);

/// The rows of (state index s, q), as [first, last) indices into t.rows (sorted by h).
[[nodiscard]] std::pair<std::size_t, std::size_t> row_range(const StrategyTable& t, std::uint32_t s, std::uint32_t q);

/// The row of (state index s, q, h) exactly, or nullptr.
[[nodiscard]] const Row* find_row(const StrategyTable& t, std::uint32_t s, std::uint32_t q, std::uint32_t h);

/// Node values recomputed from the rows (docs/semantics.md "The game"):
///   ROBOT(v, q, h) = 0 if q is accepting, else the row's value (+inf without a row);
///   HUMAN(v, q, h) = max(ROBOT(v, q, h), max over human moves m of HUMAN(m.to, δ(q, ρ(m.to)), h − 1)),
/// where moves into a state the table has no row for (and not accepting) are not counted:
/// the table does not know their value (`known`).
class Values {
 public:
  /// `ex` gives the DFA steps and the state index; it must outlive this object.
  explicit Values(const Executive& ex) : ex_(ex), t_(ex.table()) {}
  [[nodiscard]] bool accepting(std::uint32_t q) const;
  [[nodiscard]] double robot(const AbstractState& v, std::uint32_t q, std::uint32_t h) const;
  /// The move leads somewhere the table knows: an accepting DFA state or a state with rows.
  [[nodiscard]] bool known(const AbstractState& to, std::uint32_t q_to) const;
  double human(const AbstractState& v, std::uint32_t q, std::uint32_t h);

 private:
  const Executive& ex_;
  const StrategyTable& t_;
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, double> memo_;
};

}  // namespace rsc::rt
