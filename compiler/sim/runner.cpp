// The closed loop of `rsc simulate` (compiler/sim/runner.hpp; docs/simulate.md): the world
// the robot acts in, the executive's decisions executed along their witness motions with
// every segment collision-checked against the actual objects, the cost measured, and the
// checks of a run's outcome.
#include "compiler/sim/runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lang/text.hpp"

namespace rsc::sim {

std::string fmt(double v, int prec) {
  std::string s = format_fixed(v, prec);
  if (s == "-0.000" || s == "-0.00" || s == "-0.0") s = s.substr(1);
  return s;
}

rt::ObjPose obj_pose(const Eigen::Isometry3d& t) {
  rt::ObjPose p;
  for (int k = 0; k < 3; ++k) p.xyz[static_cast<std::size_t>(k)] = t.translation()[k];
  Eigen::Quaterniond q(t.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  p.quat = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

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
      checker_(world.make_checker()), metric_(motion::CostMetric::from(scene.costs)) {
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

std::string Runner::culprit(const double* a, const double* b) {
  const double res = scene_.planner.resolution;
  std::string who;
  checker_->set_objects({});
  if (!checker_->motion_valid(a, b, res)) {
    who = "a static obstacle or the robot itself";
  } else {
    for (int j = 0; j < n_; ++j) {
      if (j == w_.held) continue;
      checker_->set_objects({{world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)])}});
      if (!checker_->motion_valid(a, b, res))
        who += (who.empty() ? "" : ", ") + scene_.objects[static_cast<std::size_t>(j)].name + " at " + where(j);
    }
    if (who.empty()) who = "the objects together";
  }
  set_world_objects(-1);
  return who;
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
  if (keep_trace_ && !path.empty()) tcp(path.front().data());
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double* a = path[k].data();
    const double* b = path[k + 1].data();
    cost += metric_(a, b, static_cast<std::uint32_t>(world_.dof()));
    if (!collided && !checker_->motion_valid(a, b, res)) {
      collided = true;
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
    collided = true;
    issue(SimIssue::Collision, what + ": the configuration collides");
  }
  if (!path.empty()) w_.q = path.back();
  if (w_.held >= 0) w_.frame[static_cast<std::size_t>(w_.held)] = held_frame(w_.q, w_.held, w_.grasp);
  run_.cost += cost;
  if (keep_trace_ && trace.size() > 1) run_.tcp_trace.push_back(std::move(trace));
  event(SimEvent::Kind::Robot, what + " cost " + fmt(cost) + " (total " + fmt(run_.cost) + ")");
  return true;
}

bool Runner::execute(const rt::Decision& d) {
  const rt::Action& a = d.action;
  const int i = static_cast<int>(a.object);
  const std::string name = scene_.objects[a.object].name;
  switch (a.kind) {
    case rt::ActionKind::Transit:
    case rt::ActionKind::Transfer: {
      // The target configuration: the canonical pre-grasp of the object's actual position
      // (transit) or the pre-place of the location (transfer); for an object at an Else pose
      // that is no sample, its pre-grasp there, computed now (paper Sec. V-B).
      int p = -1;
      Config target;
      bool runtime_target = false;
      if (a.kind == rt::ActionKind::Transit) {
        p = position_of(w_.frame[a.object]);
        if (p < 0) {
          std::string why;
          std::optional<Config> pre = runtime_pregrasp(i, static_cast<int>(a.grasp), why);
          if (!pre) {
            issue(SimIssue::UnreachableElse, d.name + ": " + name + " is at " + where(i) + ", an Else pose that is not a sample, where " +
                                                 scene_.grasps[a.grasp].name + " is infeasible: " + why);
            return false;
          }
          target = std::move(*pre);
          runtime_target = true;
        }
      } else {
        p = static_cast<int>(a.location);
      }
      if (!runtime_target) {
        const std::vector<double>* cfg = grasp_config(static_cast<std::uint32_t>(p), a.grasp, a.object);
        if (!cfg) {
          issue(SimIssue::NoWitness, d.name + ": no canonical pre-grasp configuration for " + world_.position_name(static_cast<std::uint32_t>(p)));
          return false;
        }
        target = *cfg;
      }
      auto arrived = [&](bool ok) {
        w_.q_runtime = runtime_target;
        if (runtime_target) rt_target_ = RuntimeTarget{i, static_cast<int>(a.grasp), w_.frame[a.object], target};
        else rt_target_.reset();
        return ok;
      };
      if (max_norm(w_.q, target) <= kExact) return arrived(follow({w_.q}, d.name));  // already there
      std::string reason;
      if (runtime_target) {
        reason = name + " is at an off-sample Else pose " + xy_text(w_.frame[a.object]);
      } else {
        // The decision's motion if it fits, else another witness of the row from here to there.
        std::vector<const std::vector<std::vector<double>>*> cands;
        if (d.path >= 0) cands.push_back(&t_.paths[static_cast<std::size_t>(d.path)].waypoints);
        if (d.row >= 0)
          for (std::uint32_t pi : t_.rows[static_cast<std::size_t>(d.row)].paths) cands.push_back(&t_.paths[pi].waypoints);
        const std::vector<std::vector<double>>* fit = nullptr;
        for (const auto* c : cands)
          if (!c->empty() && max_norm(c->front(), w_.q) <= kExact && max_norm(c->back(), target) <= kExact) {
            fit = c;
            break;
          }
        if (fit) {
          // A witness assumes the objects in Else stand at the samples; one that only objects
          // at other Else poses block is replaced by a run-time plan (a collision with anything
          // else is executed and reported).
          const std::string blockers = any_off_sample() ? blocked_off_sample(*fit) : std::string();
          if (blockers.empty()) return arrived(follow(*fit, d.name));
          reason = "the witness is blocked by " + blockers;
        } else if (w_.q_runtime) {
          reason = "no witness starts at the joints a run-time motion ended at";
        } else {
          issue(SimIssue::NoWitness, d.name + ": no witness motion of the row goes from the current joints to " +
                                         world_.position_name(static_cast<std::uint32_t>(p)) +
                                         (d.motion.empty() ? " (the decision has no motion)" : ""));
          return false;
        }
      }
      if (!plan_and_follow(target, d.name, reason, runtime_target ? i : -1, runtime_target ? static_cast<int>(a.grasp) : -1))
        return false;
      return arrived(true);
    }
    case rt::ActionKind::Grab: {
      const int p = position_of(w_.frame[a.object]);
      if (p < 0) {
        // At an off-sample Else pose: the hand must be at the run-time pre-grasp of it, and
        // the primitive still feasible (another object may have been put next to it).
        if (!rt_target_ || rt_target_->object != i || rt_target_->grasp != static_cast<int>(a.grasp) ||
            !same_pose(rt_target_->frame, w_.frame[a.object]) || max_norm(rt_target_->q, w_.q) > kExact) {
          issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-grasp of " + name + " at " + where(i));
          return false;
        }
        std::string why;
        if (!approach_ok(i, static_cast<int>(a.grasp), w_.q, why)) {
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
      return true;
    }
  }
  return false;
}

SimRun Runner::run(int index, bool keep_trace) {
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
  if (!observe("the start")) return std::move(run_);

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
      else
        issue(SimIssue::CostOverBound, "executed cost " + fmt(run_.cost, 6) + " > E_p = " + fmt(t_.value, 6));
    }
  }
  return std::move(run_);
}

}  // namespace rsc::sim
