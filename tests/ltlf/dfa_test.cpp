// LTLf -> minimal DFA: the sizes of tests/ltlf/cases.tsv, agreement with the direct
// evaluator, complementation, validity, minimality (by an explicit table-filling check),
// completeness of the guards, the rsc-dfa/1 JSON, DOT and --accepts traces.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/dfa/dfa_emit.hpp"
#include "lang/ltlf.hpp"
#include "test_util.hpp"

namespace rsc {
namespace {

using test::parse_ok;
using test::Trace;

Dfa dfa_of(FormulaManager& fm, Formula f) {
  Diagnostics d;
  std::optional<Dfa> dfa = build_dfa(f, fm, d);
  EXPECT_FALSE(d.has_errors()) << to_string(f);
  EXPECT_TRUE(dfa) << to_string(f);
  if (!dfa) return Dfa{};
  EXPECT_GT(dfa->num_states, 0u) << to_string(f);
  return std::move(*dfa);
}

std::vector<std::string> names_of(const Dfa& dfa, std::uint64_t letter) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < dfa.atoms.size(); ++i) {
    if ((letter >> i) & 1u) out.push_back(dfa.atoms[i]);
  }
  return out;
}

std::vector<std::uint64_t> letters_of(const Dfa& dfa, const Trace& t) {
  std::vector<std::uint64_t> out;
  for (const auto& step : t) out.push_back(dfa.letter(step));
  return out;
}

// Every letter matches exactly one edge of every state; the guard text means the cubes.
void expect_complete_and_guards_readable(const Dfa& dfa) {
  ASSERT_LE(dfa.atoms.size(), 10u);
  FormulaManager gm;
  std::vector<Formula> guards;
  for (const DfaEdge& e : dfa.edges) guards.push_back(parse_ok(gm, e.guard));
  const std::uint64_t n_letters = std::uint64_t{1} << dfa.atoms.size();
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) {
    for (std::uint64_t l = 0; l < n_letters; ++l) {
      int matches = 0;
      for (std::uint32_t e = dfa.edge_begin[q]; e < dfa.edge_begin[q + 1]; ++e) {
        bool cube_match = false;
        for (const Cube& c : dfa.edges[e].cubes) cube_match = cube_match || c.matches(l);
        matches += cube_match ? 1 : 0;
        // The guard, read as a propositional LTLf formula on a one-step trace.
        EXPECT_EQ(evaluate(guards[e], {names_of(dfa, l)}), cube_match) << dfa.edges[e].guard;
      }
      EXPECT_EQ(matches, 1) << "state " << q << " letter " << l;
    }
  }
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) {
    for (std::uint32_t e = dfa.edge_begin[q]; e < dfa.edge_begin[q + 1]; ++e) {
      EXPECT_EQ(dfa.edges[e].src, q);
      if (e > dfa.edge_begin[q]) {
        EXPECT_LT(dfa.edges[e - 1].dst, dfa.edges[e].dst);  // one edge per (src, dst), sorted
      }
    }
  }
}

// Independent minimality check on the explicit alphabet: every state is reachable, and the
// table-filling algorithm finds every pair of states distinguishable.
void expect_minimal(const Dfa& dfa) {
  const std::size_t n = dfa.num_states;
  const std::uint64_t n_letters = std::uint64_t{1} << dfa.atoms.size();
  std::vector<std::uint8_t> reach(n, 0);
  std::vector<std::uint32_t> stack{dfa.initial};
  reach[dfa.initial] = 1;
  while (!stack.empty()) {
    std::uint32_t q = stack.back();
    stack.pop_back();
    for (std::uint64_t l = 0; l < n_letters; ++l) {
      std::uint32_t r = dfa.step(q, l);
      if (reach[r] == 0) {
        reach[r] = 1;
        stack.push_back(r);
      }
    }
  }
  for (std::size_t q = 0; q < n; ++q) EXPECT_TRUE(reach[q]) << "unreachable state " << q;
  std::vector<std::vector<std::uint8_t>> dist(n, std::vector<std::uint8_t>(n, 0));
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t q = 0; q < n; ++q) dist[p][q] = dfa.accepting[p] != dfa.accepting[q];
  }
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t p = 0; p < n; ++p) {
      for (std::size_t q = p + 1; q < n; ++q) {
        if (dist[p][q]) continue;
        for (std::uint64_t l = 0; l < n_letters; ++l) {
          if (dist[dfa.step(static_cast<std::uint32_t>(p), l)][dfa.step(static_cast<std::uint32_t>(q), l)]) {
            dist[p][q] = dist[q][p] = 1;
            changed = true;
            break;
          }
        }
      }
    }
  }
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t q = p + 1; q < n; ++q) EXPECT_TRUE(dist[p][q]) << "states " << p << " and " << q << " are equivalent";
  }
}

