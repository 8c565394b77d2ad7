// libFuzzer target: the .rscene loader on arbitrary bytes (no file checks). Besides not
// crashing, the loader must return a scene exactly when it reported no error, and both
// the summary and the rendered diagnostics must be producible. It also checks the depth
// pre-scan (lang/yaml_depth.hpp) against the depth yaml-cpp's own parser reaches: the
// estimate must never be lower, or deep input could overflow yaml-cpp's recursion.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "lang/scene.hpp"
#include "lang/summary.hpp"
#include "lang/yaml_depth.hpp"
#include "tests/lang/yaml_depth_oracle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rsc::LoadOptions opts;
  opts.check_files = false;
  opts.max_file_bytes = 1u << 20;

  const rsc::YamlDepth est = rsc::scan_yaml_depth(text, opts.max_depth);
  // The loader refuses NUL bytes before yaml-cpp (which would read the text as UTF-16/32).
  if (est.depth <= opts.max_depth && text.find('\0') == std::string::npos) {
    if (rsc::test::yaml_cpp_depth(text) > est.depth) __builtin_trap();
  }

  rsc::FormulaManager fm;
  rsc::Diagnostics diags;
  rsc::SourceMap sources;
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
