// Closed-loop simulation (compiler/sim/sim.hpp; docs/simulate.md): the input checks, the
// worker threads and the totals. The closed loop is runner.cpp, the human models human.cpp,
// run-time planning online.cpp, the script parser script.cpp, the report report.cpp and the
// figures figures.cpp (shared pieces: runner.hpp).
#include "compiler/sim/sim.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "compiler/sim/record.hpp"
#include "compiler/sim/runner.hpp"

namespace rsc {

const char* to_string(HumanModel::Kind k) {
  switch (k) {
    case HumanModel::Kind::Random: return "random";
    case HumanModel::Kind::Adversarial: return "adversarial";
    case HumanModel::Kind::Scripted: return "scripted";
  }
  return "scripted";
}

const char* to_string(SimIssue i) {
  switch (i) {
    case SimIssue::Collision: return "collision";
    case SimIssue::CostOverBound: return "cost over bound";
    case SimIssue::NotCompleted: return "task not completed";
    case SimIssue::NoWitness: return "no witness motion";
    case SimIssue::ObservationMismatch: return "observation mismatch";
    case SimIssue::Unguaranteed: return "guarantee lost within k";
    case SimIssue::UnreachableElse: return "unreachable Else pose";
    case SimIssue::PlanFailed: return "run-time planning failed";
    case SimIssue::PlannedOverBound: return "over E_p with run-time planned motions";
    case SimIssue::TickStatus: return "stalled, diverged or no progress";
  }
  return "?";
}

bool is_violation(SimIssue i) {
  switch (i) {
    case SimIssue::Collision:
    case SimIssue::CostOverBound:
    case SimIssue::NotCompleted:
    case SimIssue::NoWitness:
    case SimIssue::ObservationMismatch:
    case SimIssue::Unguaranteed:
    case SimIssue::TickStatus: return true;
    case SimIssue::UnreachableElse:
    case SimIssue::PlanFailed:
    case SimIssue::PlannedOverBound: return false;
  }
  return true;
}

std::optional<SimReport> simulate(const Scene& scene, const World& world,
                                  std::shared_ptr<const rt::StrategyTable> table, const GameSolution* solution,
                                  const SimOptions& opts, Diagnostics& diags) {
  const rt::StrategyTable& t = *table;
  const SrcLoc where{scene.path, 0, 0};
  if (t.objects.size() != scene.objects.size() || t.locations.size() != scene.locations.size() ||
      t.grasps.size() != scene.grasps.size() || t.dof != world.dof() ||
      t.else_samples.size() != world.num_positions() - world.num_locations()) {
    diags.error(where, "the strategy table does not fit the scene (objects, locations, grasps, joints or Else samples differ)",
                "simulate a table with the scene it was compiled from");
    return std::nullopt;
  }
  for (std::size_t i = 0; i < t.objects.size(); ++i)
    if (t.objects[i] != scene.objects[i].name) {
      diags.error(where, "the strategy table's object `" + t.objects[i] + "` is not the scene's `" + scene.objects[i].name + "`");
      return std::nullopt;
    }
  // The Else samples must be the ones the table was compiled for (same seed, same skipped
  // draws): the witnesses end at them.
  for (std::size_t k = 0; k < t.else_samples.size(); ++k) {
    const Eigen::Vector3d w = world.position_pose(world.num_locations() + static_cast<std::uint32_t>(k)).translation();
    const auto& x = t.else_samples[k].xyz;
    if ((w - Eigen::Vector3d(x[0], x[1], x[2])).norm() > 1e-6) {
      diags.error(where, "the strategy table's Else sample " + std::to_string(k) + " is not where the scene puts it",
                  "simulate a table with the scene (and planner seed) it was compiled from");
      return std::nullopt;
    }
  }
  if (opts.runs < 0 || opts.first_run < 0) {
    diags.error(where, "the number of runs and the first run's index must be >= 0");
    return std::nullopt;
  }
  if (const TickOptions& to = opts.tick; to.rate != 0) {
    const bool ok = std::isfinite(to.rate) && to.rate > 0 && to.rate <= 100000 && std::isfinite(to.joint_speed) &&
                    to.joint_speed > 0 && std::isfinite(to.primitive_duration) && to.primitive_duration >= 0 &&
                    std::isfinite(to.noise) && to.noise >= 0 && std::isfinite(to.joint_noise) && to.joint_noise >= 0 &&
                    std::isfinite(to.time_limit) && to.time_limit > 0 && to.time_limit * to.rate <= 1e9;
    if (!ok) {
      diags.error(where, "bad tick-mode options (rate in (0, 100000] Hz, joint speed > 0, durations, noise >= 0, time limit > 0)");
      return std::nullopt;
    }
  }
  SimReport rep;
  rep.bound = t.value;
  rep.runs.resize(static_cast<std::size_t>(opts.runs));
  const int threads = std::max(1, std::min(opts.threads, std::max(1, opts.runs)));
  auto work = [&](int w) {
    sim::Runner runner(scene, world, table, solution, opts);
    for (int i = w; i < opts.runs; i += threads) {
      SimRun& run = rep.runs[static_cast<std::size_t>(i)];
      run = runner.run(opts.first_run + i, i == 0);
      if (!may_be_recorded(run, i)) run.record.reset();
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < threads; ++w) pool.emplace_back(work, w);
    for (std::thread& th : pool) th.join();
  }
  for (const SimRun& run : rep.runs) {
    bool viol = false, unreachable = false, failed = false, over = false;
    for (const SimIssueRecord& is : run.issues) {
      viol = viol || is_violation(is.kind);
      unreachable = unreachable || is.kind == SimIssue::UnreachableElse;
      failed = failed || is.kind == SimIssue::PlanFailed;
      over = over || is.kind == SimIssue::PlannedOverBound;
    }
    rep.violations += viol ? 1 : 0;
    rep.unreachable += unreachable ? 1 : 0;
    rep.plan_failed += failed ? 1 : 0;
    rep.planned_runs += run.planned_motions > 0 ? 1 : 0;
    rep.planned_over_bound += over ? 1 : 0;
  }
  if (opts.tick.rate > 0) {  // the executive's tick times over all runs (wall clock: not in `text`)
    std::vector<std::uint32_t> ns;
    for (SimRun& run : rep.runs) {
      ns.insert(ns.end(), run.tick.tick_ns.begin(), run.tick.tick_ns.end());
      run.tick.tick_ns = {};
    }
    if (!ns.empty()) {
      std::sort(ns.begin(), ns.end());
      auto at = [&](double f) {
        return 1e-3 * ns[std::min(ns.size() - 1, static_cast<std::size_t>(std::ceil(f * static_cast<double>(ns.size()))) -
                                                     (f > 0 ? 1 : 0))];
      };
      rep.tick_p50_us = at(0.5);
      rep.tick_p99_us = at(0.99);
      rep.tick_max_us = 1e-3 * ns.back();
      rep.timing_text = "executive tick time (wall clock, not deterministic): p50 " + sim::fmt(rep.tick_p50_us, 1) +
                        " us, p99 " + sim::fmt(rep.tick_p99_us, 1) + " us, max " + sim::fmt(rep.tick_max_us, 1) +
                        " us over " + std::to_string(ns.size()) + " ticks\n";
    }
  }
  rep.text = sim::report_text(scene, t, opts, rep);
  if (opts.record_runs > 0) rep.runs_json = runs_json(scene, world, t, opts, rep);
  rep.scene_svg = sim::scene_svg(scene, world, rep.runs.empty() ? nullptr : &rep.runs.front());
  const char* human = to_string(opts.human.kind);
  rep.cost_svg = sim::cost_svg(rep, scene.name + ": cost per run, " + human + " human, " + std::to_string(opts.runs) +
                                   " runs, seed " + std::to_string(opts.seed));
  return rep;
}

}  // namespace rsc
