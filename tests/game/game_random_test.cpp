// The solver against an independent brute-force min-max (tests/game/oracle.hpp) on small
// random instances for k = 0..3; every strategy row played out against every human
// behaviour; monotonicity in k and in an added location that blocks nothing.
#include <gtest/gtest.h>

#include <optional>

#include <cmath>
#include <map>
#include <set>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "tests/game/oracle.hpp"
#include "tests/game/random_instance.hpp"

namespace rsc {
namespace {

bool same(double a, double b) {
  if (a == kInfinity || b == kInfinity) return a == b;
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

// The exhaustive solver by default (AgreesWithBruteForceOnEveryNode reads every node's
// value); the strategy is also played out from the on-the-fly solver's rows.
GameSolution solve(const Abstraction& abs, int k, GameOptions::Solver solver = GameOptions::Solver::Exhaustive) {
  GameOptions o;
  o.human_moves = k;
  o.budget = 1e9;
  o.solver = solver;
  Diagnostics d;
  auto sol = solve_game(abs, o, d);
  EXPECT_TRUE(sol.has_value()) << (d.empty() ? "" : d.items()[0].message);
  return std::move(*sol);
}

constexpr int kInstances = 60;

TEST(GameRandom, AgreesWithBruteForceOnEveryNode) {
  int finite_values = 0;
  for (int seed = 1; seed <= kInstances; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed));
    const std::optional<Abstraction> abs_built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs_built);
    const Abstraction& abs = *abs_built;
    oracle::Model md(in.scene, in.cm, in.dfa);
    for (int k = 0; k <= 3; ++k) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " k " + std::to_string(k));
      const oracle::Solved bf = oracle::brute_force(md, k);
      GameSolution sol = solve(abs, k);
      EXPECT_TRUE(same(sol.value, bf.start)) << sol.value << " vs brute force " << bf.start;
      if (bf.start < oracle::kInf) ++finite_values;
      EXPECT_EQ(sol.stats.product, bf.nodes.size());
      for (std::size_t x = 0; x < bf.nodes.size(); ++x) {
        const StateId s = test::to_code(abs, bf.nodes[x].first);
        const std::uint32_t q = bf.nodes[x].second;
        for (int h = 0; h <= k; ++h) {
          ASSERT_TRUE(same(sol.human_value(s, q, h), bf.H[h][x])) << abs.state_name(s) << " q" << q << " h" << h;
          ASSERT_TRUE(same(sol.robot_value(s, q, h), bf.R[h][x])) << abs.state_name(s) << " q" << q << " h" << h;
        }
      }
    }
  }
  // The instances are not all trivial.
  EXPECT_GT(finite_values, kInstances);
}

// Plays the strategy from a ROBOT node against every human behaviour (pass or any allowed
// move, re-derived by the oracle), checking each robot step against the oracle's actions.
// Returns the worst total cost; kInfinity if some play does not end in an accepting state.
struct Player {
  const Abstraction& abs;
  const GameSolution& sol;
  const oracle::Model& md;
  std::map<std::tuple<oracle::OState, std::uint32_t, int, bool>, double> memo;
  std::set<std::tuple<oracle::OState, std::uint32_t, int, bool>> on_path;
  bool broken = false;
  std::string why;

  double robot(const oracle::OState& v, std::uint32_t q, int h) { return visit(v, q, h, false); }
  double human(const oracle::OState& v, std::uint32_t q, int h) { return visit(v, q, h, true); }

  double visit(const oracle::OState& v, std::uint32_t q, int h, bool human_turn) {
    if (md.dfa.accepting[q] != 0) return 0;
    const auto key = std::make_tuple(v, q, h, human_turn);
    if (const auto it = memo.find(key); it != memo.end()) return it->second;
    if (on_path.count(key) != 0) {
      broken = true;
      why = "the strategy loops";
      return kInfinity;
    }
    on_path.insert(key);
    double out = 0;
    if (human_turn) {
      out = visit(v, q, h, false);
      if (h > 0) {
        for (const oracle::OState& u : md.human(v)) out = std::max(out, visit(u, md.next_q(q, u), h - 1, true));
      }
    } else {
      const auto c = sol.choice(test::to_code(abs, v), q, h);
      if (!c) {
        broken = true;
        why = "no action at a reachable robot node " + abs.state_name(test::to_code(abs, v));
        out = kInfinity;
      } else {
        bool legal = false;
        oracle::OState next;
        for (const oracle::OMove& mv : md.robot(v)) {
          if (test::to_code(abs, mv.to) == c->next && same(mv.cost, c->cost)) {
            legal = true;
            next = mv.to;
          }
        }
        if (!legal) {
          broken = true;
          why = "illegal or mispriced action " + abs.action_name(c->action);
          out = kInfinity;
        } else {
          out = c->cost + visit(next, md.next_q(q, next), h, true);
        }
      }
    }
    on_path.erase(key);
    memo[key] = out;
    return out;
  }
};

