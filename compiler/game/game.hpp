// The quantitative game of docs/semantics.md "The game" (paper Sec. V-A, its reference [6]):
// nodes (v, q, h, turn) of the product of the abstraction, the task's DFA and the human
// budget. Built on the fly from the start node (the reachable (v, q) pairs are explored
// first), then solved layer by layer h = 0..k with a Dijkstra-style propagation:
//   ROBOT(x, h) = min over enabled a of  F(v, a) + HUMAN(succ_a(x), h)
//   HUMAN(x, h) = max( ROBOT(x, h),  max over moves of HUMAN(move(x), h-1) )   (h > 0)
//   any node with accepting q has value 0.
// Costs are >= 0, so within a layer the values settle in increasing order (a generalised
// Dijkstra: max(r, M) and c + d are non-decreasing and never below their argument).
// Tie-breaking is documented in docs/game.md.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compiler/game/abstraction.hpp"
#include "lang/diag.hpp"
#include "lang/text.hpp"  // format_value

namespace rsc {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Options of the game solver.
struct GameOptions {
  int human_moves = 0;   ///< k
  double budget = 0;     ///< E
  /// Which solver (docs/game.md "Solvers"). Both give the same value E_p to the last bit
  /// and rows whose values are those of the exhaustive game.
  enum class Solver : std::uint8_t {
    /// Exhaustive when k >= 2, its estimate fits max_game_nodes and the abstraction has no
    /// interchangeable objects, else on-the-fly (the default; docs/game.md "Solvers" has the
    /// measurements behind the rule).
    Auto,
    /// Forward search from the start node, pruned by an admissible lower bound computed from
    /// the cost map and by the bound B <= E, B raised until the value is proved (default).
    OnTheFly,
    /// The whole reachable product, solved layer by layer (the reference).
    Exhaustive,
  };
  Solver solver = Solver::Auto;
  /// Resource limit: the exhaustive solver refuses when the estimate |valid states| x |live
  /// DFA states| x (k+1) x 2 exceeds this (live: non-accepting states that can still reach an
  /// accepting one; pairs with another DFA state are never expanded), and both solvers stop
  /// if the explored game grows beyond it (the on-the-fly solver: the (state, q) pairs it
  /// generated, kept or only seen, x (k+1) x 2, or its kept nodes x 2). Memory is roughly
  /// 33 bytes per node for the exhaustive solver (measured: 39.6 M nodes, 1.23 GiB peak,
  /// game_scale 6/8/2/3) and 40–60 for the on-the-fly one (palletising any N = 8, k = 2:
  /// 6.9 M nodes, 0.7 GiB), so the default stays below about 5–8 GiB.
  std::uint64_t max_game_nodes = 150'000'000;
  /// Longest spoiling play reported (steps).
  int max_spoil_steps = 200;
  /// Options from the scene's task (k and E).
  static GameOptions from_scene(const Scene& scene);
};

/// One row of the strategy: a ROBOT node (state, q, h) reachable from the start under the
/// strategy, its chosen action, the action's cost and the node's value.
struct StrategyRow {
  StateId state = 0;
  std::uint32_t q = 0;
  int h = 0;
  RobotAction action;
  StateId next = 0;    ///< state after the action
  std::uint32_t next_q = 0;
  double cost = 0;     ///< F(v, a)
  double value = 0;    ///< value of the ROBOT node (cost + value of the successor)
  int roadmap = -1;    ///< roadmap of the motion (0 = free hand), -1 for grab/drop
  std::vector<WitnessPair> witnesses;  ///< GetCost pairs with their witness path ids
  int argmax = -1;     ///< index into witnesses of the pair that gave the cost
};

/// One step of a spoiling play.
struct PlayStep {
  /// A pass of the human is not a step: a Robot step after a Robot step means the human passed.
  enum class Kind : std::uint8_t { HumanMove, Robot, Blocked, Accepted };
  Kind kind = Kind::Robot;
  StateId state = 0;    ///< state before the step
  std::uint32_t q = 0;
  int h = 0;            ///< human moves left before the step
  RobotAction robot;    ///< Robot
  HumanEdge human;      ///< HumanMove
  double cost = 0;      ///< Robot: cost of the action
  double total = 0;     ///< cost accumulated after the step
  std::string text;     ///< "human moves black to support_1", "robot transit(w1,top) cost 2.31"
};

struct GameStats {
  std::uint64_t valid_states = 0;    ///< |V| (combinatorial)
  std::uint64_t estimate = 0;        ///< |V| x |live Q| x (k+1) x 2, the pre-build estimate
  std::uint64_t states = 0;          ///< distinct abstract states v explored
  std::uint64_t product = 0;         ///< reachable (v, q) pairs
  std::uint64_t game_nodes = 0;      ///< product x (k+1) x 2
  std::uint64_t robot_edges = 0;     ///< per layer, between explored pairs
  std::uint64_t human_edges = 0;     ///< per layer
  std::uint64_t settled = 0;         ///< nodes with a finite value (all layers)
  double explore_seconds = 0;
  double solve_seconds = 0;
  /// On-the-fly solver: bounds tried (B_1 < B_2 < ...), the last one proving the value, and
  /// (state, q, h) nodes it expanded in all; 0 for the exhaustive solver.
  std::vector<double> bounds;
  /// The last run left nodes out (else it was the whole game and its value exact anyway).
  bool last_pruned = false;
  std::uint64_t expanded = 0;
  /// Bytes of the solver's main arrays at their peak (pairs, edges, values).
  std::uint64_t bytes = 0;
  /// "on-the-fly" or "exhaustive"; "exhaustive (fallback)" when the on-the-fly solver found the
  /// game losing and the exhaustive one computed the exact value and spoiling play.
  std::string solver;
};

/// The solved game. Keeps pointers to the Abstraction (and its Dfa): they must outlive it.
class GameSolution {
 public:
  double value = kInfinity;  ///< E_p
  double budget = 0;         ///< E
  int human_moves = 0;       ///< k
  bool winning = false;      ///< E_p <= E
  StateId start_state = 0;
  std::uint32_t start_q = 0;
  /// ROBOT nodes reachable from the start under the strategy against any allowed human
  /// play, with a finite value, sorted by (state, q, h).
  std::vector<StrategyRow> rows;
  /// When not winning: the human's best counter-play against the strategy, and why.
  std::vector<PlayStep> spoil;
  std::string reason;
  GameStats stats;

