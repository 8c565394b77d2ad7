// LTLf -> complete minimal DFA (docs/semantics.md "LTLf").
//
// Method: formula progression with a symbolic alphabet.
//  * A DFA state is a Boolean function, kept as a BDD, over "obligation" variables, one per
//    temporal term `X g` (strong: false when the trace ends) or `WX g` (weak: true when it
//    ends). Atoms are BDD variables too and come first in the variable order.
//  * prog(f) is the BDD over atoms and obligations of "f holds now": atoms are read from the
//    current letter; a U b = b | (a & X(a U b)), a R b = b & (a | WX(a R b)) (the
//    finite-trace expansion laws of De Giacomo & Vardi 2013, Sec. 3).
//  * The successor function of a state S is S with every obligation X g / WX g replaced by
//    prog(g). In its BDD, the atom-level nodes form a decision diagram over the atoms that
//    matter; its first obligation-level nodes are the successor states. So per state only
//    the atoms occurring in the "now" part are ever split on, never 2^|atoms| letters.
//  * A state accepts iff the trace may end there: X g -> false, WX g -> true.
//  * The initial state has successor function prog(f) and never accepts (the empty trace
//    is not a trace).
//  * Minimisation: Moore partition refinement. A state's signature is the reduced decision
//    diagram over the atoms whose leaves are the classes of its successors (hash-consed,
//    so equal signatures have equal ids): the refinement works on the joint partition of
//    the letters without enumerating them.
#include "compiler/dfa/dfa.hpp"

#include <algorithm>
#include <bit>
#include <map>
#include <unordered_map>

#include "compiler/dfa/bdd.hpp"
#include "compiler/dfa/dfa_emit.hpp"
#include "lang/ltlf_node.hpp"

namespace rsc {

// ---------------------------------------------------------------------------------------
// Dfa queries

std::uint32_t Dfa::step(std::uint32_t q, std::uint64_t letter) const {
  for (std::uint32_t e = edge_begin[q]; e < edge_begin[q + 1]; ++e) {
    for (const Cube& c : edges[e].cubes) {
      if (c.matches(letter)) return edges[e].dst;
    }
  }
  return q;  // unreachable for a complete DFA
}

bool Dfa::accepts(const std::vector<std::uint64_t>& trace) const {
  if (trace.empty() || num_states == 0) return false;
  std::uint32_t q = initial;
  for (std::uint64_t l : trace) q = step(q, l);
  return accepting[q] != 0;
}

std::size_t Dfa::accepting_count() const {
  return static_cast<std::size_t>(std::count_if(accepting.begin(), accepting.end(), [](std::uint8_t a) { return a != 0; }));
}

int Dfa::sink() const {
  for (std::uint32_t q = 0; q < num_states; ++q) {
    if (accepting[q] != 0) continue;
    bool self = true;
    for (std::uint32_t e = edge_begin[q]; e < edge_begin[q + 1]; ++e) self = self && edges[e].dst == q;
    if (self) return static_cast<int>(q);
  }
  return -1;
}

std::uint64_t Dfa::letter(const std::vector<std::string>& true_atoms) const {
  std::uint64_t l = 0;
  for (const std::string& a : true_atoms) {
    auto it = std::lower_bound(atoms.begin(), atoms.end(), a);
    if (it != atoms.end() && *it == a) l |= std::uint64_t{1} << static_cast<unsigned>(it - atoms.begin());
  }
  return l;
}

namespace {

using bdd::Manager;
constexpr std::uint32_t kUnset = 0xFFFFFFFFu;

// ---------------------------------------------------------------------------------------
// Progression

struct Progression {
  Manager bdd;
  std::uint32_t num_atoms = 0;
  std::map<std::string, std::uint32_t> atom_var;
  struct Term {
    const FormulaNode* arg;
    bool strong;
  };
  std::vector<Term> terms;                               // var - num_atoms
  std::unordered_map<std::uint64_t, std::uint32_t> term_var;  // (arg id, strong) -> var
  std::vector<std::uint32_t> prog_memo;                  // by formula id
  std::vector<std::uint32_t> step_memo;                  // by BDD node

