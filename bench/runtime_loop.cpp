// Prints, per strategy table, the latency (p50 / p99 / max) and the heap allocations per
// call of the controller's cycle with DEFAULT ExecutiveOptions (docs/runtime.md "Real
// time"), in a 1 kHz loop of Executive::tick (C++) and rsc_exec_tick (C):
//   rest      the arm at home, the objects still, seen with ±2 mm noise (the same decision);
//   play      the nominal play at 1 kHz: the arm follows every witness motion at 1 rad/s,
//             grab / drop approach, close / open and retreat (tests/runtime/tick_cell.hpp);
//             every tick timed, confirmations and new decisions included;
//   off-table the arm 0.3 rad off home at rest: a state no row has (the nearest-row path);
// and the legacy at-rest cycle observe_continuous + next. Allocations are counted by a
// replaced global operator new (tests/support/alloc_counter.hpp) around the timed calls only.
// Usage: bench_runtime TABLE.rstrat... [--seconds S]   (S of simulated time per play, 120)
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
#include "tests/runtime/tick_cell.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {
using Clock = std::chrono::steady_clock;
using namespace rsc::rt;

struct Figures {
  std::vector<double> ns;
  long allocs = 0;
  void add(Clock::time_point a, Clock::time_point b) { ns.push_back(std::chrono::duration<double, std::nano>(b - a).count()); }
};

void print(const char* table, const char* api, const char* what, Figures& f, const std::string& note = "") {
  if (f.ns.empty()) return;
  std::sort(f.ns.begin(), f.ns.end());
  std::printf("%-8s %-4s %-10s %9zu %9.0f %9.0f %10.0f %8.3f  %s\n", table, api, what, f.ns.size(), f.ns[f.ns.size() / 2],
              f.ns[f.ns.size() * 99 / 100], f.ns.back(), static_cast<double>(f.allocs) / static_cast<double>(f.ns.size()),
              note.c_str());
}

void to_c(const ContinuousObs& o, std::vector<double>& poses) {
  poses.resize(7 * o.objects.size());
  for (std::size_t i = 0; i < o.objects.size(); ++i) {
    std::copy(o.objects[i].xyz.begin(), o.objects[i].xyz.end(), &poses[7 * i]);
    std::copy(o.objects[i].quat.begin(), o.objects[i].quat.end(), &poses[7 * i + 3]);
  }
}

// n noisy observations of the still cell (±2 mm per axis), the arm at `q`.
std::vector<ContinuousObs> noisy(const StrategyTable& t, const std::vector<double>& q, int n) {
  rsc::rt::tick::Cell c(t);
  c.q = q;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.002, 0.002);
  std::vector<ContinuousObs> v(static_cast<std::size_t>(n), c.obs());
  for (auto& o : v)
    for (auto& p : o.objects)
      for (double& x : p.xyz) x += u(rng);
  return v;
}

// At rest: C++ tick, C tick, C++ observe + next.
void at_rest(const StrategyTable& t, const std::vector<double>& q, int cycles, const char* what) {
  const std::vector<ContinuousObs> obs = noisy(t, q, 64);
  {
    Executive ex(t);
    Figures f;
    f.ns.reserve(static_cast<std::size_t>(cycles));
    DecisionStatus status = ex.tick(obs[0], 0.0).status;
    int changed = 0;
    const long a0 = rsc::support::heap_allocations.load();
    for (int i = 1; i < cycles; ++i) {
      const auto c0 = Clock::now();
      const Decision& d = ex.tick(obs[static_cast<std::size_t>(i) % obs.size()], 1e-3 * i);
      const auto c1 = Clock::now();
      f.add(c0, c1);
      changed += d.status != status ? 1 : 0;
    }
    f.allocs = rsc::support::heap_allocations.load() - a0;
    print(t.scene.c_str(), "C++", what, f, std::string("status ") + to_string(status) + (changed ? " (changed!)" : ""));
  }
  {
    const std::string bytes = write_table(t);
    rsc_table* ct = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
    rsc_exec* ce = rsc_exec_create(ct, nullptr);
    std::vector<std::vector<double>> poses(obs.size());
    for (std::size_t k = 0; k < obs.size(); ++k) to_c(obs[k], poses[k]);
    rsc_decision d = RSC_DECISION_INIT;
    const std::size_t n = t.objects.size();
    Figures f;
    f.ns.reserve(static_cast<std::size_t>(cycles));
    rsc_exec_tick(ce, poses[0].data(), n, q.data(), t.dof, -1, -1, 0.0, &d);
    const long a0 = rsc::support::heap_allocations.load();
    for (int i = 1; i < cycles; ++i) {
      const auto c0 = Clock::now();
      rsc_exec_tick(ce, poses[static_cast<std::size_t>(i) % poses.size()].data(), n, q.data(), t.dof, -1, -1, 1e-3 * i, &d);
      const auto c1 = Clock::now();
      f.add(c0, c1);
    }
    f.allocs = rsc::support::heap_allocations.load() - a0;
    print(t.scene.c_str(), "C", what, f, std::string("status ") + rsc_status_string(d.status));
    rsc_exec_free(ce);
    rsc_table_free(ct);
  }
  {
    Executive ex(t);
    Figures f;
    f.ns.reserve(static_cast<std::size_t>(cycles));
    (void)ex.observe_continuous(obs[0]);
    (void)ex.next();
    const long a0 = rsc::support::heap_allocations.load();
    DecisionStatus last = DecisionStatus::Ok;
    for (int i = 1; i < cycles; ++i) {
      const auto c0 = Clock::now();
      (void)ex.observe_continuous(obs[static_cast<std::size_t>(i) % obs.size()]);
      last = ex.next().status;
      const auto c1 = Clock::now();
      f.add(c0, c1);
    }
    f.allocs = rsc::support::heap_allocations.load() - a0;
    print(t.scene.c_str(), "C++", "obs+next", f, std::string("status ") + to_string(last) + " (call counting: see docs)");
  }
}