  /// Value of a node; kInfinity when it is not in the explored game or has no finite value.
  [[nodiscard]] double robot_value(StateId s, std::uint32_t q, int h) const;
  [[nodiscard]] double human_value(StateId s, std::uint32_t q, int h) const;
  /// The strategy's choice at ROBOT node (s, q, h) (with witnesses), or nullopt when the
  /// node is unexplored, accepting or has infinite value.
  [[nodiscard]] std::optional<StrategyRow> choice(StateId s, std::uint32_t q, int h) const;
  [[nodiscard]] const Abstraction& abstraction() const { return *abs_; }
  /// Solved on canonical states (docs/semantics.md "Symmetry"): the on-the-fly solver over a
  /// symmetric() abstraction. Lookups then canonicalise the state they are given, and rows
  /// (state, next) are canonical; RealStrategy maps them back to real objects.
  [[nodiscard]] bool reduced() const { return reduced_; }
  [[nodiscard]] bool accepting(std::uint32_t q) const;
  /// DFA successor of q on the label of s.
  [[nodiscard]] std::uint32_t step(std::uint32_t q, StateId s) const;

 private:
  friend class GameBuilder;
  friend class GameSearch;
  const Abstraction* abs_ = nullptr;
  // On-the-fly solutions: (state, q) -> pair index + 1 by open addressing, (tag << 32) | index.
  std::vector<std::uint64_t> pair_table_;
  bool reduced_ = false;
  [[nodiscard]] StateId key(StateId s) const;
  // Explored (v, q) pairs. They are grouped in blocks: a block is (loc part, q), the loc
  // part being the state code without its end-effector digit (code / ee radix); a block
  // holds one slot per end-effector value. Blocks are found by an open-addressing hash.
  std::uint64_t ee_radix_ = 1;
  std::vector<StateId> key_state_;           // per pair
  std::vector<std::uint32_t> key_q_;         // per pair
  std::vector<std::uint32_t> pair_block_;    // per pair
  std::vector<std::uint64_t> block_lp_;      // per block: loc part
  std::vector<std::uint32_t> block_q_;       // per block
  std::vector<std::uint32_t> slots_;         // [block * ee_radix + ee] -> pair index + 1, 0 = none
  std::vector<std::uint64_t> block_table_;   // (hash tag << 32) | (block + 1), 0 = empty
  [[nodiscard]] std::int64_t find_block(std::uint64_t lp, std::uint32_t q) const;
  std::vector<std::vector<double>> robot_val_;     // [h][pair]
  std::vector<std::vector<double>> human_val_;     // [h][pair]
  std::vector<std::vector<std::uint16_t>> choice_;  // [h][pair]: index into robot_actions, 0xffff none
  [[nodiscard]] std::int64_t find(StateId s, std::uint32_t q) const;
};

/// Builds and solves the game of `abs` (whose Dfa is the task's) for k = opts.human_moves.
/// Returns nullopt with an error in `diags` when the size estimate (or the explored game)
/// exceeds opts.max_game_nodes, or the abstraction is not ok().
std::optional<GameSolution> solve_game(const Abstraction& abs, const GameOptions& opts,
                                       Diagnostics& diags);

/// The lower bounds LB_0 .. LB_k of the on-the-fly solver (docs/game.md "Solvers") at each
/// (state, q) of `nodes`, as its pruning uses them; for tests, which check them against the
/// exhaustive values.
[[nodiscard]] std::vector<std::vector<double>> game_lower_bounds(const Abstraction& abs, int k,
                                                                 const std::vector<std::pair<StateId, std::uint32_t>>& nodes);

/// The DFA successor of q on `letter` (Dfa::step).
[[nodiscard]] std::uint32_t dfa_step(const Dfa& dfa, std::uint32_t q, std::uint64_t letter);

}  // namespace rsc
