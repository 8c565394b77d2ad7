// The closed loop of `rsc simulate` (compiler/sim/runner.hpp; docs/simulate.md): the world
// the robot acts in, the executive's decisions executed along their witness motions with
// every segment collision-checked against the actual objects, the cost measured, and the
// checks of a run's outcome.
#include "compiler/sim/runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lang/text.hpp"
#include "rsc/planning_core.hpp"

namespace rsc::sim {

std::string fmt(double v, int prec) {
  std::string s = format_fixed(v, prec);
  if (s == "-0.000" || s == "-0.00" || s == "-0.0") s = s.substr(1);
  return s;
}

rt::ObjPose obj_pose(const Eigen::Isometry3d& t) { return planning_core::pose_of(t); }

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  if ((a.translation() - b.translation()).norm() > kExact) return false;
  const Eigen::AngleAxisd d(a.rotation().transpose() * b.rotation());
  return std::fabs(d.angle()) <= kExact;
}

double max_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double d = a.size() == b.size() ? 0 : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

std::string xy_text(const Eigen::Isometry3d& t) {
  return "(" + fmt(t.translation().x()) + ", " + fmt(t.translation().y()) + ")";
}

Runner::Runner(const Scene& scene, const World& world, std::shared_ptr<const rt::StrategyTable> table,
               const GameSolution* sol, const SimOptions& opts)
    : scene_(scene), world_(world), t_(*table), ex_(table), oracle_(ex_, sol), opts_(opts),
      checker_(world.make_checker()), metric_(motion::CostMetric::from(scene.costs)),
      planner_(make_planner(scene, world, table, opts)), rec_(scene, world) {
  L_ = world.num_locations();
  P_ = world.num_positions();
  n_ = static_cast<int>(scene.objects.size());
}

bool Runner::observe(const std::string& after) {
  rt::ObserveResult r = observe_world();
  if (!r.ok) {
    issue(SimIssue::ObservationMismatch, "the executive refused the observation after " + after + ": " + r.error);
    return false;
  }
  return true;
}

bool Runner::follow(const std::vector<std::vector<double>>& path, const std::string& what) {
  set_world_objects(-1);
  const double res = scene_.planner.resolution;
  std::vector<std::array<double, 3>> trace;
  auto tcp = [&](const double* q) {
    const Eigen::Vector3d p = world_.fk(q).translation();
    trace.push_back({p.x(), p.y(), p.z()});
  };
  double cost = 0;
  bool collided = false;
  std::optional<RecordedCollision> where_hit;
  if (keep_trace_ && !path.empty()) tcp(path.front().data());
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double* a = path[k].data();
    const double* b = path[k + 1].data();
    cost += metric_(a, b, static_cast<std::uint32_t>(world_.dof()));
    if (!collided && !checker_->motion_valid(a, b, res)) {
      collided = true;
      where_hit = rec_.find_collision(*checker_, a, b, res, static_cast<int>(k), w_.held);
      issue(SimIssue::Collision, what + ": segment " + std::to_string(k + 1) + " of " + std::to_string(path.size() - 1) +
                                     " collides with " + culprit(a, b));
    }
    if (keep_trace_) {
      double span = 0;
      for (std::size_t j = 0; j < path[k].size(); ++j) span = std::max(span, std::fabs(b[j] - a[j]));
      const int pieces = std::max(1, static_cast<int>(std::ceil(span / 0.05)));
      Config qi(path[k].size());
      for (int s = 1; s <= pieces; ++s) {
        const double u = static_cast<double>(s) / pieces;
        for (std::size_t j = 0; j < qi.size(); ++j) qi[j] = a[j] + u * (b[j] - a[j]);
        tcp(qi.data());
      }
    }
  }
  if (path.size() == 1 && !checker_->valid(path.front())) {
    where_hit = rec_.find_collision(*checker_, path.front().data(), path.front().data(), res, 0, w_.held);
    collided = true;
    issue(SimIssue::Collision, what + ": the configuration collides");
  }
  if (!path.empty()) w_.q = path.back();
  if (w_.held >= 0) w_.frame[static_cast<std::size_t>(w_.held)] = held_frame(w_.q, w_.held, w_.grasp);
  run_.cost += cost;
  if (keep_trace_ && trace.size() > 1) run_.tcp_trace.push_back(std::move(trace));
  event(SimEvent::Kind::Robot, what + " cost " + fmt(cost) + " (total " + fmt(run_.cost) + ")");
  rec_.motion(what, path, w_.held, w_.grasp, cost, run_.cost, std::move(where_hit));
  return true;
}


