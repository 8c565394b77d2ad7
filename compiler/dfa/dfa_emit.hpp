// Printing and reading around a Dfa: the `rsc-dfa/1` JSON of docs/semantics.md, DOT for people,
// guards in the LTLf propositional syntax, and traces written as `a,b;b;;c`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/dfa/dfa.hpp"

namespace rsc {

/// A disjunction of cubes as text over `atoms`: "a & !b", "!a | b", "(a & b) | c";
/// "true" for the empty cube, "false" for no cube.
std::string guard_to_string(const std::vector<Cube>& cubes, const std::vector<std::string>& atoms);

/// The smallest sum of products equal to the disjunction `cubes`: exact two-level
/// minimisation (Quine-McCluskey primes, then a least cover: fewest cubes, then fewest
/// literals) over the atoms the guard mentions, when they are at most 12 and the cover
/// search stays small; otherwise the cubes as given. Deterministic.
std::vector<Cube> minimise_guard(const std::vector<Cube>& cubes);

/// A guard for people: its minimal form with the literals common to every cube factored out
/// ("at(a,l) & (!b | c)"), or the negation of the complement's minimal form ("!(…)") when
/// that is clearly shorter. Equivalent to `cubes` (tests/ltlf/dfa_test.cpp checks it on
/// every letter).
std::string readable_guard(const std::vector<Cube>& cubes, const std::vector<std::string>& atoms);

/// The automaton in docs/semantics.md's `rsc-dfa/1` format, keys in the order format, atoms,
/// initial, accepting, states, edges; one edge per line; ends with a newline.
std::string dfa_to_json(const Dfa& dfa);

/// Graphviz DOT, laid out top to bottom: accepting states double circles, the rejecting
/// sink grey, an arrow into the initial state, edges labelled with their readable guards
/// (readable_guard), wrapped. A state's longest guard, when long, is labelled "otherwise"
/// (a state's edges partition the letters); guards still longer than a few lines are
/// labelled e1, e2, ... and listed in a table of edges under the graph.
std::string dfa_to_dot(const Dfa& dfa, const std::string& title);

/// Parses a trace for `rsc dfa --accepts`: steps separated by `;`, the atoms true in a
/// step separated by `,` (spaces ignored; `at(a, b)` may contain a comma). An empty step
/// means no atom holds; the empty text is one such step. An atom that is not among
/// `dfa.atoms` is an error (message in `*error` when non-null) and gives nullopt.
std::optional<std::vector<std::uint64_t>> parse_trace(std::string_view text, const Dfa& dfa, std::string* error);

}  // namespace rsc
