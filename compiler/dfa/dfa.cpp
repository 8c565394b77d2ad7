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
//  * Output: the stable round's signatures, leaves renumbered breadth-first, are the
//    minimal DFA's shared transition diagram (Dfa::nodes/trans); the explicit edges with
//    their guards are derived from it per state (edges_from_diagram), by default for every
//    state (docs/ltlf.md "The DFA", "At scale").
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
  if (!trans.empty()) {
    std::uint32_t n = trans[q];
    while ((n & kDfaLeaf) == 0) {
      const DfaNode& d = nodes[n];
      n = ((letter >> d.var) & 1u) != 0 ? d.hi : d.lo;
    }
    return n & ~kDfaLeaf;
  }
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
    if (!trans.empty()) {
      // The diagram is reduced: every letter leads back to q iff the root is the leaf q.
      if (trans[q] == (kDfaLeaf | q)) return static_cast<int>(q);
      continue;
    }
    bool self = true;
    for (std::uint32_t e = edge_begin[q]; e < edge_begin[q + 1]; ++e) self = self && edges[e].dst == q;
    if (self) return static_cast<int>(q);
  }
  return -1;
}

std::uint64_t Dfa::edge_count() const {
  if (trans.empty()) return edges.size();
  // Distinct leaves of each state's diagram; `stamp` marks the nodes seen for state q.
  std::vector<std::uint32_t> stamp(nodes.size(), 0xFFFFFFFFu);
  std::vector<std::uint32_t> leaf_stamp(num_states, 0xFFFFFFFFu);
  std::vector<std::uint32_t> stack;
  std::uint64_t count = 0;
  for (std::uint32_t q = 0; q < num_states; ++q) {
    stack.assign(1, trans[q]);
    while (!stack.empty()) {
      const std::uint32_t n = stack.back();
      stack.pop_back();
      if ((n & kDfaLeaf) != 0) {
        if (leaf_stamp[n & ~kDfaLeaf] != q) leaf_stamp[n & ~kDfaLeaf] = q, ++count;
        continue;
      }
      if (stamp[n] == q) continue;
      stamp[n] = q;
      stack.push_back(nodes[n].hi);
      stack.push_back(nodes[n].lo);
    }
  }
  return count;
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
  bdd::UniqueTable<Manager::Node> unique;
  void clear() {
    nodes.clear();
    unique.clear();
  }
  std::uint32_t mk(std::uint32_t var, std::uint32_t lo, std::uint32_t hi) {
    if (lo == hi) return lo;
    return unique.find_or_add(nodes, kInternal, var, lo, hi);
  }
};

// Cube cover of one edge, made small: expand each cube as long as it stays inside the
// edge's letters (= disjoint from the other edges of the state), then drop cubes contained
// in another one.
bool contains(const Cube& big, const Cube& small) {
  return (big.care & ~small.care) == 0 && (small.value & big.care) == big.value;
}

void merge_into(Cube& a, const Cube& b) {
  const std::uint64_t diff = a.value ^ b.value;
  a.care &= ~diff;
  a.value &= ~diff;
}

