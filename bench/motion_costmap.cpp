// Prints, per example scene and algorithm: roadmap sizes, collision checks per second, the
// wall time of the costmap stage, and the density check (costs with 2x milestones).
// Usage: rsc_bench_motion_costmap [--threads N] [--milestones N] [--no-density]
//                                 [--algorithm start-goal|recursive] [--dump DIR] [SCENE...]
// --dump writes DIR/<scene>.<algorithm>.costmap.json and .dot.
// Default scenes: examples/arch.rscene examples/line.rscene; both algorithms.
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "compiler/motion/motion.hpp"
#include "compiler/world/world.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"
#include "lang/text.hpp"

int main(int argc, char** argv) {
  int threads = 0;
  int milestones = 0;
  bool density = true;
  std::string dump;
  std::vector<rsc::PlannerSpec::Algorithm> algorithms = {rsc::PlannerSpec::Algorithm::StartGoal,
                                                         rsc::PlannerSpec::Algorithm::Recursive};
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--milestones" && i + 1 < argc) {
      milestones = std::atoi(argv[++i]);
    } else if (a == "--dump" && i + 1 < argc) {
      dump = argv[++i];
    } else if (a == "--no-density") {
      density = false;
    } else if (a == "--algorithm" && i + 1 < argc) {
      const std::string v = argv[++i];
      algorithms = {v == "start-goal" ? rsc::PlannerSpec::Algorithm::StartGoal : rsc::PlannerSpec::Algorithm::Recursive};
    } else {
      scenes.push_back(a);
    }
  }
  if (scenes.empty()) scenes = {RSC_EXAMPLES_DIR "/arch.rscene", RSC_EXAMPLES_DIR "/line.rscene"};

  for (const auto& path : scenes) {
    rsc::FormulaManager fm;
    rsc::Diagnostics diags;
    rsc::SourceMap sources;
    auto scene = rsc::load_scene(path, fm, diags, sources);
    if (!scene) {
      std::fprintf(stderr, "%s", diags.render(sources).c_str());
      return 1;
    }
    if (milestones > 0) scene->planner.milestones = milestones;
    auto world = rsc::World::build(*scene, diags);
    if (!world) {
      std::fprintf(stderr, "%s", diags.render(sources).c_str());
      return 1;
    }
    for (auto alg : algorithms) {
      scene->planner.algorithm = alg;
      rsc::CostmapStats stats;
      rsc::CostmapOptions opts;
      opts.threads = threads;
      opts.stats = &stats;
      rsc::Diagnostics d;
      const std::clock_t c0 = std::clock();
      auto cm = rsc::build_costmap(*scene, *world, d, opts);
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      if (!cm) {
        std::fprintf(stderr, "%s", d.render(sources).c_str());
        return 1;
      }
      std::size_t checks = 0;
      for (const auto& r : cm->roadmaps) checks += r.collision_checks;
      std::printf("== %s  %s  milestones=%d neighbors=%d resolution=%g threads=%d\n", scene->name.c_str(),
                  rsc::algorithm_name(alg), scene->planner.milestones,
                  scene->planner.neighbors, scene->planner.resolution, threads);
      std::printf("%s", rsc::costmap_report(*cm, *scene, &stats).c_str());
      std::printf("  total: %zu collision checks in %.3f s wall (%.3f s CPU) = %.0f checks/s wall, %.0f per CPU second\n",
                  checks, stats.seconds, cpu, stats.seconds > 0 ? static_cast<double>(checks) / stats.seconds : 0.0,
                  cpu > 0 ? static_cast<double>(checks) / cpu : 0.0);
      if (!dump.empty()) {
        const std::string base = dump + "/" + scene->name + "." + rsc::algorithm_name(alg);
        std::ofstream(base + ".costmap.json") << rsc::costmap_to_json(*cm, *scene);
        std::ofstream(base + ".costmap.dot") << rsc::costmap_to_dot(*cm, *scene);
      }
      if (density) {
        rsc::Diagnostics dd;
        auto dc = rsc::costmap_density_check(*scene, *world, *cm, dd, opts);
        if (dc)
          std::printf("  density check (2x milestones, %.2f s): %zu costs compared, mean rel. improvement %.4f, "
                      "max %.4f; finite only in 2x: %zu, only in 1x: %zu\n",
                      dc->seconds, dc->compared, dc->mean_rel_change, dc->max_rel_change, dc->only_dense, dc->only_base);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
