// Golden-file test of the scene loader (STYLE.md 8): loads tests/golden/lang/NAME.rscene and
// compares what `rsc check` would show with the expectation next to it: NAME.err (rendered
// diagnostics) for an invalid scene, NAME.out (describe_scene) for a valid one. The file is
// named `NAME.rscene` in diagnostics so expectations do not depend on the checkout's path.
//
// Usage: rsc_golden_lang_runner GOLDEN_DIR NAME
// With RSC_UPDATE_GOLDEN=1 in the environment the expectation is (re)written instead.
// A line `# options: max_file_bytes=N max_depth=N check_files=0 max_mesh_bytes=N max_urdf_bytes=N`
// in the scene sets LoadOptions.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "lang/scene.hpp"
#include "lang/summary.hpp"

namespace fs = std::filesystem;

static bool read(const fs::path& p, std::string& out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

static rsc::LoadOptions options_of(const std::string& text) {
  rsc::LoadOptions o;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::string tag = "# options:";
    if (line.rfind(tag, 0) != 0) continue;
    std::istringstream kv(line.substr(tag.size()));
    std::string item;
    while (kv >> item) {
      auto eq = item.find('=');
      if (eq == std::string::npos) continue;
      std::string k = item.substr(0, eq);
      long long v = std::atoll(item.c_str() + eq + 1);
      if (k == "max_file_bytes") o.max_file_bytes = static_cast<std::size_t>(v);
      else if (k == "max_depth") o.max_depth = static_cast<int>(v);
      else if (k == "check_files") o.check_files = v != 0;
      else if (k == "max_mesh_bytes") o.max_mesh_bytes = static_cast<std::uintmax_t>(v);
      else if (k == "max_urdf_bytes") o.max_urdf_bytes = static_cast<std::uintmax_t>(v);
    }
  }
  return o;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: " << argv[0] << " GOLDEN_DIR NAME\n";
    return 2;
  }
  const fs::path dir = argv[1];
  const std::string name = argv[2];
  std::string text;
  if (!read(dir / (name + ".rscene"), text)) {
    std::cerr << "cannot read " << (dir / (name + ".rscene")) << "\n";
    return 2;
  }
  rsc::FormulaManager fm;
  rsc::Diagnostics diags;
  rsc::SourceMap sources;
  auto scene = rsc::load_scene_text(text, name + ".rscene", dir.string(), fm, diags, sources, options_of(text));
  const std::string actual = scene ? rsc::describe_scene(*scene) : diags.render(sources);
  const fs::path expected_file = dir / (name + (scene ? ".out" : ".err"));
  const fs::path other_file = dir / (name + (scene ? ".err" : ".out"));
  const char* update = std::getenv("RSC_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::ofstream(expected_file, std::ios::binary) << actual;
    std::cout << "wrote " << expected_file << "\n";
    if (fs::exists(other_file)) std::cout << "note: " << other_file << " is stale; remove it\n";
    return 0;
  }
  std::string expected;
  if (!read(expected_file, expected)) {
    std::cerr << "no " << expected_file.filename() << " (the scene " << (scene ? "loaded" : "failed to load")
              << "); got:\n"
              << actual << "run with RSC_UPDATE_GOLDEN=1 to create it, then review it\n";
    return 1;
  }
  if (expected != actual) {
    std::cerr << "mismatch with " << expected_file << "\n--- expected\n" << expected << "--- actual\n" << actual;
    return 1;
  }
  return 0;
}
