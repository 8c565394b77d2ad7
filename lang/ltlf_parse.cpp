// Parser for the LTLf syntax of docs/semantics.md ("LTLf"). An operator-precedence (shunting-yard)
// parser with explicit stacks: nothing recurses, so no input can overflow the stack; chains
// of &, | and -> are built n-ary in one constructor call (linear time on long chains);
// nesting beyond FormulaManager::kMaxDepth is refused with an error.
#include <cctype>
#include <string>

#include "lang/ltlf.hpp"
#include "lang/ltlf_node.hpp"

namespace rsc {
namespace {

enum class Tok : std::uint8_t {
  End, Ident, LParen, RParen, Comma, Not, And, Or, Implies, Iff,
  Next, WeakNext, Eventually, Always, Until, WeakUntil, Release, True, False, Bad
};

struct Token {
  Tok kind = Tok::End;
  std::size_t begin = 0;
  std::size_t end = 0;  // one past the last byte
};

struct ParseFailure {};

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

class Parser {
 public:
  Parser(std::string_view text, FormulaManager& fm, Diagnostics& diags, const SrcLoc& origin)
      : text_(text), fm_(fm), diags_(diags), origin_(origin) {
    advance();
  }

  ParseResult run() {
    ParseResult res;
    try {
      if (tok_.kind == Tok::End) fail(tok_.begin, "empty formula", "write an LTLf formula, e.g. `F(a) & G(!b)`");
      res.formula = parse_all();
      res.atoms = std::move(atoms_);
    } catch (const ParseFailure&) {
      res.formula = Formula();
      res.atoms.clear();
    }
    return res;
  }

 private:
  std::string_view text_;
  FormulaManager& fm_;
  Diagnostics& diags_;
  SrcLoc origin_;
  Token tok_;
  std::size_t pos_ = 0;
  std::vector<AtomUse> atoms_;

  SrcLoc loc_at(std::size_t offset) const {
    SrcLoc l = origin_;
    std::size_t line_start = 0;
    int lines = 0;
    for (std::size_t i = 0; i < offset && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++lines;
        line_start = i + 1;
      }
    }
    if (lines == 0) return l.shifted(static_cast<int>(offset));
    l.line += lines;
    l.col = 1 + static_cast<int>(offset - line_start);
    return l;
  }

  [[noreturn]] void fail(std::size_t offset, std::string message, std::string hint = {}) {
    diags_.error(loc_at(offset), std::move(message), std::move(hint));
    throw ParseFailure{};
  }

