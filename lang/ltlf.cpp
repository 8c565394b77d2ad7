// LTLf formulas: hash-consed nodes, canonicalising smart constructors (NNF), printer,
// parser and a direct finite-trace evaluator (De Giacomo & Vardi 2013). STYLE.md 1-2.
#include "lang/ltlf.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <utility>

#include "lang/ltlf_node.hpp"

namespace rsc {

// ---------------------------------------------------------------------------------------
// Handles

FOp Formula::op() const { return n_->op; }
std::uint32_t Formula::id() const { return n_->id; }
const std::string& Formula::atom() const { return n_->name; }
std::size_t Formula::arity() const { return n_->kids.size(); }
Formula Formula::child(std::size_t i) const { return Formula(n_->kids.at(i)); }
bool operator<(Formula a, Formula b) {
  if (a.n_ == nullptr || b.n_ == nullptr) return a.n_ == nullptr && b.n_ != nullptr;
  return a.n_->id < b.n_->id;
}

// ---------------------------------------------------------------------------------------
// Manager

struct FormulaManager::Impl {
  std::vector<std::unique_ptr<FormulaNode>> nodes;  // index == id
  std::unordered_map<std::string, const FormulaNode*> table;
  const FormulaNode* tt = nullptr;
  const FormulaNode* ff = nullptr;

