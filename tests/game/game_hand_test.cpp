// Hand-worked abstractions and games: values computed by hand in the comments.
#include <gtest/gtest.h>

#include <optional>

#include <nlohmann/json.hpp>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "compiler/game/game_emit.hpp"
#include "tests/game/fixtures.hpp"

namespace rsc {
namespace {

// One object o0 at l0; locations l0 (x=1), l1 (x=3); one Else sample e0 (x=10); home x=2;
// one grasp g0. Every roadmap costs |x_a - x_b|, unconditionally. grasp = place = 5.
// Task F at(o0,l1).
struct Line {
  Scene scene = test::make_scene(1, 2, 1, {0});
  Costmap cm;
  Dfa dfa = test::eventually_dfa("at(o0,l1)");
  Line(bool grasp_else_ok = true) {
    test::add_prop(scene, false, "o0", 1);
    cm.num_locations = 2;
    cm.num_positions = 3;
    cm.num_grasps = 1;
    cm.dof = 1;
    cm.home = {2};
    cm.shapes = {Shape{}};
    cm.object_shape = {0};
    cm.roadmaps = {RoadmapInfo{"free"}, RoadmapInfo{"hold:0:0", 0, 0}};
    cm.holding_roadmap = {1};
    cm.allocate(1);
    const double x[4] = {2, 1, 3, 10};  // endpoint 0 = home, 1..3 = positions
    for (auto& p : cm.pregrasp) p = Config{0};
    for (std::uint32_t p = 0; p < 3; ++p) {
      cm.grasp_ok[p] = (p == 2 && !grasp_else_ok) ? 0 : 1;
      cm.place_ok[p] = 1;
    }
    for (std::size_t r = 0; r < 2; ++r) {
      for (std::uint32_t a = 0; a < 4; ++a) {
        for (std::uint32_t b = 0; b < 4; ++b) {
          if (a == b) continue;
          cm.paths.push_back({Config{x[a]}, Config{x[b]}});
          cm.at(r, a, b).push_back({{}, std::abs(x[a] - x[b]), static_cast<std::uint32_t>(cm.paths.size() - 1)});
        }
      }
    }
  }
  GameSolution solve(int k, double budget = 1000) {
    abs = Abstraction::build(scene, cm, dfa);
    EXPECT_TRUE(abs.has_value());
    GameOptions o;
    o.human_moves = k;
    o.budget = budget;
    Diagnostics d;
    auto sol = solve_game(abs.value(), o, d);  // value(): an empty abs fails the test
    EXPECT_TRUE(sol.has_value());
    return std::move(*sol);
  }
  std::optional<Abstraction> abs;
};

TEST(GameHand, LineValuesByHand) {
  Line line;
  // k = 0: transit home->l0 (1) + grab (5) + transfer l0->l1 (2) + drop (5) = 13.
  EXPECT_DOUBLE_EQ(line.solve(0).value, 13);
  // k = 1: after the transit (1) the human moves o0 to else; the hand hovers at l0's
  // pre-grasp: transit l0 -> e0 costs 9, then grab 5, transfer e0->l1 7, drop 5: 1 + 26 = 27
  // (moving o0 away at the start gives only 8 + 17 = 25).
  EXPECT_DOUBLE_EQ(line.solve(1).value, 27);
  // k = 2: as above, and when the hand reaches e0 the human puts o0 back at l0 (the hand
  // hovers at e0): 1 + 9 + 9 + 5 + 2 + 5 = 31. Moving o0 within else instead leaves the hand
  // at e0's pre-grasp, the only sample, where o0 still is: 1 + 9 + 0 + 17 = 27. (With the
  // free-hand ELSE value of format 3, "anywhere", the second answer cost max(9, 7, 0) = 9 and
  // the value was 36.)
  EXPECT_DOUBLE_EQ(line.solve(2).value, 31);
}

TEST(GameHand, FirstRobotActionAndRows) {
  Line line;
  GameSolution sol = line.solve(1);
  ASSERT_TRUE(sol.winning);
  const auto c = sol.choice(sol.start_state, sol.start_q, 1);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->action.kind, RobotAction::Kind::Transit);
  EXPECT_DOUBLE_EQ(c->cost, 1);
  EXPECT_DOUBLE_EQ(c->value, 27);
  // Witness: one (home, pre-grasp l0) pair whose path is the one stored for it.
  ASSERT_EQ(c->witnesses.size(), 1u);
  EXPECT_EQ(c->witnesses[0].start, 0u);
  EXPECT_EQ(c->witnesses[0].goal, 1u);
  EXPECT_EQ(line.cm.paths[c->witnesses[0].path].back(), Config{1});
  // Rows: every row's value is its cost plus the value of the human node that follows.
  ASSERT_FALSE(sol.rows.empty());
  for (const StrategyRow& r : sol.rows) {
    EXPECT_DOUBLE_EQ(r.value, r.cost + sol.human_value(r.next, r.next_q, r.h));
  }
}

TEST(GameHand, BudgetExceededGivesSpoilingPlay) {
  Line line;
  GameSolution sol = line.solve(1, 20);
  EXPECT_FALSE(sol.winning);
  EXPECT_DOUBLE_EQ(sol.value, 27);
  EXPECT_NE(sol.reason.find("27"), std::string::npos) << sol.reason;
  EXPECT_NE(sol.reason.find("20"), std::string::npos) << sol.reason;
  ASSERT_FALSE(sol.spoil.empty());
  // The play: robot transit, human moves o0 to else, robot transit/grab/transfer/drop.
  EXPECT_EQ(sol.spoil.front().kind, PlayStep::Kind::Robot);
  EXPECT_EQ(sol.spoil[1].kind, PlayStep::Kind::HumanMove);
  EXPECT_EQ(sol.spoil[1].text, "human moves o0 to else");
  EXPECT_EQ(sol.spoil.back().kind, PlayStep::Kind::Accepted);
  EXPECT_DOUBLE_EQ(sol.spoil.back().total, 27);
  const std::string text = explain_strategy(sol, 2);
  EXPECT_NE(text.find("NOT winning"), std::string::npos);
  EXPECT_NE(text.find("human moves o0 to else"), std::string::npos);
}

TEST(GameHand, HumanCanBlockWhenElseIsUngraspable) {
  Line line(/*grasp_else_ok=*/false);
  // Without the human the task costs 13; one move to else makes o0 ungraspable forever.
  EXPECT_DOUBLE_EQ(line.solve(0).value, 13);
  GameSolution sol = line.solve(1);
  EXPECT_EQ(sol.value, kInfinity);
  EXPECT_FALSE(sol.winning);
  EXPECT_NE(sol.reason.find("block"), std::string::npos) << sol.reason;
  ASSERT_GE(sol.spoil.size(), 2u);
  EXPECT_EQ(sol.spoil.back().kind, PlayStep::Kind::Blocked);
  bool moved_to_else = false;
  for (const PlayStep& s : sol.spoil) moved_to_else = moved_to_else || s.text == "human moves o0 to else";
  EXPECT_TRUE(moved_to_else);
  // The JSON says so: value null, not winning.
  const auto j = nlohmann::json::parse(strategy_to_json(sol));
  EXPECT_TRUE(j["value"].is_null());
  EXPECT_FALSE(j["winning"].get<bool>());
}

// With more human moves than the block needs, the spoiling play shows only the moves it
// needs: one here, however large k is (it used to pad the play with moves of o0 within
// Else). Every other human move in the play would be filler.
TEST(GameHand, SpoilingPlayUsesOnlyTheMovesTheBlockNeeds) {
  Line line(/*grasp_else_ok=*/false);
  for (int k : {1, 3, 5}) {
    GameSolution sol = line.solve(k);
    ASSERT_EQ(sol.value, kInfinity);
    ASSERT_FALSE(sol.spoil.empty());
    EXPECT_EQ(sol.spoil.back().kind, PlayStep::Kind::Blocked);
    int moves = 0;
    for (const PlayStep& s : sol.spoil) moves += s.kind == PlayStep::Kind::HumanMove ? 1 : 0;
    EXPECT_EQ(moves, 1) << "k = " << k;
    EXPECT_NE(sol.reason.find("block the task with 1 move(s)"), std::string::npos) << sol.reason;
  }
}

TEST(GameHand, NoActionAtAll) {
  Line line;
  for (auto& f : line.cm.grasp_ok) f = 0;
  GameSolution sol = line.solve(0);
  EXPECT_EQ(sol.value, kInfinity);
  EXPECT_NE(sol.reason.find("even without human moves"), std::string::npos) << sol.reason;
}

TEST(GameHand, AcceptedAtStartCostsNothing) {
  Line line;
  line.scene.objects[0].initial = 1;  // o0 already at l1
  GameSolution sol = line.solve(2);
  EXPECT_DOUBLE_EQ(sol.value, 0);
  EXPECT_TRUE(sol.rows.empty());
}

// Two objects; o1 at l2 blocks every direct transfer into l1 (cost 2, rule {l2}); the
// detour costs 20. Every other motion costs 1.
TEST(GameHand, BlockerIsMovedWhenCheaper) {
  Scene scene = test::make_scene(2, 4, 1, {0, 2});
  test::add_prop(scene, false, "o0", 1);
  Dfa dfa = test::eventually_dfa("at(o0,l1)");
  Costmap cm = test::one_grasp_costmap(2, 4, 4);
  // Every move costs 1 except the holding transfer between l0 and l1.
  for (std::size_t r = 0; r < 2; ++r) {
    for (std::uint32_t a = 0; a < 5; ++a) {
      for (std::uint32_t b = 0; b < 5; ++b) {
        if (a != b) cm.at(r, a, b).push_back({{}, 1, 0});
      }
    }
  }
  cm.paths.push_back({Config{0}});
  // Carrying anything into l1 (endpoint 2) is direct (2) only while l2 is free, else 20.
  for (std::uint32_t a = 0; a < 5; ++a) {
    if (a != 2) cm.at(1, a, 2) = {{{2}, 2, 0}, {{}, 20, 0}};
  }
  const std::optional<Abstraction> abs_built = Abstraction::build(scene, cm, dfa);
  ASSERT_TRUE(abs_built);
  const Abstraction& abs = *abs_built;
  GameOptions o;
  o.budget = 100;
  Diagnostics d;
  auto sol = solve_game(abs, o, d);
  ASSERT_TRUE(sol.has_value());
  // Direct with detour: transit 1 + grab 5 + transfer 20 + drop 5 = 31.
  // Clear l2 first: transit 1, grab 5, transfer 1, drop 5 (o1 to l3 or l0... l3), then
  // transit 1 + grab 5 + transfer 2 + drop 5: 12 + 13 = 25.
  EXPECT_DOUBLE_EQ(sol->value, 25);
  const auto first = sol->choice(sol->start_state, sol->start_q, 0);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->action.kind, RobotAction::Kind::Transit);
  EXPECT_EQ(first->action.object, 1);  // the blocker first
}