  std::string describe(const Token& t) const {
    if (t.kind == Tok::End) return "the end of the formula";
    std::string out(1, '`');
    out.append(text_.substr(t.begin, t.end - t.begin));
    out.push_back('`');
    return out;
  }

  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])) != 0) ++pos_;
  }

  void advance() {
    skip_space();
    Token t;
    t.begin = pos_;
    if (pos_ >= text_.size()) {
      t.kind = Tok::End;
      t.end = pos_;
      tok_ = t;
      return;
    }
    auto starts = [&](std::string_view s) { return text_.substr(pos_, s.size()) == s; };
    auto take = [&](Tok k, std::size_t n) {
      t.kind = k;
      pos_ += n;
    };
    const char c = text_[pos_];
    if (ident_start(c)) {
      std::size_t e = pos_;
      while (e < text_.size() && ident_char(text_[e])) ++e;
      std::string_view w = text_.substr(pos_, e - pos_);
      Tok k = Tok::Ident;
      if (w == "X") k = Tok::Next;
      else if (w == "WX") k = Tok::WeakNext;
      else if (w == "F") k = Tok::Eventually;
      else if (w == "G") k = Tok::Always;
      else if (w == "U") k = Tok::Until;
      else if (w == "W") k = Tok::WeakUntil;
      else if (w == "R") k = Tok::Release;
      else if (w == "true" || w == "TRUE") k = Tok::True;
      else if (w == "false" || w == "FALSE") k = Tok::False;
      pos_ = e;
      t.kind = k;
      if (k == Tok::Next && text_.substr(pos_, 3) == "[!]") pos_ += 3;  // X[!] = X
    } else if (starts("<->")) {
      take(Tok::Iff, 3);
    } else if (starts("->")) {
      take(Tok::Implies, 2);
    } else if (starts("&&")) {
      take(Tok::And, 2);
    } else if (starts("||")) {
      take(Tok::Or, 2);
    } else if (c == '&') {
      take(Tok::And, 1);
    } else if (c == '|') {
      take(Tok::Or, 1);
    } else if (c == '!') {
      take(Tok::Not, 1);
    } else if (c == '(') {
      take(Tok::LParen, 1);
    } else if (c == ')') {
      take(Tok::RParen, 1);
    } else if (c == ',') {
      take(Tok::Comma, 1);
    } else {
      // One UTF-8 sequence as the "character".
      std::size_t n = 1;
      while (pos_ + n < text_.size() && (static_cast<unsigned char>(text_[pos_ + n]) & 0xC0u) == 0x80u) ++n;
      take(Tok::Bad, n);
    }
    t.end = pos_;
    tok_ = t;
  }

  void check_depth(Formula f, std::size_t offset) {
    if (f.node()->depth > FormulaManager::kMaxDepth) {
      fail(offset, "formula nested too deeply (more than " + std::to_string(FormulaManager::kMaxDepth) + " levels)",
           "split the task into smaller parts");
    }
  }

  // --- shunting-yard core ---------------------------------------------------------------

  struct Operand {
    Formula f;
    std::size_t begin;  // offset where the subformula starts
  };
  struct Op {
    Tok kind;
    std::size_t begin;  // offset of the operator (or of the parenthesis)
  };

  static int precedence(Tok k) {
    switch (k) {
      case Tok::Iff: return 1;
      case Tok::Implies: return 2;
      case Tok::Or: return 3;
      case Tok::And: return 4;
      case Tok::Until:
      case Tok::WeakUntil: return 5;
      case Tok::Release: return 6;
      case Tok::Not:
      case Tok::Next:
      case Tok::WeakNext:
      case Tok::Eventually:
      case Tok::Always: return 7;
      case Tok::End:
      case Tok::Ident:
      case Tok::LParen:
      case Tok::RParen:
      case Tok::Comma:
      case Tok::True:
      case Tok::False:
      case Tok::Bad: return 0;
    }
    return 0;
  }
  static bool is_binary(Tok k) {
    return k == Tok::Iff || k == Tok::Implies || k == Tok::Or || k == Tok::And || k == Tok::Until ||
           k == Tok::WeakUntil || k == Tok::Release;
  }
  static bool is_prefix(Tok k) {
    return k == Tok::Not || k == Tok::Next || k == Tok::WeakNext || k == Tok::Eventually || k == Tok::Always;
  }
  // Chains of these are collected and built in one call.
  static bool is_chain(Tok k) { return k == Tok::And || k == Tok::Or || k == Tok::Implies; }

  std::vector<Operand> vals_;
  std::vector<Op> ops_;

  // Applies the operator on top of the stack (a whole chain for & | ->).
  void reduce() {
    const Op op = ops_.back();
    if (is_prefix(op.kind)) {
      ops_.pop_back();
      Operand& x = vals_.back();
      if (op.kind == Tok::Not) x.f = fm_.lnot(x.f);
      if (op.kind == Tok::Next) x.f = fm_.next(x.f);
      if (op.kind == Tok::WeakNext) x.f = fm_.weak_next(x.f);
      if (op.kind == Tok::Eventually) x.f = fm_.eventually(x.f);
      if (op.kind == Tok::Always) x.f = fm_.always(x.f);
      x.begin = op.begin;
      check_depth(x.f, x.begin);
      return;
    }
    if (is_chain(op.kind)) {
      std::size_t k = 0;
      while (k < ops_.size() && ops_[ops_.size() - 1 - k].kind == op.kind) ++k;
      ops_.resize(ops_.size() - k);
      const std::size_t first = vals_.size() - (k + 1);
      std::vector<Formula> parts;
      parts.reserve(k + 1);
      for (std::size_t i = first; i < vals_.size(); ++i) parts.push_back(vals_[i].f);
      Formula r;
      if (op.kind == Tok::And) {
        r = fm_.land(std::move(parts));
      } else if (op.kind == Tok::Or) {
        r = fm_.lor(std::move(parts));
      } else {
        // a1 -> a2 -> ... -> an  =  !a1 | !a2 | ... | an  (right associative)
        for (std::size_t i = 0; i + 1 < parts.size(); ++i) parts[i] = fm_.lnot(parts[i]);
        r = fm_.lor(std::move(parts));
      }
      const std::size_t begin = vals_[first].begin;
      vals_.resize(first);
      vals_.push_back({r, begin});
      check_depth(r, begin);
      return;
    }
    ops_.pop_back();
    Operand rhs = vals_.back();
    vals_.pop_back();
    Operand& lhs = vals_.back();
    if (op.kind == Tok::Iff) lhs.f = fm_.iff(lhs.f, rhs.f);
    if (op.kind == Tok::Until) lhs.f = fm_.until(lhs.f, rhs.f);
    if (op.kind == Tok::WeakUntil) lhs.f = fm_.weak_until(lhs.f, rhs.f);
    if (op.kind == Tok::Release) lhs.f = fm_.release(lhs.f, rhs.f);
    check_depth(lhs.f, lhs.begin);
  }

  // Reduces operators that bind at least as tightly as a binary `k` about to be pushed.
  void reduce_for(Tok k) {
    const int p = precedence(k);
    while (!ops_.empty() && ops_.back().kind != Tok::LParen) {
      const Tok t = ops_.back().kind;
      const int q = precedence(t);
      // Only <-> is left associative; chains and right-associative operators wait.
      if (q > p || (q == p && t == Tok::Iff)) {
        reduce();
      } else {
        break;
      }
    }
  }

  const Op* innermost_paren() const {
    for (std::size_t i = ops_.size(); i-- > 0;) {
      if (ops_[i].kind == Tok::LParen) return &ops_[i];
    }
    return nullptr;
  }

  Formula parse_all() {
    bool want_operand = true;
    std::size_t parens = 0;
    while (true) {
      if (want_operand) {
        if (is_prefix(tok_.kind)) {
          ops_.push_back({tok_.kind, tok_.begin});
          advance();
          continue;
        }
        if (tok_.kind == Tok::LParen) {
          if (++parens > FormulaManager::kMaxDepth) {
            fail(tok_.begin, "parentheses nested too deeply (more than " +
                                 std::to_string(FormulaManager::kMaxDepth) + " levels)",
                 "split the task into smaller parts");
          }
          ops_.push_back({Tok::LParen, tok_.begin});
          advance();
          if (tok_.kind == Tok::RParen) fail(tok_.begin, "expected a formula inside `()`, found `)`");
          continue;
        }
        const std::size_t begin = tok_.begin;
        Formula f = parse_primary();
        vals_.push_back({f, begin});
        want_operand = false;
        continue;
      }
      // An operator, `)` or the end is expected.
      if (is_binary(tok_.kind)) {
        reduce_for(tok_.kind);
        ops_.push_back({tok_.kind, tok_.begin});
        advance();
        want_operand = true;
        continue;
      }
      if (tok_.kind == Tok::RParen) {
        while (!ops_.empty() && ops_.back().kind != Tok::LParen) reduce();
        if (ops_.empty()) fail(tok_.begin, "unexpected `)` without a matching `(`");
        ops_.pop_back();
        --parens;
        advance();
        continue;
      }
      if (tok_.kind == Tok::End) {
        if (const Op* open = innermost_paren()) {
          fail(open->begin, "unbalanced parenthesis: this `(` is never closed", "add `)` at the end of the formula");
        }
        while (!ops_.empty()) reduce();
        return vals_.back().f;
      }
      if (const Op* open = innermost_paren()) {
        fail(tok_.begin, "expected `)` or an operator, found " + describe(tok_),
             "the parenthesis it should close opens at column " + std::to_string(loc_at(open->begin).col));
      }
      fail(tok_.begin, "expected an operator or the end of the formula, found " + describe(tok_),
           "binary operators are <->, ->, |, &, U, W, R");
    }
  }

  std::string expect_name(const char* what, const Token& open) {
    if (tok_.kind != Tok::Ident && tok_.kind != Tok::Next && tok_.kind != Tok::WeakNext &&
        tok_.kind != Tok::Eventually && tok_.kind != Tok::Always && tok_.kind != Tok::Until &&
        tok_.kind != Tok::WeakUntil && tok_.kind != Tok::Release) {
      if (tok_.kind == Tok::End) {
        fail(open.begin, std::string("unclosed `(`: expected ") + what + ", found the end of the formula");
      }
      fail(tok_.begin, std::string("expected ") + what + ", found " + describe(tok_));
    }
    std::string name(text_.substr(tok_.begin, tok_.end - tok_.begin));
    advance();
    return name;
  }

  Formula parse_primary() {
    switch (tok_.kind) {
      case Tok::True: advance(); return fm_.tt();
      case Tok::False: advance(); return fm_.ff();
      case Tok::Ident: {
        const Token id = tok_;
        std::string word(text_.substr(id.begin, id.end - id.begin));
        advance();
        AtomUse use;
        use.offset = id.begin;
        if ((word == "at" || word == "holding") && tok_.kind == Tok::LParen) {
          const Token open = tok_;
          advance();
          use.kind = word;
          use.arg_offsets.push_back(tok_.begin);
          use.args.push_back(expect_name(word == "at" ? "an object or class name" : "an object or class name", open));
          if (word == "at") {
            if (tok_.kind != Tok::Comma) {
              fail(tok_.begin, "expected `,` and a location in `at(NAME, LOC)`, found " + describe(tok_));
            }
            advance();
            use.arg_offsets.push_back(tok_.begin);
            use.args.push_back(expect_name("a location name", open));
          }
          if (tok_.kind != Tok::RParen) {
            if (tok_.kind == Tok::Comma && word == "holding") {
              fail(tok_.begin, "`holding` takes one argument", "write `holding(NAME)`");
            }
            if (tok_.kind == Tok::Comma) fail(tok_.begin, "`at` takes two arguments", "write `at(NAME, LOC)`");
            if (tok_.kind == Tok::End) fail(open.begin, "unbalanced parenthesis: this `(` is never closed");
            fail(tok_.begin, "expected `)`, found " + describe(tok_));
          }
          advance();
          use.atom = word + "(" + use.args[0] + (word == "at" ? "," + use.args[1] : std::string()) + ")";
        } else {
          use.atom = word;
        }
        Formula a = fm_.atom(use.atom);
        atoms_.push_back(std::move(use));
        return a;
      }
      case Tok::RParen: fail(tok_.begin, "expected a formula, found `)`");
      case Tok::End: fail(tok_.begin, "expected a formula, found the end of the formula");
      case Tok::Bad:
        fail(tok_.begin, "unexpected character " + describe(tok_),
             "operators are ! & | -> <-> X WX F G U W R; atoms are identifiers, at(NAME, LOC), holding(NAME)");
      case Tok::Until:
      case Tok::WeakUntil:
      case Tok::Release:
      case Tok::And:
      case Tok::Or:
      case Tok::Implies:
      case Tok::Iff:
        fail(tok_.begin, "expected a formula before the binary operator " + describe(tok_),
             tok_.kind == Tok::Until || tok_.kind == Tok::WeakUntil || tok_.kind == Tok::Release
                 ? "X, WX, F, G, U, W and R are operators and cannot name atoms"
                 : "");
      case Tok::Comma: fail(tok_.begin, "expected a formula, found `,`");
      case Tok::LParen:  // handled by parse_all
      case Tok::Not:
      case Tok::Next:
      case Tok::WeakNext:
      case Tok::Eventually:
      case Tok::Always:
        break;  // handled by parse_all
    }
    fail(tok_.begin, "expected a formula, found " + describe(tok_));
  }
};

}  // namespace

ParseResult parse_ltlf(std::string_view text, FormulaManager& fm, Diagnostics& diags, const SrcLoc& origin) {
  Parser p(text, fm, diags, origin);
  return p.run();
}

}  // namespace rsc