oracle::OState from_code(const Abstraction& abs, StateId s) {
  const AbsState a = abs.decode(s);
  oracle::OState o;
  for (int v : a.loc) o.loc.push_back(v < abs.num_locations() ? v : (v == abs.else_value() ? -1 : -2 - (v - abs.num_locations() - 1)));
  switch (a.ee.kind) {
    case EndEffector::Kind::Home: o.ee = 0; break;
    case EndEffector::Kind::Else: o.ee = 1; break;
    case EndEffector::Kind::Location: o.ee = 2; o.a = a.ee.location; break;
    case EndEffector::Kind::At: o.ee = 3; o.a = a.ee.object; o.b = a.ee.grasp; break;
    case EndEffector::Kind::Hover:
      o.ee = 4;
      o.a = a.ee.location < abs.num_locations() ? a.ee.location : -1;
      o.b = a.ee.grasp;
      break;
  }
  return o;
}

TEST(GameRandom, EveryRowHoldsAgainstEveryHumanBehaviour) {
  std::size_t rows_checked = 0;
  for (int seed = 1; seed <= kInstances; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed));
    const std::optional<Abstraction> abs_built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs_built);
    const Abstraction& abs = *abs_built;
    oracle::Model md(in.scene, in.cm, in.dfa);
    for (int run = 0; run < 8; ++run) {
      const int k = run / 2;
      const auto solver = run % 2 == 0 ? GameOptions::Solver::Exhaustive : GameOptions::Solver::OnTheFly;
      SCOPED_TRACE("seed " + std::to_string(seed) + " k " + std::to_string(k) + (run % 2 == 0 ? " exhaustive" : " on-the-fly"));
      GameSolution sol = solve(abs, k, solver);
      // The start node itself: the human moves first.
      if (sol.value < kInfinity) {
        Player p{abs, sol, md, {}, {}, false, {}};
        const double worst = p.human(from_code(abs, sol.start_state), sol.start_q, k);
        EXPECT_FALSE(p.broken) << p.why;
        EXPECT_TRUE(same(worst, sol.value)) << worst << " vs " << sol.value;
      }
      for (const StrategyRow& r : sol.rows) {
        Player p{abs, sol, md, {}, {}, false, {}};
        const double worst = p.robot(from_code(abs, r.state), r.q, r.h);
        ASSERT_FALSE(p.broken) << p.why;
        ASSERT_LE(worst, r.value + 1e-9 * std::max(1.0, r.value));
        ASSERT_TRUE(same(worst, r.value)) << "value not tight: " << worst << " vs " << r.value;
        ++rows_checked;
      }
    }
  }
  EXPECT_GT(rows_checked, 100u);
}

TEST(GameRandom, ValueNeverDecreasesWithK) {
  for (int seed = 100; seed < 100 + kInstances; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed));
    const std::optional<Abstraction> abs_built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs_built);
    const Abstraction& abs = *abs_built;
    double prev = 0;
    for (int k = 0; k <= 4; ++k) {
      const double v = solve(abs, k).value;
      EXPECT_GE(v, prev) << "seed " << seed << " k " << k;
      prev = v;
    }
  }
}

// A new location that is a copy of the first Else sample (same costs, same feasibility) and
// that no costmap condition names: the robot gains a place, the human gains nothing useful.
TEST(GameRandom, AddingAnUnblockingLocationNeverIncreasesTheValue) {
  int compared = 0;
  for (int seed = 200; seed < 200 + kInstances; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed));
    const int m = static_cast<int>(in.scene.locations.size());
    if (static_cast<int>(in.pos.size()) == m) continue;  // needs an Else sample to copy
    const int n = static_cast<int>(in.scene.objects.size());
    // With fewer Else samples than objects, two objects in ELSE can share a sample's
    // configuration, and a transit between them costs 0 (seed 234: the robot goes to o0 in
    // Else, then to o1 "at the same sample" for free). A human who puts o1 on the new
    // location instead denies the robot that artefact, so the value can rise there; the
    // bound is for objects at distinct samples (docs/simulate.md).
    if (static_cast<int>(in.pos.size()) - m < n) continue;
    const int G = static_cast<int>(in.scene.grasps.size());
    Scene big = in.scene;
    Location extra;
    extra.name = "extra";
    big.locations.push_back(extra);
    std::vector<test::SynthPos> pos(in.pos.begin(), in.pos.begin() + m);
    test::SynthPos copy = in.pos[static_cast<std::size_t>(m)];
    copy.may_block = false;
    pos.push_back(copy);
    pos.insert(pos.end(), in.pos.begin() + m, in.pos.end());
    Costmap big_cm = test::synth_costmap(n, m + 1, G, pos, in.home, in.seed, 0.4, 0.1);
    const std::optional<Abstraction> small_abs_built = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(small_abs_built);
    const Abstraction& small_abs = *small_abs_built;
    const std::optional<Abstraction> big_abs_built = Abstraction::build(big, big_cm, in.dfa);
    ASSERT_TRUE(big_abs_built);
    const Abstraction& big_abs = *big_abs_built;
    for (int k = 0; k <= 2; ++k) {
      const double vs = solve(small_abs, k).value;
      const double vb = solve(big_abs, k).value;
      EXPECT_LE(vb, vs + 1e-9) << "seed " << seed << " k " << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, 30);
}

}  // namespace
}  // namespace rsc
