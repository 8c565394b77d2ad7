// Tables with interchangeable objects (docs/semantics.md "Symmetry", docs/rstrat.md "SYMM"):
// the runtime's canonical form, the SYMM checks of the validator, and the executive playing a
// canonical table on observations whose objects are permuted, against the independently
// solved symmetric sample game (sample_game.hpp, Game(true), solved over every state).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rsc/executive.hpp"
#include "rsc/symmetry.hpp"
#include "sample_game.hpp"

namespace rsc::rt {
namespace {

const sample::Game& game() {
  static const sample::Game g(true);
  return g;
}

AbstractState swapped(const AbstractState& v) {
  AbstractState w = v;
  std::swap(w.loc[0], w.loc[1]);
  if (w.ee.kind == EeKind::At) w.ee.object = 1 - w.ee.object;
  return w;
}

std::vector<int> locs(const AbstractState& v) { return {static_cast<int>(v.loc[0]), static_cast<int>(v.loc[1])}; }

TEST(RuntimeSymmetry, TableHasOrbitsAndCanonicalRows) {
  const StrategyTable& t = game().t;
  EXPECT_EQ(t.orbit_of, (std::vector<std::uint32_t>{0, 0}));
  ASSERT_EQ(validate_table(t).first, LoadError::Ok) << validate_table(t).second;
  const Symmetry sym(t);
  EXPECT_TRUE(sym.symmetric());
  for (const Row& r : t.rows) EXPECT_TRUE(sym.is_canonical(t.states[r.state])) << state_name(t, t.states[r.state]);
  const LoadResult back = load_table(write_table(t));
  ASSERT_TRUE(back.ok()) << back.message;
  EXPECT_EQ(back.table, t);
  EXPECT_NE(describe_table(t).find("interchangeable: a b"), std::string::npos) << describe_table(t);
  // The unreduced sample table has no orbit and says nothing about it.
  const StrategyTable plain = sample::make_table();
  EXPECT_TRUE(plain.orbit_of.empty());
  EXPECT_FALSE(Symmetry(plain).symmetric());
  EXPECT_EQ(describe_table(plain).find("interchangeable"), std::string::npos);
}

TEST(RuntimeSymmetry, CanonicalFormOnEveryState) {
  const auto& g = game();
  const Symmetry sym(g.t);
  AbstractState c, c2, cs;
  std::vector<std::uint32_t> perm, perm2;
  Executive ex(g.t);
  std::size_t moved = 0;
  for (const AbstractState& v : g.all) {
    sym.canonical(v, c, perm);
    sym.canonical(swapped(v), cs, perm2);
    EXPECT_EQ(cs, c) << state_name(g.t, v);  // invariant under the orbit permutation
    sym.canonical(c, c2, perm2);
    EXPECT_EQ(c2, c);  // idempotent
    EXPECT_EQ(perm2, (std::vector<std::uint32_t>{0, 1}));
    // perm maps v onto c
    AbstractState mapped = v;
    for (std::uint32_t i = 0; i < 2; ++i) mapped.loc[perm[i]] = v.loc[i];
    if (v.ee.kind == EeKind::At) mapped.ee.object = perm[v.ee.object];
    EXPECT_EQ(mapped, c);
    EXPECT_EQ(ex.letter(c), ex.letter(v));
    EXPECT_EQ(ex.state_index(v), ex.state_index(c));
    // Ascending location codes; equal codes (both in ELSE) with the aligned object first.
    EXPECT_LE(c.loc[0], c.loc[1]);
    if (c.loc[0] == c.loc[1] && c.ee.kind == EeKind::At) {
      EXPECT_EQ(c.ee.object, 0u);
    }
    moved += c == v ? 0 : 1;
  }
  EXPECT_GT(moved, g.all.size() / 3);
}

TEST(RuntimeSymmetry, ValidatorChecksTheOrbits) {
  const StrategyTable& good = game().t;
  {
    StrategyTable t = good;
    t.orbit_of = {0};
    EXPECT_EQ(validate_table(t).first, LoadError::BadCount);
  }
  {
    StrategyTable t = good;
    t.orbit_of = {1, 1};  // orbit id above the object index
    EXPECT_EQ(validate_table(t).first, LoadError::BadIndex);
  }
  {
    StrategyTable t = good;
    t.propositions[0].objects = {1};  // names b alone: a and b are told apart
    const auto [e, m] = validate_table(t);
    EXPECT_EQ(e, LoadError::BadValue);
    EXPECT_NE(m.find("covers part of the orbit"), std::string::npos) << m;
  }
  {
    StrategyTable t = good;
    t.object_shape_poses = {Frame{}, Frame{{0, 0, 0.01}, {0, 0, 0, 1}}};
    EXPECT_EQ(validate_table(t).first, LoadError::BadValue);
  }
  {  // a row whose state is not canonical
    StrategyTable t = good;
    const Symmetry sym(t);
    bool done = false;
    for (Row& r : t.rows) {
      const AbstractState w = swapped(t.states[r.state]);
      if (w == t.states[r.state] || std::find(t.states.begin(), t.states.end(), w) != t.states.end()) continue;
      ASSERT_FALSE(sym.is_canonical(w));
      const std::uint32_t s = r.state;
      t.states[s] = w;
      for (Row& x : t.rows)
        if (x.state == s) x.action.object = 1 - x.action.object;
      done = true;
      break;
    }
    ASSERT_TRUE(done);
    const auto [e, m] = validate_table(t);
    EXPECT_EQ(e, LoadError::BadRow);
    EXPECT_NE(m.find("canonical"), std::string::npos) << m;
    t.orbit_of.clear();  // without orbits the same rows are fine
    EXPECT_EQ(validate_table(t).first, LoadError::Ok) << validate_table(t).second;
  }
}

// Closed loop against a random human: at every real state (often a permutation of the
// canonical row's state) the executive answers with an action on the right real object: it is
// enabled in the real state, costs what the row says, and is optimal in the game solved over
// every state (cost + value of its successor = the node's value).
TEST(RuntimeSymmetry, ExecutiveActsOnRealObjects) {
  const auto& g = game();
  const StrategyTable& t = g.t;
  const Symmetry sym(t);
  std::mt19937 rng(77);
  int done = 0, permuted = 0, decisions = 0;
  AbstractState c;
  std::vector<std::uint32_t> perm;
  for (int ep = 0; ep < 300; ++ep) {
    Executive ex(t);
    AbstractState truth = t.states[t.initial_state];
    std::uint32_t q = sample::Game::step(0, g.letter(truth)), moves = 0;
    ASSERT_TRUE(ex.observe_symbolic(locs(truth), truth.ee).ok);  // no decision before an observation
    for (int stepn = 0; stepn < 40; ++stepn) {
      if (moves < t.human_moves && rng() % 2 == 0) {
        std::vector<sample::Game::HumanMove> hm;
        for (auto& x : g.human_moves(truth))
          if (x.next != truth) hm.push_back(x);
        if (!hm.empty()) {
          truth = hm[rng() % hm.size()].next;
          q = sample::Game::step(q, g.letter(truth));
          ++moves;
          const ObserveResult& r = ex.observe_symbolic(locs(truth), truth.ee);
          ASSERT_TRUE(r.ok) << r.error;
          ASSERT_EQ(r.human_moves, 1u);
        }
      }
      ASSERT_EQ(ex.state(), truth);  // the executive keeps the real state
      if (sample::Game::accepting(q)) {
        EXPECT_EQ(ex.next().status, DecisionStatus::Done);
        ++done;
        break;
      }
      const Decision& d = ex.next();
      ASSERT_EQ(d.status, DecisionStatus::Ok) << d.reason << " in " << state_name(t, truth);
      ASSERT_GE(d.row, 0);
      const Row& row = t.rows[static_cast<std::size_t>(d.row)];
      sym.canonical(truth, c, perm);
      ASSERT_EQ(t.states[row.state], c);
      if (c != truth) ++permuted;
      // The real object is the one standing where the row's (canonical) object stands.
      EXPECT_EQ(truth.loc[d.action.object], c.loc[row.action.object]);
      EXPECT_EQ(d.action.object, std::find(perm.begin(), perm.end(), row.action.object) - perm.begin());
      EXPECT_EQ(d.name, action_name(t, d.action));
      const std::optional<AbstractState> next = ex.apply(truth, d.action);
      ASSERT_TRUE(next) << d.name << " not enabled in " << state_name(t, truth);
      double cost = -1;
      for (const auto& m : g.robot_moves(truth))
        if (m.a == d.action) cost = m.cost;
      EXPECT_EQ(d.cost, cost);
      const std::uint32_t h = t.human_moves - moves;
      const double here = g.vr.at({g.id.at(truth), q, h});
      const double after = g.vh.at({g.id.at(*next), sample::Game::step(q, g.letter(*next)), h});
      EXPECT_NEAR(d.value, here, 1e-9);
      EXPECT_NEAR(d.cost + after, here, 1e-9) << d.name << " is not optimal in " << state_name(t, truth);
      ++decisions;
      truth = *next;
      q = sample::Game::step(q, g.letter(truth));
      if (stepn % 2 == 0) {
        ASSERT_TRUE(ex.action_done());
      } else {
        const ObserveResult& r = ex.observe_symbolic(locs(truth), truth.ee);
        ASSERT_TRUE(r.ok);
        EXPECT_TRUE(r.robot_action_confirmed);
      }
    }
  }
  EXPECT_GT(done, 250);
  EXPECT_GT(permuted, 200);
  EXPECT_GT(decisions, 1000);
}

}  // namespace
}  // namespace rsc::rt
