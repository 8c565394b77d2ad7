// The solvers agree on the palletising cells of issue 18 (docs/game.md "Solvers",
// docs/semantics.md "Symmetry"): for N = 3 and 4 boxes, the "fixed" and the "any" task,
// k = 0, 1, 2, the exhaustive solver on the unreduced game, the on-the-fly solver on the
// unreduced game and the on-the-fly solver on canonical states give the same E_p to the last
// bit; the reduced rows are canonical and fewer. One cost map per cell (fewer milestones
// than the scenes' default: the comparison is about the game).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "bench/palletgen.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/game/game.hpp"

namespace rsc {
namespace {

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void compare(palletgen::Variant variant, int n) {
  palletgen::Params p;
  p.variant = variant;
  p.n = n;
  p.k = 2;
  p.milestones = 500;
  const palletgen::Cell cell = palletgen::generate(p, std::string(RSC_SOURCE_DIR) + "/examples");
  const std::string path = ::testing::TempDir() + cell.name + ".rscene";
  std::ofstream(path) << cell.text;
  CompileOptions o;
  o.threads = 1;
  o.stop_after = StopAfter::Costmap;
  Diagnostics diags;
  SourceMap sources;
  std::unique_ptr<Compiled> c = compile_in_memory(path, o, diags, sources);
  ASSERT_TRUE(c && c->costmap && c->dfa) << diags.render(sources);
  std::optional<Abstraction> abs = Abstraction::build(*c->scene, *c->costmap, *c->dfa, diags);
  ASSERT_TRUE(abs);
  // "any" has one orbit of every box; "fixed" names each box, so none.
  const bool any = variant == palletgen::Variant::Any;
  abs->set_symmetry(true);
  EXPECT_EQ(abs->symmetric(), any);
  for (int k = 0; k <= 2; ++k) {
    SCOPED_TRACE(cell.name + " k " + std::to_string(k));
    GameOptions g;
    g.human_moves = k;
    g.budget = cell.budget;
    auto solve = [&](GameOptions::Solver s, bool symmetry) {
      abs->set_symmetry(symmetry);
      g.solver = s;
      Diagnostics d;
      std::optional<GameSolution> sol = solve_game(*abs, g, d);
      EXPECT_TRUE(sol) << d.render(sources);
      return sol;
    };
    const std::optional<GameSolution> ex = solve(GameOptions::Solver::Exhaustive, false);
    const std::optional<GameSolution> fly = solve(GameOptions::Solver::OnTheFly, false);
    const std::optional<GameSolution> red = solve(GameOptions::Solver::OnTheFly, true);
    ASSERT_TRUE(ex && fly && red);
    EXPECT_TRUE(ex->winning);
    EXPECT_TRUE(bits_equal(fly->value, ex->value)) << fly->value << " vs " << ex->value;
    EXPECT_TRUE(bits_equal(red->value, ex->value)) << red->value << " vs " << ex->value;
    EXPECT_EQ(red->reduced(), any);
    EXPECT_FALSE(ex->reduced());
    for (const StrategyRow& r : red->rows) EXPECT_EQ(abs->canonical(r.state), r.state);
    // The pruning's lower bounds (with the per-human-move increment these reach-a-conjunction
    // tasks get) never exceed the exhaustive value, at the rows' states and after every human
    // move from them.
    abs->set_symmetry(false);
    std::vector<std::pair<StateId, std::uint32_t>> nodes;
    std::vector<HumanEdge> moves;
    for (const StrategyRow& r : ex->rows) {
      nodes.emplace_back(r.state, r.q);
      abs->human_actions(r.state, moves);
      for (const HumanEdge& e : moves) nodes.emplace_back(e.to, ex->step(r.q, e.to));
    }
    const std::vector<std::vector<double>> lb = game_lower_bounds(*abs, k, nodes);
    std::size_t tight = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      for (int h = 0; h <= k; ++h) {
        const double v = ex->human_value(nodes[i].first, nodes[i].second, h);
        ASSERT_LE(lb[i][static_cast<std::size_t>(h)], v) << abs->state_name(nodes[i].first) << " h " << h;
        tight += lb[i][static_cast<std::size_t>(h)] >= 0.5 * v ? 1 : 0;
      }
    EXPECT_GT(tight, nodes.size() / 2);  // and not trivial: mostly within a factor 2
    if (any && k > 0) {
      EXPECT_LT(red->rows.size(), ex->rows.size());
      EXPECT_LT(red->stats.states, ex->stats.states);
    }
  }
}

TEST(Solvers, AgreeOnPalletisingFixed3) { compare(palletgen::Variant::Fixed, 3); }
TEST(Solvers, AgreeOnPalletisingFixed4) { compare(palletgen::Variant::Fixed, 4); }
TEST(Solvers, AgreeOnPalletisingAny3) { compare(palletgen::Variant::Any, 3); }
TEST(Solvers, AgreeOnPalletisingAny4) { compare(palletgen::Variant::Any, 4); }

}  // namespace
}  // namespace rsc
