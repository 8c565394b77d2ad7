// The report text of `rsc simulate` (compiler/sim/runner.hpp; docs/simulate.md "The report").
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "compiler/sim/runner.hpp"

namespace rsc::sim {

namespace {

std::string human_text(const SimOptions& o, std::uint32_t k) {
  switch (o.human.kind) {
    case HumanModel::Kind::Random:
      return "random (before each robot action, with probability " + fmt(o.human.move_probability, 2) +
             ", one uniformly random move; at most k = " + std::to_string(k) + " per run)";
    case HumanModel::Kind::Adversarial:
      return "adversarial (the game's spoiling strategy; at most k = " + std::to_string(k) + " per run)";
    case HumanModel::Kind::Scripted:
      return "scripted (" + std::to_string(o.human.script.size()) + " lines, k = " + std::to_string(k) + " not enforced)";
  }
  return "?";
}

std::string play_text(const SimRun& run) {
  std::string s;
  for (const SimEvent& e : run.play) {
    const char* tag = e.kind == SimEvent::Kind::Human ? "" : e.kind == SimEvent::Kind::Robot ? "robot " : "note: ";
    s += std::string("      ") + tag + e.text + "\n";
  }
  return s;
}

}  // namespace

std::string report_text(const Scene& scene, const rt::StrategyTable& t, const SimOptions& o, const SimReport& rep) {
  std::ostringstream r;
  const std::size_t n = rep.runs.size();
  std::size_t completed = 0, lost = 0, actions_max = 0, planned_completed = 0, motions = 0;
  double cmean = 0, cworst = 0, hmean = 0, amean = 0, pworst = 0, pmean = 0;
  int hmax = 0;
  std::map<SimIssue, int> by_kind;
  for (const SimRun& run : rep.runs) {
    completed += run.completed ? 1 : 0;
    lost += run.guarantee_lost ? 1 : 0;
    motions += static_cast<std::size_t>(run.planned_motions);
    if (run.completed && run.planned_motions > 0) ++planned_completed, pmean += run.cost, pworst = std::max(pworst, run.cost);
    else if (run.completed) cmean += run.cost, cworst = std::max(cworst, run.cost);
    hmean += run.human_moves;
    hmax = std::max(hmax, run.human_moves);
    amean += run.robot_actions;
    actions_max = std::max(actions_max, static_cast<std::size_t>(run.robot_actions));
    for (const SimIssueRecord& is : run.issues) ++by_kind[is.kind];
  }
  const std::size_t plain = completed - planned_completed;
  if (plain) cmean /= static_cast<double>(plain);
  if (planned_completed) pmean /= static_cast<double>(planned_completed);
  if (n) hmean /= static_cast<double>(n), amean /= static_cast<double>(n);
  r << "rsc simulate report\n";
  r << "scene: " << scene.name << "\n";
  r << "strategy: E_p = " << fmt(t.value) << ", E = " << fmt(t.budget) << ", k = " << t.human_moves << ", algorithm "
    << t.algorithm << ", " << t.rows.size() << " rows\n";
  r << "human: " << human_text(o, t.human_moves) << "\n";
  r << "runs: " << n;
  if (o.first_run > 0 && n == 1) r << " (run " << o.first_run + 1 << ")";
  else if (o.first_run > 0) r << " (runs " << o.first_run + 1 << " to " << o.first_run + n << ")";
  r << " (seed " << o.seed << ", at most " << o.max_steps << " robot actions each)\n";
  r << "completed: " << completed << " / " << n << "\n";
  if (plain) {
    r << "cost per completed run without run-time planned motions: mean " << fmt(cmean) << ", worst " << fmt(cworst)
      << " vs E_p " << fmt(t.value);
    if (t.value > 0 && std::isfinite(t.value)) r << " (worst = " << fmt(100 * cworst / t.value, 1) << "% of E_p)";
    r << "\n";
  } else {
    r << "cost per completed run without run-time planned motions: no such run (E_p " << fmt(t.value) << ")\n";
  }
  r << "runs with run-time planned motions (paper Sec. V-B; E_p holds for the Else samples only, docs/simulate.md): "
    << rep.planned_runs << " (" << motions << " motions), of which over E_p: " << rep.planned_over_bound;
  if (planned_completed)
    r << "; completed " << planned_completed << ", cost mean " << fmt(pmean) << ", worst " << fmt(pworst) << " vs E_p "
      << fmt(t.value);
  r << "\n";
  r << "human moves per run: mean " << fmt(hmean, 2) << ", max " << hmax << "\n";
  r << "robot actions per run: mean " << fmt(amean, 2) << ", max " << actions_max << "\n";
  if (o.tick.rate > 0) {  // tick mode (docs/simulate.md "Tick mode"); the tick times are SimReport::timing_text
    const TickOptions& to = o.tick;
    long ticks = 0, ticks_max = 0, stalled = 0, diverged = 0, no_progress = 0;
    int mid = 0, replaced = 0, at_gripper = 0, between = 0, replaced_gripper = 0;
    double secs_max = 0;
    std::array<long, 11> by{};
    for (const SimRun& run : rep.runs) {
      ticks += run.tick.ticks;
      ticks_max = std::max(ticks_max, run.tick.ticks);
      secs_max = std::max(secs_max, run.tick.seconds);
      stalled += run.tick.stalled, diverged += run.tick.diverged, no_progress += run.tick.no_progress;
      mid += run.tick.human_mid_motion, replaced += run.tick.replaced;
      at_gripper += run.tick.human_at_gripper, between += run.tick.human_between;
      replaced_gripper += run.tick.replaced_at_gripper;
      for (std::size_t s = 0; s < by.size(); ++s) by[s] += run.tick.by_status[s];
    }
    r << "tick mode: " << fmt(to.rate, 1) << " Hz, joint speed " << fmt(to.joint_speed, 2) << " rad/s (max-norm), grab / drop "
      << fmt(to.primitive_duration, 2) << " s, noise +-" << fmt(1e3 * to.noise, 1) << " mm uniform on object positions and +-"
      << fmt(1e3 * to.joint_noise, 1) << " mrad on joints, time limit " << fmt(to.time_limit, 1) << " s, human moves "
      << (to.human_mid_motion ? "at a random cycle of an action's motion" : "at an action's first cycle") << "\n";
    r << "ticks: " << ticks << " (per run: mean " << fmt(n ? static_cast<double>(ticks) / static_cast<double>(n) : 0.0, 1)
      << ", max " << ticks_max << "; longest run " << fmt(secs_max, 2) << " s)\n";
    r << "ticks by status:";
    bool first = true;
    for (std::size_t s = 0; s < by.size(); ++s) {
      if (by[s] == 0) continue;
      r << (first ? " " : ", ") << rt::to_string(static_cast<rt::DecisionStatus>(s)) << " " << by[s];
      first = false;
    }
    r << "\n";
    r << "while the arm followed its motion: Stalled " << stalled << ", Diverged " << diverged << ", NoProgress "
      << no_progress << "\n";
    long connects = 0, zero = 0;
    for (const SimRun& run : rep.runs) connects += run.tick.gripper_connects, zero += run.tick.zero_motions;
    r << "human moves: " << mid + at_gripper + between << " (" << mid << " while the arm was on its way, " << at_gripper
      << " with a grab / drop at its pre-grasp before the gripper acted, " << between
      << " with no action under way)\n";
    r << "actions replaced before confirmation: " << replaced << " (" << replaced - replaced_gripper
      << " motions part-way, " << replaced_gripper << " grabs / drops before the gripper acted)"
      << "; grabs / drops decided away from their pre-grasp (a planned Connect there first): " << connects
      << "; one-waypoint motions to where the arm was: " << zero << "\n";
  }
  if (lost) r << "runs where the executive said not guaranteed: " << lost << "\n";
  r << "unreachable Else poses (the strategy's grasp infeasible at an object's actual Else pose; not a violation): "
    << rep.unreachable << " runs\n";
  r << "run-time planning failed (no collision-free path found; not a violation): " << rep.plan_failed << " runs\n";
  r << "issues by kind:";
  for (SimIssue k : {SimIssue::Collision, SimIssue::CostOverBound, SimIssue::NotCompleted, SimIssue::NoWitness,
                     SimIssue::ObservationMismatch, SimIssue::Unguaranteed, SimIssue::UnreachableElse, SimIssue::PlanFailed,
                     SimIssue::PlannedOverBound, SimIssue::TickStatus})
    if (k != SimIssue::TickStatus || o.tick.rate > 0)  // a kind of the tick mode only
      r << (k == SimIssue::Collision ? " " : ", ") << to_string(k) << " " << by_kind[k];
  r << "\n";
  r << "summary: " << n << " runs, " << completed << " completed, worst cost " << (plain ? fmt(cworst) : "-") << " vs E_p "
    << fmt(t.value) << ", runs with run-time planned motions: " << rep.planned_runs << " (worst cost "
    << (planned_completed ? fmt(pworst) : "-") << ", over E_p: " << rep.planned_over_bound << "), unreachable Else: " << rep.unreachable << ", planning failed: " << rep.plan_failed
    << ", violations: " << rep.violations << "\n";
  int shown = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const SimRun& run = rep.runs[i];
    bool viol = false;
    for (const SimIssueRecord& is : run.issues) viol = viol || is_violation(is.kind);
    if (!viol) continue;
    if (shown++ >= o.max_violations_shown) continue;
    r << "violation in run " << (o.first_run + i + 1) << ":\n";
    for (const SimIssueRecord& is : run.issues)
      if (is_violation(is.kind)) r << "    " << to_string(is.kind) << ": " << is.detail << "\n";
    r << "    play:\n" << play_text(run);
  }
  if (shown > o.max_violations_shown)
    r << "(" << (shown - o.max_violations_shown) << " more runs with violations not shown)\n";
  if (!rep.runs.empty()) r << "play of run " << (o.first_run + 1) << ":\n" << play_text(rep.runs.front());
  for (SimIssue k : {SimIssue::UnreachableElse, SimIssue::PlanFailed, SimIssue::PlannedOverBound}) {
    int shown_k = 0;
    for (std::size_t i = 0; i < n && shown_k < 3; ++i)
      for (const SimIssueRecord& is : rep.runs[i].issues)
        if (is.kind == k) {
          if (shown_k++ == 0) r << to_string(k) << " (examples):\n";
          r << "  run " << (o.first_run + i + 1) << ": " << is.detail << "\n";
          break;
        }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!rep.runs[i].planned.empty()) {
      r << "first run with run-time planned motions: run " << (o.first_run + i + 1) << "\n";
      for (const PlannedMotion& pm : rep.runs[i].planned)
        r << "  " << pm.action << ": " << pm.reason << ", " << pm.path.size() << " waypoints, cost " << fmt(pm.cost) << "\n";
      r << "    play:\n" << play_text(rep.runs[i]);
      break;
    }
  return r.str();
}

}  // namespace rsc::sim
