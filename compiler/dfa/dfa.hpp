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
struct Dfa {
  std::vector<std::string> atoms;  ///< sorted; at most 64
  std::uint32_t initial = 0;
  std::uint32_t num_states = 0;
  std::vector<std::uint8_t> accepting;  ///< per state
  std::vector<DfaEdge> edges;           ///< sorted by (src, dst)
  std::vector<std::uint32_t> edge_begin;  ///< edges of q: [edge_begin[q], edge_begin[q+1])

  /// The successor of q on `letter`.
  [[nodiscard]] std::uint32_t step(std::uint32_t q, std::uint64_t letter) const;
  /// Whether the trace (one letter per step) is accepted.
  [[nodiscard]] bool accepts(const std::vector<std::uint64_t>& trace) const;
  [[nodiscard]] std::size_t accepting_count() const;
  /// Index of the rejecting sink (non-accepting, all edges to itself), or -1 if none.
  [[nodiscard]] int sink() const;
  /// Letter of a set of atom names (names not among `atoms` are ignored).
  [[nodiscard]] std::uint64_t letter(const std::vector<std::string>& true_atoms) const;
};

struct DfaOptions {
  std::size_t max_states = 1u << 20;  ///< refuse beyond this (error in diags)
  /// Refuse when the construction's BDDs exceed this many nodes (bounds time and memory,
  /// ~50 bytes a node); the 3376-state row of cases.tsv needs about 42 thousand.
  std::size_t max_bdd_nodes = 1u << 22;
};

/// Builds the minimal DFA of `f`. On failure (no formula, too many atoms: DiagCode::Input; too
/// many states or BDD nodes: DiagCode::ResourceLimit) returns nullopt with an error in diags.
std::optional<Dfa> build_dfa(Formula f, FormulaManager& fm, Diagnostics& diags, const DfaOptions& opts = {});

}  // namespace rsc
