// Prints, per strategy table: heap allocations per call and latency percentiles of the
// controller's cycle, observe_continuous + next, in the steady state (the objects still,
// seen with ±2 mm noise, the arm at home: the same decision each cycle), through the C++
// API and the C API; and the allocations of a whole nominal play (state changes included).
// Usage: bench_runtime TABLE.rstrat... [--cycles N]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "rsc/executive.hpp"
#include "rsc_runtime.h"
#include "tests/support/alloc_counter.hpp"

namespace {
using Clock = std::chrono::steady_clock;

// The continuous observation of the initial state: objects at their locations (or Else
// samples, in order), the arm at home.
rsc::rt::ContinuousObs initial_obs(const rsc::rt::StrategyTable& t) {
  rsc::rt::ContinuousObs o;
  const auto& v = t.states[t.initial_state];
  std::size_t s = 0;
  for (std::uint32_t code : v.loc) {
    const rsc::rt::PlaceGeom& g = code < t.locations.size() ? t.location_geom[code] : t.else_samples[s++ % t.else_samples.size()];
    o.objects.push_back({g.xyz, g.quat});
  }
  o.joints = t.home;
  return o;
}

struct Figures {
  double p50 = 0, p99 = 0, max = 0;
  double allocs_per_cycle = 0;
};

Figures summarise(std::vector<double>& ns, long allocs, int cycles) {
  std::sort(ns.begin(), ns.end());
  Figures f;
  f.p50 = ns[ns.size() / 2];
  f.p99 = ns[ns.size() * 99 / 100];
  f.max = ns.back();
  f.allocs_per_cycle = static_cast<double>(allocs) / cycles;
  return f;
}
}  // namespace

int main(int argc, char** argv) {
  int cycles = 100000;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--cycles") == 0 && a + 1 < argc) cycles = std::max(100, std::atoi(argv[++a]));
    else files.emplace_back(argv[a]);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: bench_runtime TABLE.rstrat... [--cycles N]\n");
    return 2;
  }
  std::printf("%-12s %-5s %10s %10s %10s %12s\n", "table", "api", "p50 ns", "p99 ns", "max ns", "allocs/cycle");
  for (const std::string& file : files) {
    rsc::rt::LoadResult lr = rsc::rt::load_table_file(file);
    if (!lr.ok()) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), lr.message.c_str());
      return 1;
    }
    const rsc::rt::StrategyTable& t = lr.table;
    if (t.dof == 0 || t.else_samples.empty()) {
      std::fprintf(stderr, "%s: no geometry\n", file.c_str());
      return 1;
    }
    // 64 noisy observations of the still start (±2 mm per axis), made before timing.
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-0.002, 0.002);
    std::vector<rsc::rt::ContinuousObs> obs(64, initial_obs(t));
    for (auto& o : obs)
      for (auto& p : o.objects)
        for (double& x : p.xyz) x += u(rng);
    std::vector<double> ns(static_cast<std::size_t>(cycles));

    {  // C++
      rsc::rt::ExecutiveOptions opt;
      opt.max_repeats = 1u << 30;  // one decision repeated on purpose
      rsc::rt::Executive ex(t, opt);
      (void)ex.observe_continuous(obs[0]);
      (void)ex.next();
      int bad = 0;
      const long a0 = rsc::support::heap_allocations.load();
      for (int i = 0; i < cycles; ++i) {
        const auto c0 = Clock::now();
        const rsc::rt::ObserveResult& r = ex.observe_continuous(obs[static_cast<std::size_t>(i) % obs.size()]);
        const rsc::rt::Decision& d = ex.next();
        ns[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::nano>(Clock::now() - c0).count();
        bad += (!r.ok || r.human_moves > 0 || d.row < 0) ? 1 : 0;
      }
      Figures f = summarise(ns, rsc::support::heap_allocations.load() - a0, cycles);
      std::printf("%-12s %-5s %10.0f %10.0f %10.0f %12.2f%s\n", t.scene.c_str(), "C++", f.p50, f.p99, f.max,
                  f.allocs_per_cycle, bad ? "  (some cycles were not steady)" : "");
    }
    {  // C
      const std::string bytes = rsc::rt::write_table(t);
      rsc_table* ct = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
      rsc_exec* ce = rsc_exec_create(ct, nullptr);
      rsc_exec_options o = RSC_EXEC_OPTIONS_INIT;
      rsc_exec_get_options(ce, &o);
      o.max_repeats = 1u << 30;
      rsc_exec_set_options(ce, &o);
      const std::size_t n = t.objects.size();
      std::vector<double> poses(7 * n * obs.size());
      for (std::size_t k = 0; k < obs.size(); ++k)
        for (std::size_t i = 0; i < n; ++i) {
          std::copy(obs[k].objects[i].xyz.begin(), obs[k].objects[i].xyz.end(), &poses[7 * (k * n + i)]);
          std::copy(obs[k].objects[i].quat.begin(), obs[k].objects[i].quat.end(), &poses[7 * (k * n + i) + 3]);
        }
      rsc_decision d = RSC_DECISION_INIT;
      rsc_exec_observe_continuous(ce, poses.data(), n, t.home.data(), t.dof, -1, -1, nullptr);
      rsc_exec_next(ce, &d);
      const long a0 = rsc::support::heap_allocations.load();
      for (int i = 0; i < cycles; ++i) {
        const auto c0 = Clock::now();
        rsc_exec_observe_continuous(ce, &poses[7 * n * (static_cast<std::size_t>(i) % obs.size())], n, t.home.data(),
                                    t.dof, -1, -1, nullptr);
        rsc_exec_next(ce, &d);
        ns[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::nano>(Clock::now() - c0).count();
      }
      Figures f = summarise(ns, rsc::support::heap_allocations.load() - a0, cycles);
      std::printf("%-12s %-5s %10.0f %10.0f %10.0f %12.2f\n", t.scene.c_str(), "C", f.p50, f.p99, f.max,
                  f.allocs_per_cycle);
      rsc_exec_free(ce);
      rsc_table_free(ct);
    }
    {  // a nominal play: symbolic, next + action_done until done (state changes every call)
      rsc::rt::Executive ex(t);
      int calls = 0;
      const long a0 = rsc::support::heap_allocations.load();
      for (; calls < 1000; ++calls) {
        if (ex.next().status == rsc::rt::DecisionStatus::Done) break;
        ex.action_done();
      }
      std::printf("%-12s %-5s nominal play: %d actions, %.1f allocations per next+action_done (state changes)\n",
                  t.scene.c_str(), "C++", calls, calls ? static_cast<double>(rsc::support::heap_allocations.load() - a0) / calls : 0.0);
    }
  }
  return 0;
}