TEST(GameHand, RefusesAboveNodeLimit) {
  Line line;
  const std::optional<Abstraction> abs_built = Abstraction::build(line.scene, line.cm, line.dfa);
  ASSERT_TRUE(abs_built);
  const Abstraction& abs = *abs_built;
  GameOptions o;
  o.human_moves = 3;
  o.max_game_nodes = 10;
  o.solver = GameOptions::Solver::Exhaustive;
  Diagnostics d;
  EXPECT_FALSE(solve_game(abs, o, d).has_value());
  ASSERT_TRUE(d.has_errors());
  EXPECT_NE(d.items()[0].message.find("estimated size"), std::string::npos);
  // The on-the-fly solver refuses what it generates beyond the limit, with the limit and the option.
  o.solver = GameOptions::Solver::OnTheFly;
  Diagnostics d2;
  EXPECT_FALSE(solve_game(abs, o, d2).has_value());
  ASSERT_TRUE(d2.has_errors());
  EXPECT_NE(d2.items()[0].message.find("exceeds the limit of 10 game nodes"), std::string::npos) << d2.items()[0].message;
  EXPECT_NE(d2.items()[0].message.find("pairs generated"), std::string::npos) << d2.items()[0].message;
  EXPECT_NE(d2.items()[0].hint.find("--max-states"), std::string::npos);
}

