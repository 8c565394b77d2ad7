// The on-the-fly solver (compiler/game/game_search.cpp, docs/game.md "Solvers") against the
// exhaustive one on random instances: the same value E_p to the last bit for k = 0..3 and for
// budgets below, at and above the value; every row's value is the exhaustive game's value of
// that node, its action attains it, and the rows are closed under the strategy and every
// allowed human move (so the table plays the value against every human behaviour).
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <set>
#include <tuple>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "tests/game/random_instance.hpp"

namespace rsc {
namespace {

std::optional<GameSolution> solve(const Abstraction& abs, int k, double budget, GameOptions::Solver solver) {
  GameOptions o;
  o.human_moves = k;
  o.budget = budget;
  o.solver = solver;
  Diagnostics d;
  auto sol = solve_game(abs, o, d);
  EXPECT_TRUE(sol.has_value()) << (d.empty() ? "" : d.items()[0].message);
  return sol;
}

// Bit-for-bit equality (inf == inf).
bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Checks the on-the-fly solution `fly` against the exhaustive `ex`; returns rows checked.
std::size_t check_against(const Abstraction& abs, const GameSolution& fly, const GameSolution& ex) {
  EXPECT_TRUE(bits_equal(fly.value, ex.value)) << fly.value << " vs exhaustive " << ex.value;
  EXPECT_EQ(fly.winning, ex.winning);
  if (fly.value == kInfinity || !fly.winning) return 0;
  std::set<std::tuple<StateId, std::uint32_t, int>> rows;
  for (const StrategyRow& r : fly.rows) rows.emplace(r.state, r.q, r.h);
  std::vector<HumanEdge> moves;
  auto has_row = [&](StateId s, std::uint32_t q, int h) { return fly.accepting(q) || rows.count({s, q, h}) != 0; };
  EXPECT_TRUE(has_row(fly.start_state, fly.start_q, fly.human_moves)) << "no row at the start";
  for (const StrategyRow& r : fly.rows) {
    // The row's value is the exhaustive value of its node, and its action attains it.
    EXPECT_TRUE(bits_equal(r.value, ex.robot_value(r.state, r.q, r.h)))
        << abs.state_name(r.state) << " q" << r.q << " h" << r.h << ": " << r.value << " vs " << ex.robot_value(r.state, r.q, r.h);
    EXPECT_TRUE(bits_equal(r.value, r.cost + ex.human_value(r.next, r.next_q, r.h))) << abs.state_name(r.state);
    // Closed: the next robot node, and every human move from the node reached.
    if (fly.accepting(r.next_q)) continue;
    EXPECT_TRUE(has_row(r.next, r.next_q, r.h)) << "missing row after " << abs.state_name(r.state);
    if (r.h == 0) continue;
    abs.human_actions(r.next, moves);
    for (const HumanEdge& e : moves) {
      const std::uint32_t q2 = fly.step(r.next_q, e.to);
      EXPECT_TRUE(has_row(e.to, q2, r.h - 1)) << "missing row after human " << abs.action_name(e) << " in "
                                              << abs.state_name(r.next);
    }
  }
  return fly.rows.size();
}

TEST(GameSearch, SameValueAndRowValuesAsExhaustiveOnRandomInstances) {
  std::size_t rows = 0;
  int winning = 0, losing = 0;
  for (int seed = 1; seed <= 80; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed), seed % 2 == 0 ? 3 : 2);
    const std::optional<Abstraction> built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(built);
    const Abstraction& abs = *built;
    for (int k = 0; k <= 3; ++k) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " k " + std::to_string(k));
      const std::optional<GameSolution> ex = solve(abs, k, 1e9, GameOptions::Solver::Exhaustive);
      ASSERT_TRUE(ex);
      // Budgets: generous, exactly the value, just below it (lost: the exact value all the same).
      std::vector<double> budgets{1e9};
      if (ex->value < kInfinity && ex->value > 0) {
        budgets.push_back(ex->value);
        budgets.push_back(ex->value * 0.999);
        budgets.push_back(ex->value * 1.5);
      }
      for (double E : budgets) {
        SCOPED_TRACE("E " + std::to_string(E));
        const std::optional<GameSolution> exE = solve(abs, k, E, GameOptions::Solver::Exhaustive);
        const std::optional<GameSolution> fly = solve(abs, k, E, GameOptions::Solver::OnTheFly);
        ASSERT_TRUE(exE && fly);
        rows += check_against(abs, *fly, *exE);
        (fly->winning ? winning : losing) += 1;
        // A losing game explains itself as the exhaustive solver does.
        if (!fly->winning) {
          EXPECT_EQ(fly->reason, exE->reason);
        }
      }
    }
  }
  EXPECT_GT(rows, 1000u);
  EXPECT_GT(winning, 100);
  EXPECT_GT(losing, 50);
}