bool Runner::unplannable(const rt::Decision& d) {
  if (!planner_) {
    issue(SimIssue::PlanFailed, d.name + ": " + d.reason + "; the planning library refused the table");
    return true;
  }
  // A request the world does not explain means the table lacks a witness: a Target with the
  // table's own target configuration (no witness of the row ends there), or a Connect from
  // joints exactly at a configuration of the table (none starts there).
  bool at_table_config = max_norm(w_.q, t_.home) <= kExact;
  for (const rt::GraspConfig& c : t_.grasp_configs) at_table_config = at_table_config || max_norm(w_.q, c.q) <= kExact;
  if ((d.plan.kind == rt::PlanKind::Target && !d.plan.target.empty()) ||
      (d.plan.kind == rt::PlanKind::Connect && at_table_config)) {
    issue(SimIssue::NoWitness, d.name + ": the table has no witness motion for it (executive: " + d.reason + ")");
    return true;
  }
  return false;
}

bool Runner::execute(const rt::Decision& d) {
  const rt::Action& a = d.action;
  const int i = static_cast<int>(a.object);
  const std::string name = scene_.objects[a.object].name;
  switch (a.kind) {
    case rt::ActionKind::Transit:
    case rt::ActionKind::Transfer: {
      // As a controller: an Ok decision's motion is the executive's witness (chosen by both
      // ends, docs/runtime.md "Motions"); NeedsPlanning asks the planning library for
      // exactly what `d.plan` says (rsc/planning.hpp) and follows its path.
      if (d.status == rt::DecisionStatus::NeedsPlanning) {
        if (unplannable(d)) return false;
        const planning::PlanResult r = planner_->plan(d, observation());
        if (!r.ok()) return plan_failed(d, r);
        // Target without a table configuration: the pre-grasp at the object's observed pose
        // (the hand stands there after the transit: observe_world extends γ by it).
        const bool runtime_target = d.plan.kind == rt::PlanKind::Target && d.plan.target.empty();
        std::string reason = d.reason.substr(0, d.reason.find("; "));
        if (runtime_target && position_of(w_.frame[a.object]) < 0)
          reason = name + " is at an off-sample Else pose " + xy_text(w_.frame[a.object]);
        if (!follow_planned(r, d.name, reason, runtime_target ? i : -1, runtime_target ? static_cast<int>(a.grasp) : -1))
          return false;
        if (runtime_target) rt_target_ = RuntimeTarget{i, static_cast<int>(a.grasp), w_.frame[a.object], r.target};
        else rt_target_.reset();
        return true;
      }
      rt_target_.reset();
      if (d.motion.empty()) {
        issue(SimIssue::NoWitness, d.name + ": the decision (status " + rt::to_string(d.status) + ") has no motion");
        return false;
      }
      // The executive accepts a witness starting within joint_tolerance of the joints: the
      // arm goes there first (a segment checked like the others).
      std::vector<std::vector<double>> path(d.motion.begin(), d.motion.end());
      if (max_norm(path.front(), w_.q) > kExact) path.insert(path.begin(), w_.q);
      // A witness assumes the objects in Else stand at the samples; one that only objects at
      // other Else poses block (Planner::check) is replaced by a run-time plan to its end (a
      // collision with anything else is executed and reported).
      const std::string blockers = blocked_off_sample(path);
      if (blockers.empty()) return follow(path, d.name);
      const planning::PlanResult r = planner_->plan_to(path.back(), observation());
      if (!r.ok()) {
        issue(SimIssue::PlanFailed, d.name + ": the witness is blocked by " + blockers + "; run-time planning failed (" +
                                        planning::to_string(r.status) + "): " + r.reason);
        return false;
      }
      return follow_planned(r, d.name, "the witness is blocked by " + blockers, -1, -1);
    }
    case rt::ActionKind::Grab: {
      const int p = position_of(w_.frame[a.object]);
      if (p < 0) {
        // At an off-sample Else pose: the hand must be at the run-time pre-grasp of it (or at
        // the canonical pre-grasp of the Else sample it stands near, within the executive's
        // grasp_position_tolerance plus the perception error: else_capture()), and the
        // primitive feasible from there at the object's actual pose (another object may
        // have been put next to it).
        const RuntimeTarget* rtt = runtime_target(i, static_cast<int>(a.grasp));
        const bool at_runtime = rtt && max_norm(rtt->q, w_.q) <= kExact;
        bool at_sample = false;
        for (std::uint32_t pp = L_; pp < P_ && !at_runtime && !at_sample; ++pp) {
          const std::vector<double>* cfg = grasp_config(pp, a.grasp, a.object);
          at_sample = cfg && max_norm(*cfg, w_.q) <= kExact &&
                      (world_.position_pose(pp).translation() - w_.frame[a.object].translation()).norm() <=
                          else_capture();
        }
        if (!at_runtime && !at_sample) {
          issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-grasp of " + name + " at " + where(i));
          return false;
        }
        std::string why;
        if (!grasp_primitive_ok(i, static_cast<int>(a.grasp), why)) {
          issue(SimIssue::UnreachableElse, d.name + ": " + name + " at " + where(i) + ": " + why);
          return false;
        }
      } else {
        const std::vector<double>* cfg = grasp_config(static_cast<std::uint32_t>(p), a.grasp, a.object);
        if (!cfg || max_norm(*cfg, w_.q) > kExact) {
          issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-grasp of " + name + " at " + where(i));
          return false;
        }
      }
      rt_target_.reset();
      w_.held = i;
      w_.grasp = static_cast<int>(a.grasp);
      w_.frame[a.object] = held_frame(w_.q, i, w_.grasp);
      run_.cost += scene_.costs.grasp;
      event(SimEvent::Kind::Robot, d.name + " cost " + fmt(scene_.costs.grasp) + " (total " + fmt(run_.cost) + ")");
      rec_.primitive(d.name, i, w_.grasp, w_.frame[a.object], scene_.costs.grasp, run_.cost);
      return true;
    }
    case rt::ActionKind::Drop: {
      const std::vector<double>* cfg = grasp_config(a.location, a.grasp, a.object);
      if (w_.held != i || !cfg || max_norm(*cfg, w_.q) > kExact) {
        issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-place of " + scene_.locations[a.location].name +
                                       " holding " + name);
        return false;
      }
      w_.frame[a.object] = world_.position_pose(a.location);
      w_.held = -1;
      w_.grasp = -1;
      run_.cost += scene_.costs.place;
      event(SimEvent::Kind::Robot, d.name + " cost " + fmt(scene_.costs.place) + " (total " + fmt(run_.cost) + ")");
      rec_.primitive(d.name, i, static_cast<int>(a.grasp), w_.frame[a.object], scene_.costs.place, run_.cost);
      return true;
    }
  }
  return false;
}