// Breadth-first numbering with successors by least letter, recomputed explicitly.
void expect_bfs_numbering(const Dfa& dfa) {
  const std::uint64_t n_letters = std::uint64_t{1} << dfa.atoms.size();
  // Least letter with the first atom most significant = the order of the low-first paths.
  std::vector<std::uint64_t> order;
  for (std::uint64_t i = 0; i < n_letters; ++i) {
    std::uint64_t l = 0;
    for (std::size_t b = 0; b < dfa.atoms.size(); ++b) {
      if ((i >> (dfa.atoms.size() - 1 - b)) & 1u) l |= std::uint64_t{1} << b;
    }
    order.push_back(l);
  }
  std::vector<std::int64_t> seen(dfa.num_states, -1);
  std::vector<std::uint32_t> queue{dfa.initial};
  seen[dfa.initial] = 0;
  for (std::size_t i = 0; i < queue.size(); ++i) {
    for (std::uint64_t l : order) {
      std::uint32_t r = dfa.step(queue[i], l);
      if (seen[r] < 0) {
        seen[r] = static_cast<std::int64_t>(queue.size());
        queue.push_back(r);
      }
    }
  }
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) EXPECT_EQ(seen[q], q);
}

TEST(DfaCases, SizesMatchTheIndependentTranslator) {
  auto rows = test::read_cases(RSC_LTLF_CASES);
  ASSERT_GE(rows.size(), 100u);
  std::mt19937 rng(3);
  for (const auto& row : rows) {
    FormulaManager fm;
    Formula f = parse_ok(fm, row.formula);
    Diagnostics d;
    const std::optional<Dfa> built = build_dfa(f, fm, d);
    ASSERT_TRUE(built) << "line " << row.line << ": " << row.formula << "\n" << d.render({});
    const Dfa& dfa = *built;
    EXPECT_EQ(dfa.num_states, static_cast<std::uint32_t>(row.states)) << "line " << row.line << ": " << row.formula;
    EXPECT_EQ(dfa.accepting_count(), static_cast<std::size_t>(row.accepting)) << "line " << row.line;
    EXPECT_EQ(dfa.accepting.size(), dfa.num_states);
    EXPECT_EQ(dfa.edge_begin.size(), dfa.num_states + 1u);
    EXPECT_FALSE(dfa.accepting[dfa.initial]);  // the empty trace is not accepted
    // Agreement with the evaluator on random traces.
    std::vector<std::string> atoms = atoms_of(f);
    if (atoms.empty()) atoms.push_back("unused");
    for (int i = 0; i < 30; ++i) {
      Trace t = test::random_trace(rng, atoms, 8);
      EXPECT_EQ(dfa.accepts(letters_of(dfa, t)), evaluate(f, t)) << "line " << row.line;
    }
    if (dfa.atoms.size() <= 6 && dfa.num_states <= 60) {
      expect_complete_and_guards_readable(dfa);
      expect_bfs_numbering(dfa);
      if (dfa.atoms.size() <= 4) expect_minimal(dfa);
    }
  }
}

TEST(DfaProperties, RandomFormulasAgreeWithTheEvaluator) {
  const std::vector<std::string> atoms{"a", "b", "c"};
  std::mt19937 rng(42);
  for (int i = 0; i < 300; ++i) {
    FormulaManager fm;
    test::Ast ast = test::random_ast(rng, atoms, 5);
    Formula f = ast.build(fm);
    Dfa dfa = dfa_of(fm, f);
    for (int j = 0; j < 40; ++j) {
      Trace t = test::random_trace(rng, atoms, 9);
      ASSERT_EQ(dfa.accepts(letters_of(dfa, t)), ast.holds(t, 0)) << ast.text();
    }
  }
}