// The lower bounds are admissible: LB_h never exceeds the exhaustive value of the HUMAN node
// (v, q, h) (every node the search enters is a human node), on every explored pair of the
// random instances and of hand-checked ones; and they are not all trivial.
TEST(GameSearch, LowerBoundsNeverExceedTheValue) {
  std::size_t checked = 0, positive = 0;
  for (int seed = 1; seed <= 80; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed), seed % 2 == 0 ? 3 : 2);
    const std::optional<Abstraction> built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(built);
    for (int k = 0; k <= 3; ++k) {
      const std::optional<GameSolution> ex = solve(*built, k, 1e9, GameOptions::Solver::Exhaustive);
      ASSERT_TRUE(ex);
      std::vector<std::pair<StateId, std::uint32_t>> nodes;
      for (const StrategyRow& r : ex->rows) nodes.emplace_back(r.state, r.q);
      // The rows' states, their human successors, and the robot successors of both (off the
      // strategy: where the hand is aligned, hovers or holds in other ways than the rows').
      std::vector<HumanEdge> moves;
      std::vector<RobotEdge> acts;
      const std::size_t rows = nodes.size();
      for (std::size_t i = 0; i < rows; ++i) {
        built->human_actions(nodes[i].first, moves);
        for (const HumanEdge& e : moves) nodes.emplace_back(e.to, ex->step(nodes[i].second, e.to));
      }
      const std::size_t with_moves = nodes.size();
      for (std::size_t i = 0; i < with_moves; ++i) {
        if (ex->accepting(nodes[i].second)) continue;
        built->robot_actions(nodes[i].first, acts);
        for (const RobotEdge& e : acts) nodes.emplace_back(e.to, ex->step(nodes[i].second, e.to));
      }
      const std::vector<std::vector<double>> lb = game_lower_bounds(*built, k, nodes);
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        for (int h = 0; h <= k; ++h) {
          const double v = ex->human_value(nodes[i].first, nodes[i].second, h);
          ASSERT_LE(lb[i][static_cast<std::size_t>(h)], v)
              << "seed " << seed << " k " << k << " h " << h << " " << built->state_name(nodes[i].first);
          ++checked;
          positive += lb[i][static_cast<std::size_t>(h)] > 0 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(positive, 1000u);
}

// The search keeps fewer nodes than the whole game when the bound prunes (it would not
// be worth its name otherwise), and reports the bounds it tried, the last proving the value.
TEST(GameSearch, PrunesAndReportsItsBounds) {
  std::uint64_t fly_nodes = 0, ex_nodes = 0;
  for (int seed = 1; seed <= 40; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed), 3);
    const std::optional<Abstraction> built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(built);
    const std::optional<GameSolution> ex = solve(*built, 2, 1e9, GameOptions::Solver::Exhaustive);
    const std::optional<GameSolution> fly = solve(*built, 2, 1e9, GameOptions::Solver::OnTheFly);
    ASSERT_TRUE(ex && fly);
    ASSERT_FALSE(fly->stats.bounds.empty());
    EXPECT_EQ(fly->stats.solver, "on-the-fly");
    if (fly->winning) {
      // Proved by the last bound, or the last run left nothing out.
      EXPECT_TRUE(fly->value <= fly->stats.bounds.back() || !fly->stats.last_pruned);
    }
    for (std::size_t i = 1; i < fly->stats.bounds.size(); ++i) EXPECT_GT(fly->stats.bounds[i], fly->stats.bounds[i - 1]);
    fly_nodes += fly->stats.game_nodes;
    ex_nodes += ex->stats.game_nodes;
  }
  EXPECT_LT(fly_nodes, ex_nodes);
}

}  // namespace
}  // namespace rsc
