// Interchangeable objects in the runtime (docs/semantics.md "Symmetry"): the canonical form of
// an abstract state under a table's orbits (section SYMM, docs/rstrat.md). The same form as
// the compiler's Abstraction::canonical (compiler/game/abstraction.hpp), written again here
// because the runtime uses the C++ standard library alone. C++ standard library only.
#pragma once

#include <cstdint>
#include <vector>

#include "rsc/strategy_table.hpp"

namespace rsc::rt {

/// Interchangeable objects of a table (docs/semantics.md "Symmetry"): the canonical form of
/// an abstract state under the table's orbits (`StrategyTable::orbit_of`), the same form as
/// the compiler's Abstraction::canonical. Holds scratch space: one instance per thread.
class Symmetry {
 public:
  Symmetry() = default;
  /// The orbits of `t` (none when `orbit_of` is empty). `orbit_of` must pass validate_table's
  /// SYMM checks (each entry <= its index and the index of an orbit's smallest member).
  explicit Symmetry(const StrategyTable& t);
  /// Some orbit has two or more objects.
  [[nodiscard]] bool symmetric() const { return begin_.size() > 1; }
  /// out = the canonical form of v: within each orbit the objects, by ascending index, take
  /// the orbit's location codes sorted ascending, an object the hand is AT first among equal
  /// codes (several in ELSE); ee = AT(i, g) follows object i; other ee values are kept.
  /// perm[i] = the canonical index of real object i. With `out` and `perm` sized once, it
  /// allocates nothing. out = v and perm = identity when !symmetric() or v has not as many
  /// objects as the table.
  void canonical(const AbstractState& v, AbstractState& out, std::vector<std::uint32_t>& perm) const;
  /// Whether v is its own canonical form.
  [[nodiscard]] bool is_canonical(const AbstractState& v) const;

 private:
  std::size_t n_ = 0;                   ///< objects of the table
  std::vector<std::uint32_t> members_;  ///< orbits of >= 2 objects, one after the other, ascending
  std::vector<std::uint32_t> begin_{0}; ///< orbit o is members_[begin_[o] .. begin_[o+1])
  mutable std::vector<std::uint64_t> keys_;  ///< scratch: (key << 32 | real index) per member
};

}  // namespace rsc::rt