TEST(DfaProperties, NegationGivesTheComplement) {
  const std::vector<std::string> atoms{"a", "b"};
  std::mt19937 rng(11);
  for (int i = 0; i < 150; ++i) {
    FormulaManager fm;
    Formula f = test::random_ast(rng, atoms, 4).build(fm);
    Formula g = fm.lnot(f);
    Dfa df = dfa_of(fm, f);
    Dfa dg = dfa_of(fm, g);
    EXPECT_EQ(df.atoms, dg.atoms);
    // Complementing over non-empty traces flips every state but the initial one, so the
    // minimal sizes differ by at most the initial state.
    EXPECT_LE(df.num_states, dg.num_states + 1) << to_string(f);
    EXPECT_LE(dg.num_states, df.num_states + 1) << to_string(f);
    for (int j = 0; j < 40; ++j) {
      Trace t = test::random_trace(rng, atoms, 7);
      EXPECT_NE(df.accepts(letters_of(df, t)), dg.accepts(letters_of(dg, t))) << to_string(f);
    }
    EXPECT_FALSE(df.accepts({}));
    EXPECT_FALSE(dg.accepts({}));
  }
}

TEST(DfaProperties, NextImpliesWeakNextIsValid) {
  FormulaManager fm;
  Dfa dfa = dfa_of(fm, parse_ok(fm, "X a -> WX a"));
  ASSERT_EQ(dfa.atoms, std::vector<std::string>{"a"});
  // Every non-empty trace up to length 5 is accepted.
  for (std::size_t len = 1; len <= 5; ++len) {
    for (std::uint64_t w = 0; w < (std::uint64_t{1} << len); ++w) {
      std::vector<std::uint64_t> t;
      for (std::size_t i = 0; i < len; ++i) t.push_back((w >> i) & 1u);
      EXPECT_TRUE(dfa.accepts(t));
    }
  }
  EXPECT_FALSE(dfa.accepts({}));
  EXPECT_EQ(dfa.sink(), -1);
  // Its negation is unsatisfiable: the one-state sink.
  Dfa neg = dfa_of(fm, parse_ok(fm, "!(X a -> WX a)"));
  EXPECT_EQ(neg.num_states, 1u);
  EXPECT_EQ(neg.sink(), 0);
}

TEST(DfaProperties, SmallRandomDfasAreMinimalCompleteAndBfsNumbered) {
  const std::vector<std::string> atoms{"a", "b"};
  std::mt19937 rng(5);
  for (int i = 0; i < 150; ++i) {
    FormulaManager fm;
    Formula f = test::random_ast(rng, atoms, 5).build(fm);
    Dfa dfa = dfa_of(fm, f);
    expect_minimal(dfa);
    expect_complete_and_guards_readable(dfa);
    expect_bfs_numbering(dfa);
  }
}

TEST(DfaProperties, FormulasNearTheDepthLimitGoThroughThePipeline) {
  FormulaManager fm;
  std::string text;
  for (int i = 0; i < 600; ++i) text += "X ";
  text += "(a U !(b U !c))";
  Diagnostics d;
  Formula f = parse_ltlf(text, fm, d).formula;
  ASSERT_FALSE(f.is_null()) << (d.empty() ? "" : d.items()[0].message);
  EXPECT_EQ(parse_ok(fm, to_string(f)), f);
  Formula g = fm.lnot(f);
  Dfa df = dfa_of(fm, f);
  Dfa dg = dfa_of(fm, g);
  EXPECT_GT(df.num_states, 600u);
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    Trace tr(600);
    Trace tail = test::random_trace(rng, {"a", "b", "c"}, 4);
    tr.insert(tr.end(), tail.begin(), tail.end());
    EXPECT_EQ(df.accepts(letters_of(df, tr)), evaluate(f, tr));
    EXPECT_NE(df.accepts(letters_of(df, tr)), dg.accepts(letters_of(dg, tr)));
  }
}

