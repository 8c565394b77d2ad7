// libFuzzer target: the LTLf parser on arbitrary bytes. A formula that parses must print
// to text that parses back to the same (hash-consed) formula; a failure must come with an
// error diagnostic.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lang/ltlf.hpp"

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
  const std::string printed = rsc::to_string(r.formula);
  rsc::Diagnostics again_diags;
  rsc::ParseResult again = rsc::parse_ltlf(printed, fm, again_diags);
  if (again.formula.is_null() || !(again.formula == r.formula)) __builtin_trap();
  (void)rsc::atoms_of(r.formula);
  return 0;
}
