// LTLf formulas: parsing, canonical forms, printing round trip, evaluation, parse errors.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "lang/ltlf.hpp"
#include "test_util.hpp"

namespace rsc {
namespace {

using test::parse_ok;
using test::Trace;

Diagnostic parse_err(std::string_view text, const SrcLoc& origin = {"<formula>", 1, 1}) {
  FormulaManager fm;
  Diagnostics d;
  ParseResult r = parse_ltlf(text, fm, d, origin);
  EXPECT_TRUE(r.formula.is_null()) << text;
  EXPECT_EQ(d.error_count(), 1u) << text;
  return d.items().empty() ? Diagnostic{} : d.items()[0];
}

// All traces over `atoms` of length 1..max_len.
std::vector<Trace> all_traces(const std::vector<std::string>& atoms, std::size_t max_len) {
  std::vector<Trace> out;
  const std::size_t letters = std::size_t{1} << atoms.size();
  std::vector<Trace> layer{Trace{}};
  for (std::size_t len = 1; len <= max_len; ++len) {
    std::vector<Trace> next;
    for (const Trace& t : layer) {
      for (std::size_t l = 0; l < letters; ++l) {
        Trace u = t;
        std::vector<std::string> step;
        for (std::size_t i = 0; i < atoms.size(); ++i) {
          if ((l >> i) & 1u) step.push_back(atoms[i]);
        }
        u.push_back(step);
        next.push_back(u);
      }
    }
    out.insert(out.end(), next.begin(), next.end());
    layer = std::move(next);
  }
  return out;
}

TEST(LtlfCases, EveryRowParsesAndRoundTrips) {
  auto rows = test::read_cases(RSC_LTLF_CASES);
  ASSERT_GE(rows.size(), 100u) << "cases file missing or short: " << RSC_LTLF_CASES;
  FormulaManager fm;
  for (const auto& row : rows) {
    Formula f = parse_ok(fm, row.formula);
    ASSERT_FALSE(f.is_null()) << "line " << row.line;
    std::string printed = to_string(f);
    Formula g = parse_ok(fm, printed);
    EXPECT_EQ(f, g) << "line " << row.line << ": " << row.formula << "\n printed: " << printed;
    EXPECT_EQ(to_string(g), printed);
  }
}

TEST(LtlfCanonical, AndOrAreFlattenedSortedDeduped) {
  FormulaManager fm;
  EXPECT_EQ(parse_ok(fm, "a & b"), parse_ok(fm, "b & a"));
  EXPECT_EQ(parse_ok(fm, "a & (b & c)"), parse_ok(fm, "(c & a) & b"));
  EXPECT_EQ(parse_ok(fm, "a | (b | a)"), parse_ok(fm, "b | a"));
  EXPECT_EQ(parse_ok(fm, "a & a"), fm.atom("a"));
  EXPECT_EQ(parse_ok(fm, "a & true"), fm.atom("a"));
  EXPECT_EQ(parse_ok(fm, "a & false"), fm.ff());
  EXPECT_EQ(parse_ok(fm, "a | true"), fm.tt());
  EXPECT_EQ(parse_ok(fm, "b & a & !a"), fm.ff());
  EXPECT_EQ(parse_ok(fm, "b | !a | a"), fm.tt());
  EXPECT_EQ(parse_ok(fm, "a && b || c"), parse_ok(fm, "(a & b) | c"));
}

TEST(LtlfCanonical, NegationIsPushedToAtoms) {
  FormulaManager fm;
  EXPECT_EQ(parse_ok(fm, "!X a"), parse_ok(fm, "WX !a"));
  EXPECT_EQ(parse_ok(fm, "!WX a"), parse_ok(fm, "X !a"));
  EXPECT_EQ(parse_ok(fm, "!(a U b)"), parse_ok(fm, "!a R !b"));
  EXPECT_EQ(parse_ok(fm, "!(a R b)"), parse_ok(fm, "!a U !b"));
  EXPECT_EQ(parse_ok(fm, "!F a"), parse_ok(fm, "G !a"));
  EXPECT_EQ(parse_ok(fm, "!!a"), fm.atom("a"));
  EXPECT_EQ(parse_ok(fm, "!(a & !b)"), parse_ok(fm, "!a | b"));
  EXPECT_EQ(parse_ok(fm, "X[!] a"), parse_ok(fm, "X a"));
  EXPECT_EQ(parse_ok(fm, "TRUE & a"), fm.atom("a"));
  // Only Not-on-atom survives: walk a random canonical formula.
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    Formula f = test::random_ast(rng, {"a", "b", "c"}, 5).build(fm);
    std::vector<Formula> stack{f};
    while (!stack.empty()) {
      Formula g = stack.back();
      stack.pop_back();
      if (g.op() == FOp::Not) {
        EXPECT_EQ(g.child(0).op(), FOp::Atom) << to_string(f);
      }
      for (std::size_t k = 0; k < g.arity(); ++k) stack.push_back(g.child(k));
    }
  }
}

TEST(LtlfCanonical, DerivedOperatorsRewritten) {
  FormulaManager fm;
  Formula a = fm.atom("a");
  Formula b = fm.atom("b");
  EXPECT_EQ(parse_ok(fm, "F a"), fm.until(fm.tt(), a));
  EXPECT_EQ(parse_ok(fm, "G a"), fm.release(fm.ff(), a));
  EXPECT_EQ(parse_ok(fm, "a W b"), fm.release(b, fm.lor(a, b)));
  EXPECT_EQ(parse_ok(fm, "a -> b"), fm.lor(fm.lnot(a), b));
  EXPECT_EQ(parse_ok(fm, "F F a"), parse_ok(fm, "F a"));
  EXPECT_EQ(parse_ok(fm, "G G a"), parse_ok(fm, "G a"));
}

TEST(LtlfParse, Precedence) {
  FormulaManager fm;
  EXPECT_EQ(parse_ok(fm, "a | b & c"), parse_ok(fm, "a | (b & c)"));
  EXPECT_EQ(parse_ok(fm, "a -> b -> c"), parse_ok(fm, "a -> (b -> c)"));
  EXPECT_NE(parse_ok(fm, "a -> b -> c"), parse_ok(fm, "(a -> b) -> c"));
  EXPECT_EQ(parse_ok(fm, "a <-> b -> c"), parse_ok(fm, "a <-> (b -> c)"));
  EXPECT_EQ(parse_ok(fm, "a & b U c"), parse_ok(fm, "a & (b U c)"));
  EXPECT_EQ(parse_ok(fm, "a U b U c"), parse_ok(fm, "a U (b U c)"));
  EXPECT_EQ(parse_ok(fm, "a U b W c"), parse_ok(fm, "a U (b W c)"));
  EXPECT_EQ(parse_ok(fm, "a U b R c"), parse_ok(fm, "a U (b R c)"));
  EXPECT_EQ(parse_ok(fm, "a R b R c"), parse_ok(fm, "a R (b R c)"));
  EXPECT_EQ(parse_ok(fm, "!a U b"), parse_ok(fm, "(!a) U b"));
  EXPECT_EQ(parse_ok(fm, "X a R b"), parse_ok(fm, "(X a) R b"));
  EXPECT_EQ(parse_ok(fm, "F G a"), parse_ok(fm, "F(G(a))"));
}

TEST(LtlfParse, AtomsOfScenes) {
  FormulaManager fm;
  Diagnostics d;
  std::string text = "F at(black, top) & !holding( w1 ) | X p_2";
  ParseResult r = parse_ltlf(text, fm, d);
  ASSERT_FALSE(r.formula.is_null());
  ASSERT_EQ(r.atoms.size(), 3u);
  EXPECT_EQ(r.atoms[0].atom, "at(black,top)");
  EXPECT_EQ(r.atoms[0].kind, "at");
  EXPECT_EQ(r.atoms[0].offset, text.find("at("));
  ASSERT_EQ(r.atoms[0].args.size(), 2u);
  EXPECT_EQ(r.atoms[0].args[1], "top");
  EXPECT_EQ(r.atoms[0].arg_offsets[1], text.find("top"));
  EXPECT_EQ(r.atoms[1].atom, "holding(w1)");
  EXPECT_EQ(r.atoms[1].arg_offsets[0], text.find("w1"));
  EXPECT_EQ(r.atoms[2].atom, "p_2");
  EXPECT_EQ(r.atoms[2].kind, "");
  EXPECT_EQ(atoms_of(r.formula), (std::vector<std::string>{"at(black,top)", "holding(w1)", "p_2"}));
  // The canonical text re-parses to the same atom.
  EXPECT_EQ(parse_ok(fm, to_string(r.formula)), r.formula);
}

TEST(LtlfParse, ErrorsPointAtTheProblem) {
  Diagnostic d = parse_err("a & (b | c");
  EXPECT_EQ(d.loc.col, 5);  // the unclosed parenthesis
  EXPECT_NE(d.message.find("never closed"), std::string::npos) << d.message;

  d = parse_err("a & & b");
  EXPECT_EQ(d.loc.col, 5);
  EXPECT_NE(d.message.find("`&`"), std::string::npos) << d.message;

  d = parse_err("a $ b");
  EXPECT_EQ(d.loc.col, 3);
  EXPECT_NE(d.message.find("`$`"), std::string::npos) << d.message;

  d = parse_err("a b");
  EXPECT_EQ(d.loc.col, 3);
  EXPECT_NE(d.message.find("found `b`"), std::string::npos) << d.message;

  d = parse_err("(a))");
  EXPECT_EQ(d.loc.col, 4);
  EXPECT_NE(d.message.find("`)`"), std::string::npos) << d.message;

  d = parse_err("F");
  EXPECT_EQ(d.loc.col, 2);
  EXPECT_NE(d.message.find("end of the formula"), std::string::npos) << d.message;

  d = parse_err("");
  EXPECT_EQ(d.loc.col, 1);

  d = parse_err("at(black top)");
  EXPECT_EQ(d.loc.col, 10);
  d = parse_err("holding(a, b)");
  EXPECT_EQ(d.loc.col, 10);

  // Shifted by the origin (a formula inside a YAML string at 7:12).
  d = parse_err("G(a -> ) ", SrcLoc{"arch.rscene", 7, 12});
  EXPECT_EQ(d.loc.file, "arch.rscene");
  EXPECT_EQ(d.loc.line, 7);
  EXPECT_EQ(d.loc.col, 12 + 7);

  // Multi-line text advances lines; columns restart at 1.
  d = parse_err("F a &\n  (b", SrcLoc{"s.rscene", 3, 9});
  EXPECT_EQ(d.loc.line, 4);
  EXPECT_EQ(d.loc.col, 3);
}

TEST(LtlfParse, DeepNestingIsAnErrorNotACrash) {
  std::string deep(5000, '(');
  deep += "a";
  deep += std::string(5000, ')');
  Diagnostic d = parse_err(deep);
  EXPECT_NE(d.message.find("deep"), std::string::npos) << d.message;

  std::string nexts;
  for (int i = 0; i < 3000; ++i) nexts += "X ";
  d = parse_err(nexts + "a");
  EXPECT_NE(d.message.find("deep"), std::string::npos) << d.message;

  std::string untils = "a";
  for (int i = 0; i < 3000; ++i) untils += " U a" + std::to_string(i);
  d = parse_err(untils);
  EXPECT_NE(d.message.find("deep"), std::string::npos) << d.message;

  // Long flat chains and many negations are fine.
  FormulaManager fm;
  std::string chain = "a0";
  for (int i = 1; i < 20000; ++i) chain += " & a" + std::to_string(i);
  EXPECT_EQ(parse_ok(fm, chain).arity(), 20000u);
  EXPECT_EQ(parse_ok(fm, std::string(100001, '!') + "a"), parse_ok(fm, "!a"));
  std::string nested;
  for (int i = 0; i < 900; ++i) nested += "(";
  nested += "a";
  for (int i = 0; i < 900; ++i) nested += ")";
  EXPECT_EQ(parse_ok(fm, nested), fm.atom("a"));
}

// Random token soup: the parser either succeeds or reports exactly one error inside the
// text, and a success prints and re-parses to the same formula.
TEST(LtlfParse, RandomInputNeverCrashes) {
  static const char* pieces[] = {"a", "b", "at(", "holding(", ",", ")", "(", "!", "&", "&&", "|", "->", "<->", "<",
                                 "-", "X", "X[!]", "WX", "F", "G", "U", "W", "R", "true", "false", " ", "\n", "$", "\xc3\xa9"};
  std::mt19937 rng(99);
  std::uniform_int_distribution<std::size_t> pick(0, std::size(pieces) - 1);
  std::uniform_int_distribution<int> len(0, 30);
  int ok = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string text;
    for (int k = len(rng); k > 0; --k) text += pieces[pick(rng)];
    FormulaManager fm;
    Diagnostics d;
    ParseResult r = parse_ltlf(text, fm, d, SrcLoc{"f", 1, 1});
    if (r.formula.is_null()) {
      ASSERT_EQ(d.error_count(), 1u) << text;
      EXPECT_GE(d.items()[0].loc.line, 1);
      EXPECT_GE(d.items()[0].loc.col, 1);
      EXPECT_LE(d.items()[0].loc.col, static_cast<int>(text.size()) + 1);
      EXPECT_FALSE(d.items()[0].message.empty());
    } else {
      ++ok;
      EXPECT_TRUE(d.empty());
      EXPECT_EQ(parse_ok(fm, to_string(r.formula)), r.formula) << text;
    }
  }
  EXPECT_GT(ok, 30);
}