void Runner::start_run(int index, bool keep_trace) {
  run_ = SimRun{};
  keep_trace_ = keep_trace;
  rng_.s = opts_.seed ^ (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(index) + 1));
  rng_.next();
  // The initial world: objects at their locations (or their Else pose, else the first free
  // Else sample), the hand empty at home.
  w_ = WorldState{};
  rt_target_.reset();
  w_.q = world_.home();
  w_.frame.assign(static_cast<std::size_t>(n_), Eigen::Isometry3d::Identity());
  for (int i = 0; i < n_; ++i) {
    const Object& o = scene_.objects[static_cast<std::size_t>(i)];
    if (o.initial >= 0) w_.frame[static_cast<std::size_t>(i)] = world_.position_pose(static_cast<std::uint32_t>(o.initial));
    else if (o.else_pose) w_.frame[static_cast<std::size_t>(i)] = to_iso(*o.else_pose);
    else {
      w_.frame[static_cast<std::size_t>(i)] = Eigen::Translation3d(1e3 * (i + 1), 0, 0) * Eigen::Isometry3d::Identity();
      Eigen::Isometry3d f;
      if (free_else_sample(i, f)) w_.frame[static_cast<std::size_t>(i)] = f;
    }
  }
  ex_.reset();
  if (opts_.record_runs > 0) rec_.start(w_.q, w_.frame);  // else the recorder stays off
}

