// The abstraction IR against docs/semantics.md: encoding, validity, successors and costs compared
// with the independent oracle model, labels with classes, GetCost rule choice and witnesses.
#include <gtest/gtest.h>

#include <optional>

#include <set>

#include "compiler/game/abstraction.hpp"
#include "tests/game/fixtures.hpp"
#include "tests/game/oracle.hpp"
#include "tests/game/random_instance.hpp"

namespace rsc {
namespace {

// Every code below the radix product, decoded: the valid ones are counted and round-trip.
TEST(Abstraction, ValidStatesCountAndRoundTrip) {
  for (int n = 1; n <= 3; ++n) {
    for (int m = 1; m <= 3; ++m) {
      for (int G = 1; G <= 2; ++G) {
        Scene sc = test::make_scene(n, m, G, std::vector<int>(n, -1));
        std::vector<test::SynthPos> pos{{0, 0, 1, true}};
        for (int l = 0; l < m; ++l) pos.insert(pos.begin(), test::SynthPos{1.0 + l, 0, 10u + l, true});
        Costmap cm = test::synth_costmap(n, m, G, pos, {0, 0}, 1, 0);
        Dfa dfa = test::eventually_dfa("x");
        const std::optional<Abstraction> abs_built = Abstraction::build(sc, cm, dfa);
        ASSERT_TRUE(abs_built);
        const Abstraction& abs = *abs_built;
        // Enumerate all tuples of the radices by brute force.
        std::uint64_t valid = 0;
        std::vector<int> loc(n, 0);
        const int R = m + 1 + G;
        std::uint64_t total = 1;
        for (int i = 0; i < n; ++i) total *= static_cast<std::uint64_t>(R);
        for (std::uint64_t t = 0; t < total; ++t) {
          std::uint64_t u = t;
          for (int i = 0; i < n; ++i) {
            loc[i] = static_cast<int>(u % R);
            u /= R;
          }
          std::vector<EndEffector> ees{{EndEffector::Kind::Home}, {EndEffector::Kind::Else}};
          for (int l = 0; l < m; ++l) ees.push_back({EndEffector::Kind::Location, -1, -1, l});
          for (int i = 0; i < n; ++i) {
            for (int g = 0; g < G; ++g) ees.push_back({EndEffector::Kind::At, i, g, -1});
          }
          for (int p = 0; p <= m; ++p) {
            for (int g = 0; g < G; ++g) ees.push_back({EndEffector::Kind::Hover, -1, g, p});
          }
          for (const EndEffector& ee : ees) {
            AbsState s{loc, ee};
            if (!abs.valid(s)) continue;
            ++valid;
            EXPECT_EQ(abs.decode(abs.encode(s)), s);
          }
        }
        EXPECT_EQ(abs.count_valid_states(), valid) << n << " " << m << " " << G;
      }
    }
  }
}

// Robot and human successors (with costs) equal the oracle's, on every state reachable
// from v0, for random instances; every successor is valid.
TEST(Abstraction, SuccessorsMatchIndependentModel) {
  std::size_t states_checked = 0;
  for (int seed = 1; seed <= 40; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed), 3);
    const std::optional<Abstraction> abs_built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs_built);
    const Abstraction& abs = *abs_built;
    oracle::Model md(in.scene, in.cm, in.dfa);
    ASSERT_EQ(abs.initial(), test::to_code(abs, md.initial()));
    std::set<oracle::OState> seen{md.initial()};
    std::vector<oracle::OState> todo{md.initial()};
    std::vector<RobotEdge> re;
    std::vector<HumanEdge> he;
    while (!todo.empty()) {
      const oracle::OState v = todo.back();
      todo.pop_back();
      const StateId s = test::to_code(abs, v);
      ASSERT_TRUE(abs.valid(abs.decode(s)));
      std::multiset<std::pair<StateId, double>> want_r, got_r;
      for (const oracle::OMove& mv : md.robot(v)) {
        want_r.insert({test::to_code(abs, mv.to), mv.cost});
        if (seen.insert(mv.to).second) todo.push_back(mv.to);
      }
      abs.robot_actions(s, re);
      for (const RobotEdge& e : re) {
        got_r.insert({e.to, e.cost});
        EXPECT_TRUE(abs.valid(abs.decode(e.to)));
      }
      ASSERT_EQ(got_r, want_r) << "seed " << seed << " " << abs.state_name(s);
      // Sorted in RobotAction order.
      for (std::size_t i = 1; i < re.size(); ++i) EXPECT_TRUE(re[i - 1].action < re[i].action);
      std::multiset<StateId> want_h, got_h;
      for (const oracle::OState& u : md.human(v)) {
        want_h.insert(test::to_code(abs, u));
        if (seen.insert(u).second) todo.push_back(u);
      }
      abs.human_actions(s, he);
      for (const HumanEdge& e : he) got_h.insert(e.to);
      ASSERT_EQ(got_h, want_h) << "seed " << seed << " " << abs.state_name(s);
      ++states_checked;
    }
  }
  EXPECT_GT(states_checked, 1000u);
}

