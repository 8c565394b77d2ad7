// A reduced strategy table end to end (docs/semantics.md "Symmetry"): tiny_symmetric.rscene
// (two interchangeable boxes, v0 not canonical) compiled by the on-the-fly solver on canonical
// states and, as the reference, by the exhaustive solver on the whole game. Both must give
// the same E_p; the reduced table must store the orbits and the real v0; RealStrategy must
// map the reduced choices back to real objects optimally (valued by the unreduced game); the
// readable outputs must start from the real v0; and the executive must play the canonical
// table in closed loop against random and adversarial humans without a violation.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <string>

#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/game/game_emit.hpp"
#include "compiler/game/real_strategy.hpp"
#include "compiler/sim/sim.hpp"
#include "rsc/symmetry.hpp"

namespace rsc {
namespace {

std::unique_ptr<Compiled> compile(GameOptions::Solver solver) {
  Diagnostics diags;
  SourceMap sources;
  CompileOptions o;
  o.threads = 1;
  o.svg = false;
  o.solver = solver;
  std::unique_ptr<Compiled> c = compile_in_memory(std::string(RSC_SIM_TEST_DIR) + "/tiny_symmetric.rscene", o, diags, sources);
  EXPECT_EQ(c->status, CompileResult::Status::Ok) << diags.render(sources);
  return c;
}

TEST(SymmetrySim, ReducedTablePlaysInClosedLoop) {
  const std::unique_ptr<Compiled> full = compile(GameOptions::Solver::Exhaustive);
  const std::unique_ptr<Compiled> red = compile(GameOptions::Solver::Auto);  // interchangeable objects: on-the-fly, reduced
  ASSERT_TRUE(full->solution && red->solution);
  const GameSolution& sol = *full->solution;
  const GameSolution& rsol = *red->solution;
  const Abstraction& abs = sol.abstraction();
  ASSERT_EQ(abs.orbit_of(), (std::vector<int>{0, 0}));
  ASSERT_NE(abs.canonical(abs.initial()), abs.initial());  // v0 is not canonical
  ASSERT_TRUE(rsol.reduced());
  EXPECT_FALSE(sol.reduced());
  EXPECT_FALSE(RealStrategy(sol).reduced());
  EXPECT_EQ(rsol.value, sol.value);  // to the last bit
  EXPECT_LT(rsol.rows.size(), sol.rows.size());

  // RealStrategy: at every real state of the unreduced strategy, the reduced strategy's
  // action on real objects is optimal in the unreduced game (cost + value after = value).
  const RealStrategy real(rsol);
  ASSERT_TRUE(real.reduced());
  std::size_t mapped = 0;
  std::vector<RobotEdge> edges;
  for (const StrategyRow& r : sol.rows) {
    const std::optional<StrategyRow> m = real.choice(r.state, r.q, r.h);
    ASSERT_TRUE(m) << abs.state_name(r.state);
    EXPECT_EQ(m->state, r.state);
    EXPECT_NEAR(m->cost + sol.human_value(m->next, m->next_q, r.h), sol.robot_value(r.state, r.q, r.h), 1e-9)
        << abs.state_name(r.state) << ": " << abs.action_name(m->action);
    EXPECT_EQ(real.human_value(r.state, r.q, r.h), sol.human_value(r.state, r.q, r.h));
    abs.robot_actions(r.state, edges);  // next is the real successor, not its canonical form
    const auto e = std::find_if(edges.begin(), edges.end(), [&](const RobotEdge& x) { return x.action == m->action; });
    ASSERT_NE(e, edges.end());
    EXPECT_EQ(m->next, e->to) << abs.state_name(r.state) << ": " << abs.action_name(m->action);
    EXPECT_EQ(m->cost, e->cost);
    mapped += abs.canonical(r.state) != r.state ? 1 : 0;
  }
  EXPECT_GT(mapped, 0u);

  // The readable outputs play the reduced solution from the real v0 on real objects.
  const std::string text = explain_strategy(rsol, 2);
  EXPECT_NE(text.find("interchangeable objects: solved on canonical states"), std::string::npos) << text;
  EXPECT_NE(text.find("start: " + abs.state_name(abs.initial())), std::string::npos) << text;
  EXPECT_EQ(explain_strategy(sol, 2).find("interchangeable"), std::string::npos);
  {
    const std::optional<StrategyRow> first = real.choice(abs.initial(), rsol.start_q, rsol.human_moves);
    ASSERT_TRUE(first);
    EXPECT_NE(text.find("robot " + abs.action_name(first->action) + " — " + abs.action_text(first->action)), std::string::npos)
        << text;
  }
  EXPECT_NE(strategy_to_dot(rsol).find("digraph strategy"), std::string::npos);

  // The tables: the reduced one has the orbits, the real v0 and canonical rows only.
  Diagnostics diags;
  std::optional<rt::StrategyTable> ft = make_strategy_table(*full->scene, *full->costmap, *full->dfa, sol, {}, diags);
  std::optional<rt::StrategyTable> t = make_strategy_table(*red->scene, *red->costmap, *red->dfa, rsol, {}, diags);
  ASSERT_TRUE(ft && t) << diags.render(SourceMap{});
  EXPECT_TRUE(ft->orbit_of.empty());
  EXPECT_EQ(t->orbit_of, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(t->states[t->initial_state], to_runtime_state(abs.decode(abs.initial())));
  EXPECT_EQ(t->value, ft->value);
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
    const std::optional<SimReport> rep = simulate(*red->scene, *red->world, table, &rsol, o, sd);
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