TEST(DfaProperties, OutputDoesNotDependOnTheManagersHistory) {
  const std::string text = "F(a & X b) & G(c -> WX(!a U b))";
  FormulaManager fresh;
  Dfa d1 = dfa_of(fresh, parse_ok(fresh, text));
  FormulaManager used;
  std::mt19937 rng(9);
  for (int i = 0; i < 50; ++i) (void)test::random_ast(rng, {"c", "b", "a"}, 4).build(used);
  Dfa d2 = dfa_of(used, parse_ok(used, text));
  EXPECT_EQ(dfa_to_json(d1), dfa_to_json(d2));
  EXPECT_EQ(dfa_to_dot(d1, "t"), dfa_to_dot(d2, "t"));
}

TEST(DfaApi, StepSinkLetter) {
  FormulaManager fm;
  Dfa dfa = dfa_of(fm, parse_ok(fm, "a & X b"));
  ASSERT_EQ(dfa.atoms, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(dfa.letter({"b", "zzz"}), 2u);
  const int sink = dfa.sink();
  ASSERT_GE(sink, 0);
  EXPECT_FALSE(dfa.accepting[static_cast<std::size_t>(sink)]);
  EXPECT_EQ(dfa.step(dfa.initial, dfa.letter({"b"})), static_cast<std::uint32_t>(sink));
  EXPECT_TRUE(dfa.accepts({dfa.letter({"a"}), dfa.letter({"b"})}));
  EXPECT_TRUE(dfa.accepts({dfa.letter({"a"}), dfa.letter({"a", "b"}), 0}));
  EXPECT_FALSE(dfa.accepts({dfa.letter({"a"})}));

  Dfa f = dfa_of(fm, parse_ok(fm, "F a"));
  EXPECT_EQ(f.sink(), -1);
  Dfa t = dfa_of(fm, fm.tt());
  EXPECT_TRUE(t.atoms.empty());
  EXPECT_EQ(t.num_states, 2u);  // "true" still needs one step
  EXPECT_TRUE(t.accepts({0}));
  EXPECT_FALSE(t.accepts({}));
}

TEST(DfaApi, TooManyAtomsIsAnError) {
  FormulaManager fm;
  std::vector<Formula> fs;
  for (int i = 0; i < 65; ++i) {
    std::string name = std::to_string(i);
    name.insert(name.begin(), 'p');
    fs.push_back(fm.atom(name));
  }
  Diagnostics d;
  EXPECT_FALSE(build_dfa(fm.lor(fs), fm, d));
  EXPECT_TRUE(d.has_error(DiagCode::Input)) << d.render({});
  EXPECT_NE(d.items()[0].message.find("64"), std::string::npos);

  // Many atoms are fine when the alphabet stays symbolic (2^40 letters).
  fs.resize(40);
  Diagnostics d2;
  const std::optional<Dfa> big = build_dfa(fm.land(fm.eventually(fm.land(fs)), fm.always(fm.lor(fs))), fm, d2);
  EXPECT_FALSE(d2.has_errors());
  ASSERT_TRUE(big);
  EXPECT_EQ(big->num_states, 3u);
}

TEST(DfaApi, StateLimitIsAnError) {
  FormulaManager fm;
  Diagnostics d;
  DfaOptions opts;
  opts.max_states = 10;
  EXPECT_FALSE(build_dfa(parse_ok(fm, "(((G(p1) & F(p2)) & F(p3)) & F(p4)) & F(p5)"), fm, d, opts));
  EXPECT_TRUE(d.has_error(DiagCode::ResourceLimit)) << d.render({});
}

TEST(DfaApi, ExponentialFormulaIsRefusedQuickly) {
  // "c exactly 40 steps after every b": the DFA must remember 40 positions (2^40 states).
  FormulaManager fm;
  std::string text = "G(b -> ";
  for (int i = 0; i < 40; ++i) text += "WX ";
  text += "c)";
  Diagnostics d;
  DfaOptions opts;
  opts.max_bdd_nodes = 200000;
  EXPECT_FALSE(build_dfa(parse_ok(fm, text), fm, d, opts));
  ASSERT_TRUE(d.has_error(DiagCode::ResourceLimit)) << d.render({});
  EXPECT_NE(d.items()[0].message.find("BDD nodes"), std::string::npos) << d.items()[0].message;
}

TEST(DfaEmit, JsonFollowsRscDfa1) {
  FormulaManager fm;
  Dfa dfa = dfa_of(fm, parse_ok(fm, "F at(black, top) & G(holding(w1) -> X !holding(w1))"));
  std::string text = dfa_to_json(dfa);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "atoms", "initial", "accepting", "states", "edges"}));
  EXPECT_EQ(j["format"], "rsc-dfa/1");
  EXPECT_EQ(j["atoms"].get<std::vector<std::string>>(), dfa.atoms);
  EXPECT_EQ(j["states"].get<std::uint32_t>(), dfa.num_states);
  EXPECT_EQ(j["accepting"].size(), dfa.accepting_count());
  for (const auto& q : j["accepting"]) EXPECT_TRUE(dfa.accepting[q.get<std::size_t>()]);
  ASSERT_EQ(j["edges"].size(), dfa.edges.size());
  // The guards, parsed back as LTLf over `atoms`, give the same automaton.
  FormulaManager gm;
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) {
    for (std::uint64_t l = 0; l < 4; ++l) {
      int hits = 0;
      for (const auto& e : j["edges"]) {
        if (e["src"] != q) continue;
        Diagnostics d;
        Formula g = parse_ltlf(e["guard"].get<std::string>(), gm, d).formula;
        ASSERT_FALSE(g.is_null()) << e["guard"];
        if (evaluate(g, {names_of(dfa, l)})) {
          ++hits;
          EXPECT_EQ(e["dst"].get<std::uint32_t>(), dfa.step(q, l));
        }
      }
      EXPECT_EQ(hits, 1);
    }
  }
}

