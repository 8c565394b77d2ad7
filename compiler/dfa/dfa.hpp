// LTLf -> complete minimal DFA (docs/semantics.md "LTLf"). The alphabet is symbolic: a letter is a
// bit set over `atoms` (bit i = atoms[i] true); guards are stored as sets of cubes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lang/ltlf.hpp"

namespace rsc {

/// A conjunction of literals: a letter matches iff (letter & care) == value.
struct Cube {
  std::uint64_t care = 0;
  std::uint64_t value = 0;
  [[nodiscard]] bool matches(std::uint64_t letter) const { return (letter & care) == value; }
};

/// A node of a Dfa's shared transition diagram: a decision on atom `var` (bit `var` of the
/// letter); `lo` (atom false) and `hi` (atom true) are node indices, or kDfaLeaf | q for the
/// successor state q.
struct DfaNode {
  std::uint32_t var = 0;
  std::uint32_t lo = 0;
  std::uint32_t hi = 0;
};
inline constexpr std::uint32_t kDfaLeaf = 0x80000000u;

struct DfaEdge {
  std::uint32_t src = 0;
  std::uint32_t dst = 0;
  std::vector<Cube> cubes;  ///< disjunction; the edges of one state partition all letters
  std::string guard;        ///< readable, in the LTLf propositional syntax over `atoms`
};

/// A complete, minimal DFA. It reads one letter per trace step; the empty trace is never
/// accepted (traces have length >= 1). State 0 is the initial state; states are numbered
/// deterministically (breadth-first from the initial state, edges in guard order); the
/// rejecting sink, if any, is counted in `num_states`.
///
/// Transitions come in two forms (docs/ltlf.md "The DFA"). `nodes`/`trans` is the shared
/// transition diagram that build_dfa always fills: a reduced decision diagram over the atoms
/// whose leaves are states, with nodes shared between states (as MONA's). `edges`/`edge_begin`
/// is the explicit list, one edge per (source, destination) with its guard; build_dfa fills
/// it unless DfaOptions::explicit_edges is off (it can be far larger: `F p1 & ... & F pn`
/// has 2^n states but 3^n edges). A Dfa assembled by hand may have only the explicit list.
struct Dfa {
  std::vector<std::string> atoms;  ///< sorted; at most 64
  std::uint32_t initial = 0;
  std::uint32_t num_states = 0;
  std::vector<std::uint8_t> accepting;  ///< per state
  std::vector<DfaEdge> edges;           ///< sorted by (src, dst); may be empty, see above
  std::vector<std::uint32_t> edge_begin;  ///< edges of q: [edge_begin[q], edge_begin[q+1])
  std::vector<DfaNode> nodes;             ///< the shared transition diagram (may be empty)
  std::vector<std::uint32_t> trans;       ///< per state: its diagram's root (node or kDfaLeaf | q)

  /// The successor of q on `letter`.
  [[nodiscard]] std::uint32_t step(std::uint32_t q, std::uint64_t letter) const;
  /// The edges of q, sorted by destination, exactly as the explicit list holds them
  /// (computed from the diagram when there is one).
  [[nodiscard]] std::vector<DfaEdge> edges_of(std::uint32_t q) const;
  /// The number of edges, i.e. of (source, destination) pairs (counted on the diagram when
  /// the explicit list is absent).
  [[nodiscard]] std::uint64_t edge_count() const;
  /// Fills `edges`/`edge_begin` from the diagram if they are absent (what build_dfa does
  /// with DfaOptions::explicit_edges).
  void materialise_edges();
  /// Whether the trace (one letter per step) is accepted.
  [[nodiscard]] bool accepts(const std::vector<std::uint64_t>& trace) const;
  [[nodiscard]] std::size_t accepting_count() const;
  /// Index of the rejecting sink (non-accepting, all edges to itself), or -1 if none.
  [[nodiscard]] int sink() const;
  /// Letter of a set of atom names (names not among `atoms` are ignored).
  [[nodiscard]] std::uint64_t letter(const std::vector<std::string>& true_atoms) const;
};

struct DfaOptions {
  std::size_t max_states = 1u << 20;  ///< refuse beyond this (error in diags); at most 2^31
  /// Refuse when the construction's BDD exceeds this many nodes (bounds time and memory:
  /// 50-64 bytes a node with its tables, docs/ltlf.md "Performance"); the 3376-state row
  /// of cases.tsv needs about 42 thousand, `F p1 & ... & F p16` about 590 thousand. Neither
  /// limit counts the explicit edge list (see explicit_edges).
  std::size_t max_bdd_nodes = 1u << 22;
  /// Also build the explicit edge list (Dfa::edges, with guard texts). Off: only the shared
  /// transition diagram (Dfa::step and Dfa::edges_of still work), which is what keeps large
  /// DFAs small.
  bool explicit_edges = true;
};

/// Builds the minimal DFA of `f`. On failure (no formula, too many atoms: DiagCode::Input; too
/// many states or BDD nodes: DiagCode::ResourceLimit) returns nullopt with an error in diags.
std::optional<Dfa> build_dfa(Formula f, FormulaManager& fm, Diagnostics& diags, const DfaOptions& opts = {});

}  // namespace rsc
