// Helpers shared by the LTLf tests: the cases file, random formulas and traces.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "lang/ltlf.hpp"

namespace rsc::test {

/// A finite trace: the atoms true at each step.
using Trace = std::vector<std::vector<std::string>>;

/// `text` parsed with `fm`; a parse error fails the calling test (and names the formula).
inline Formula parse_ok(FormulaManager& fm, std::string_view text) {
  Diagnostics d;
  ParseResult r = parse_ltlf(text, fm, d);
  EXPECT_FALSE(r.formula.is_null()) << text << "\n" << (d.empty() ? "" : d.items()[0].message);
  EXPECT_FALSE(d.has_errors()) << text;
  return r.formula;
}

struct CaseRow {
  int states = 0;
  int accepting = 0;
  std::string formula;
  int line = 0;
};

inline std::vector<CaseRow> read_cases(const std::string& path) {
  std::vector<CaseRow> rows;
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::size_t t1 = line.find('\t');
    std::size_t t2 = line.find('\t', t1 + 1);
    if (t1 == std::string::npos || t2 == std::string::npos) continue;
    CaseRow r;
    r.states = std::stoi(line.substr(0, t1));
    r.accepting = std::stoi(line.substr(t1 + 1, t2 - t1 - 1));
    r.formula = line.substr(t2 + 1);
    r.line = n;
    rows.push_back(r);
  }
  return rows;
}

/// A formula as a plain syntax tree, evaluated by the textbook definitions of every
/// operator (including the derived ones), independently of the manager's rewriting.
struct Ast {
  enum Op { True, False, Atom, Not, And, Or, Implies, Iff, X, WX, U, R, W, F, G } op = True;
  std::string atom;
  std::vector<Ast> kids;

  [[nodiscard]] Formula build(FormulaManager& fm) const {
    auto k = [&](std::size_t i) { return kids[i].build(fm); };
    switch (op) {
      case True: return fm.tt();
      case False: return fm.ff();
      case Atom: return fm.atom(atom);
      case Not: return fm.lnot(k(0));
      case And: return fm.land(k(0), k(1));
      case Or: return fm.lor(k(0), k(1));
      case Implies: return fm.implies(k(0), k(1));
      case Iff: return fm.iff(k(0), k(1));
      case X: return fm.next(k(0));
      case WX: return fm.weak_next(k(0));
      case U: return fm.until(k(0), k(1));
      case R: return fm.release(k(0), k(1));
      case W: return fm.weak_until(k(0), k(1));
      case F: return fm.eventually(k(0));
      case G: return fm.always(k(0));
    }
    return {};
  }

  /// Fully parenthesised text in the surface syntax.
  [[nodiscard]] std::string text() const {
    auto bin = [&](const char* o) {
      std::string s(1, '(');
      s += kids[0].text();
      s += ' ';
      s += o;
      s += ' ';
      s += kids[1].text();
      s += ')';
      return s;
    };
    auto un = [&](const char* o) {
      std::string s(o);
      s += '(';
      s += kids[0].text();
      s += ')';
      return s;
    };
    switch (op) {
      case True: return "true";
      case False: return "false";
      case Atom: return atom;
      case Not: return un("!");
      case And: return bin("&");
      case Or: return bin("|");
      case Implies: return bin("->");
      case Iff: return bin("<->");
      case X: return un("X");
      case WX: return un("WX");
      case U: return bin("U");
      case R: return bin("R");
      case W: return bin("W");
      case F: return un("F");
      case G: return un("G");
    }
    return {};
  }

  /// Truth at step i of a non-empty trace, by definition (De Giacomo & Vardi 2013).
  [[nodiscard]] bool holds(const std::vector<std::vector<std::string>>& tr, std::size_t i) const {
    const std::size_t n = tr.size();
    auto k = [&](std::size_t c, std::size_t j) { return kids[c].holds(tr, j); };
    switch (op) {
      case True: return true;
      case False: return false;
      case Atom:
        for (const auto& a : tr[i]) {
          if (a == atom) return true;
        }
        return false;
      case Not: return !k(0, i);
      case And: return k(0, i) && k(1, i);
      case Or: return k(0, i) || k(1, i);
      case Implies: return !k(0, i) || k(1, i);
      case Iff: return k(0, i) == k(1, i);
      case X: return i + 1 < n && k(0, i + 1);
      case WX: return i + 1 >= n || k(0, i + 1);
      case U:
      case W:
        for (std::size_t j = i; j < n; ++j) {
          if (k(1, j)) return true;
          if (!k(0, j)) return false;
        }
        return op == W;  // W: a held to the end
      case R:
        for (std::size_t j = i; j < n; ++j) {
          if (!k(1, j)) return false;
          if (k(0, j)) return true;
        }
        return true;
      case F:
        for (std::size_t j = i; j < n; ++j) {
          if (k(0, j)) return true;
        }
        return false;
      case G:
        for (std::size_t j = i; j < n; ++j) {
          if (!k(0, j)) return false;
        }
        return true;
    }
    return false;
  }
};

/// A random syntax tree of at most `depth` levels over `atoms`.
inline Ast random_ast(std::mt19937& rng, const std::vector<std::string>& atoms, int depth) {
  std::uniform_int_distribution<int> pick(0, depth <= 0 ? 3 : 20);
  std::uniform_int_distribution<std::size_t> which(0, atoms.size() - 1);
  Ast a;
  int k = pick(rng);
  if (k <= 3) {
    if (k == 3 && std::uniform_int_distribution<int>(0, 4)(rng) == 0) {
      a.op = std::uniform_int_distribution<int>(0, 1)(rng) ? Ast::True : Ast::False;
    } else {
      a.op = Ast::Atom;
      a.atom = atoms[which(rng)];
    }
    return a;
  }
  static constexpr Ast::Op ops[] = {Ast::Not, Ast::And, Ast::Or, Ast::Implies, Ast::Iff, Ast::X, Ast::WX,
                                    Ast::U, Ast::R, Ast::W, Ast::F, Ast::G, Ast::And, Ast::Or, Ast::X,
                                    Ast::WX, Ast::U};
  a.op = ops[static_cast<std::size_t>(k - 4)];
  const bool unary = a.op == Ast::Not || a.op == Ast::X || a.op == Ast::WX || a.op == Ast::F || a.op == Ast::G;
  a.kids.push_back(random_ast(rng, atoms, depth - 1));
  if (!unary) a.kids.push_back(random_ast(rng, atoms, depth - 1));
  return a;
}

/// A random trace of length in [1, max_len] over `atoms`.
inline std::vector<std::vector<std::string>> random_trace(std::mt19937& rng, const std::vector<std::string>& atoms,
                                                           int max_len) {
  std::uniform_int_distribution<int> len(1, max_len);
  std::bernoulli_distribution coin(0.5);
  std::vector<std::vector<std::string>> tr(static_cast<std::size_t>(len(rng)));
  for (auto& step : tr) {
    for (const auto& a : atoms) {
      if (coin(rng)) step.push_back(a);
    }
  }
  return tr;
}

}  // namespace rsc::test
