// libFuzzer target: the .rscene loader on arbitrary bytes (no file checks). Besides not
// crashing, the loader must return a scene exactly when it reported no error, and both
// the summary and the rendered diagnostics must be producible.
#include <cstddef>
#include <cstdint>
#include <string>

#include "lang/scene.hpp"
#include "lang/summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rsc::FormulaManager fm;
  rsc::Diagnostics diags;
  rsc::SourceMap sources;
  rsc::LoadOptions opts;
  opts.check_files = false;
  opts.max_file_bytes = 1u << 20;
  auto scene = rsc::load_scene_text(text, "fuzz.rscene", "/nonexistent", fm, diags, sources, opts);
  if (scene.has_value() == diags.has_errors()) __builtin_trap();
  if (scene) {
    const std::string summary = rsc::describe_scene(*scene);
    if (summary.empty()) __builtin_trap();
  } else {
    const std::string shown = diags.render(sources);
    if (shown.empty()) __builtin_trap();
  }
  return 0;
}