  std::uint32_t obligation(const FormulaNode* arg, bool strong) {
    std::uint64_t key = (static_cast<std::uint64_t>(arg->id) << 1) | (strong ? 1u : 0u);
    auto it = term_var.find(key);
    std::uint32_t v;
    if (it == term_var.end()) {
      v = num_atoms + static_cast<std::uint32_t>(terms.size());
      terms.push_back({arg, strong});
      term_var.emplace(key, v);
    } else {
      v = it->second;
    }
    return bdd.var(v);
  }

  std::uint32_t prog(const FormulaNode* f) {
    if (f->id < prog_memo.size() && prog_memo[f->id] != kUnset) return prog_memo[f->id];
    std::uint32_t r = Manager::kFalse;
    switch (f->op) {
      case FOp::True: r = Manager::kTrue; break;
      case FOp::False: r = Manager::kFalse; break;
      case FOp::Atom: r = bdd.var(atom_var.at(f->name)); break;
      case FOp::Not: r = bdd.nvar(atom_var.at(f->kids[0]->name)); break;
      case FOp::And:
        r = Manager::kTrue;
        for (const FormulaNode* k : f->kids) r = bdd.land(r, prog(k));
        break;
      case FOp::Or:
        r = Manager::kFalse;
        for (const FormulaNode* k : f->kids) r = bdd.lor(r, prog(k));
        break;
      case FOp::Next: r = obligation(f->kids[0], true); break;
      case FOp::WeakNext: r = obligation(f->kids[0], false); break;
      case FOp::Until: {
        std::uint32_t a = prog(f->kids[0]);
        std::uint32_t b = prog(f->kids[1]);
        r = bdd.lor(b, bdd.land(a, obligation(f, true)));
        break;
      }
      case FOp::Release: {
        std::uint32_t a = prog(f->kids[0]);
        std::uint32_t b = prog(f->kids[1]);
        r = bdd.land(b, bdd.lor(a, obligation(f, false)));
        break;
      }
    }
    if (f->id >= prog_memo.size()) prog_memo.resize(f->id + 1, kUnset);
    prog_memo[f->id] = r;
    return r;
  }

  // S over obligations -> successor function over atoms and obligations.
  std::uint32_t step(std::uint32_t s) {
    if (Manager::terminal(s)) return s;
    if (s < step_memo.size() && step_memo[s] != kUnset) return step_memo[s];
    const Manager::Node n = bdd.node(s);
    std::uint32_t hi = step(n.hi);
    std::uint32_t lo = step(n.lo);
    std::uint32_t p = prog(terms[n.var - num_atoms].arg);
    std::uint32_t r = bdd.ite(p, hi, lo);
    if (s >= step_memo.size()) step_memo.resize(s + 1, kUnset);
    step_memo[s] = r;
    return r;
  }

  // Whether S holds on the empty remainder: strong obligations false, weak ones true.
  bool accepts_at_end(std::uint32_t s) const {
    while (!Manager::terminal(s)) {
      const Manager::Node& n = bdd.node(s);
      s = terms[n.var - num_atoms].strong ? n.lo : n.hi;
    }
    return s == Manager::kTrue;
  }

