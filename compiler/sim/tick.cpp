// Tick mode of `rsc simulate` (compiler/sim/runner.hpp; docs/simulate.md "Tick mode"): the
// closed loop at a controller's rate. Every cycle the executive is ticked with the cycle's
// observation (perception noise on the objects and joints) and time, exactly as a controller
// calls `Executive::tick(obs, t)`; the simulated controller then acts on the decision — keeps
// following the motion while Executing, starts the next action when a new decision arrives,
// hands NeedsPlanning to the planning library — and the arm moves by one cycle at the joint
// speed along the commanded waypoints. Human moves come at a random cycle of an action's
// motion. Every executed piece of the trajectory is collision-checked (the same checker and
// resolution as the step mode) and costed; the world is exact, only the observations are
// noisy.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "compiler/sim/runner.hpp"

namespace rsc::sim {

namespace {

using S = rt::DecisionStatus;

std::string secs(double t) { return fmt(t, 2) + " s"; }

}  // namespace

bool Runner::hidden_else_move(int i, int target) const {
  if (!tick_mode_ || !ta_.on || target >= 0) return false;
  const rt::Action& a = ta_.d.action;
  if ((a.kind != rt::ActionKind::Transit && a.kind != rt::ActionKind::Grab) || static_cast<int>(a.object) != i) return false;
  const int p = position_of(w_.frame[static_cast<std::size_t>(i)]);
  return p < 0 || static_cast<std::uint32_t>(p) >= L_;  // it is in Else: a move within Else
}

bool Runner::remaining_path_free() {
  if (ta_.arrived || ta_.path.empty()) return true;
  const double res = scene_.planner.resolution;
  const double* a = w_.q.data();
  for (std::size_t k = ta_.seg + 1; k < ta_.path.size(); ++k) {
    if (!checker_->motion_valid(a, ta_.path[k].data(), res)) return false;
    a = ta_.path[k].data();
  }
  return true;
}

void Runner::tick_flush() {
  if (!ta_.on || ta_.executed.empty()) return;
  const Config from = ta_.executed.back();
  if (max_norm(from, w_.q) <= 0) return;
  set_world_objects(-1);
  const double res = scene_.planner.resolution;
  const double* a = from.data();
  const double* b = w_.q.data();
  // A grab / drop's approach to the exact pre-grasp and its retreat are the primitive's
  // (costs.grasp / costs.place); the rest of a motion it completes is costed.
  if (!ta_.primitive || (!ta_.gripper_done && ta_.seg < ta_.costed_segments))
    ta_.cost += metric_(a, b, static_cast<std::uint32_t>(world_.dof()));
  const int segment = static_cast<int>(ta_.executed.size()) - 1;
  if (!ta_.collided && !checker_->motion_valid(a, b, res)) {
    ta_.collided = true;
    ta_.hit = rec_.find_collision(*checker_, a, b, res, segment, w_.held);
    issue(SimIssue::Collision, ta_.d.name + ": the executed piece " + std::to_string(segment + 1) + " (before t = " +
                                   secs(ta_.t_now) + ") collides with " + culprit(a, b));
  }
  ta_.executed.push_back(w_.q);
}

void Runner::tick_finish(long k, double t, const char* how) {
  if (!ta_.on) return;
  ta_.t_now = t;
  tick_flush();
  const long ticks = k - ta_.tick0;
  const std::string when = " [t " + fmt(ta_.t0, 2) + " to " + secs(t) + ", " + std::to_string(ticks) + " ticks" +
                           (how && *how ? std::string("; ") + how : std::string()) + "]";
  // The record's samples: at most samples_per_action, evenly spread (first and last kept).
  auto subsample = [&]() {
    std::vector<RecordedTick>& all = ta_.samples;
    const auto n = all.size();
    const auto m = static_cast<std::size_t>(std::max(2, opts_.tick.samples_per_action));
    if (n <= m) return std::move(all);
    std::vector<RecordedTick> out;
    for (std::size_t j = 0; j < m; ++j) out.push_back(std::move(all[j * (n - 1) / (m - 1)]));
    return out;
  };
  const long total_samples = static_cast<long>(ta_.samples.size());
  // A motion the executive confirmed before the arm reached its end (within its tolerances):
  // the rest of it, which the controller completes before a grab / drop (tick_start).
  rest_of_motion_.clear();
  if (ta_.action_motion && !ta_.arrived && how && !*how)
    rest_of_motion_.assign(ta_.path.begin() + static_cast<std::ptrdiff_t>(ta_.seg + 1), ta_.path.end());
  if (ta_.primitive) {
    run_.cost += ta_.cost;  // the arm brought exactly to the pre-grasp (at most joint_tolerance)
    if (!ta_.gripper_done) event(SimEvent::Kind::Note, ta_.d.name + " abandoned before the gripper acted" + when);
  } else if (ta_.executed.size() < 2) {
    event(SimEvent::Kind::Note, ta_.d.name + " ended before the arm moved" + when);
  } else {
    run_.cost += ta_.cost;
    const std::string what = ta_.planned.empty() ? ta_.d.name : ta_.d.name + " [run-time planned: " + ta_.planned + "]";
    event(SimEvent::Kind::Robot, what + " cost " + fmt(ta_.cost) + " (total " + fmt(run_.cost) + ")" + when);
    if (!ta_.planned.empty()) rec_.planned(ta_.planned);
    rec_.motion(what, ta_.executed, w_.held, w_.grasp, ta_.cost, run_.cost, std::move(ta_.hit));
    rec_.ticks(subsample(), total_samples);
    if (keep_trace_) {  // the TCP along the executed polyline, as follow() traces it
      std::vector<std::array<double, 3>> trace;
      auto tcp = [&](const double* q) {
        const Eigen::Vector3d p = world_.fk(q).translation();
        trace.push_back({p.x(), p.y(), p.z()});
      };
      tcp(ta_.executed.front().data());
      for (std::size_t s = 0; s + 1 < ta_.executed.size(); ++s) {
        const Config& a = ta_.executed[s];
        const Config& b = ta_.executed[s + 1];
        const int pieces = std::max(1, static_cast<int>(std::ceil(max_norm(a, b) / 0.05)));
        Config qi(a.size());
        for (int p = 1; p <= pieces; ++p) {
          const double u = static_cast<double>(p) / pieces;
          for (std::size_t j = 0; j < qi.size(); ++j) qi[j] = a[j] + u * (b[j] - a[j]);
          tcp(qi.data());
        }
      }
      if (trace.size() > 1) run_.tcp_trace.push_back(std::move(trace));
    }
  }
  ta_ = TickAction{};
}

bool Runner::tick_start(const rt::Decision& d, long k, double t) {
  ta_ = TickAction{};
  ta_.on = true;
  ta_.d = d;
  ta_.tick0 = k;
  ta_.t0 = ta_.t_now = t;
  ta_.faulty = opts_.tick.fault != TickOptions::Fault::None && run_.robot_actions >= opts_.tick.fault_action;
  const rt::Action& a = d.action;
  const int i = static_cast<int>(a.object);
  const std::string name = scene_.objects[a.object].name;
  const double jt = t_.joint_tolerance;
  std::vector<Config> path;
  switch (a.kind) {
    case rt::ActionKind::Transit:
    case rt::ActionKind::Transfer: {
      ta_.action_motion = true;
      rest_of_motion_.clear();  // the new motion starts from where the arm is
      if (d.status == S::NeedsPlanning) {
        // As the step mode (execute()): what the executive asks, planned by the library,
        // from the observation the controller has (this cycle's, noisy).
        if (unplannable(d)) return false;
        const planning::PlanResult r = planner_->plan(d, obs_);
        if (!r.ok()) return plan_failed(d, r);
        ex_.set_planned_motion(r.path);  // the executive tracks it like a witness (tube, progress)
        const bool runtime_target = d.plan.kind == rt::PlanKind::Target && d.plan.target.empty();
        std::string reason = d.reason.substr(0, d.reason.find("; "));
        if (runtime_target && position_of(w_.frame[a.object]) < 0)
          reason = name + " is at an off-sample Else pose " + xy_text(w_.frame[a.object]);
        note_planned(r, d.name, reason, runtime_target ? i : -1, runtime_target ? static_cast<int>(a.grasp) : -1);
        ta_.planned = reason;
        path = r.path;
        // The run-time pre-grasp is kept while its object stays where it was planned for
        // (a human move of it clears it): a motion elsewhere can be replaced before its end
        // is confirmed, and the executive, for which the hand still hovers over the object,
        // then decides the grab with a Connect back to that pre-grasp.
        if (runtime_target) rt_target_ = RuntimeTarget{i, static_cast<int>(a.grasp), w_.frame[a.object], r.target};
      } else {
        if (d.motion.empty()) {
          // A motion to where the arm already is (within joint_tolerance; e.g. HOVER over an
          // object a human put back under the hand, which the executive still counts): the
          // arm goes exactly to the target configuration.
          const int pos = a.kind == rt::ActionKind::Transfer ? static_cast<int>(a.location) : position_of(w_.frame[a.object]);
          const std::vector<double>* cfg = pos < 0 ? nullptr : grasp_config(static_cast<std::uint32_t>(pos), a.grasp, a.object);
          if (!cfg || max_norm(*cfg, w_.q) > jt) {
            issue(SimIssue::NoWitness, d.name + ": the decision (status " + rt::to_string(d.status) + ") has no motion");
            return false;
          }
          path = {w_.q, *cfg};
        } else {
          path.assign(d.motion.begin(), d.motion.end());
          if (d.motion.size() == 1) ++run_.tick.zero_motions;  // one waypoint: where the arm already is
        }
        if (max_norm(path.front(), w_.q) > 0) path.insert(path.begin(), w_.q);
        const std::string blockers = blocked_off_sample(path);
        if (!blockers.empty()) {
          const planning::PlanResult r = planner_->plan_to(path.back(), obs_);
          if (!r.ok()) {
            issue(SimIssue::PlanFailed, d.name + ": the witness is blocked by " + blockers + "; run-time planning failed (" +
                                            planning::to_string(r.status) + "): " + r.reason);
            return false;
          }
          note_planned(r, d.name, "the witness is blocked by " + blockers, -1, -1);
          ta_.planned = "the witness is blocked by " + blockers;
          path = r.path;
        }
      }
      break;
    }
    case rt::ActionKind::Grab:
    case rt::ActionKind::Drop: {
      // The hand is within the executive's tolerance of the pre-grasp (pre-place): the arm is
      // brought exactly there (a checked piece), then the gripper acts (execute() checks the
      // primitive as the step mode does). A grab / drop decided with the arm away from it (a
      // motion replaced part-way) is NeedsPlanning with a Connect to it: planned by the
      // library first.
      const double tol = jt + ex_.options().joint_hysteresis + opts_.tick.joint_noise;  // the executive sees noisy joints
      const std::vector<double>* cfg = nullptr;
      std::vector<Config> connect;
      if (d.status == S::NeedsPlanning) {
        if (!planner_) {
          issue(SimIssue::PlanFailed, d.name + ": " + d.reason + "; the planning library refused the table");
          return false;
        }
        if (d.plan.kind != rt::PlanKind::Connect || d.plan.target.empty()) {
          issue(SimIssue::NoWitness, d.name + ": a grab / drop asks for planning the table does not explain (executive: " +
                                         d.reason + ")");
          return false;
        }
        const planning::PlanResult r = planner_->plan(d, obs_);
        if (!r.ok()) return plan_failed(d, r);
        ex_.set_planned_motion(r.path);
        const std::string reason = d.reason.substr(0, d.reason.find("; "));
        note_planned(r, d.name, reason, -1, -1);
        ta_.planned = reason;
        ++run_.tick.gripper_connects;
        connect.assign(r.path.begin(), r.path.end());
        rest_of_motion_.clear();
      }
      if (a.kind == rt::ActionKind::Drop) {
        cfg = w_.held == i ? grasp_config(a.location, a.grasp, a.object) : nullptr;
      } else if (const int p = position_of(w_.frame[a.object]); p >= 0) {
        cfg = grasp_config(static_cast<std::uint32_t>(p), a.grasp, a.object);
      } else {
        // The run-time pre-grasp planned for the object where it stands, or the canonical
        // pre-grasp of an Else sample it is near: the one the arm is brought to.
        const Config& from = !connect.empty() ? connect.back() : rest_of_motion_.empty() ? w_.q : rest_of_motion_.back();
        if (const RuntimeTarget* rtt = runtime_target(i, static_cast<int>(a.grasp)); rtt && max_norm(rtt->q, from) <= tol)
          cfg = &rtt->q;
        for (std::uint32_t pp = L_; pp < P_ && !cfg; ++pp) {
          const std::vector<double>* c = grasp_config(pp, a.grasp, a.object);
          if (c && max_norm(*c, from) <= tol &&
              (world_.position_pose(pp).translation() - w_.frame[a.object].translation()).norm() <= else_capture())
            cfg = c;
        }
      }
      // The arm completes the motion the executive confirmed early (or the connecting
      // motion), then goes exactly to the pre-grasp (pre-place).
      std::vector<Config> rest = !connect.empty() ? std::move(connect) : std::move(rest_of_motion_);
      rest_of_motion_.clear();
      if (!rest.empty() && max_norm(rest.front(), w_.q) <= 0) rest.erase(rest.begin());
      const Config& from = rest.empty() ? w_.q : rest.back();
      if (!cfg || max_norm(*cfg, from) > tol) {
        issue(SimIssue::NoWitness, d.name + ": the hand is not within joint_tolerance of the " +
                                       (a.kind == rt::ActionKind::Grab ? "pre-grasp of " + name + " at " + where(i)
                                                                       : "pre-place of " + scene_.locations[a.location].name) +
                                       (a.kind == rt::ActionKind::Drop && w_.held != i ? " holding " + name : ""));
        return false;
      }
      ta_.primitive = true;
      path = {w_.q};
      path.insert(path.end(), rest.begin(), rest.end());
      ta_.costed_segments = rest.size();
      if (max_norm(path.back(), *cfg) > 0) path.push_back(*cfg);
      ta_.retreat_to = *cfg;  // the executive confirms with the arm back at the pre-grasp (pre-place)
      break;
    }
  }
  ta_.path = std::move(path);
  for (std::size_t s = 0; s + 1 < ta_.path.size(); ++s) ta_.length += max_norm(ta_.path[s], ta_.path[s + 1]);
  ta_.executed = {w_.q};
  if (ta_.path.size() < 2) ta_.arrived = true;
  return true;
}

bool Runner::tick_advance(double dt, double t) {
  if (!ta_.on) return true;
  ta_.t_now = t + dt;
  double budget = opts_.tick.joint_speed * dt;
  if (ta_.faulty && ta_.action_motion && ta_.moved >= 0.5 * ta_.length) {
    if (opts_.tick.fault == TickOptions::Fault::StopArm) {
      budget = 0;
    } else if (ta_.drift < 0.3) {  // LeaveTube: the joint the motion moves least drifts off it, 0.3 rad in all
      if (ta_.drift_joint < 0) {
        const Config& a = ta_.path[std::min(ta_.seg, ta_.path.size() - 1)];
        const Config& b = ta_.path[std::min(ta_.seg + 1, ta_.path.size() - 1)];
        double least = kInfinity;
        for (std::size_t j = 0; j < a.size(); ++j)  // a joint with room for the drift
          if (world_.upper()[j] - world_.lower()[j] > 0.7 && std::fabs(b[j] - a[j]) < least)
            least = std::fabs(b[j] - a[j]), ta_.drift_joint = static_cast<int>(j);
        const auto j = static_cast<std::size_t>(std::max(0, ta_.drift_joint));
        ta_.drift_joint = static_cast<int>(j);
        ta_.drift_sign = w_.q[j] < (world_.lower()[j] + world_.upper()[j]) / 2 ? 1.0 : -1.0;
      }
      const auto j = static_cast<std::size_t>(ta_.drift_joint);
      const double step = std::min(budget, 0.3 - ta_.drift);
      w_.q[j] += ta_.drift_sign * step;
      ta_.drift += step;
      budget = 0;
    } else {
      budget = 0;
    }
  }
  while (budget > 0 && ta_.seg + 1 < ta_.path.size()) {
    const Config& b = ta_.path[ta_.seg + 1];
    const double gap = max_norm(w_.q, b);
    if (gap <= budget) {
      w_.q = b;
      budget -= gap;
      ta_.moved += gap;
      ++ta_.seg;
      tick_flush();  // a waypoint: the piece since the last check point is one straight segment
    } else {
      for (std::size_t j = 0; j < w_.q.size(); ++j) w_.q[j] += (b[j] - w_.q[j]) * budget / gap;
      ta_.moved += budget;
      budget = 0;
    }
  }
  if (w_.held >= 0) w_.frame[static_cast<std::size_t>(w_.held)] = held_frame(w_.q, w_.held, w_.grasp);
  if (ta_.seg + 1 >= ta_.path.size()) ta_.arrived = true;
  if (ta_.primitive && ta_.arrived && !ta_.gripper_done) {
    ta_.gripper += dt;
    if (ta_.gripper >= opts_.tick.primitive_duration - 1e-9) {  // the gripper closes / opens now
      tick_flush();
      ta_.gripper_done = true;
      if (!execute(ta_.d)) return false;
      // The primitive's line (execute()) gets the cycles so far.
      const long n = static_cast<long>(ta_.samples.size());
      std::vector<RecordedTick> keep;
      const auto m = static_cast<std::size_t>(std::max(2, opts_.tick.samples_per_action));
      for (std::size_t j = 0; j < m && n > 0; ++j) {
        const std::size_t at = static_cast<std::size_t>(n) <= m ? j : j * static_cast<std::size_t>(n - 1) / (m - 1);
        if (at >= static_cast<std::size_t>(n)) break;
        keep.push_back(ta_.samples[at]);
      }
      rec_.ticks(std::move(keep), n);
      // The retreat: back to where the approach started (the executive confirms a grab / drop
      // with the arm back within joint_tolerance of where it was decided).
      ta_.path = {w_.q, ta_.retreat_to};
      ta_.seg = 0;
      ta_.arrived = max_norm(w_.q, ta_.retreat_to) <= 0;
    }
  }
  return true;
}

SimRun Runner::run_tick() {
  tick_mode_ = true;
  const TickOptions& to = opts_.tick;
  // The perception noise has its own stream, seeded from the run's generator.
  noise_rng_.s = rng_.next() ^ 0x8CB92BA72F3D8DD7ull;
  noise_rng_.next();
  const double dt = 1.0 / to.rate;
  const long max_ticks = static_cast<long>(std::ceil(to.time_limit * to.rate));
  const bool record = opts_.record_runs > 0;
  ta_ = TickAction{};
  rest_of_motion_.clear();
  obs_ = observation();
  TickStats& st = run_.tick;
  long human_at = -1;  // the cycle of the pending human turn, or -1
  int human_step = 0;
  int step = 0;
  bool stopped = false;
  auto human_now = [&](double t) {
    tick_flush();  // the piece so far, in the world before the move
    human_t_ = t;
    human_during_ = ta_.on ? ta_.d.name : std::string();
    human_turn(human_step);
    human_t_ = -1;
    human_during_.clear();
    human_at = -1;
  };
  auto is_new = [&](const rt::Decision& d) {
    if (!ta_.on || d.confirmed) return true;
    const rt::Decision& c = ta_.d;
    if (!(d.action == c.action) || d.row != c.row || d.path != c.path) return true;
    if ((d.status == S::NeedsPlanning) != (c.status == S::NeedsPlanning)) return true;
    if (d.motion.size() != c.motion.size()) return true;
    return !d.motion.empty() && max_norm(d.motion.back(), c.motion.back()) > kExact;
  };
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k >= max_ticks) {
      tick_finish(k, t, "time limit");
      issue(SimIssue::NotCompleted, "no Done within the time limit of " + secs(to.time_limit) + " (" +
                                        std::to_string(max_ticks) + " ticks at " + fmt(to.rate, 1) + " Hz)");
      stopped = true;
      break;
    }
    // The cycle's observation: every object position with uniform noise, the joints too.
    for (int i = 0; i < n_; ++i) {
      rt::ObjPose& p = obs_.objects[static_cast<std::size_t>(i)];
      p = obj_pose(w_.frame[static_cast<std::size_t>(i)]);
      for (double& x : p.xyz) x += to.noise > 0 ? noise_rng_.uni(-to.noise, to.noise) : 0.0;
    }
    for (std::size_t j = 0; j < w_.q.size(); ++j)
      obs_.joints[j] = w_.q[j] + (to.joint_noise > 0 ? noise_rng_.uni(-to.joint_noise, to.joint_noise) : 0.0);
    obs_.held_object = w_.held;
    obs_.held_grasp = w_.grasp;
    // γ extended by a run-time pre-grasp the hand stands at (as observe_world).
    std::optional<rt::EeObs> ee;
    // The controller knows when its arm stands at the run-time pre-grasp it planned: exactly there.
    if (rt_target_ && w_.held < 0 && max_norm(w_.q, rt_target_->q) <= kExact) {
      const RuntimeTarget& rtt = *rt_target_;
      std::optional<rt::AbstractState> v = ex_.classify(obs_, nullptr);
      if (v && (v->ee.kind == rt::EeKind::Else || v->ee.kind == rt::EeKind::Hover)) {
        if (v->loc[static_cast<std::size_t>(rtt.object)] == L_ &&
            same_pose(w_.frame[static_cast<std::size_t>(rtt.object)], rtt.frame))
          ee = rt::Ee::at(static_cast<std::uint32_t>(rtt.object), static_cast<std::uint32_t>(rtt.grasp));
        else
          ee = rt::Ee::hover(L_, static_cast<std::uint32_t>(rtt.grasp));
      }
    }
    const auto c0 = std::chrono::steady_clock::now();
    const rt::Decision& d = ee ? ex_.tick(obs_, *ee, t) : ex_.tick(obs_, t);
    const auto c1 = std::chrono::steady_clock::now();
    st.tick_ns.push_back(static_cast<std::uint32_t>(
        std::min<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(c1 - c0).count(), 0xFFFFFFFFll)));
    ++st.ticks;
    ++st.by_status[static_cast<std::size_t>(d.status)];
    if (record && ta_.on) ta_.samples.push_back({k, t, static_cast<int>(d.status), d.progress, w_.q});
    bool end = false;
    switch (d.status) {
      case S::Done:
        tick_finish(k, t, "");
        run_.completed = true;
        end = true;
        break;
      case S::NoAction:
      case S::NotObserved:
        tick_finish(k, t, "");
        event(SimEvent::Kind::Note, std::string("executive: ") + rt::to_string(d.status) + " (" + d.reason + ")");
        end = true;
        break;
      case S::NoProgress:
      case S::Stalled:
      case S::Diverged: {
        (d.status == S::Stalled ? st.stalled : d.status == S::Diverged ? st.diverged : st.no_progress) += 1;
        const std::string during = ta_.on ? " during " + ta_.d.name : "";
        tick_finish(k, t, rt::to_string(d.status));
        issue(SimIssue::TickStatus, std::string("the executive said ") + rt::to_string(d.status) + " at t = " + secs(t) +
                                        during + ": " + d.reason);
        stopped = end = true;
        break;
      }
      case S::ObservationRefused:
        tick_finish(k, t, "observation refused");
        issue(SimIssue::ObservationMismatch, "the executive refused the observation at t = " + secs(t) + ": " + d.reason);
        stopped = end = true;
        break;
      case S::Executing: break;
      case S::Ok:
      case S::NotGuaranteed:
      case S::NeedsPlanning: {
        if (!is_new(d)) break;
        const bool replaced = ta_.on && !d.confirmed;
        st.replaced += replaced ? 1 : 0;
        st.replaced_at_gripper += replaced && ta_.primitive && ta_.arrived && !ta_.gripper_done ? 1 : 0;
        tick_finish(k, t, replaced ? "replaced by a new decision" : "");
        // The turn of the action that ended, not made yet: after the new action started (the
        // controller acts on the decision of this cycle's observation; the next tick sees it).
        const bool pending_turn = human_at >= 0;
        human_at = -1;
        if (++step > opts_.max_steps) {
          event(SimEvent::Kind::Note, "step limit " + std::to_string(opts_.max_steps) + " reached");
          end = true;
          break;
        }
        if (!d.guaranteed) {
          if (!run_.guarantee_lost) event(SimEvent::Kind::Note, "executive: not guaranteed (" + d.reason + ")");
          run_.guarantee_lost = true;
        }
        ++run_.robot_actions;
        const rt::Decision copy = d;  // the human turn below may copy the executive (adversary)
        if (!tick_start(copy, k, t)) {
          ta_ = TickAction{};
          stopped = end = true;
          break;
        }
        if (pending_turn) human_now(t);
        // The human's turn of this action: a uniformly random cycle of its motion (the first
        // cycle of a grab / drop, before the gripper acts).
        const long cycles = static_cast<long>(std::ceil(ta_.length / (to.joint_speed * dt)));
        human_step = step;
        human_at = k + (ta_.primitive || cycles <= 1 || !to.human_mid_motion
                            ? 0
                            : rng_.below(static_cast<std::uint64_t>(cycles)));
        break;
      }
    }
    if (end) break;
    if (human_at == k) human_now(t);
    if (!tick_advance(dt, t)) {
      tick_finish(k + 1, t + dt, "");
      stopped = true;
      break;
    }
  }
  st.seconds = static_cast<double>(st.ticks) * dt;
  tick_mode_ = false;
  return end_run(stopped);
}

}  // namespace rsc::sim