TEST(GameHand, EmitsAreDeterministicAndWellFormed) {
  Line a, b;
  GameSolution s1 = a.solve(1);
  GameSolution s2 = b.solve(1);
  EXPECT_EQ(strategy_to_json(s1), strategy_to_json(s2));
  EXPECT_EQ(strategy_to_dot(s1), strategy_to_dot(s2));
  EXPECT_EQ(explain_strategy(s1, 3), explain_strategy(s2, 3));
  const auto j = nlohmann::json::parse(strategy_to_json(s1));
  EXPECT_EQ(j["format"], "rsc-strategy/1");
  EXPECT_DOUBLE_EQ(j["value"].get<double>(), 27);
  EXPECT_EQ(j["human_moves"], 1);
  ASSERT_EQ(j["rows"].size(), s1.rows.size());
  for (const auto& r : j["rows"]) {
    for (const char* key : {"state", "q", "h", "action", "cost", "value"}) EXPECT_TRUE(r.contains(key)) << key;
  }
  Diagnostics d;
  const auto aj = abstraction_to_json(*a.abs, d);
  ASSERT_TRUE(aj.has_value());
  const auto ja = nlohmann::json::parse(*aj);
  EXPECT_EQ(ja["format"], "rsc-abstraction/1");
  EXPECT_EQ(ja["initial"].get<std::uint64_t>(), a.abs->initial());
  // Every strategy row names a state of the abstraction file.
  std::set<std::uint64_t> ids;
  for (const auto& s : ja["states"]) ids.insert(s["id"].get<std::uint64_t>());
  for (const auto& r : j["rows"]) EXPECT_TRUE(ids.count(r["state"].get<std::uint64_t>()));
  Diagnostics d2;
  EXPECT_FALSE(abstraction_to_json(*a.abs, d2, 2).has_value());
  EXPECT_TRUE(d2.has_errors());
  EXPECT_TRUE(abstraction_to_json(*a.abs, d2, 2, /*force=*/true).has_value());
  const std::string dot = strategy_to_dot(s1);
  EXPECT_NE(dot.find("digraph strategy"), std::string::npos);
  EXPECT_NE(dot.find("o0:l0 | ee=home"), std::string::npos);
  EXPECT_NE(dot.find("style=dashed"), std::string::npos);
}

// The strategy picture: a spine of one node per robot step of the nominal play, ending with
// the task done at the play's total, and the worst human move per step in red.
TEST(GameHand, PlayTreeFollowsTheNominalPlay) {
  Line line;
  GameSolution sol = line.solve(1);
  const std::string dot = strategy_play_tree_dot(sol);
  std::size_t spine = 0;
  for (std::size_t p = dot.find("group=spine"); p != std::string::npos; p = dot.find("group=spine", p + 1)) ++spine;
  // start + transit, grab, transfer, drop (13 without the human).
  EXPECT_EQ(spine, 5u) << dot;
  EXPECT_NE(dot.find("task complete, total 13"), std::string::npos) << dot;
  EXPECT_NE(dot.find("1. transit(o0,g0) 1"), std::string::npos) << dot;
  EXPECT_NE(dot.find("style=dashed, color=\"#c03030\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("move(o0,else)"), std::string::npos) << dot;
  EXPECT_NE(dot.find("E_p = 27"), std::string::npos) << dot;
  EXPECT_EQ(dot, strategy_play_tree_dot(line.solve(1)));
}

}  // namespace
}  // namespace rsc