TEST(DfaEmit, DotMarksAcceptingSinkAndInitial) {
  FormulaManager fm;
  Dfa dfa = dfa_of(fm, parse_ok(fm, "a U b"));
  std::string dot = dfa_to_dot(dfa, "a \"U\" b");
  EXPECT_EQ(dot.rfind("digraph \"a \\\"U\\\" b\" {", 0), 0u) << dot;
  std::size_t doubles = 0;
  for (std::size_t p = dot.find("doublecircle"); p != std::string::npos; p = dot.find("doublecircle", p + 1)) ++doubles;
  EXPECT_EQ(doubles, dfa.accepting_count());
  ASSERT_GE(dfa.sink(), 0);
  EXPECT_NE(dot.find("  " + std::to_string(dfa.sink()) + " [style=filled, fillcolor=lightgrey"), std::string::npos);
  EXPECT_NE(dot.find("__start -> 0;"), std::string::npos);
  for (const DfaEdge& e : dfa.edges) EXPECT_NE(dot.find("label=\"" + readable_guard(e.cubes, dfa.atoms) + "\""), std::string::npos);
  EXPECT_NE(dot.find("rankdir=TB"), std::string::npos);
}

// The guards people read are the automaton's: minimise_guard and readable_guard keep every
// letter's truth value, and the minimal form is never larger.
TEST(DfaEmit, ReadableGuardsMeanTheSame) {
  FormulaManager fm;
  FormulaManager gm;
  for (const char* text : {"F(at(black, top) & at(white, support_1) & at(white, support_2)) & "
                           "G(!(at(block, support_1) & at(block, support_2)) -> !at(block, top))",
                           "F(a & b) & F c & G(!d | X e)", "a U (b & !c)", "G(a -> F(b | c)) & F d", "(a | b) U (c & X d)"}) {
    Dfa dfa = dfa_of(fm, parse_ok(fm, text));
    ASSERT_LE(dfa.atoms.size(), 10u) << text;
    for (const DfaEdge& e : dfa.edges) {
      const std::vector<Cube> m = minimise_guard(e.cubes);
      EXPECT_LE(m.size(), e.cubes.size()) << e.guard;
      const std::string readable = readable_guard(e.cubes, dfa.atoms);
      EXPECT_LE(readable.size(), e.guard.size()) << e.guard;
      Diagnostics d;
      Formula g = parse_ltlf(readable, gm, d).formula;
      ASSERT_FALSE(g.is_null()) << readable;
      for (std::uint64_t l = 0; l < (std::uint64_t{1} << dfa.atoms.size()); ++l) {
        bool orig = false, min = false;
        for (const Cube& c : e.cubes) orig = orig || c.matches(l);
        for (const Cube& c : m) min = min || c.matches(l);
        ASSERT_EQ(orig, min) << e.guard << " letter " << l;
        ASSERT_EQ(orig, evaluate(g, {names_of(dfa, l)})) << readable << " (" << e.guard << ") letter " << l;
      }
    }
  }
}