// The nominal play at 1 kHz through tick (C++ or C).
void play(const StrategyTable& t, double seconds, bool c_api) {
  rsc::rt::tick::Cell cell(t);
  Executive ex(t);
  const std::string bytes = write_table(t);
  rsc_table* ct = c_api ? rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr) : nullptr;
  rsc_exec* ce = c_api ? rsc_exec_create(ct, nullptr) : nullptr;
  ContinuousObs o;
  cell.observe_into(o);
  std::vector<double> poses;
  to_c(o, poses);
  rsc_decision cd = RSC_DECISION_INIT;
  Figures f;
  f.ns.reserve(static_cast<std::size_t>(seconds * 1000) + 1);
  int actions = 0, executing = 0, other = 0;
  bool done = false;
  std::string stop;
  for (int k = 0; k * 1e-3 < seconds && !done; ++k) {
    cell.observe_into(o);
    if (c_api) to_c(o, poses);  // sizes fixed: no allocation
    const long a0 = rsc::support::heap_allocations.load();
    const auto c0 = Clock::now();
    DecisionStatus status;
    bool confirmed;
    const Decision* dp = nullptr;
    if (c_api) {
      rsc_exec_tick(ce, poses.data(), t.objects.size(), o.joints.data(), t.dof, o.held_object, o.held_grasp, 1e-3 * k, &cd);
      status = static_cast<DecisionStatus>(cd.status);
      confirmed = cd.confirmed != 0;
    } else {
      dp = &ex.tick(o, 1e-3 * k);
      status = dp->status;
      confirmed = dp->confirmed;
    }
    const auto c1 = Clock::now();
    f.allocs += rsc::support::heap_allocations.load() - a0;
    f.add(c0, c1);
    if (status == DecisionStatus::Done) {
      done = true;
    } else if (status == DecisionStatus::Executing) {
      ++executing;
    } else if ((status == DecisionStatus::Ok || status == DecisionStatus::NotGuaranteed) && (actions == 0 || confirmed)) {
      ++actions;
      if (!c_api) {
        cell.start(*dp);
      } else {
        Decision d;
        d.action = {static_cast<ActionKind>(cd.action_kind), cd.object, cd.grasp, cd.location};
        d.motion = cd.path >= 0 ? std::span<const std::vector<double>>(t.paths[static_cast<std::size_t>(cd.path)].waypoints)
                                : std::span<const std::vector<double>>();
        cell.start(d);
      }
    } else if (status != DecisionStatus::Ok && status != DecisionStatus::NotGuaranteed) {
      ++other;
      if (stop.empty()) stop = to_string(status) + std::string(": ") + (c_api ? cd.reason : dp->reason.c_str());
      if (status != DecisionStatus::ObservationRefused) break;
    }
    cell.step(1e-3);
  }
  char note[256];
  std::snprintf(note, sizeof note, "%s after %d actions, %.1f s%s%s", done ? "done" : "NOT done", actions,
                static_cast<double>(f.ns.size()) * 1e-3, stop.empty() ? "" : "; stopped: ", stop.substr(0, 120).c_str());
  print(t.scene.c_str(), c_api ? "C" : "C++", "play", f, note);
  rsc_exec_free(ce);
  rsc_table_free(ct);
}
}  // namespace

int main(int argc, char** argv) {
  double seconds = 120;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--seconds") == 0 && a + 1 < argc) seconds = std::max(1.0, std::atof(argv[++a]));
    else files.emplace_back(argv[a]);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: bench_runtime TABLE.rstrat... [--seconds S]\n");
    return 2;
  }
  std::printf("runtime %s, default ExecutiveOptions, 1 kHz ticks\n", rsc_version());
  std::printf("%-8s %-4s %-10s %9s %9s %9s %10s %8s\n", "table", "api", "loop", "ticks", "p50 ns", "p99 ns", "max ns",
              "allocs");
  for (const std::string& file : files) {
    LoadResult lr = load_table_file(file);
    if (!lr.ok()) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), lr.message.c_str());
      return 1;
    }
    const StrategyTable& t = lr.table;
    if (t.dof == 0 || t.else_samples.empty()) {
      std::fprintf(stderr, "%s: no geometry\n", file.c_str());
      return 1;
    }
    const int cycles = static_cast<int>(seconds * 1000);
    at_rest(t, t.home, cycles, "rest");
    play(t, seconds, false);
    play(t, seconds, true);
    std::vector<double> off = t.home;
    off[0] += 0.3;
    at_rest(t, off, cycles, "off-table");
  }
  return 0;
}
