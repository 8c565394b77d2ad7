// LTLf -> DFA at scale, checked by meaning (docs/ltlf.md "The DFA"): `F p1 & ... & F pn`
// for n = 10..12 has 2^n states (one per set of atoms seen so far, all distinguishable), one
// accepting state, no sink, and accepts exactly the traces in which every p_i occurred —
// checked on random traces against that direct evaluation, for both transition forms (the
// shared diagram alone, and with the explicit edge list). Figures (time, memory) are in
// bench/dfa_scale.cpp, never asserted here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/dfa/dfa_emit.hpp"
#include "lang/ltlf.hpp"
#include "test_util.hpp"

namespace rsc {
namespace {

std::string conjunction_of_eventualities(int n) {
  std::string s;
  for (int i = 1; i <= n; ++i) s += (i > 1 ? " & F p" : "F p") + std::to_string(i);
  return s;
}

// Atom i of the formula ("p1".."pn") is bit `bit[i]` of the DFA's letters (atoms are sorted
// as strings: p1, p10, p11, p2, ...).
std::vector<unsigned> bits_of(const Dfa& dfa, int n) {
  std::vector<unsigned> bit(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    const std::uint64_t l = dfa.letter({"p" + std::to_string(i)});
    EXPECT_EQ(__builtin_popcountll(l), 1) << "p" << i;
    bit[static_cast<std::size_t>(i)] = static_cast<unsigned>(__builtin_ctzll(l));
  }
  return bit;
}

void expect_means_every_p_occurs(const Dfa& dfa, int n, std::uint32_t seed) {
  ASSERT_EQ(dfa.atoms.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(dfa.num_states, std::uint32_t{1} << n);
  EXPECT_EQ(dfa.accepting_count(), 1u);
  EXPECT_EQ(dfa.sink(), -1);  // every state can still reach acceptance
  EXPECT_FALSE(dfa.accepting[dfa.initial]);
  const std::vector<unsigned> bit = bits_of(dfa, n);
  const std::uint64_t all = (std::uint64_t{1} << n) - 1;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> len(1, 3 * n);
  std::bernoulli_distribution sparse(0.12);
  int accepted = 0, rejected = 0;
  for (int t = 0; t < 2000; ++t) {
    std::vector<std::uint64_t> trace(static_cast<std::size_t>(len(rng)));
    std::uint64_t seen = 0;  // direct evaluation: the p_i that occurred, p_i = bit i-1
    for (std::uint64_t& letter : trace) {
      for (int i = 1; i <= n; ++i) {
        if (!sparse(rng)) continue;
        letter |= std::uint64_t{1} << bit[static_cast<std::size_t>(i)];
        seen |= std::uint64_t{1} << (i - 1);
      }
    }
    // Every other trace: the remaining atoms but at most one, in one extra step, so that
    // both outcomes are common.
    if (t % 2 == 1) {
      std::uint64_t extra = 0;
      std::uint64_t added = seen;
      const int skip = std::uniform_int_distribution<int>(0, n)(rng);  // n: skip none
      for (int i = 1; i <= n; ++i) {
        if (i - 1 == skip) continue;
        extra |= std::uint64_t{1} << bit[static_cast<std::size_t>(i)];
        added |= std::uint64_t{1} << (i - 1);
      }
      trace.push_back(extra);
      seen = added;
    }
    const bool expected = seen == all;
    ASSERT_EQ(dfa.accepts(trace), expected) << "n " << n << " trace " << t;
    (expected ? accepted : rejected) += 1;
  }
  EXPECT_GT(accepted, 300) << "the traces must exercise acceptance";
  EXPECT_GT(rejected, 300) << "the traces must exercise rejection";
}

// Distinct sets of seen atoms lead to distinct states, and equal sets to the same state,
// whatever the order the atoms came in: the states are exactly the 2^n subsets.
void expect_states_are_the_seen_sets(const Dfa& dfa, int n, std::uint32_t seed) {
  const std::vector<unsigned> bit = bits_of(dfa, n);
  std::vector<std::uint8_t> set_hit(dfa.num_states, 0);
  std::mt19937 rng(seed);
  for (std::uint64_t set = 0; set < (std::uint64_t{1} << n); ++set) {
    // The atoms of `set` one a step, in a random order (the empty set: one empty step).
    std::vector<int> atoms;
    for (int i = 1; i <= n; ++i) {
      if ((set >> (i - 1)) & 1u) atoms.push_back(i);
    }
    std::shuffle(atoms.begin(), atoms.end(), rng);
    std::uint32_t q = dfa.step(dfa.initial, 0);
    for (int i : atoms) q = dfa.step(q, std::uint64_t{1} << bit[static_cast<std::size_t>(i)]);
    EXPECT_EQ(dfa.accepting[q] != 0, set + 1 == (std::uint64_t{1} << n)) << "set " << set;
    EXPECT_EQ(set_hit[q], 0) << "two sets reach state " << q;
    set_hit[q] = 1;
  }
  // The initial state is the empty set's (it reads a letter just as that state does and
  // neither accepts), so the 2^n sets reach every state.
  std::size_t hit = 0;
  for (std::uint8_t h : set_hit) hit += h;
  EXPECT_EQ(hit, std::size_t{1} << n);
}

TEST(DfaScale, ConjunctionOfEventualitiesMeansEveryAtomOccurs) {
  for (int n = 10; n <= 12; ++n) {
    for (bool explicit_edges : {false, true}) {
      if (explicit_edges && n > 10) continue;  // 3^n edges: the list is checked at n = 10
      FormulaManager fm;
      Diagnostics d;
      DfaOptions opts;
      opts.explicit_edges = explicit_edges;
      const std::optional<Dfa> dfa = build_dfa(test::parse_ok(fm, conjunction_of_eventualities(n)), fm, d, opts);
      ASSERT_TRUE(dfa) << d.render({});
      expect_means_every_p_occurs(*dfa, n, static_cast<std::uint32_t>(n));
      expect_states_are_the_seen_sets(*dfa, n, static_cast<std::uint32_t>(100 + n));
      if (explicit_edges) {
        // One edge per (source, destination): from a state with k atoms missing, one to each
        // of the 2^k sets it can add, 3^n in all; and the diagram derives exactly those edges.
        EXPECT_EQ(dfa->edges.size(), 59049u);  // 3^10
        for (std::uint32_t q = 0; q < dfa->num_states; ++q) {
          const std::vector<DfaEdge> es = dfa->edges_of(q);
          ASSERT_EQ(es.size(), dfa->edge_begin[q + 1] - dfa->edge_begin[q]) << q;
          for (std::size_t i = 0; i < es.size(); ++i) {
            const DfaEdge& e = dfa->edges[dfa->edge_begin[q] + i];
            EXPECT_EQ(es[i].dst, e.dst);
            EXPECT_EQ(es[i].guard, e.guard);
          }
        }
      } else {
        EXPECT_TRUE(dfa->edges.empty());
        EXPECT_EQ(dfa->edge_count(), n == 10 ? 59049u : n == 11 ? 177147u : 531441u);
      }
    }
  }
}

// The two transition forms are the same automaton: without the explicit list, step, sink,
// edges_of, the JSON and the DOT are those of the DFA built with it.
TEST(DfaScale, DiagramAloneGivesTheSameAutomaton) {
  for (const char* text : {"F p1 & F p2 & F p3 & F p4 & F p5 & F p6", "a U (b & !c)", "G(a -> F(b | c)) & F d",
                           "F(a & X b) & G(c -> WX(!a U b))", "G(r1 -> X(!r1 U g1)) & G(r2 -> X(!r2 U g2)) & G(!(g1 & g2))",
                           "X a -> WX a", "!(X a -> WX a)", "true"}) {
    FormulaManager fm;
    const Formula f = test::parse_ok(fm, text);
    Diagnostics d1, d2;
    DfaOptions lean;
    lean.explicit_edges = false;
    const std::optional<Dfa> full = build_dfa(f, fm, d1);
    const std::optional<Dfa> diagram = build_dfa(f, fm, d2, lean);
    ASSERT_TRUE(full && diagram) << text;
    EXPECT_TRUE(diagram->edges.empty()) << text;
    EXPECT_FALSE(diagram->trans.empty()) << text;
    EXPECT_EQ(diagram->num_states, full->num_states) << text;
    EXPECT_EQ(diagram->accepting, full->accepting) << text;
    EXPECT_EQ(diagram->sink(), full->sink()) << text;
    EXPECT_EQ(diagram->edge_count(), full->edges.size()) << text;
    for (std::uint32_t q = 0; q < full->num_states; ++q) {
      const std::vector<DfaEdge> es = diagram->edges_of(q);
      ASSERT_EQ(es.size(), full->edge_begin[q + 1] - full->edge_begin[q]) << text;
      for (std::size_t i = 0; i < es.size(); ++i) {
        const DfaEdge& e = full->edges[full->edge_begin[q] + i];
        EXPECT_EQ(es[i].src, e.src);
        EXPECT_EQ(es[i].dst, e.dst);
        EXPECT_EQ(es[i].guard, e.guard);
        ASSERT_EQ(es[i].cubes.size(), e.cubes.size());
        for (std::size_t k = 0; k < e.cubes.size(); ++k) {
          EXPECT_EQ(es[i].cubes[k].care, e.cubes[k].care);
          EXPECT_EQ(es[i].cubes[k].value, e.cubes[k].value);
        }
      }
      // Every letter over the atoms: the diagram's step is the explicit edges' step.
      if (full->atoms.size() <= 8) {
        for (std::uint64_t l = 0; l < (std::uint64_t{1} << full->atoms.size()); ++l) {
          std::uint32_t by_edges = full->num_states;
          for (std::uint32_t e = full->edge_begin[q]; e < full->edge_begin[q + 1]; ++e) {
            for (const Cube& c : full->edges[e].cubes) {
              if (c.matches(l)) by_edges = full->edges[e].dst;
            }
          }
          EXPECT_EQ(diagram->step(q, l), by_edges) << text << " state " << q << " letter " << l;
        }
      }
    }
    EXPECT_EQ(dfa_to_json(*diagram), dfa_to_json(*full)) << text;
    EXPECT_EQ(dfa_to_dot(*diagram, "t"), dfa_to_dot(*full, "t")) << text;
  }
}

}  // namespace
}  // namespace rsc
