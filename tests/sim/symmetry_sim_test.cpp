// A reduced strategy table end to end (docs/semantics.md "Symmetry"): tiny_symmetric.rscene
// (two interchangeable boxes, v0 not canonical) is compiled unreduced; its solution, asked only
// at canonical states and closed under canonical play, gives a reduced solution. The table
// writer must store the orbits and the real v0, RealStrategy must map choices back to real
// objects optimally, and the executive must play the canonical table in closed loop against
// random and adversarial humans without a violation, with the unreduced E_p.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <fstream>
#include <set>
#include <string>
#include <tuple>

#include "compiler/emit/table.hpp"
#include "compiler/game/game_emit.hpp"
#include "compiler/game/real_strategy.hpp"
#include "compiler/sim/sim.hpp"
#include "rsc/symmetry.hpp"
#include "tests/sim/compiled_scene.hpp"

namespace rsc {
namespace {

TEST(SymmetrySim, ReducedTablePlaysInClosedLoop) {
  // Unreduced (the exhaustive solver) and reduced (the default: on canonical states).
  CompileOptions unreduced;
  unreduced.solver = GameOptions::Solver::Exhaustive;
  test::CompiledScene cu = test::compile_scene(std::string(RSC_SIM_TEST_DIR) + "/tiny_symmetric.rscene", unreduced);
  test::CompiledScene c = test::compile_scene(std::string(RSC_SIM_TEST_DIR) + "/tiny_symmetric.rscene");
  ASSERT_TRUE(cu.table && c.table);
  const GameSolution& sol = *cu.compiled->solution;
  const Abstraction& abs = sol.abstraction();
  ASSERT_EQ(abs.orbit_of(), (std::vector<int>{0, 0}));
  ASSERT_TRUE(abs.symmetric());
  ASSERT_NE(abs.canonical(abs.initial()), abs.initial());  // v0 is not canonical
  EXPECT_TRUE(cu.table->orbit_of.empty());                 // the unreduced solution's table: no orbits
  EXPECT_FALSE(RealStrategy(sol).reduced());

  const GameSolution& red = *c.compiled->solution;
  ASSERT_TRUE(red.reduced());
  EXPECT_EQ(red.value, sol.value);  // to the last bit
  ASSERT_FALSE(red.rows.empty());
  EXPECT_LT(red.rows.size(), sol.rows.size());
  for (const StrategyRow& r : red.rows) EXPECT_EQ(red.abstraction().canonical(r.state), r.state);
  const RealStrategy real(red);
  ASSERT_TRUE(real.reduced());
  // RealStrategy: at every real state of the unreduced strategy, an action on real objects
  // that is optimal (cost + value after = the node's value).
  std::size_t mapped = 0;
  for (const StrategyRow& r : sol.rows) {
    const std::optional<StrategyRow> m = real.choice(r.state, r.q, r.h);
    ASSERT_TRUE(m) << abs.state_name(r.state);
    EXPECT_EQ(m->state, r.state);
    EXPECT_NEAR(m->cost + sol.human_value(m->next, m->next_q, r.h), sol.robot_value(r.state, r.q, r.h), 1e-9)
        << abs.state_name(r.state) << ": " << abs.action_name(m->action);
    mapped += abs.canonical(r.state) != r.state ? 1 : 0;
  }
  EXPECT_GT(mapped, 0u);

  // The readable outputs play the reduced solution from the real v0 on real objects.
  const std::string text = explain_strategy(red, 2);
  EXPECT_NE(text.find("interchangeable objects: solved on canonical states"), std::string::npos) << text;
  EXPECT_NE(text.find("start: " + abs.state_name(abs.initial())), std::string::npos) << text;
  EXPECT_EQ(explain_strategy(sol, 2).find("interchangeable"), std::string::npos);
  {  // the first robot action is the one the real state calls for
    const std::optional<StrategyRow> first = real.choice(abs.initial(), sol.start_q, sol.human_moves);
    ASSERT_TRUE(first);
    EXPECT_NE(text.find("robot " + abs.action_name(first->action) + " — " + abs.action_text(first->action)), std::string::npos)
        << text;
  }
  EXPECT_NE(strategy_play_tree_dot(red).find(abs.state_name(abs.initial()).substr(0, 5)), std::string::npos);
  EXPECT_NE(strategy_to_dot(red).find("digraph strategy"), std::string::npos);

  const rt::StrategyTable* t = c.table.get();
  EXPECT_EQ(t->orbit_of, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(t->states[t->initial_state], to_runtime_state(abs.decode(abs.initial())));  // the real v0
  EXPECT_EQ(t->value, sol.value);
  const rt::Symmetry sym(*t);
  for (const rt::Row& r : t->rows) EXPECT_TRUE(sym.is_canonical(t->states[r.state]));
  const rt::LoadResult back = rt::load_table(rt::write_table(*t));
  ASSERT_TRUE(back.ok()) << back.message;
  auto table = std::make_shared<const rt::StrategyTable>(back.table);
  {  // for `rsc explain` / `rsc show` by hand: the reduced table in the test's temporary directory
    std::ofstream out(::testing::TempDir() + "tiny_symmetric_reduced.rstrat", std::ios::binary);
    out << rt::write_table(*t);
  }

  for (HumanModel::Kind kind : {HumanModel::Kind::Random, HumanModel::Kind::Adversarial}) {
    SimOptions o;
    o.runs = kind == HumanModel::Kind::Random ? 60 : 30;
    o.human.kind = kind;
    Diagnostics sd;
    const std::optional<SimReport> rep = simulate(*c.compiled->scene, *c.compiled->world, table, &red, o, sd);
    ASSERT_TRUE(rep) << sd.render(SourceMap{});
    EXPECT_EQ(rep->violations, 0) << rep->text;
    EXPECT_EQ(rep->bound, sol.value);
    int completed = 0;
    for (const SimRun& run : rep->runs) completed += run.completed ? 1 : 0;
    // Every run completes, but those a random human left at an Else pose where the grasp is
    // infeasible (not a violation, docs/simulate.md).
    EXPECT_EQ(completed + rep->unreachable, o.runs) << rep->text;
    EXPECT_GE(completed, o.runs * 9 / 10);
  }
}

}  // namespace
}  // namespace rsc
