// What writing the outputs costs on a large scene (docs/architecture.md "Outputs that
// scale"): a palletising scene of issue 18 — N boxes 5x5x6 cm of class `box` in a pick row
// 10 cm apart, N tray slots in two rows, 3 Else samples, one top grasp, the UR5 of
// examples/ — compiled in memory, then every output writer timed on its own, with the size
// of what it writes and whether it was cut. Prints figures; asserts nothing.
//
//   outputs_bench N K [any]      e.g. outputs_bench 4 2; `any`: the task by class atoms
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <streambuf>
#include <string>

#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/render.hpp"
#include "compiler/game/game_emit.hpp"
#include "compiler/motion/motion.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Counts the bytes written to it and keeps none.
class CountingBuf : public std::streambuf {
 public:
  std::size_t bytes = 0;

 protected:
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) ++bytes;
    return c;
  }
  std::streamsize xsputn(const char*, std::streamsize n) override {
    bytes += static_cast<std::size_t>(n);
    return n;
  }
};

std::string fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

std::string pallet_scene(int n, int k, bool any) {
  const std::string ex = std::string(RSC_SOURCE_DIR) + "/examples/";
  std::string s = "rscene: 1\nname: pallet" + std::to_string(n) + "\nrobot:\n  urdf: " + ex +
                  "robots/ur5/ur5.urdf\n  ee_link: tool0\n  tcp: {xyz: [0, 0, 0.07]}\n"
                  "  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, "
                  "wrist_3_joint]\n  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]\n"
                  "  allowed_collisions: [[forearm_link, wrist_2_link], [wrist_1_link, wrist_3_link]]\n"
                  "world:\n  - name: table\n    shape: {mesh: " + ex + "meshes/table.stl}\n    pose: {xyz: [0.3, 0, 0]}\nobjects:\n";
  for (int i = 1; i <= n; ++i)
    s += "  - name: b" + std::to_string(i) + "\n    classes: [box]\n    shape: {box: [0.05, 0.05, 0.06]}\n    at: p" +
         std::to_string(i) + "\n";
  s += "locations:\n";
  for (int i = 0; i < n; ++i)
    s += "  - name: p" + std::to_string(i + 1) + "\n    pose: {xyz: [0.35, " + fixed(-0.05 * (n - 1) + 0.1 * i) + ", 0]}\n";
  const int cols = (n + 1) / 2;
  for (int i = 0; i < n; ++i)
    s += "  - name: s" + std::to_string(i + 1) + "\n    pose: {xyz: [" + fixed(0.55 + 0.1 * (i / cols)) + ", " +
         fixed(-0.05 * (cols - 1) + 0.1 * (i % cols)) + ", 0]}\n";
  s += "else:\n  pose: {xyz: [0.3, -0.45, 0]}\n  size: [0.4, 0.2]\n  samples: 3\n  min_separation: 0.1\n"
       "grasps:\n  - name: top\n    frame: {xyz: [0, 0, 0.02], rpy: [3.141592653589793, 0, 0]}\n"
       "    approach: [0, 0, 1]\n    distance: 0.10\ntask:\n  formula: \"F(";
  for (int i = 1; i <= n; ++i)
    s += std::string(i > 1 ? " & " : "") + "at(" + (any ? std::string("box") : "b" + std::to_string(i)) + ", s" +
         std::to_string(i) + ")";
  s += ")\"\n  budget: 1000\n  human_moves: " + std::to_string(k) + "\nplanner:\n  algorithm: recursive\n  seed: 1\n";
  return s;
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

void row(const char* what, double seconds, std::size_t bytes, const std::string& note = {}) {
  std::printf("  %-34s %9.3f s %14zu B  %s\n", what, seconds, bytes, note.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: outputs_bench N K [any]\n");
    return 2;
  }
  const int n = std::atoi(argv[1]), k = std::atoi(argv[2]);
  const bool any = argc > 3 && std::string(argv[3]) == "any";
  const std::filesystem::path scene =
      std::filesystem::temp_directory_path() / ("rsc_outputs_bench_" + std::to_string(::getpid()) + ".rscene");
  std::ofstream(scene) << pallet_scene(n, k, any);

  rsc::CompileOptions opts;
  rsc::Diagnostics diags;
  rsc::SourceMap sources;
  const auto t0 = Clock::now();
  auto c = rsc::compile_in_memory(scene.string(), opts, diags, sources);
  const double compile_seconds = since(t0);
  std::filesystem::remove(scene);
  if (!c->solution) {
    std::fprintf(stderr, "%s", diags.render(sources).c_str());
    return 1;
  }
  std::printf("palletising N = %d, k = %d (%s): compile in memory %.3f s, peak RSS %ld KB\n", n, k,
              any ? "any" : "fixed", compile_seconds, peak_rss_kb());
  for (const rsc::StageFigure& s : c->stages) std::printf("  stage %-10s %9.3f s  %s\n", s.stage.c_str(), s.seconds, s.sizes.c_str());
  std::printf("writers (each on its own; bytes written):\n");
  const rsc::GameSolution& sol = *c->solution;

  auto t = Clock::now();
  CountingBuf sbuf;
  std::ostream sout(&sbuf);
  rsc::write_strategy_json(sol, sout);
  row("strategy.json (streamed)", since(t), sbuf.bytes, std::to_string(sol.rows.size()) + " rows");

  t = Clock::now();
  auto capped = rsc::reachable_states(*c->abstraction, rsc::kMaxAbstractionJsonStates);
  row("abstraction.json size check", since(t), 0,
      capped ? "written by default" : "left out by default (> " + std::to_string(rsc::kMaxAbstractionJsonStates) + " states)");
  t = Clock::now();
  auto states = rsc::reachable_states(*c->abstraction);
  const double search = since(t);
  t = Clock::now();
  CountingBuf abuf;
  std::ostream aout(&abuf);
  rsc::write_abstraction_json(*c->abstraction, *states, aout);
  row("abstraction.json forced: search", search, 0, std::to_string(states->size()) + " states");
  row("abstraction.json forced: write", since(t), abuf.bytes);
  std::printf("  (peak RSS now %ld KB)\n", peak_rss_kb());

  for (std::size_t cap : {std::numeric_limits<std::size_t>::max(), opts.max_costmap_svg_edges}) {
    t = Clock::now();
    std::size_t dropped = 0;
    const std::string dot = rsc::costmap_to_dot(*c->costmap, *c->scene, cap, &dropped);
    std::string err;
    const auto svg = rsc::render_svg(dot, &err);
    row(cap == opts.max_costmap_svg_edges ? "costmap.svg as written (capped)" : "costmap.svg of every pair", since(t),
        svg ? svg->size() : 0, dropped > 0 ? std::to_string(dropped) + " pairs left out" : "nothing cut");
  }
  t = Clock::now();
  bool cut = false;
  const std::string sdot = rsc::strategy_to_dot(sol, opts.max_dot_nodes, &cut);
  row("strategy.dot", since(t), sdot.size(), cut ? "cut at " + std::to_string(opts.max_dot_nodes) + " nodes" : "nothing cut");
  t = Clock::now();
  const std::string play = rsc::strategy_play_tree_dot(sol, {});
  std::string err;
  const auto psvg = rsc::render_svg(play, &err);
  row("play.dot + strategy.svg", since(t), psvg ? psvg->size() : 0);
  return 0;
}