// A failed Abstraction::build is empty and leaves an error with a code (docs/architecture.md
// "How a stage fails"): a costmap that does not match the scene is an input error.
TEST(Abstraction, BuildFailsWithACodedError) {
  Scene sc = test::make_scene(3, 3, 1, {0, 1, -1}, {{}, {}, {}});
  std::vector<test::SynthPos> pos{{1, 0, 1, true}, {2, 0, 2, true}, {3, 0, 3, true}, {9, 9, 4, true}};
  Costmap cm = test::synth_costmap(3, 3, 1, pos, {0, 0}, 1, 0);
  Dfa dfa = test::make_dfa({}, 1, {0}, {{0, 0, {Cube{0, 0}}, "true"}});
  {
    Diagnostics d;
    EXPECT_TRUE(Abstraction::build(sc, cm, dfa, d)) << d.render({});
    EXPECT_FALSE(d.has_errors()) << d.render({});
  }
  Scene other = test::make_scene(3, 2, 1, {0, 1, -1}, {{}, {}, {}});  // one location fewer than the costmap
  Diagnostics d;
  EXPECT_FALSE(Abstraction::build(other, cm, dfa, d));
  ASSERT_TRUE(d.has_errors());
  EXPECT_TRUE(d.has_error(DiagCode::Input)) << d.render({});
  EXPECT_NE(d.render({}).find("costmap does not match"), std::string::npos) << d.render({});
}

TEST(Abstraction, LabelsWithClassesAndHolding) {
  // o0 and o2 are "red"; o1 is not.
  Scene sc = test::make_scene(3, 3, 1, {0, 1, -1}, {{"red"}, {}, {"red"}});
  test::add_prop(sc, false, "red", 1);
  test::add_prop(sc, false, "o1", 1);
  test::add_prop(sc, true, "red", 0);
  std::vector<test::SynthPos> pos{{1, 0, 1, true}, {2, 0, 2, true}, {3, 0, 3, true}, {9, 9, 4, true}};
  Costmap cm = test::synth_costmap(3, 3, 1, pos, {0, 0}, 1, 0);
  // Atoms sorted: at(o1,l1), at(red,l1), holding(red), plus one the scene does not define.
  Dfa dfa = test::make_dfa({"at(o1,l1)", "at(red,l1)", "holding(red)", "nope"}, 1, {0}, {{0, 0, {Cube{0, 0}}, "true"}});
  Diagnostics d;
  const std::optional<Abstraction> abs_built = Abstraction::build(sc, cm, dfa, d);
  ASSERT_TRUE(abs_built);
  const Abstraction& abs = *abs_built;
  ASSERT_EQ(abs.unmatched_atoms(), std::vector<std::string>{"nope"});
  EXPECT_FALSE(d.empty());
  AbsState s{{0, 1, abs.else_value()}, {EndEffector::Kind::Home}};
  EXPECT_EQ(abs.label(abs.encode(s)), 0b0001u);  // o1 at l1 (not red)
  s.loc = {abs.hand_value(0), abs.else_value(), 1};
  s.ee = {EndEffector::Kind::Location, -1, -1, 2};
  EXPECT_EQ(abs.label(abs.encode(s)), 0b0110u);  // red o2 at l1, red o0 held
  EXPECT_EQ(abs.label_atoms(abs.encode(s)), (std::vector<std::string>{"at(red,l1)", "holding(red)"}));
  EXPECT_EQ(abs.state_name(abs.encode(s)), "o0:hand(g0) o1:else o2:l1 | ee=l2");
}