TEST(DfaEmit, GuardMinimisationFindsTheSmallestForm) {
  const std::vector<std::string> atoms{"a", "b", "c"};
  // (a & b) | (a & !b) = a
  EXPECT_EQ(readable_guard({Cube{3, 3}, Cube{3, 1}}, atoms), "a");
  // (!a & c) | (!b & c) = c & (!a | !b); its complement's form !(a & b) ... is not shorter.
  EXPECT_EQ(readable_guard({Cube{5, 4}, Cube{6, 4}}, atoms), "c & (!a | !b)");
  // Consensus: (a & b) | (!a & c) | (b & c) = (a & b) | (!a & c)
  EXPECT_EQ(minimise_guard({Cube{3, 3}, Cube{5, 4}, Cube{6, 6}}).size(), 2u);
  // Everything but a & b & c: seven minterms become three literals.
  std::vector<Cube> all_but;
  for (std::uint64_t l = 0; l < 7; ++l) all_but.push_back(Cube{7, l});
  EXPECT_EQ(readable_guard(all_but, atoms), "!a | !b | !c");
  EXPECT_EQ(readable_guard({Cube{0, 0}}, atoms), "true");
  EXPECT_EQ(readable_guard({}, atoms), "false");
}

// The arch task's picture: top to bottom, every label at most five short lines.
TEST(DfaEmit, ArchDotIsReadable) {
  FormulaManager fm;
  Dfa dfa = dfa_of(fm, parse_ok(fm, "F(at(black, top) & at(white, support_1) & at(white, support_2)) & "
                                    "G(!(at(block, support_1) & at(block, support_2)) -> !at(block, top))"));
  const std::string dot = dfa_to_dot(dfa, "arch task");
  std::size_t p = 0;
  while ((p = dot.find("label=\"", p)) != std::string::npos) {
    const std::size_t end = dot.find('"', p + 7);
    const std::string label = dot.substr(p + 7, end - p - 7);
    std::size_t lines = 1, longest = 0, cur = 0;
    for (std::size_t i = 0; i < label.size(); ++i) {
      if (label.compare(i, 2, "\\n") == 0) {
        ++lines;
        longest = std::max(longest, cur);
        cur = 0;
        ++i;
      } else {
        ++cur;
      }
    }
    longest = std::max(longest, cur);
    EXPECT_LE(lines, 5u) << label;
    EXPECT_LE(longest, 48u) << label;
    p = end;
  }
}

TEST(DfaEmit, ParseTrace) {
  FormulaManager fm;
  Dfa dfa = dfa_of(fm, parse_ok(fm, "F(a & b) & F c & G(!at(x, y) | d)"));
  std::string err;
  auto t = parse_trace("a,b;b;;c", dfa, &err);
  ASSERT_TRUE(t.has_value()) << err;
  EXPECT_EQ(*t, (std::vector<std::uint64_t>{dfa.letter({"a", "b"}), dfa.letter({"b"}), 0, dfa.letter({"c"})}));
  EXPECT_TRUE(dfa.accepts(*t));
  auto u = parse_trace(" at(x, y) , d ; c", dfa, &err);
  ASSERT_TRUE(u.has_value()) << err;
  EXPECT_EQ(*u, (std::vector<std::uint64_t>{dfa.letter({"at(x,y)", "d"}), dfa.letter({"c"})}));
  EXPECT_FALSE(dfa.accepts(*u));
  EXPECT_EQ(parse_trace("", dfa, &err)->size(), 1u);
  auto bad = parse_trace("a;e", dfa, &err);
  EXPECT_FALSE(bad.has_value());
  EXPECT_NE(err.find("`e`"), std::string::npos) << err;
  EXPECT_NE(err.find("step 2"), std::string::npos) << err;
}

}  // namespace
}  // namespace rsc