// Merges cubes that differ in exactly one literal, until none do (exact: the union is kept).
// The merges are those of "merge the first adjacent pair (i < j, in that order) into i,
// remove j, start again", without starting again: every pair (x, y) with x before the cube
// `a` being scanned is known not to merge, except with a cube that has just changed. The
// cubes are pairwise disjoint (paths of a decision diagram, and merging keeps that), so a
// cube's adjacent cubes are found by looking up its one-literal flips in a hash table;
// removed cubes keep their place (dead) until the end, so positions keep their order.
void merge_adjacent(std::vector<Cube>& cubes) {
  const std::size_t n = cubes.size();
  if (n < 2) return;
  // Open addressing over (care, value) -> position; `kFree` slots end a probe, `kGone`
  // (erased) ones do not. At most 2n insertions into 8n slots.
  constexpr std::size_t kFree = static_cast<std::size_t>(-1), kGone = static_cast<std::size_t>(-2);
  struct Slot {
    Cube key;
    std::size_t pos;
  };
  std::size_t cap = 16;
  while (cap < 8 * n) cap *= 2;
  std::vector<Slot> table(cap, Slot{Cube{}, kFree});
  auto home = [&](const Cube& c) {
    return static_cast<std::size_t>(bdd::hash3(static_cast<std::uint32_t>(c.care), static_cast<std::uint32_t>(c.care >> 32),
                                               static_cast<std::uint32_t>(c.value ^ (c.value >> 32)))) &
           (cap - 1);
  };
  auto find_slot = [&](const Cube& c) -> Slot* {
    for (std::size_t i = home(c);; i = (i + 1) & (cap - 1)) {
      Slot& s = table[i];
      if (s.pos == kFree) return nullptr;
      if (s.pos != kGone && s.key.care == c.care && s.key.value == c.value) return &s;
    }
  };
  auto insert = [&](const Cube& c, std::size_t pos) {
    std::size_t i = home(c);
    while (table[i].pos != kFree && table[i].pos != kGone) i = (i + 1) & (cap - 1);
    table[i] = Slot{c, pos};
  };
  auto erase = [&](const Cube& c) {
    if (Slot* s = find_slot(c)) s->pos = kGone;
  };
  for (std::size_t i = 0; i < n; ++i) insert(cubes[i], i);
  std::vector<std::uint8_t> dead(n, 0);
  // The first live cube adjacent to cubes[a] at a position in [lo, hi), or n.
  auto first_adjacent = [&](std::size_t a, std::size_t lo, std::size_t hi) {
    std::size_t best = n;
    const Cube& c = cubes[a];
    for (std::uint64_t rest = c.care; rest != 0; rest &= rest - 1) {
      const std::uint64_t bit = rest & (~rest + 1);
      const Slot* it = find_slot(Cube{c.care, c.value ^ bit});
      if (it != nullptr && it->pos >= lo && it->pos < hi && it->pos < best) best = it->pos;
    }
    return best;
  };
  auto merge = [&](std::size_t into, std::size_t gone) {
    erase(cubes[into]);
    erase(cubes[gone]);
    dead[gone] = 1;
    merge_into(cubes[into], cubes[gone]);
    insert(cubes[into], into);
  };
  std::size_t a = 0;
  while (a < n) {
    if (dead[a] != 0) {
      ++a;
      continue;
    }
    const std::size_t b = first_adjacent(a, a + 1, n);
    if (b == n) {
      ++a;
      continue;
    }
    merge(a, b);
    // The widened cube a may now merge with an earlier cube x: then (x, a) is the first
    // adjacent pair, since x's pairs with the unchanged cubes were found not to merge.
    while (true) {
      const std::size_t x = first_adjacent(a, 0, a);
      if (x == n) break;
      merge(x, a);
      a = x;
    }
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (dead[i] == 0) cubes[k++] = cubes[i];
  }
  cubes.resize(k);
}