  const FormulaNode* intern(FOp op, std::vector<const FormulaNode*> kids, std::string_view name = {}) {
    std::string key;
    key.reserve(1 + 4 * kids.size() + name.size());
    key.push_back(static_cast<char>(op));
    for (const FormulaNode* k : kids) {
      std::uint32_t id = k->id;
      for (int b = 0; b < 4; ++b) key.push_back(static_cast<char>((id >> (8 * b)) & 0xffu));
    }
    key.append(name);
    auto it = table.find(key);
    if (it != table.end()) return it->second;
    auto n = std::make_unique<FormulaNode>();
    n->op = op;
    n->id = static_cast<std::uint32_t>(nodes.size());
    n->name = std::string(name);
    std::uint32_t d = 0;
    for (const FormulaNode* k : kids) d = std::max(d, k->depth);
    n->depth = d + 1;
    n->kids = std::move(kids);
    const FormulaNode* raw = n.get();
    nodes.push_back(std::move(n));
    table.emplace(std::move(key), raw);
    return raw;
  }
};

FormulaManager::FormulaManager() : impl_(std::make_unique<Impl>()) {
  impl_->tt = impl_->intern(FOp::True, {});
  impl_->ff = impl_->intern(FOp::False, {});
}
FormulaManager::~FormulaManager() = default;

std::size_t FormulaManager::size() const { return impl_->nodes.size(); }

Formula FormulaManager::tt() { return Formula(impl_->tt); }
Formula FormulaManager::ff() { return Formula(impl_->ff); }
Formula FormulaManager::atom(std::string_view name) { return Formula(impl_->intern(FOp::Atom, {}, name)); }

Formula FormulaManager::lnot(Formula f) {
  const FormulaNode* n = f.node();
  if (n->neg != nullptr) return Formula(n->neg);
  Formula r;
  switch (n->op) {
    case FOp::True: r = ff(); break;
    case FOp::False: r = tt(); break;
    case FOp::Atom: r = Formula(impl_->intern(FOp::Not, {n})); break;
    case FOp::Not: r = Formula(n->kids[0]); break;
    case FOp::And:
    case FOp::Or: {
      std::vector<Formula> ks;
      ks.reserve(n->kids.size());
      for (const FormulaNode* k : n->kids) ks.push_back(lnot(Formula(k)));
      r = n->op == FOp::And ? lor(std::move(ks)) : land(std::move(ks));
      break;
    }
    case FOp::Next: r = weak_next(lnot(Formula(n->kids[0]))); break;
    case FOp::WeakNext: r = next(lnot(Formula(n->kids[0]))); break;
    case FOp::Until: r = release(lnot(Formula(n->kids[0])), lnot(Formula(n->kids[1]))); break;
    case FOp::Release: r = until(lnot(Formula(n->kids[0])), lnot(Formula(n->kids[1]))); break;
  }
  n->neg = r.node();
  if (r.node()->neg == nullptr) r.node()->neg = n;
  return r;
}

namespace {

// Flattens, folds constants, sorts by id, dedupes; detects complementary literals.
// `absorbing` is false for And, true for Or; returns null when the result is absorbing.
bool collect_multop(FOp op, const std::vector<Formula>& in, std::vector<const FormulaNode*>& out) {
  const FOp absorbing = op == FOp::And ? FOp::False : FOp::True;
  const FOp neutral = op == FOp::And ? FOp::True : FOp::False;
  for (Formula f : in) {
    const FormulaNode* n = f.node();
    if (n->op == absorbing) return false;
    if (n->op == neutral) continue;
    if (n->op == op) {
      out.insert(out.end(), n->kids.begin(), n->kids.end());
    } else {
      out.push_back(n);
    }
  }
  std::sort(out.begin(), out.end(), [](const FormulaNode* a, const FormulaNode* b) { return a->id < b->id; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  // x & !x (x an atom): a Not node is created after its atom, so look the atom up.
  for (const FormulaNode* n : out) {
    if (n->op == FOp::Not &&
        std::binary_search(out.begin(), out.end(), n->kids[0],
                           [](const FormulaNode* a, const FormulaNode* b) { return a->id < b->id; })) {
      return false;
    }
  }
  return true;
}

}  // namespace

Formula FormulaManager::land(std::vector<Formula> fs) {
  std::vector<const FormulaNode*> ks;
  if (!collect_multop(FOp::And, fs, ks)) return ff();
  if (ks.empty()) return tt();
  if (ks.size() == 1) return Formula(ks[0]);
  return Formula(impl_->intern(FOp::And, std::move(ks)));
}

Formula FormulaManager::lor(std::vector<Formula> fs) {
  std::vector<const FormulaNode*> ks;
  if (!collect_multop(FOp::Or, fs, ks)) return tt();
  if (ks.empty()) return ff();
  if (ks.size() == 1) return Formula(ks[0]);
  return Formula(impl_->intern(FOp::Or, std::move(ks)));
}

Formula FormulaManager::implies(Formula a, Formula b) { return lor(lnot(a), b); }

Formula FormulaManager::iff(Formula a, Formula b) {
  if (a == b) return tt();
  return lor(land(a, b), land(lnot(a), lnot(b)));
}

Formula FormulaManager::next(Formula f) {
  // X false = false. (X true is "not the last step" and stays.)
  if (f.op() == FOp::False) return ff();
  return Formula(impl_->intern(FOp::Next, {f.node()}));
}

Formula FormulaManager::weak_next(Formula f) {
  // WX true = true. (WX false is "the last step" and stays.)
  if (f.op() == FOp::True) return tt();
  return Formula(impl_->intern(FOp::WeakNext, {f.node()}));
}

Formula FormulaManager::until(Formula a, Formula b) {
  if (b.op() == FOp::True || b.op() == FOp::False) return b;  // a U true = true, a U false = false
  if (a.op() == FOp::False || a == b) return b;                // false U b = b, b U b = b
  // F F b = F b
  if (a.op() == FOp::True && b.op() == FOp::Until && b.child(0).op() == FOp::True) return b;
  return Formula(impl_->intern(FOp::Until, {a.node(), b.node()}));
}

Formula FormulaManager::release(Formula a, Formula b) {
  if (b.op() == FOp::True || b.op() == FOp::False) return b;  // a R true = true, a R false = false
  if (a.op() == FOp::True || a == b) return b;                 // true R b = b, b R b = b
  // G G b = G b
  if (a.op() == FOp::False && b.op() == FOp::Release && b.child(0).op() == FOp::False) return b;
  return Formula(impl_->intern(FOp::Release, {a.node(), b.node()}));
}

Formula FormulaManager::weak_until(Formula a, Formula b) { return release(b, lor(a, b)); }
Formula FormulaManager::eventually(Formula f) { return until(tt(), f); }
Formula FormulaManager::always(Formula f) { return release(ff(), f); }

// ---------------------------------------------------------------------------------------
// Queries and printing

std::vector<std::string> atoms_of(Formula f) {
  std::vector<std::string> out;
  if (f.is_null()) return out;
  std::vector<const FormulaNode*> stack{f.node()};
  std::vector<std::uint32_t> seen;
  while (!stack.empty()) {
    const FormulaNode* n = stack.back();
    stack.pop_back();
    if (n->op == FOp::Atom) out.push_back(n->name);
    for (const FormulaNode* k : n->kids) {
      if (k->id >= seen.size()) seen.resize(k->id + 1, 0);
      if (seen[k->id] == 0) {
        seen[k->id] = 1;
        stack.push_back(k);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

void print(const FormulaNode* n, bool top, std::string& out) {
  auto open = [&] { if (!top) out.push_back('('); };
  auto close = [&] { if (!top) out.push_back(')'); };
  switch (n->op) {
    case FOp::True: out += "true"; return;
    case FOp::False: out += "false"; return;
    case FOp::Atom: out += n->name; return;
    case FOp::Not: out += '!'; print(n->kids[0], false, out); return;
    case FOp::And:
    case FOp::Or: {
      open();
      for (std::size_t i = 0; i < n->kids.size(); ++i) {
        if (i > 0) out += n->op == FOp::And ? " & " : " | ";
        print(n->kids[i], false, out);
      }
      close();
      return;
    }
    case FOp::Next: out += "X("; print(n->kids[0], true, out); out += ')'; return;
    case FOp::WeakNext: out += "WX("; print(n->kids[0], true, out); out += ')'; return;
    case FOp::Until:
      if (n->kids[0]->op == FOp::True) {
        out += "F(";
        print(n->kids[1], true, out);
        out += ')';
        return;
      }
      open();
      print(n->kids[0], false, out);
      out += " U ";
      print(n->kids[1], false, out);
      close();
      return;
    case FOp::Release: {
      const FormulaNode* a = n->kids[0];
      const FormulaNode* b = n->kids[1];
      if (a->op == FOp::False) {
        out += "G(";
        print(b, true, out);
        out += ')';
        return;
      }
      // b R (c | b) is c W b.
      if (b->op == FOp::Or && a->op != FOp::Or &&
          std::find(b->kids.begin(), b->kids.end(), a) != b->kids.end()) {
        std::vector<const FormulaNode*> rest;
        for (const FormulaNode* k : b->kids) {
          if (k != a) rest.push_back(k);
        }
        open();
        if (rest.size() == 1) {
          print(rest[0], false, out);
        } else {
          out.push_back('(');
          for (std::size_t i = 0; i < rest.size(); ++i) {
            if (i > 0) out += " | ";
            print(rest[i], false, out);
          }
          out.push_back(')');
        }
        out += " W ";
        print(a, false, out);
        close();
        return;
      }
      open();
      print(a, false, out);
      out += " R ";
      print(b, false, out);
      close();
      return;
    }
  }
}

}  // namespace

std::string to_string(Formula f) {
  if (f.is_null()) return "<null>";
  std::string out;
  print(f.node(), true, out);
  return out;
}

// ---------------------------------------------------------------------------------------
// Evaluation on finite traces (De Giacomo & Vardi 2013, Sec. 2), by the definition.

namespace {

struct Evaluator {
  const std::vector<std::vector<std::string>>& trace;
  std::map<std::pair<std::uint32_t, std::size_t>, bool> memo;

  bool at(const FormulaNode* n, std::size_t i) {
    auto key = std::make_pair(n->id, i);
    auto it = memo.find(key);
    if (it != memo.end()) return it->second;
    const std::size_t len = trace.size();
    bool r = false;
    switch (n->op) {
      case FOp::True: r = true; break;
      case FOp::False: r = false; break;
      case FOp::Atom: r = std::find(trace[i].begin(), trace[i].end(), n->name) != trace[i].end(); break;
      case FOp::Not: r = !at(n->kids[0], i); break;
      case FOp::And:
        r = true;
        for (const FormulaNode* k : n->kids) r = r && at(k, i);
        break;
      case FOp::Or:
        r = false;
        for (const FormulaNode* k : n->kids) r = r || at(k, i);
        break;
      case FOp::Next: r = i + 1 < len && at(n->kids[0], i + 1); break;
      case FOp::WeakNext: r = i + 1 >= len || at(n->kids[0], i + 1); break;
      case FOp::Until:
        // exists j >= i: b at j and a at every k in [i, j)
        r = false;
        for (std::size_t j = i; j < len; ++j) {
          if (at(n->kids[1], j)) { r = true; break; }
          if (!at(n->kids[0], j)) break;
        }
        break;
      case FOp::Release:
        // for all j >= i: b at j, or a at some k in [i, j)
        r = true;
        for (std::size_t j = i; j < len; ++j) {
          if (!at(n->kids[1], j)) { r = false; break; }
          if (at(n->kids[0], j)) break;
        }
        break;
    }
    memo.emplace(key, r);
    return r;
  }
};

}  // namespace

bool evaluate(Formula f, const std::vector<std::vector<std::string>>& trace) {
  if (f.is_null() || trace.empty()) return false;
  Evaluator ev{trace, {}};
  return ev.at(f.node(), 0);
}

}  // namespace rsc
