// Outputs of the game stage: the abstraction and the strategy as JSON (docs/semantics.md
// "Interchange formats": rsc-abstraction/1, rsc-strategy/1), the strategy graph as DOT,
// and a readable explanation of the strategy (for `rsc explain`). Deterministic output.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "lang/diag.hpp"

namespace rsc {

/// Default cap of NAME.abstraction.json: above this many reachable states `rsc compile`
/// leaves the file out unless forced (`--force-abstraction-json`; docs/architecture.md).
inline constexpr std::uint64_t kMaxAbstractionJsonStates = 10'000;

/// The states reachable from v0 by robot and human actions, sorted by id (the mixed-radix
/// code); nullopt as soon as more than `max_states` are found (the search stops there).
std::optional<std::vector<StateId>> reachable_states(const Abstraction& abs,
                                                     std::uint64_t max_states = UINT64_MAX);

/// Streams rsc-abstraction/1 of `states` (reachable_states) to `out`: the states, then
/// every robot and every human action from them. Memory is that of `states`, whatever the
/// size of the file; the bytes are those of the in-memory document (abstraction_to_json).
void write_abstraction_json(const Abstraction& abs, const std::vector<StateId>& states, std::ostream& out);

/// rsc-abstraction/1 of the states reachable from v0 in memory (write_abstraction_json).
/// Refuses (nullopt + error) above `max_states` states unless `force`.
std::optional<std::string> abstraction_to_json(const Abstraction& abs, Diagnostics& diags,
                                               std::uint64_t max_states = kMaxAbstractionJsonStates,
                                               bool force = false);

/// rsc-strategy/1 exactly as docs/semantics.md: format, value (null when infinite), budget,
/// winning, human_moves, rows {state, q, h, action, cost, value} (value null when infinite).
/// Streamed: no in-memory document.
void write_strategy_json(const GameSolution& sol, std::ostream& out);
std::string strategy_to_json(const GameSolution& sol);

/// The reachable part of the strategy graph: ROBOT nodes (boxes) and HUMAN nodes
/// (ellipses) with readable labels and values; robot edges solid with action and cost,
/// human edges dashed ("pass" dotted). At most `max_nodes` nodes (then a note node, and
/// `*truncated` set when given).
std::string strategy_to_dot(const GameSolution& sol, std::size_t max_nodes = 2000, bool* truncated = nullptr);

/// What the strategy SVG draws (strategy_play_tree_dot).
struct PlayTreeOptions {
  int deviations = 1;           ///< human moves drawn at each step of the nominal play: the worst ones
  int depth = 2;                ///< robot steps drawn after each deviation (then its value)
  std::size_t max_nodes = 120;  ///< node budget; deviations beyond it are counted in a note
};

/// The strategy as a play tree (DOT, top to bottom): the nominal play (the human never
/// moves) as a spine with one node per robot step, labelled with what the step changed and
/// the cost still guaranteed; at each step the `deviations` human moves of highest value
/// (dashed red) with the robot's answers for `depth` steps. Equal subtrees (the same game
/// node at the same remaining depth) are drawn once. Deterministic.
std::string strategy_play_tree_dot(const GameSolution& sol, const PlayTreeOptions& opts = {});

/// What `rsc explain` shows.
struct ExplainOptions {
  int depth = 3;            ///< robot actions along every branch
  bool worst_only = false;  ///< at each human turn only the worst-case human's choice
  int human_depth = -1;     ///< human moves shown along a branch (-1: all k); beyond, the robot alone
  bool hide_noop = false;   ///< leave out human moves that change no abstract state (Else to Else)
};

/// Readable text: the value, what the robot does from the start and how it answers each
/// possible human move, to `depth` robot actions along every branch. When not winning,
/// the reason and the spoiling play. States are named as in the spoiling play
/// ("w1:else w2:table_2 black:hand(top) | ee=support_1").
std::string explain_strategy(const GameSolution& sol, const ExplainOptions& opts);
std::string explain_strategy(const GameSolution& sol, int depth = 3);

/// The spoiling play alone, one step per line (empty when winning).
std::string spoil_text(const GameSolution& sol);

}  // namespace rsc
