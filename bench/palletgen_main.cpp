// bench_palletgen: writes one palletising or kitting scene of bench/palletgen.hpp.
//
//   bench_palletgen --variant fixed -n 4 -k 1 -o cell.rscene
//   bench_palletgen --variant any -n 8 -k 2 --seed 1 --name palletise_8_any --relative
//       -o examples/palletise_8_any.rscene      (how examples/palletise_8_any.rscene is made)
//
// Without -o the scene goes to standard output. --relative writes the robot and table paths
// relative to examples/ (for a scene stored there); otherwise they are absolute, under
// --examples (default: this checkout's examples/). The scene's header comment repeats the
// command line that regenerates it.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "bench/palletgen.hpp"

int main(int argc, char** argv) {
  using namespace rsc;
  CLI::App app{"Writes a palletising or kitting scene (bench/palletgen.hpp, docs/scale.md)"};
  std::string variant = "fixed", out, examples = std::string(RSC_SOURCE_DIR) + "/examples";
  palletgen::Params p;
  bool relative = false;
  app.add_option("--variant", variant, "fixed | any | kitting")->check(CLI::IsMember({"fixed", "any", "kitting"}));
  app.add_option("-n", p.n, "Parts and slots N (1 ... " + std::to_string(palletgen::kMaxParts) + ")");
  app.add_option("-k", p.k, "Human moves k");
  app.add_option("-E,--budget", p.budget, "Budget E (default 30 * (N + 2k + 1))");
  app.add_option("--seed", p.seed, "planner.seed (default 1)");
  app.add_option("--milestones", p.milestones, "planner.milestones (default: the scene default)");
  app.add_option("--name", p.name, "The scene's name (default palletise_N_kK, palletise_any_N_kK, kitting_N_kK)");
  app.add_flag("--relative", relative, "Robot and table paths relative to examples/ (for a scene stored there)");
  app.add_option("--examples", examples, "The examples/ directory for absolute paths");
  app.add_option("-o,--output", out, "Write the scene here (default: standard output)");
  CLI11_PARSE(app, argc, argv);
  p.variant = *palletgen::variant_from_string(variant);
  if (const std::string err = palletgen::check(p); !err.empty()) {
    std::fprintf(stderr, "bench_palletgen: %s\n", err.c_str());
    return 2;
  }
  // The header names the command that regenerates the file; stored in examples/, the
  // file is named by its path there (the test checks that examples/palletise_*.rscene are
  // exactly what this writes).
  const std::string shown =
      out.empty() ? std::string() : relative ? "examples/" + std::filesystem::path(out).filename().string() : out;
  const palletgen::Cell c =
      palletgen::generate(p, relative ? std::string() : examples, palletgen::example_header(p, relative, shown));
  if (out.empty()) {
    std::cout << c.text;
    return 0;
  }
  const std::string tmp = out + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << c.text;
    f.close();
    if (!f) {
      std::fprintf(stderr, "bench_palletgen: cannot write `%s`\n", tmp.c_str());
      std::filesystem::remove(tmp);
      return 5;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::fprintf(stderr, "bench_palletgen: cannot write `%s`: %s\n", out.c_str(), ec.message().c_str());
    std::filesystem::remove(tmp);
    return 5;
  }
  return 0;
}