// GetCost: per pair the least-cost satisfied rule; over pairs the maximum; witnesses name
// the chosen rule's path and the argmax pair.
TEST(Abstraction, GetCostPicksLeastSatisfiedRuleAndMaxOverPairs) {
  // Two objects; l0, l1; two Else samples e0 (pos 2), e1 (pos 3); one grasp.
  Scene sc = test::make_scene(2, 2, 1, {0, -1});
  Costmap cm = test::one_grasp_costmap(2, 2, 4);
  cm.paths.resize(10, {Config{0}});
  // home -> o0 at l0 (endpoint 1): 3 if l1 free (path 1), else 8 (path 2).
  cm.at(0, 0, 1) = {{{1}, 3, 1}, {{}, 8, 2}};
  // home -> Else samples (endpoints 3, 4): 4 (path 3) and, if no *other* object in Else, 2 (path 4) / 6 (path 5).
  cm.at(0, 0, 3) = {{{}, 4, 3}};
  cm.at(0, 0, 4) = {{{3}, 2, 4}, {{}, 6, 5}};
  Dfa dfa = test::eventually_dfa("x");
  const std::optional<Abstraction> abs_built = Abstraction::build(sc, cm, dfa);
  ASSERT_TRUE(abs_built);
  const Abstraction& abs = *abs_built;
  std::vector<RobotEdge> re;
  AbsState s{{0, abs.else_value()}, {EndEffector::Kind::Home}};
  abs.robot_actions(abs.encode(s), re, true);
  ASSERT_EQ(re.size(), 2u);
  // transit(o0): l1 free -> 3 via path 1.
  EXPECT_DOUBLE_EQ(re[0].cost, 3);
  ASSERT_EQ(re[0].witnesses.size(), 1u);
  EXPECT_EQ(re[0].witnesses[0].path, 1u);
  // transit(o1) to Else: pairs (home,e0)=4, (home,e1)=2 (o1 itself is the only object in Else) -> max 4.
  EXPECT_DOUBLE_EQ(re[1].cost, 4);
  ASSERT_EQ(re[1].witnesses.size(), 2u);
  EXPECT_EQ(re[1].argmax, 0);
  EXPECT_EQ(re[1].witnesses[1].path, 4u);
  // o0 moved to l1: transit(o0) now costs 3 (o0 itself at l1 does not block) ... but its
  // goal is now pre-grasp at l1 (endpoint 2), which has no rule: no transit(o0).
  s.loc = {1, abs.else_value()};
  abs.robot_actions(abs.encode(s), re, true);
  ASSERT_EQ(re.size(), 1u);
  EXPECT_EQ(re[0].action.object, 1);
  // o0 in Else too: the cheap (home, e1) rule is blocked by the other object in Else; and
  // o0's own transit needs every Else sample: (home,e0)=4, (home,e1)=6 -> 6.
  s.loc = {abs.else_value(), abs.else_value()};
  abs.robot_actions(abs.encode(s), re, true);
  ASSERT_EQ(re.size(), 2u);
  EXPECT_DOUBLE_EQ(re[0].cost, 6);
  EXPECT_DOUBLE_EQ(re[1].cost, 6);
  EXPECT_EQ(re[1].argmax, 1);
  EXPECT_EQ(re[1].witnesses[1].path, 5u);
  // The other object at l1 blocks the cheap path to o0 at l0.
  s.loc = {0, 1};
  abs.robot_actions(abs.encode(s), re, true);
  ASSERT_EQ(re.size(), 1u);
  EXPECT_DOUBLE_EQ(re[0].cost, 8);
  EXPECT_EQ(re[0].witnesses[0].path, 2u);
}

TEST(Abstraction, HumanMoveMisalignsTheHand) {
  Scene sc = test::make_scene(2, 2, 1, {0, 1});
  std::vector<test::SynthPos> pos{{1, 0, 1, true}, {2, 0, 2, true}, {3, 0, 3, true}};
  Costmap cm = test::synth_costmap(2, 2, 1, pos, {0, 0}, 1, 0);
  Dfa dfa = test::eventually_dfa("x");
  const std::optional<Abstraction> abs_built = Abstraction::build(sc, cm, dfa);
  ASSERT_TRUE(abs_built);
  const Abstraction& abs = *abs_built;
  AbsState s{{0, abs.else_value()}, {EndEffector::Kind::At, 0, 0, -1}};
  std::vector<HumanEdge> he;
  abs.human_actions(abs.encode(s), he);
  // o0: to else, to l1; o1 (in Else): within else, to l1.
  ASSERT_EQ(he.size(), 4u);
  EXPECT_EQ(abs.action_name(he[0]), "move(o0,else)");
  // The hand stays where it was, at o0's old pre-grasp at l0, aligned with nothing.
  const EndEffector hover{EndEffector::Kind::Hover, -1, 0, 0};
  EXPECT_EQ(abs.decode(he[0].to).ee, hover);
  EXPECT_EQ(abs.action_name(he[1]), "move(o0,l1)");
  EXPECT_EQ(abs.decode(he[1].to).ee, hover);
  EXPECT_EQ(abs.state_name(he[1].to), "o0:l1 o1:else | ee=hover(l0,g0)");
  // From there a transit starts at that one configuration (not a set of possible ones).
  std::vector<RobotEdge> re;
  abs.robot_actions(he[1].to, re, true);
  ASSERT_FALSE(re.empty());
  for (const RobotEdge& e : re) {
    ASSERT_EQ(e.action.kind, RobotAction::Kind::Transit);
    for (const WitnessPair& w : e.witnesses) EXPECT_EQ(w.start, cm.endpoint(0, 0));
  }
  EXPECT_EQ(abs.action_name(he[2]), "move(o1,else)");
  EXPECT_EQ(he[2].to, abs.encode(s));  // within Else, hand stays aligned with o0
  EXPECT_EQ(abs.decode(he[3].to).ee, s.ee);
}

}  // namespace
}  // namespace rsc
