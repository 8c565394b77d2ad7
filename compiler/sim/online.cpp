// Run-time motion planning of `rsc simulate` (compiler/sim/runner.hpp; paper Sec. V-B;
// docs/simulate.md "Run-time planned motions"): the simulator plans through the planning
// library a controller links (rsc/planning.hpp, built here from its static core
// rsc_planning_core), exactly what the executive's NeedsPlanning decisions ask for, and
// checks the witnesses of Ok decisions with the library's Planner::check. The world side
// (pre-grasps at observed poses, the GRASP primitive there, the seeded static roadmaps,
// culprits) is compiler/motion/online_world.hpp, the library's one copy.
#include "compiler/sim/runner.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/motion/online_world.hpp"
#include "rsc/planning_core.hpp"

namespace rsc::sim {

std::unique_ptr<planning::Planner> Runner::make_planner(const Scene& scene, const World& world,
                                                        std::shared_ptr<const rt::StrategyTable> table,
                                                        const SimOptions& opts) {
  planning::PlannerOptions po;
  po.milestones = opts.online_milestones;
  po.seed = opts.seed;  // the roadmaps depend on the simulation seed and the attachment only
  // As a controller with this perception error would: a pre-grasp planned at run time
  // clears its object wherever it may stand (the largest horizontal error of the noise).
  po.pose_uncertainty = std::sqrt(2.0) * opts.tick.noise;
  return planning_core::Access::over(scene, world, std::move(table), po);
}

rt::ObserveResult Runner::observe_world() {
  const rt::ContinuousObs obs = observation();
  if (rt_target_ && w_.held < 0) {
    const RuntimeTarget& rt = *rt_target_;
    std::optional<rt::AbstractState> v = ex_.classify(obs, nullptr);
    if (v && (v->ee.kind == rt::EeKind::Else || v->ee.kind == rt::EeKind::Hover) && max_norm(w_.q, rt.q) <= t_.joint_tolerance) {
      // The hand is at the run-time pre-grasp of an object at an off-sample Else pose, which γ
      // cannot know: AT that object while it is still there, else hovering "at an Else sample"
      // (a human moved it away from under the hand), as the game has it.
      if (v->loc[static_cast<std::size_t>(rt.object)] == L_ && same_pose(w_.frame[static_cast<std::size_t>(rt.object)], rt.frame))
        return ex_.observe_continuous(obs, rt::Ee::at(static_cast<std::uint32_t>(rt.object), static_cast<std::uint32_t>(rt.grasp)));
      return ex_.observe_continuous(obs, rt::Ee::hover(L_, static_cast<std::uint32_t>(rt.grasp)));
    }
  }
  return ex_.observe_continuous(obs);
}

motion::ObservedObjects Runner::observed_objects() const {
  motion::ObservedObjects o;
  o.frame = w_.frame;
  o.held = w_.held;
  o.grasp = w_.grasp;
  return o;
}

std::string Runner::culprit(const double* a, const double* b) {
  std::string who = motion::culprit(world_, *checker_, observed_objects(), a, b, scene_.planner.resolution);
  set_world_objects(-1);
  return who;
}

bool Runner::grasp_primitive_ok(int i, int g, std::string& why) {
  const bool ok = motion::approach_ok(world_, *checker_, observed_objects(), i, g, w_.q, why);
  set_world_objects(-1);
  return ok;
}

bool Runner::any_off_sample() const {
  for (int j = 0; j < n_; ++j)
    if (j != w_.held && position_of(w_.frame[static_cast<std::size_t>(j)]) < 0) return true;
  return false;
}

std::string Runner::blocked_off_sample(std::span<const std::vector<double>> path) {
  if (!planner_ || !any_off_sample()) return {};
  const planning::MotionCheck c = planner_->check(path, observation());
  if (c.status != planning::PlanStatus::PathCollides || c.static_world || c.objects.empty()) return {};
  std::string who;
  for (std::uint32_t j : c.objects) {
    if (position_of(w_.frame[j]) >= 0) return {};  // an object on a sample or a location: executed, reported
    who += (who.empty() ? "" : ", ") + scene_.objects[j].name + " at " + where(static_cast<int>(j));
  }
  return who;
}

bool Runner::follow_planned(const planning::PlanResult& r, const std::string& what, const std::string& reason,
                            int target_object, int target_grasp) {
  note_planned(r, what, reason, target_object, target_grasp);
  rec_.planned(reason);
  return follow(r.path, what + " [run-time planned: " + reason + "]");
}

void Runner::note_planned(const planning::PlanResult& r, const std::string& what, const std::string& reason,
                          int target_object, int target_grasp) {
  PlannedMotion pm;
  pm.action = what;
  pm.reason = reason;
  pm.path = r.path;
  pm.cost = r.cost;
  for (int j = 0; j < n_; ++j)
    if (j != w_.held)
      pm.objects.emplace_back(j, world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
  if (w_.held >= 0) pm.held_shape = world_.object_shape(w_.held), pm.held_grasp = w_.grasp;
  pm.target_object = target_object;
  pm.target_grasp = target_grasp;
  if (target_object >= 0) pm.target_frame = w_.frame[static_cast<std::size_t>(target_object)];
  ++run_.planned_motions;
  run_.planned.push_back(std::move(pm));
}

bool Runner::plan_failed(const rt::Decision& d, const planning::PlanResult& r) {
  const int i = static_cast<int>(d.action.object);
  if (r.status == planning::PlanStatus::NoIk || r.status == planning::PlanStatus::ApproachCollides) {
    issue(SimIssue::UnreachableElse, d.name + ": " + scene_.objects[d.action.object].name + " is at " + where(i) +
                                         ", where " + scene_.grasps[d.action.grasp].name +
                                         " is infeasible (planning library: " + r.reason + ")");
  } else {
    issue(SimIssue::PlanFailed, d.name + ": run-time planning failed (planning library, " +
                                    planning::to_string(r.status) + "): " + r.reason);
  }
  return false;
}

}  // namespace rsc::sim