TEST(LtlfEval, FiniteTraceSemantics) {
  FormulaManager fm;
  Trace t = {{"a"}, {"a", "b"}, {}};
  EXPECT_TRUE(evaluate(parse_ok(fm, "a"), t));
  EXPECT_FALSE(evaluate(parse_ok(fm, "b"), t));
  EXPECT_TRUE(evaluate(parse_ok(fm, "X b"), t));
  EXPECT_FALSE(evaluate(parse_ok(fm, "X X X true"), t));  // no 4th step
  EXPECT_TRUE(evaluate(parse_ok(fm, "X X WX false"), t));  // last step
  EXPECT_TRUE(evaluate(parse_ok(fm, "a U b"), t));
  EXPECT_FALSE(evaluate(parse_ok(fm, "G a"), t));
  EXPECT_TRUE(evaluate(parse_ok(fm, "F G !a"), t));
  EXPECT_TRUE(evaluate(parse_ok(fm, "a W false"), Trace{{"a"}, {"a"}}));
  EXPECT_FALSE(evaluate(parse_ok(fm, "a U false"), Trace{{"a"}, {"a"}}));
  EXPECT_FALSE(evaluate(parse_ok(fm, "X true"), Trace{{}}));
  EXPECT_TRUE(evaluate(parse_ok(fm, "WX false"), Trace{{}}));
  EXPECT_FALSE(evaluate(parse_ok(fm, "true"), Trace{}));  // traces have length >= 1
}

