// Interchangeable objects (rsc/symmetry.hpp, docs/semantics.md "Symmetry").
#include "rsc/symmetry.hpp"

#include <algorithm>

namespace rsc::rt {

Symmetry::Symmetry(const StrategyTable& t) {
  const std::size_t n = t.orbit_of.size();
  n_ = n;
  std::size_t largest = 0;
  for (std::uint32_t r = 0; r < n; ++r) {
    if (t.orbit_of[r] != r) continue;
    const std::size_t before = members_.size();
    for (std::uint32_t i = r; i < n; ++i)
      if (t.orbit_of[i] == r) members_.push_back(i);
    if (members_.size() - before < 2) {
      members_.resize(before);
    } else {
      begin_.push_back(static_cast<std::uint32_t>(members_.size()));
      largest = std::max(largest, members_.size() - before);
    }
  }
  keys_.reserve(largest);
}

// docs/semantics.md "Symmetry": per orbit, the keys 2 * loc + (aligned ? 0 : 1), sorted with
// the real index as the tie-break, go to the members in ascending index order.
void Symmetry::canonical(const AbstractState& v, AbstractState& out, std::vector<std::uint32_t>& perm) const {
  out.loc.assign(v.loc.begin(), v.loc.end());
  out.ee = v.ee;
  perm.resize(v.loc.size());
  for (std::uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
  if (v.loc.size() != n_) return;
  const bool at = v.ee.kind == EeKind::At;
  for (std::size_t o = 0; o + 1 < begin_.size(); ++o) {
    keys_.clear();
    for (std::uint32_t k = begin_[o]; k < begin_[o + 1]; ++k) {
      const std::uint32_t i = members_[k];
      const std::uint64_t key = 2 * std::uint64_t{v.loc[i]} + ((at && v.ee.object == i) ? 0 : 1);
      keys_.push_back(key << 32 | i);
    }
    std::sort(keys_.begin(), keys_.end());
    for (std::uint32_t k = begin_[o]; k < begin_[o + 1]; ++k) {
      const std::uint32_t dst = members_[k];
      const std::uint64_t key = keys_[k - begin_[o]];
      const auto src = static_cast<std::uint32_t>(key & 0xffffffffu);
      out.loc[dst] = static_cast<std::uint32_t>((key >> 32) / 2);
      perm[src] = dst;
      if (at && v.ee.object == src) out.ee.object = dst;
    }
  }
}

bool Symmetry::is_canonical(const AbstractState& v) const {
  if (!symmetric()) return true;
  AbstractState c;
  std::vector<std::uint32_t> perm;
  canonical(v, c, perm);
  return c == v;
}

}  // namespace rsc::rt
