// Prints, per scene: World::build time (IK, primitives, Else sampling), single-configuration
// collision checks per second on random configurations, and motion checks per second.
// Usage: bench_world SCENE...
#include <chrono>
#include <cstdio>
#include <random>

#include "compiler/world/world.hpp"

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  for (int a = 1; a < argc; ++a) {
    rsc::FormulaManager fm;
    rsc::Diagnostics d;
    rsc::SourceMap sm;
    auto scene = rsc::load_scene(argv[a], fm, d, sm);
    if (!scene) {
      std::fprintf(stderr, "%s", d.render(sm).c_str());
      return 1;
    }
    auto t0 = Clock::now();
    auto world = rsc::World::build(*scene, d);
    const double build_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!world) return 1;
    auto checker = world->make_checker();
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-3.14159, 3.14159);
    const int n = 20000;
    std::vector<rsc::Config> qs(n, rsc::Config(world->dof()));
    for (auto& q : qs)
      for (double& v : q) v = u(rng);
    int valid = 0;
    t0 = Clock::now();
    for (const auto& q : qs) valid += checker->valid(q) ? 1 : 0;
    const double check_s = std::chrono::duration<double>(Clock::now() - t0).count();
    // Motions: from home to random nearby configurations (0.5 rad per joint at most).
    std::uniform_real_distribution<double> du(-0.5, 0.5);
    const std::uint64_t before = checker->checks();
    int motions_ok = 0;
    t0 = Clock::now();
    for (int m = 0; m < 500; ++m) {
      rsc::Config b = world->home();
      for (double& v : b) v += du(rng);
      motions_ok += checker->motion_valid(world->home().data(), b.data(), scene->planner.resolution) ? 1 : 0;
    }
    const double motion_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("%s: build %.3f s (%u positions); %.0f checks/s on random configurations (%.1f%% valid); "
                "motions: %.0f checks/s, %d/500 valid\n",
                scene->name.c_str(), build_s, world->num_positions(), n / check_s, 100.0 * valid / n,
                static_cast<double>(checker->checks() - before) / motion_s, motions_ok);
  }
  return 0;
}
