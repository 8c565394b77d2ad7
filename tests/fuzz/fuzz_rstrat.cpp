// libFuzzer target: the .rstrat loader, then the executive's first answers.
// An input that starts with the .rstrat magic is loaded as is; any other input is taken as
// a payload and given a valid header (length and CRC-32), so that the fuzzer reaches the
// section parser and the validator instead of stopping at the checksum.
// Built by tests/runtime/fuzz/CMakeLists.txt (-DRSC_FUZZ=ON, clang).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "rsc/executive.hpp"
#include "tests/runtime/rstrat_bytes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view in(reinterpret_cast<const char*>(data), size);
  std::string bytes;
  if (in.substr(0, rsc::test::kRstratMagic.size()) == rsc::test::kRstratMagic) {
    bytes.assign(in);
  } else {
    bytes = rsc::test::with_header(in);
  }
  rsc::rt::LoadResult r = rsc::rt::load_table(bytes);
  if (!r.ok()) return 0;
  rsc::rt::Executive ex(std::move(r.table));
  rsc::rt::Decision d = ex.next();
  const rsc::rt::StrategyTable& t = ex.table();
  // observe every state of the table once (each is valid), answering after each
  for (std::size_t i = 0; i < t.states.size() && i < 64; ++i) {
    std::vector<int> locs(t.states[i].loc.begin(), t.states[i].loc.end());
    ex.observe_symbolic(locs, t.states[i].ee);
    d = ex.next();
    if (d.status == rsc::rt::DecisionStatus::Ok || d.status == rsc::rt::DecisionStatus::NotGuaranteed) ex.action_done();
  }
  // and one continuous observation at the home configuration
  rsc::rt::ContinuousObs o;
  o.objects.resize(t.objects.size());
  o.joints = t.home;
  ex.observe_continuous(o);
  (void)ex.next();
  (void)rsc::rt::describe_table(t);
  return 0;
}