// `inside(c)`: whether every letter of cube c belongs to the edge (no other edge has one).
// Every cube of `cubes` is inside; a cube widened by dropping the literal on `bit` is inside
// iff the cube with that literal flipped is, which is what is asked (a smaller cube).
template <class Inside>
void simplify_cover(std::vector<Cube>& cubes, const Inside& inside, std::uint32_t num_atoms) {
  for (Cube& c : cubes) {
    for (std::uint32_t i = 0; i < num_atoms; ++i) {
      const std::uint64_t bit = std::uint64_t{1} << i;
      if ((c.care & bit) == 0) continue;
      if (inside(Cube{c.care, c.value ^ bit})) c = Cube{c.care & ~bit, c.value & ~bit};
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

namespace {

// Reused buffers of edges_from_diagram (one per caller, so build_dfa allocates them once).
struct EdgeScratch {
  struct Path {
    Cube cube;
    std::uint32_t dst;
  };
  std::vector<Path> paths;
  std::vector<std::uint32_t> stack;
  std::vector<std::uint32_t> stamp;  // per diagram node: the query that last walked it
  std::uint32_t query = 0;
};

// The explicit edges of q, from the transition diagram (docs/ltlf.md "Construction" 5).
std::vector<DfaEdge> edges_from_diagram(const Dfa& d, std::uint32_t q, EdgeScratch& sc) {
  // Paths of the diagram, low branch first: cubes over the atoms, leaf = destination.
  std::vector<EdgeScratch::Path>& paths = sc.paths;
  paths.clear();
  auto rec = [&](auto&& self, std::uint32_t n, Cube c) -> void {
    if ((n & kDfaLeaf) != 0) {
      paths.push_back({c, n & ~kDfaLeaf});
      return;
    }
    const DfaNode& node = d.nodes[n];
    const std::uint64_t bit = std::uint64_t{1} << node.var;
    self(self, node.lo, Cube{c.care | bit, c.value});
    self(self, node.hi, Cube{c.care | bit, c.value | bit});
  };
  rec(rec, d.trans[q], Cube{});
  std::stable_sort(paths.begin(), paths.end(), [](const EdgeScratch::Path& a, const EdgeScratch::Path& b) { return a.dst < b.dst; });
  std::vector<DfaEdge> out;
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
      // A cube is disjoint from the other edges iff all its letters lead to e.dst, since the
      // paths partition the letters: walk the part of the diagram the cube allows, each
      // node once a query.
      if (sc.stamp.size() != d.nodes.size()) sc.stamp.assign(d.nodes.size(), 0);
      const std::uint32_t leaf = kDfaLeaf | e.dst;
      auto inside = [&](const Cube& c) {
        if (++sc.query == 0) {
          std::fill(sc.stamp.begin(), sc.stamp.end(), 0);
          sc.query = 1;
        }
        sc.stack.assign(1, d.trans[q]);
        while (!sc.stack.empty()) {
          const std::uint32_t n = sc.stack.back();
          sc.stack.pop_back();
          if ((n & kDfaLeaf) != 0) {
            if (n != leaf) return false;
            continue;
          }
          const DfaNode& node = d.nodes[n];
          // No literal of c at or below this node: all of its (at least two, the diagram
          // being reduced) distinct leaves are reachable.
          if ((c.care >> node.var) == 0) return false;
          if (sc.stamp[n] == sc.query) continue;
          sc.stamp[n] = sc.query;
          const std::uint64_t bit = std::uint64_t{1} << node.var;
          if ((c.care & bit) == 0) {
            sc.stack.push_back(node.hi);
            sc.stack.push_back(node.lo);
          } else {
            sc.stack.push_back((c.value & bit) != 0 ? node.hi : node.lo);
          }
        }
        return true;
      };
      simplify_cover(e.cubes, inside, static_cast<std::uint32_t>(d.atoms.size()));
    }
    e.guard = guard_to_string(e.cubes, d.atoms);
    out.push_back(std::move(e));
    i = j;
  }
  return out;
}

}  // namespace

void Dfa::materialise_edges() {
  if (trans.empty() || edge_begin.size() == std::size_t{num_states} + 1) return;
  edges.clear();
  edges.reserve(edge_count());
  edge_begin.assign(std::size_t{num_states} + 1, 0);
  EdgeScratch sc;
  for (std::uint32_t q = 0; q < num_states; ++q) {
    edge_begin[q] = static_cast<std::uint32_t>(edges.size());
    std::vector<DfaEdge> es = edges_from_diagram(*this, q, sc);
    for (DfaEdge& e : es) edges.push_back(std::move(e));
  }
  edge_begin[num_states] = static_cast<std::uint32_t>(edges.size());
}

std::vector<DfaEdge> Dfa::edges_of(std::uint32_t q) const {
  if (trans.empty()) {
    return std::vector<DfaEdge>(edges.begin() + edge_begin[q], edges.begin() + edge_begin[q + 1]);
  }
  EdgeScratch sc;
  return edges_from_diagram(*this, q, sc);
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
  // States and classes are tagged with kDfaLeaf / kInternal in the diagrams: below 2^31.
  const std::size_t max_states = std::min<std::size_t>(opts.max_states, kDfaLeaf - 1);
  Progression P;
  P.num_atoms = static_cast<std::uint32_t>(atoms.size());
  for (std::uint32_t i = 0; i < P.num_atoms; ++i) P.atom_var.emplace(atoms[i], i);

  // --- exploration (state 0: initial) ---
  std::vector<std::uint32_t> delta;          // successor function per state
  std::vector<std::uint8_t> acc;             // per state
  std::vector<std::uint32_t> state_of_node;  // obligation-level BDD node -> state
  std::vector<std::uint8_t> seen_atom_node;  // atom-level BDD nodes already walked
  auto state_of = [&](std::uint32_t n) -> std::uint32_t& {
    if (n >= state_of_node.size()) state_of_node.resize(std::max<std::size_t>(n + 1, state_of_node.size() * 3 / 2), kUnset);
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
        if (n >= seen_atom_node.size()) seen_atom_node.resize(std::max<std::size_t>(n + 1, seen_atom_node.size() * 3 / 2), 0);
        if (seen_atom_node[n] != 0) continue;
        seen_atom_node[n] = 1;
        const Manager::Node node = P.bdd.node(n);
        walk.push_back(node.hi);
        walk.push_back(node.lo);
        continue;
      }
      if (state_of(n) != kUnset) continue;
      if (delta.size() >= max_states) {
        diags.limit_error({}, "the DFA has more than " + std::to_string(max_states) + " states; giving up");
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
  // The exploration's own tables are done with; the refinement needs only the BDD nodes.
  std::vector<std::uint8_t>().swap(seen_atom_node);
  std::vector<std::uint32_t>().swap(P.step_memo);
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
  std::vector<std::uint32_t> next(n_states);
  while (true) {
    sig.clear();
    sig_memo.assign(P.bdd.size(), kUnset);
    // New class = (old class, signature), numbered by first occurrence: a hash table of
    // (old class, signature) pairs, as keys into `first`, the first state with that pair.
    std::vector<std::uint32_t> first;
    bdd::UniqueTable<Manager::Node> pairs;
    std::vector<Manager::Node> pair_nodes;
    std::uint32_t count = 0;
    for (std::size_t s = 0; s < n_states; ++s) {
      root[s] = sig_of(sig_of, delta[s]);
      const std::uint32_t id = pairs.find_or_add(pair_nodes, 1, 0, cls[s], root[s]);
      if (id - 1 == count) ++count;
      next[s] = id - 1;
    }
    const bool stable = count == num_classes;
    cls.swap(next);
    num_classes = count;
    if (stable) break;
  }
  // With a stable partition numbered by first occurrence, the last signatures' leaves
  // are exactly the final classes; `sig` is the minimal DFA's transition diagram over them.
  std::vector<std::uint32_t>().swap(sig_memo);
  std::vector<std::uint32_t>().swap(state_of_node);
  std::vector<std::uint32_t> rep(num_classes, kUnset);
  for (std::size_t s = 0; s < n_states; ++s) {
    if (rep[cls[s]] == kUnset) rep[cls[s]] = static_cast<std::uint32_t>(s);
  }

  // --- deterministic numbering: BFS from the initial class, successors by least letter ---
  // The least letter first = the low branch first (atoms[0] is the root variable and the
  // most significant bit), so a class's successors come in the order of the first
  // occurrence of their leaves in a low-first walk of its diagram; a node met again within
  // one walk brings no new leaf.
  std::vector<std::uint32_t> number(num_classes, kUnset);
  std::vector<std::uint32_t> order;
  order.reserve(num_classes);
  number[cls[0]] = 0;
  order.push_back(cls[0]);
  // Once a node has been walked (in any class's walk), every leaf below it has a number, so
  // each node is walked once in all: the numbering costs the diagram's size, not its paths.
  {
    std::vector<std::uint8_t> walked(sig.nodes.size(), 0);
    std::vector<std::uint32_t> stack;
    for (std::size_t i = 0; i < order.size(); ++i) {
      stack.assign(1, root[rep[order[i]]]);
      while (!stack.empty()) {
        const std::uint32_t n = stack.back();
        stack.pop_back();
        if ((n & kInternal) == 0) {
          if (number[n] == kUnset) {
            number[n] = static_cast<std::uint32_t>(order.size());
            order.push_back(n);
          }
          continue;
        }
        const std::uint32_t k = n & ~kInternal;
        if (walked[k] != 0) continue;
        walked[k] = 1;
        stack.push_back(sig.nodes[k].hi);
        stack.push_back(sig.nodes[k].lo);
      }
    }
  }

  out.atoms = atoms;
  out.initial = 0;
  out.num_states = static_cast<std::uint32_t>(order.size());
  out.accepting.assign(out.num_states, 0);
  auto relabel = [&](std::uint32_t n) { return (n & kInternal) != 0 ? n & ~kInternal : kDfaLeaf | number[n]; };
  out.nodes.resize(sig.nodes.size());
  for (std::size_t k = 0; k < sig.nodes.size(); ++k) {
    out.nodes[k] = DfaNode{sig.nodes[k].var, relabel(sig.nodes[k].lo), relabel(sig.nodes[k].hi)};
  }
  out.trans.resize(out.num_states);
  for (std::uint32_t q = 0; q < out.num_states; ++q) {
    out.accepting[q] = acc[rep[order[q]]];
    out.trans[q] = relabel(root[rep[order[q]]]);
  }
  if (opts.explicit_edges) out.materialise_edges();
  return out;
}

}  // namespace rsc
