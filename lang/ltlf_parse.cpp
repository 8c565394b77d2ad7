// Parser for the LTLf syntax of DESIGN.md ("LTLf"). Precedence climbing with one function
// per level; chains (a & b & ..., a U b U ...) and prefix operators are collected in loops,
// so only parentheses recurse, and their nesting is bounded (FormulaManager::kMaxDepth).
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
      Formula f = parse_iff();
      if (tok_.kind == Tok::RParen) {
        fail(tok_.begin, "unexpected `)` without a matching `(`");
      }
      if (tok_.kind != Tok::End) {
        fail(tok_.begin, "expected an operator or the end of the formula, found " + describe(tok_),
             "binary operators are <->, ->, |, &, U, W, R");
      }
      res.formula = f;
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
  std::uint32_t parens_ = 0;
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

  Formula parse_iff() {
    const std::size_t start = tok_.begin;
    Formula left = parse_implies();
    while (tok_.kind == Tok::Iff) {
      advance();
      Formula right = parse_implies();
      left = fm_.iff(left, right);
      check_depth(left, start);
    }
    return left;
  }

  Formula parse_implies() {
    const std::size_t start = tok_.begin;
    std::vector<Formula> parts{parse_or()};
    while (tok_.kind == Tok::Implies) {
      advance();
      parts.push_back(parse_or());
    }
    Formula r = parts.back();
    for (std::size_t i = parts.size() - 1; i-- > 0;) {
      r = fm_.implies(parts[i], r);
      check_depth(r, start);
    }
    return r;
  }

  Formula parse_or() {
    const std::size_t start = tok_.begin;
    std::vector<Formula> parts{parse_and()};
    while (tok_.kind == Tok::Or) {
      advance();
      parts.push_back(parse_and());
    }
    if (parts.size() == 1) return parts[0];
    Formula r = fm_.lor(std::move(parts));
    check_depth(r, start);
    return r;
  }

  Formula parse_and() {
    const std::size_t start = tok_.begin;
    std::vector<Formula> parts{parse_until()};
    while (tok_.kind == Tok::And) {
      advance();
      parts.push_back(parse_until());
    }
    if (parts.size() == 1) return parts[0];
    Formula r = fm_.land(std::move(parts));
    check_depth(r, start);
    return r;
  }

  Formula parse_until() {
    const std::size_t start = tok_.begin;
    std::vector<Formula> parts{parse_release()};
    std::vector<Tok> ops;
    while (tok_.kind == Tok::Until || tok_.kind == Tok::WeakUntil) {
      ops.push_back(tok_.kind);
      advance();
      parts.push_back(parse_release());
    }
    Formula r = parts.back();
    for (std::size_t i = parts.size() - 1; i-- > 0;) {
      r = ops[i] == Tok::Until ? fm_.until(parts[i], r) : fm_.weak_until(parts[i], r);
      check_depth(r, start);
    }
    return r;
  }

  Formula parse_release() {
    const std::size_t start = tok_.begin;
    std::vector<Formula> parts{parse_unary()};
    while (tok_.kind == Tok::Release) {
      advance();
      parts.push_back(parse_unary());
    }
    Formula r = parts.back();
    for (std::size_t i = parts.size() - 1; i-- > 0;) {
      r = fm_.release(parts[i], r);
      check_depth(r, start);
    }
    return r;
  }

  Formula parse_unary() {
    std::vector<Token> prefix;
    while (tok_.kind == Tok::Not || tok_.kind == Tok::Next || tok_.kind == Tok::WeakNext ||
           tok_.kind == Tok::Eventually || tok_.kind == Tok::Always) {
      prefix.push_back(tok_);
      advance();
    }
    Formula r = parse_primary();
    for (std::size_t i = prefix.size(); i-- > 0;) {
      switch (prefix[i].kind) {
        case Tok::Not: r = fm_.lnot(r); break;
        case Tok::Next: r = fm_.next(r); break;
        case Tok::WeakNext: r = fm_.weak_next(r); break;
        case Tok::Eventually: r = fm_.eventually(r); break;
        case Tok::Always: r = fm_.always(r); break;
        default: break;
      }
      check_depth(r, prefix[i].begin);
    }
    return r;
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
      case Tok::LParen: {
        const Token open = tok_;
        if (++parens_ > FormulaManager::kMaxDepth) {
          fail(open.begin, "parentheses nested too deeply (more than " +
                               std::to_string(FormulaManager::kMaxDepth) + " levels)");
        }
        advance();
        if (tok_.kind == Tok::RParen) fail(tok_.begin, "expected a formula inside `()`, found `)`");
        Formula f = parse_iff();
        if (tok_.kind != Tok::RParen) {
          if (tok_.kind == Tok::End) {
            fail(open.begin, "unbalanced parenthesis: this `(` is never closed",
                 "add `)` at the end of the formula");
          }
          fail(tok_.begin, "expected `)` or an operator, found " + describe(tok_),
               "the parenthesis it should close opens at column " +
                   std::to_string(loc_at(open.begin).col));
        }
        advance();
        --parens_;
        return f;
      }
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
        fail(tok_.begin, "expected a formula before the binary operator " + describe(tok_));
      case Tok::Comma: fail(tok_.begin, "expected a formula, found `,`");
      case Tok::Not:
      case Tok::Next:
      case Tok::WeakNext:
      case Tok::Eventually:
      case Tok::Always:
        break;  // handled by parse_unary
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
