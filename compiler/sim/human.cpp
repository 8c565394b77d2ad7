// The human models of `rsc simulate` (compiler/sim/runner.hpp; docs/simulate.md "Human
// models"): random, adversarial (the game's spoiling strategy, valued by ValueOracle) and
// scripted moves of the objects between the robot's actions.
#include "compiler/sim/runner.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/emit/table.hpp"

namespace rsc::sim {

double ValueOracle::robot(const rt::AbstractState& v, std::uint32_t q, int h) {
  if (accepting(q)) return 0;
  if (sol_) return sol_->robot_value(encode(v), q, h);
  return values_.robot(v, q, static_cast<std::uint32_t>(h));
}

double ValueOracle::human(const rt::AbstractState& v, std::uint32_t q, int h) {
  if (accepting(q)) return 0;
  if (sol_) return sol_->human_value(encode(v), q, h);
  return values_.human(v, q, static_cast<std::uint32_t>(h));
}

// The game's key of v: its canonical form when the table has orbits (the game was solved on
// canonical states, docs/semantics.md "Symmetry"; values are the same for every permutation).
StateId ValueOracle::encode(const rt::AbstractState& v) const {
  const StateId s = sol_->abstraction().encode(from_runtime_state(v));
  return ex_.table().orbit_of.empty() ? s : sol_->abstraction().canonical(s);
}

bool Runner::human_move(int i, int target, const Eigen::Isometry3d& f, const std::string& how) {
  const std::string from = where(i);
  const Eigen::Isometry3d from_frame = w_.frame[static_cast<std::size_t>(i)];
  w_.frame[static_cast<std::size_t>(i)] = f;
  ++run_.human_moves;
  std::string to = target >= 0 ? scene_.locations[static_cast<std::size_t>(target)].name : where(i);
  std::string paren = how;
  if (tick_mode_ && human_t_ >= 0)
    paren += (paren.empty() ? "" : ", ") + (human_during_.empty() ? "" : "during " + human_during_ + " ") + "at t = " +
             fmt(human_t_, 2) + " s";
  event(SimEvent::Kind::Human, "human moves " + scene_.objects[static_cast<std::size_t>(i)].name + " from " + from +
                                   " to " + to + (paren.empty() ? "" : " (" + paren + ")"));
  rec_.human(i, from_frame, f, from, to, human_t_, human_during_);
  if (tick_mode_) {  // the next tick observes it (tick.cpp)
    if (ta_.on && !ta_.arrived) ++run_.tick.human_mid_motion;
    else if (ta_.on && ta_.primitive && !ta_.gripper_done) ++run_.tick.human_at_gripper;
    else ++run_.tick.human_between;
    if (rt_target_ && rt_target_->object == i) rt_target_.reset();
    return true;
  }
  return observe("a human move");
}

bool Runner::free_else_sample(int i, Eigen::Isometry3d& out) const {
  const double sep = scene_.else_region ? scene_.else_region->min_separation / 2 : 0.05;
  for (std::uint32_t p = L_; p < P_; ++p) {
    const Eigen::Isometry3d& f = world_.position_pose(p);
    if (same_pose(f, w_.frame[static_cast<std::size_t>(i)])) continue;  // moving within Else: another sample
    if (near_other(f.translation(), i, sep)) continue;
    out = f;
    return true;
  }
  return false;
}

bool Runner::supports_hold_after(int i, int tg, std::string* why) const {
  auto occupied_after = [&](std::uint32_t l) { return static_cast<int>(l) == tg || location_occupied(l, i); };
  for (std::uint32_t l = 0; l < L_; ++l) {
    if (!occupied_after(l)) continue;
    for (int sup : scene_.locations[l].supported_by) {
      if (occupied_after(static_cast<std::uint32_t>(sup))) continue;
      if (why) {
        const std::string& ln = scene_.locations[l].name;
        const std::string& sn = scene_.locations[static_cast<std::size_t>(sup)].name;
        *why = static_cast<int>(l) == tg
                   ? ln + " is supported by " + sn + ", which would be empty"
                   : "moving " + scene_.objects[static_cast<std::size_t>(i)].name + " away from " + sn +
                         " would leave the object at " + ln + " unsupported";
      }
      return false;
    }
  }
  return true;
}

// The robot's answer is played forward on a copy of the executive from `to` (no further
// human moves) until i is dropped at a location, the task is done or 4(n+1) actions have
// passed; each motion costs its witness from the hand's concrete configuration to the
// concrete target (i standing at sample p). The game charges a motion from or to ELSE the
// maximum over the samples (docs/game.md, GetCost): this is the sample that attains it
// along the robot's own plan.
double Runner::else_answer_cost(int i, std::uint32_t p, const rt::AbstractState& to) {
  rt::Executive probe = ex_;
  if (!probe.observe_state(to).ok) return 0;
  Config q = w_.q;
  double cost = 0;
  const auto dof = static_cast<std::uint32_t>(world_.dof());
  for (int step = 0; step < 4 * (n_ + 1); ++step) {
    const rt::Decision d = probe.next();
    if (d.status != rt::DecisionStatus::Ok || d.row < 0) break;
    const rt::Action& a = d.action;
    if (a.kind == rt::ActionKind::Transit || a.kind == rt::ActionKind::Transfer) {
      int pos = static_cast<int>(a.location);
      if (a.kind == rt::ActionKind::Transit)
        pos = static_cast<int>(a.object) == i ? static_cast<int>(p) : position_of(w_.frame[a.object]);
      const std::vector<double>* cfg = pos < 0 ? nullptr : grasp_config(static_cast<std::uint32_t>(pos), a.grasp, a.object);
      if (!cfg) break;
      double best = max_norm(q, *cfg) <= kExact ? 0 : kInfinity;
      for (std::uint32_t pi : t_.rows[static_cast<std::size_t>(d.row)].paths) {
        const auto& wp = t_.paths[pi].waypoints;
        if (wp.empty() || max_norm(wp.front(), q) > kExact || max_norm(wp.back(), *cfg) > kExact) continue;
        double c = 0;
        for (std::size_t k = 0; k + 1 < wp.size(); ++k) c += metric_(wp[k].data(), wp[k + 1].data(), dof);
        best = std::min(best, c);
      }
      if (!std::isfinite(best)) break;
      cost += best;
      q = *cfg;
    }
    probe.action_done();
    if (a.kind == rt::ActionKind::Drop && static_cast<int>(a.object) == i) break;
  }
  return cost;
}

bool Runner::worst_else_sample(int i, const rt::AbstractState& to, Eigen::Isometry3d& out) {
  const double sep = scene_.else_region ? scene_.else_region->min_separation / 2 : 0.05;
  double worst = -1;
  for (std::uint32_t p = L_; p < P_; ++p) {
    const Eigen::Isometry3d& f = world_.position_pose(p);
    if (same_pose(f, w_.frame[static_cast<std::size_t>(i)])) continue;  // moving within Else: another sample
    if (near_other(f.translation(), i, sep) || !placement_ok(i, f)) continue;
    const double c = else_answer_cost(i, p, to);
    if (c > worst + kExact) worst = c, out = f;  // ties: the first sample
  }
  return worst >= 0;
}

// A uniformly random pose in the Else region (region orientation), at least min_separation
// from every location and every other object (frame origins), not intersecting another
// object, not touching the robot; up to 50 draws.
bool Runner::random_else_pose(int i, Eigen::Isometry3d& out) {
  if (!scene_.else_region) return false;
  const ElseRegion& er = *scene_.else_region;
  const Eigen::Isometry3d c = to_iso(er.pose);
  for (int draw = 0; draw < 50; ++draw) {
    const double x = (rng_.u01() - 0.5) * er.size[0];
    const double y = (rng_.u01() - 0.5) * er.size[1];
    Eigen::Isometry3d f = c * Eigen::Translation3d(x, y, 0);
    bool ok = !near_other(f.translation(), i, er.min_separation);
    for (std::uint32_t l = 0; l < L_ && ok; ++l)
      ok = (world_.position_pose(l).translation() - f.translation()).norm() >= er.min_separation;
    if (ok && !overlaps_other(i, f) && placement_ok(i, f)) {
      out = f;
      return true;
    }
  }
  return false;
}

void Runner::random_turn() {
  if (run_.human_moves >= static_cast<int>(t_.human_moves)) return;
  if (rng_.u01() >= opts_.human.move_probability) return;
  std::vector<int> movable;
  for (int i = 0; i < n_; ++i)
    if (i != w_.held) movable.push_back(i);
  if (movable.empty()) return;
  const int i = movable[static_cast<std::size_t>(rng_.below(movable.size()))];
  // Targets: every free location other than its own, and Else (one target).
  std::vector<int> targets;
  const int here = position_of(w_.frame[static_cast<std::size_t>(i)]);
  for (std::uint32_t l = 0; l < L_; ++l)
    if (static_cast<int>(l) != here && !location_occupied(l, i)) targets.push_back(static_cast<int>(l));
  if (scene_.else_region) targets.push_back(-1);
  // Physically possible moves only: nothing may be left resting on an empty location
  // (`supported_by`, docs/architecture.md) — the same rule the game's human obeys.
  targets.erase(std::remove_if(targets.begin(), targets.end(),
                               [&](int tg) { return !supports_hold_after(i, tg, nullptr) || hidden_else_move(i, tg); }),
                targets.end());
  if (targets.empty()) return;
  const int tg = targets[static_cast<std::size_t>(rng_.below(targets.size()))];
  Eigen::Isometry3d f;
  if (tg >= 0) {
    f = world_.position_pose(static_cast<std::uint32_t>(tg));
    if (!placement_ok(i, f)) {
      event(SimEvent::Kind::Note, "human passes (" + scene_.objects[static_cast<std::size_t>(i)].name + " at " +
                                      scene_.locations[static_cast<std::size_t>(tg)].name + " would touch the robot)");
      return;
    }
  } else if (!random_else_pose(i, f)) {
    event(SimEvent::Kind::Note, "human passes (no free random Else pose found)");
    return;
  }
  human_move(i, tg, f, tg < 0 ? "random Else pose" : "");
}

void Runner::adversarial_turn() {
  // The spoiling strategy (docs/semantics.md "The game"): at each HUMAN node, pass or move, whichever
  // gives the node of greatest value; ties go to the first (pass, then the moves in order).
  // Tick mode: the moves of one turn are made at one cycle and observed by the next tick,
  // so the node after each is the move's own (the state it leads to, the DFA step, h - 1).
  if (tick_mode_) {
    adv_v_ = ex_.state();
    adv_q_ = ex_.dfa_state();
    adv_h_ = static_cast<int>(t_.human_moves) - static_cast<int>(ex_.human_moves());
  }
  while (run_.human_moves < static_cast<int>(t_.human_moves)) {
    const rt::AbstractState v = tick_mode_ ? adv_v_ : ex_.state();
    const std::uint32_t q = tick_mode_ ? adv_q_ : ex_.dfa_state();
    const int h = tick_mode_ ? adv_h_ : static_cast<int>(t_.human_moves) - static_cast<int>(ex_.human_moves());
    if (h <= 0 || oracle_.accepting(q)) return;
    double best = oracle_.robot(v, q, h);
    int best_obj = -1, best_tg = -2;
    Eigen::Isometry3d best_f;
    rt::AbstractState best_to;
    for (const rt::HumanMove& m : oracle_.moves(v)) {
      const double val = oracle_.human(m.to, ex_.step(q, ex_.letter(m.to)), h - 1);
      if (!(val > best)) continue;
      const int i = static_cast<int>(m.object);
      const int tg = m.target < L_ ? static_cast<int>(m.target) : -1;  // -1: Else
      if (hidden_else_move(i, tg)) continue;
      Eigen::Isometry3d f;
      if (tg < 0) {
        if (!worst_else_sample(i, m.to, f)) continue;
      } else {
        f = world_.position_pose(m.target);
      }
      if (!placement_ok(i, f)) continue;
      best = val, best_obj = i, best_tg = tg, best_f = f;
      if (tick_mode_) best_to = m.to;
    }
    if (best_obj < 0) return;
    if (!human_move(best_obj, best_tg, best_f, "value " + fmt(best))) return;
    if (tick_mode_) adv_q_ = ex_.step(adv_q_, ex_.letter(best_to)), adv_v_ = best_to, --adv_h_;
  }
}

void Runner::scripted_turn(int step) {
  for (const ScriptedMove& m : opts_.human.script) {
    if (m.before != step) continue;
    const std::string name = scene_.objects[static_cast<std::size_t>(m.object)].name;
    if (m.object == w_.held) {
      event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: " + name + " is in the hand");
      continue;
    }
    Eigen::Isometry3d f;
    if (m.target >= 0) {
      if (location_occupied(static_cast<std::uint32_t>(m.target), m.object) ||
          position_of(w_.frame[static_cast<std::size_t>(m.object)]) == m.target) {
        event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: " +
                                        scene_.locations[static_cast<std::size_t>(m.target)].name + " is occupied");
        continue;
      }
      f = world_.position_pose(static_cast<std::uint32_t>(m.target));
    }
    if (std::string why; !supports_hold_after(m.object, m.target, &why)) {
      event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: " + why);
      continue;
    }
    if (m.target < 0 && m.else_xy) {
      const Eigen::Isometry3d c = scene_.else_region ? to_iso(scene_.else_region->pose) : Eigen::Isometry3d::Identity();
      f = c;
      f.translation().x() = (*m.else_xy)[0];
      f.translation().y() = (*m.else_xy)[1];
    } else if (m.target < 0 && !free_else_sample(m.object, f)) {
      event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: no free Else sample");
      continue;
    }
    if (!human_move(m.object, m.target, f, "script line " + std::to_string(m.line))) return;
  }
}

void Runner::human_turn(int step) {
  switch (opts_.human.kind) {
    case HumanModel::Kind::Random: random_turn(); break;
    case HumanModel::Kind::Adversarial: adversarial_turn(); break;
    case HumanModel::Kind::Scripted: scripted_turn(step); break;
  }
}

}  // namespace rsc::sim
