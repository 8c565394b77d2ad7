// The game with real task formulas: LTLf text -> parse_ltlf -> build_dfa (compiler/dfa).
// Values agree with the independent brute force over the same DFA, and every play of the
// strategy (against random human behaviours) produces a trace on which the formula itself,
// evaluated directly without any automaton, is true.
#include <gtest/gtest.h>

#include <optional>

#include <random>

#include "compiler/dfa/dfa.hpp"
#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "lang/ltlf.hpp"
#include "tests/game/oracle.hpp"
#include "tests/game/random_instance.hpp"

namespace rsc {
namespace {

bool same(double a, double b) {
  if (a == kInfinity || b == kInfinity) return a == b;
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

const char* const kTemplates[] = {
    "F A", "F (A & F B)", "!B U A", "F A & G !B", "F (A & X B)", "G (A -> F B) & F A", "F (A & WX B)",
};

std::string instantiate(std::string t, const std::string& a, const std::string& b) {
  std::string out;
  for (char c : t) {
    if (c == 'A') {
      out += a;
    } else if (c == 'B') {
      out += b;
    } else {
      out.push_back(c);
    }
  }
  return out;
}

TEST(GameLtlf, RealDfasAgreeWithBruteForceAndPlaysSatisfyTheFormula) {
  int finite = 0, plays = 0;
  for (int seed = 1; seed <= 25; ++seed) {
    test::Instance in = test::random_instance(static_cast<std::uint64_t>(seed) + 1000);
    std::vector<std::string> atoms;
    for (const Proposition& p : in.scene.propositions) atoms.push_back(p.atom);
    const std::string a = atoms[0];
    const std::string b = atoms.size() > 1 ? atoms[1] : atoms[0];
    for (const char* t : kTemplates) {
      const std::string text = instantiate(t, a, b);
      SCOPED_TRACE("seed " + std::to_string(seed) + ": " + text);
      FormulaManager fm;
      Diagnostics d;
      ParseResult pr = parse_ltlf(text, fm, d);
      ASSERT_FALSE(pr.formula.is_null()) << d.render({});
      const std::optional<Dfa> built = build_dfa(pr.formula, fm, d);
      ASSERT_TRUE(built) << d.render({});
      const Dfa& dfa = *built;
      const std::optional<Abstraction> abs_built = Abstraction::build(in.scene, in.cm, dfa);
      ASSERT_TRUE(abs_built);
      const Abstraction& abs = *abs_built;
      ASSERT_TRUE(abs.unmatched_atoms().empty());
      oracle::Model md(in.scene, in.cm, dfa);
      for (int k = 0; k <= 2; ++k) {
        GameOptions o;
        o.human_moves = k;
        o.budget = 1e9;
        auto sol = solve_game(abs, o, d);
        ASSERT_TRUE(sol.has_value());
        const oracle::Solved bf = oracle::brute_force(md, k);
        ASSERT_TRUE(same(sol->value, bf.start)) << sol->value << " vs " << bf.start;
        if (sol->value == kInfinity) continue;
        ++finite;
        // Random human behaviours: the trace of every play satisfies the formula.
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed * 31 + k));
        for (int play = 0; play < 20; ++play) {
          StateId v = sol->start_state;
          std::uint32_t q = sol->start_q;
          int h = k;
          double total = 0;
          std::vector<std::vector<std::string>> trace{abs.label_atoms(v)};
          std::vector<HumanEdge> he;
          for (int step = 0; step < 1000 && !sol->accepting(q); ++step) {
            abs.human_actions(v, he);
            if (h > 0 && !he.empty() && rng() % 3 == 0) {
              const HumanEdge& e = he[rng() % he.size()];
              v = e.to;
              q = sol->step(q, v);
              --h;
              trace.push_back(abs.label_atoms(v));
              continue;
            }
            const auto c = sol->choice(v, q, h);
            ASSERT_TRUE(c.has_value()) << abs.state_name(v);
            total += c->cost;
            v = c->next;
            q = c->next_q;
            trace.push_back(abs.label_atoms(v));
          }
          ASSERT_TRUE(sol->accepting(q));
          ASSERT_LE(total, sol->value + 1e-9 * std::max(1.0, sol->value));
          ASSERT_TRUE(evaluate(pr.formula, trace)) << "play " << play;
          ++plays;
        }
      }
    }
  }
  EXPECT_GT(finite, 50);
  EXPECT_GT(plays, 1000);
}

}  // namespace
}  // namespace rsc