  [[nodiscard]] bool atom_level(std::uint32_t n) const { return !Manager::terminal(n) && bdd.var_of(n) < num_atoms; }
};

// ---------------------------------------------------------------------------------------
// Signatures: hash-consed decision diagrams over the atoms with class leaves.

constexpr std::uint32_t kInternal = 0x80000000u;

struct SigTable {
  std::vector<Manager::Node> nodes;  // internal nodes; id = kInternal | index
  std::unordered_map<bdd::Triple, std::uint32_t, bdd::TripleHash> unique;
  void clear() {
    nodes.clear();
    unique.clear();
  }
  std::uint32_t mk(std::uint32_t var, std::uint32_t lo, std::uint32_t hi) {
    if (lo == hi) return lo;
    bdd::Triple k{var, lo, hi};
    auto it = unique.find(k);
    if (it != unique.end()) return it->second;
    std::uint32_t id = kInternal | static_cast<std::uint32_t>(nodes.size());
    nodes.push_back({var, lo, hi});
    unique.emplace(k, id);
    return id;
  }
};

// Cube cover of one edge, made small: expand each cube as long as it stays disjoint from
// the other edges of the state, then drop cubes contained in another one.
bool disjoint(const Cube& a, const Cube& b) { return ((a.value ^ b.value) & a.care & b.care) != 0; }
bool contains(const Cube& big, const Cube& small) {
  return (big.care & ~small.care) == 0 && (small.value & big.care) == big.value;
}

// Merges cubes that differ in exactly one literal, until none do (exact: the union is kept).
void merge_adjacent(std::vector<Cube>& cubes) {
  bool changed = true;
  while (changed && cubes.size() > 1) {
    changed = false;
    for (std::size_t i = 0; i < cubes.size() && !changed; ++i) {
      for (std::size_t j = i + 1; j < cubes.size(); ++j) {
        const std::uint64_t diff = cubes[i].value ^ cubes[j].value;
        if (cubes[i].care == cubes[j].care && std::popcount(diff) == 1) {
          cubes[i].care &= ~diff;
          cubes[i].value &= ~diff;
          cubes.erase(cubes.begin() + static_cast<std::ptrdiff_t>(j));
          changed = true;
          break;
        }
      }
    }
  }
}

void simplify_cover(std::vector<Cube>& cubes, const std::vector<Cube>& others, std::uint32_t num_atoms) {
  for (Cube& c : cubes) {
    for (std::uint32_t i = 0; i < num_atoms; ++i) {
      const std::uint64_t bit = std::uint64_t{1} << i;
      if ((c.care & bit) == 0) continue;
      Cube wider{c.care & ~bit, c.value & ~bit};
      if (std::all_of(others.begin(), others.end(), [&](const Cube& o) { return disjoint(wider, o); })) c = wider;
    }
  }
  std::vector<Cube> kept;
  for (std::size_t i = 0; i < cubes.size(); ++i) {
    bool redundant = false;
    for (std::size_t j = 0; j < cubes.size() && !redundant; ++j) {
      if (i == j || !contains(cubes[j], cubes[i])) continue;
      // Equal cubes: keep the first.
      redundant = !contains(cubes[i], cubes[j]) || j < i;
    }
    if (!redundant) kept.push_back(cubes[i]);
  }
  std::sort(kept.begin(), kept.end(), [](const Cube& a, const Cube& b) {
    const int pa = std::popcount(a.care), pb = std::popcount(b.care);
    if (pa != pb) return pa < pb;
    if (a.care != b.care) return a.care < b.care;
    return a.value > b.value;
  });
  cubes = std::move(kept);
}

}  // namespace

std::string guard_to_string(const std::vector<Cube>& cubes, const std::vector<std::string>& atoms) {
  if (cubes.empty()) return "false";
  std::size_t len = 0;  // exact length of the text below
  for (const Cube& c : cubes) {
    const auto lits = static_cast<std::size_t>(std::popcount(c.care));
    len += (cubes.size() > 1 && lits > 1 ? 2 : 0) + (lits > 0 ? 3 * (lits - 1) : 4) + 3;
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      if ((c.care >> i) & 1u) len += atoms[i].size() + (((c.value >> i) & 1u) == 0 ? 1 : 0);
    }
  }
  std::string out;
  out.reserve(len);
  for (std::size_t k = 0; k < cubes.size(); ++k) {
    const Cube& c = cubes[k];
    if (k > 0) out += " | ";
    const int lits = std::popcount(c.care);
    if (lits == 0) return "true";
    const bool paren = cubes.size() > 1 && lits > 1;
    if (paren) out += '(';
    bool first = true;
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      const std::uint64_t bit = std::uint64_t{1} << i;
      if ((c.care & bit) == 0) continue;
      if (!first) out += " & ";
      first = false;
      if ((c.value & bit) == 0) out += '!';
      out += atoms[i];
    }
    if (paren) out += ')';
  }
  return out;
}