SimRun Runner::run(int index, bool keep_trace) {
  start_run(index, keep_trace);
  if (opts_.tick.rate > 0) return run_tick();
  if (!observe("the start")) {
    run_.record = rec_.finish();
    return std::move(run_);
  }

  bool stopped = false;  // ended by an issue
  for (int step = 1;; ++step) {
    if (oracle_.accepting(ex_.dfa_state())) {
      run_.completed = true;
      break;
    }
    human_turn(step);
    if (!run_.issues.empty() && run_.issues.back().kind == SimIssue::ObservationMismatch) {
      stopped = true;
      break;
    }
    const rt::Decision d = ex_.next();
    if (d.status == rt::DecisionStatus::Done) {
      run_.completed = true;
      break;
    }
    if (d.status == rt::DecisionStatus::NoAction || d.status == rt::DecisionStatus::NoProgress) {
      event(SimEvent::Kind::Note, std::string("executive: ") + rt::to_string(d.status) + " (" + d.reason + ")");
      break;
    }
    if (step > opts_.max_steps) {
      event(SimEvent::Kind::Note, "step limit " + std::to_string(opts_.max_steps) + " reached");
      break;
    }
    if (!d.guaranteed) {
      if (!run_.guarantee_lost) event(SimEvent::Kind::Note, "executive: not guaranteed (" + d.reason + ")");
      run_.guarantee_lost = true;
    }
    ++run_.robot_actions;
    if (!execute(d)) {
      stopped = true;
      break;
    }
    const rt::AbstractState before = ex_.state();
    rt::ObserveResult r = observe_world();
    if (!r.ok || !r.robot_action_confirmed) {
      issue(SimIssue::ObservationMismatch,
            d.name + ": the observation after it " +
                (r.ok ? "maps to " + rt::state_name(t_, r.state) + ", not the action's successor of " + rt::state_name(t_, before)
                      : "was refused: " + r.error));
      stopped = true;
      break;
    }
  }
  return end_run(stopped);
}

SimRun Runner::end_run(bool stopped) {
  const bool within_k = run_.human_moves <= static_cast<int>(t_.human_moves);
  if (run_.guarantee_lost && within_k)
    issue(SimIssue::Unguaranteed, "the executive lost its guarantee although the human moved " +
                                      std::to_string(run_.human_moves) + " <= k times");
  if (!run_.guarantee_lost && within_k) {
    if (!run_.completed && !stopped) issue(SimIssue::NotCompleted, "the executive never said done");
    if (run_.cost > t_.value + kCostSlack) {
      if (run_.planned_motions > 0)
        issue(SimIssue::PlannedOverBound, "executed cost " + fmt(run_.cost, 6) + " > E_p = " + fmt(t_.value, 6) + " with " +
                                              std::to_string(run_.planned_motions) + " run-time planned motion(s)");
      else if (run_.tick.replaced > 0)  // tick mode: motions cut short by human moves on the way (not the game's)
        issue(SimIssue::PlannedOverBound, "executed cost " + fmt(run_.cost, 6) + " > E_p = " + fmt(t_.value, 6) + " with " +
                                              std::to_string(run_.tick.replaced) + " action(s) replaced on the way");
      else
        issue(SimIssue::CostOverBound, "executed cost " + fmt(run_.cost, 6) + " > E_p = " + fmt(t_.value, 6));
    }
  }
  run_.record = rec_.finish();
  return std::move(run_);
}

}  // namespace rsc::sim
