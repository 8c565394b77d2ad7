// libFuzzer target: the LTLf parser on arbitrary bytes. A formula that parses must print
// to text that parses back to the same (hash-consed) formula; a failure must come with an
// error diagnostic.
//
// Formulas are hash-consed DAGs; `a <-> b` becomes (a & b) | (!a & !b) and `a W b` becomes
// b R (a | b), so a printed formula can be exponentially longer than its input (25 nested
// `<->` in 130 bytes print as 2^25 copies). The round trip is checked only when the
// formula's tree size is at most kMaxTree; parsing and DFA construction work on the DAG.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <unordered_map>

#include "lang/ltlf.hpp"

namespace {

constexpr std::uint64_t kMaxTree = 200000;

// Number of nodes of f written out as a tree, saturating at kMaxTree + 1.
std::uint64_t tree_size(rsc::Formula f, std::unordered_map<std::uint32_t, std::uint64_t>& memo) {
  const auto it = memo.find(f.id());
  if (it != memo.end()) return it->second;
  std::uint64_t n = 1;
  for (std::size_t i = 0; i < f.arity() && n <= kMaxTree; ++i) n += tree_size(f.child(i), memo);
  n = std::min(n, kMaxTree + 1);
  memo.emplace(f.id(), n);
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rsc::FormulaManager fm;
  rsc::Diagnostics diags;
  rsc::ParseResult r = rsc::parse_ltlf(text, fm, diags);
  if (r.formula.is_null()) {
    if (!diags.has_errors()) __builtin_trap();
    return 0;
  }
  if (diags.has_errors()) __builtin_trap();
  (void)rsc::atoms_of(r.formula);
  std::unordered_map<std::uint32_t, std::uint64_t> memo;
  if (tree_size(r.formula, memo) > kMaxTree) return 0;
  const std::string printed = rsc::to_string(r.formula);
  rsc::Diagnostics again_diags;
  rsc::ParseResult again = rsc::parse_ltlf(printed, fm, again_diags);
  if (again.formula.is_null() || !(again.formula == r.formula)) __builtin_trap();
  return 0;
}