std::optional<Dfa> build_dfa(Formula f, FormulaManager& fm, Diagnostics& diags, const DfaOptions& opts) {
  (void)fm;
  Dfa out;
  if (f.is_null()) {
    diags.error({}, "no formula to translate");
    return std::nullopt;
  }
  std::vector<std::string> atoms = atoms_of(f);
  if (atoms.size() > 64) {
    diags.error({}, "the formula has " + std::to_string(atoms.size()) + " atoms; the DFA supports at most 64");
    return std::nullopt;
  }
  Progression P;
  P.num_atoms = static_cast<std::uint32_t>(atoms.size());
  for (std::uint32_t i = 0; i < P.num_atoms; ++i) P.atom_var.emplace(atoms[i], i);

  // --- exploration (state 0: initial) ---
  std::vector<std::uint32_t> delta;          // successor function per state
  std::vector<std::uint8_t> acc;             // per state
  std::vector<std::uint32_t> state_of_node;  // obligation-level BDD node -> state
  std::vector<std::uint8_t> seen_atom_node;  // atom-level BDD nodes already walked
  auto state_of = [&](std::uint32_t n) -> std::uint32_t& {
    if (n >= state_of_node.size()) state_of_node.resize(n + 1, kUnset);
    return state_of_node[n];
  };
  delta.push_back(P.prog(f.node()));
  acc.push_back(0);
  std::vector<std::uint32_t> walk;
  for (std::size_t s = 0; s < delta.size(); ++s) {
    walk.assign(1, delta[s]);
    while (!walk.empty()) {
      std::uint32_t n = walk.back();
      walk.pop_back();
      if (P.atom_level(n)) {
        if (n >= seen_atom_node.size()) seen_atom_node.resize(n + 1, 0);
        if (seen_atom_node[n] != 0) continue;
        seen_atom_node[n] = 1;
        const Manager::Node node = P.bdd.node(n);
        walk.push_back(node.hi);
        walk.push_back(node.lo);
        continue;
      }
      if (state_of(n) != kUnset) continue;
      if (delta.size() >= opts.max_states) {
        diags.limit_error({}, "the DFA has more than " + std::to_string(opts.max_states) + " states; giving up");
        return std::nullopt;
      }
      if (P.bdd.size() > opts.max_bdd_nodes) {
        diags.limit_error({}, "the DFA construction exceeds " + std::to_string(opts.max_bdd_nodes) +
                            " BDD nodes (after " + std::to_string(delta.size()) + " states); giving up");
        return std::nullopt;
      }
      state_of(n) = static_cast<std::uint32_t>(delta.size());
      std::uint32_t d = P.step(n);
      delta.push_back(d);
      acc.push_back(P.accepts_at_end(n) ? 1 : 0);
    }
  }
  const std::size_t n_states = delta.size();
  state_of(static_cast<std::uint32_t>(P.bdd.size()));  // size the table to every node

  // --- Moore refinement ---
  std::vector<std::uint32_t> cls(n_states);
  std::uint32_t num_classes = 0;
  {
    std::uint32_t id_of[2] = {kUnset, kUnset};
    for (std::size_t s = 0; s < n_states; ++s) {
      std::uint32_t& id = id_of[acc[s]];
      if (id == kUnset) id = num_classes++;
      cls[s] = id;
    }
  }
  SigTable sig;
  std::vector<std::uint32_t> sig_memo;
  std::vector<std::uint32_t> root(n_states);
  auto sig_of = [&](auto&& self, std::uint32_t n) -> std::uint32_t {
    if (!P.atom_level(n)) return cls[state_of_node[n]];
    if (sig_memo[n] != kUnset) return sig_memo[n];
    const Manager::Node node = P.bdd.node(n);
    std::uint32_t lo = self(self, node.lo);
    std::uint32_t hi = self(self, node.hi);
    std::uint32_t r = sig.mk(node.var, lo, hi);
    sig_memo[n] = r;
    return r;
  };
  while (true) {
    sig.clear();
    sig_memo.assign(P.bdd.size(), kUnset);
    std::unordered_map<std::uint64_t, std::uint32_t> next_id;
    std::vector<std::uint32_t> next(n_states);
    std::uint32_t count = 0;
    for (std::size_t s = 0; s < n_states; ++s) {
      root[s] = sig_of(sig_of, delta[s]);
      std::uint64_t key = (static_cast<std::uint64_t>(cls[s]) << 32) | root[s];
      auto [it, fresh] = next_id.emplace(key, count);
      if (fresh) ++count;
      next[s] = it->second;
    }
    const bool stable = count == num_classes;
    cls = std::move(next);
    num_classes = count;
    if (stable) break;
  }
  // With a stable partition numbered by first occurrence, the last signatures' leaves
  // are exactly the final classes.

  // --- transitions of the minimal DFA: paths of each class's signature ---
  struct Path {
    Cube cube;
    std::uint32_t dst;
  };
  std::vector<std::uint32_t> rep(num_classes, kUnset);
  for (std::size_t s = 0; s < n_states; ++s) {
    if (rep[cls[s]] == kUnset) rep[cls[s]] = static_cast<std::uint32_t>(s);
  }
  // Paths of a signature, low branch first: cubes over the atoms, leaf = class.
  std::vector<Path> paths;
  auto paths_of = [&](std::uint32_t r) {
    paths.clear();
    auto rec = [&](auto&& self, std::uint32_t n, Cube c) -> void {
      if ((n & kInternal) == 0) {
        paths.push_back({c, n});
        return;
      }
      const Manager::Node& node = sig.nodes[n & ~kInternal];
      const std::uint64_t bit = std::uint64_t{1} << node.var;
      self(self, node.lo, Cube{c.care | bit, c.value});
      self(self, node.hi, Cube{c.care | bit, c.value | bit});
    };
    rec(rec, r, Cube{});
  };

  // --- deterministic numbering: BFS from the initial class, successors by least letter ---
  std::vector<std::uint32_t> number(num_classes, kUnset);
  std::vector<std::uint32_t> order;
  number[cls[0]] = 0;
  order.push_back(cls[0]);
  std::size_t total_paths = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    paths_of(root[rep[order[i]]]);
    total_paths += paths.size();
    for (const Path& p : paths) {
      if (number[p.dst] == kUnset) {
        number[p.dst] = static_cast<std::uint32_t>(order.size());
        order.push_back(p.dst);
      }
    }
  }

  out.atoms = atoms;
  out.initial = 0;
  out.num_states = static_cast<std::uint32_t>(order.size());
  out.accepting.assign(out.num_states, 0);
  out.edge_begin.assign(out.num_states + 1, 0);
  out.edges.reserve(total_paths);
  std::vector<Cube> others;
  for (std::uint32_t q = 0; q < out.num_states; ++q) {
    const std::uint32_t c = order[q];
    out.accepting[q] = acc[rep[c]];
    paths_of(root[rep[c]]);
    for (Path& p : paths) p.dst = number[p.dst];
    std::stable_sort(paths.begin(), paths.end(), [](const Path& a, const Path& b) { return a.dst < b.dst; });
    out.edge_begin[q] = static_cast<std::uint32_t>(out.edges.size());
    for (std::size_t i = 0; i < paths.size();) {
      std::size_t j = i;
      while (j < paths.size() && paths[j].dst == paths[i].dst) ++j;
      DfaEdge e;
      e.src = q;
      e.dst = paths[i].dst;
      e.cubes.reserve(j - i);
      for (std::size_t k = i; k < j; ++k) e.cubes.push_back(paths[k].cube);
      // The paths to one destination are exactly its letters: when they merge into one
      // cube it is the whole guard; otherwise widen the cubes against the other edges.
      merge_adjacent(e.cubes);
      if (e.cubes.size() > 1) {
        others.clear();
        for (std::size_t k = 0; k < paths.size(); ++k) {
          if (paths[k].dst != e.dst) others.push_back(paths[k].cube);
        }
        simplify_cover(e.cubes, others, P.num_atoms);
      }
      e.guard = guard_to_string(e.cubes, atoms);
      out.edges.push_back(std::move(e));
      i = j;
    }
  }
  out.edge_begin[out.num_states] = static_cast<std::uint32_t>(out.edges.size());
  return out;
}

}  // namespace rsc