// Random syntax trees: the manager's canonical formula means what the tree means, the
// fully parenthesised text parses to the same handle, and printing round-trips.
TEST(LtlfRandom, CanonicalFormPreservesMeaningAndRoundTrips) {
  const std::vector<std::string> atoms{"a", "b", "c"};
  std::mt19937 rng(20261214);
  FormulaManager fm;
  auto traces = all_traces({"a", "b"}, 4);
  for (int i = 0; i < 400; ++i) {
    test::Ast ast = test::random_ast(rng, {"a", "b"}, 4);
    Formula f = ast.build(fm);
    EXPECT_EQ(parse_ok(fm, ast.text()), f) << ast.text();
    std::string printed = to_string(f);
    EXPECT_EQ(parse_ok(fm, printed), f) << ast.text() << " printed " << printed;
    for (const Trace& t : traces) {
      ASSERT_EQ(evaluate(f, t), ast.holds(t, 0)) << ast.text() << " canonical " << printed;
    }
  }
  for (int i = 0; i < 400; ++i) {
    test::Ast ast = test::random_ast(rng, atoms, 6);
    Formula f = ast.build(fm);
    EXPECT_EQ(parse_ok(fm, to_string(f)), f) << ast.text();
    for (int j = 0; j < 20; ++j) {
      Trace t = test::random_trace(rng, atoms, 7);
      ASSERT_EQ(evaluate(f, t), ast.holds(t, 0)) << ast.text();
    }
  }
}

TEST(LtlfManager, IdsAreDenseAndHandlesInterned) {
  FormulaManager fm;
  std::size_t before = fm.size();
  Formula a = fm.atom("a");
  Formula b = fm.atom("b");
  EXPECT_EQ(fm.atom("a"), a);
  EXPECT_EQ(a.id(), before);
  EXPECT_EQ(b.id(), before + 1);
  EXPECT_EQ(fm.land(a, b), fm.land(b, a));
  EXPECT_EQ(fm.size(), before + 3);
  EXPECT_TRUE(a < b);
  // Two managers are independent (no globals).
  FormulaManager other;
  EXPECT_EQ(other.size(), before);
}

}  // namespace
}  // namespace rsc
