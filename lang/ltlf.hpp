// LTLf formulas over finite traces (De Giacomo & Vardi 2013) as immutable, hash-consed
// handles (STYLE.md 1-2). A FormulaManager owns the nodes; a Formula is a cheap handle
// whose equality is pointer equality. Smart constructors canonicalise, so two formulas
// that differ only by flattening/ordering/idempotence/constant folding of & and | are
// the same handle. Syntax (docs/semantics.md), loosest to tightest:
//   <->   ->(right)   | ||   & &&   U W (right)   R (right)   ! X X[!] WX F G (unary)
// constants true/false, parentheses, atoms: identifiers, at(NAME, LOC), holding(NAME).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/diag.hpp"

namespace rsc {

/// Operators kept in canonical formulas. Derived operators (->, <->, F, G, W) are
/// rewritten by the manager's constructors into these.
enum class FOp : std::uint8_t { True, False, Atom, Not, And, Or, Next, WeakNext, Until, Release };

class FormulaManager;
struct FormulaNode;

/// Handle to an interned formula node. Default-constructed handles are null.
class Formula {
 public:
  Formula() = default;
  [[nodiscard]] bool is_null() const { return n_ == nullptr; }
  [[nodiscard]] FOp op() const;
  /// Dense id, unique within its manager (creation order).
  [[nodiscard]] std::uint32_t id() const;
  /// Atom name (only for FOp::Atom).
  [[nodiscard]] const std::string& atom() const;
  [[nodiscard]] std::size_t arity() const;
  [[nodiscard]] Formula child(std::size_t i) const;
  friend bool operator==(Formula a, Formula b) { return a.n_ == b.n_; }
  friend bool operator<(Formula a, Formula b);  ///< by id
  [[nodiscard]] const FormulaNode* node() const { return n_; }

 private:
  friend class FormulaManager;
  explicit Formula(const FormulaNode* n) : n_(n) {}
  const FormulaNode* n_ = nullptr;
};

/// Owns and interns formula nodes. Not thread-safe; pass it explicitly (no globals).
class FormulaManager {
 public:
  FormulaManager();
  ~FormulaManager();
  FormulaManager(const FormulaManager&) = delete;
  FormulaManager& operator=(const FormulaManager&) = delete;

  Formula tt();
  Formula ff();
  Formula atom(std::string_view name);
  Formula lnot(Formula f);
  Formula land(std::vector<Formula> fs);
  Formula lor(std::vector<Formula> fs);
  Formula land(Formula a, Formula b) { return land(std::vector<Formula>{a, b}); }
  Formula lor(Formula a, Formula b) { return lor(std::vector<Formula>{a, b}); }
  Formula implies(Formula a, Formula b);
  Formula iff(Formula a, Formula b);
  Formula next(Formula f);       ///< strong next
  Formula weak_next(Formula f);  ///< weak next
  Formula until(Formula a, Formula b);
  Formula release(Formula a, Formula b);
  Formula weak_until(Formula a, Formula b);
  Formula eventually(Formula f);
  Formula always(Formula f);

  /// Number of distinct nodes interned so far.
  [[nodiscard]] std::size_t size() const;

  /// The handle of a node interned by some manager (for stages walking FormulaNode).
  [[nodiscard]] static Formula wrap(const FormulaNode* n) { return Formula(n); }

  /// Formulas nested deeper than this are refused by the parser.
  static constexpr std::uint32_t kMaxDepth = 1000;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Atom names occurring in `f`, sorted and unique.
std::vector<std::string> atoms_of(Formula f);

/// Prints in the syntax above, fully parenthesised where needed, such that
/// parse(to_string(f)) == f. Uses F/G/W/-> sugar where the canonical form allows.
/// Prints the DAG as a tree: `<->` is stored as (a & b) | (!a & !b), so n nested `<->`
/// print 2^n copies of their innermost operand. Meant for tests and messages on small
/// formulas; nothing in the pipeline prints a whole formula.
std::string to_string(Formula f);

/// An atom as written in the source, with its offset (0-based, in bytes) in the text.
struct AtomUse {
  std::string atom;   ///< canonical name, e.g. "at(white,support_1)" or "p1"
  std::string kind;   ///< "at", "holding", or "" for a plain identifier
  std::vector<std::string> args;  ///< arguments of at/holding
  std::size_t offset = 0;
  std::vector<std::size_t> arg_offsets;  ///< offset of each argument
};

struct ParseResult {
  Formula formula;             ///< null on error
  std::vector<AtomUse> atoms;  ///< every atom occurrence, in text order
};

/// Parses `text`. Errors go to `diags` at `origin` shifted by the column inside the text
/// (origin is the place of the text's first character; multi-line text advances lines).
/// Never throws on bad input; deep nesting is refused with an error, not a crash.
ParseResult parse_ltlf(std::string_view text, FormulaManager& fm, Diagnostics& diags,
                       const SrcLoc& origin = {"<formula>", 1, 1});

/// Direct evaluation of `f` on a finite, non-empty trace (independent of any automaton):
/// trace[t] is the set of atoms true at step t (sorted names). For tests.
bool evaluate(Formula f, const std::vector<std::vector<std::string>>& trace);

}  // namespace rsc
