// A workcell at a control rate for the tick model's tests and benchmark (tick_test.cpp,
// bench/runtime_loop.cpp): true object poses, joints and gripper, and a controller that
// executes the executive's decisions. Objects start where the table's initial state says
// (Else objects on the Else samples, in order).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "rsc/executive.hpp"

namespace rsc::rt::tick {

// The workcell at a control rate: true poses, joints, gripper; a controller that
// executes the executive's decisions (motions at `speed` rad/s along the waypoints; grab /
// drop: 0.1 s approach of 0.1 rad, the gripper, 0.1 s retreat).
struct Cell {
  const StrategyTable& t;
  std::vector<ObjPose> poses;
  std::vector<double> q;
  int held = -1, grasp = -1;
  // the action being executed
  std::vector<std::vector<double>> path;
  std::size_t seg = 0;
  double speed = 1.0;  // rad/s (max-norm)
  Action act;
  int phase = -1;  // grab / drop: 0 approach, 1 gripper, 2 retreat, 3 done
  double phase_t = 0;
  std::vector<double> rest;

  explicit Cell(const StrategyTable& tab) : t(tab) {
    std::size_t s = 0;
    for (std::uint32_t code : t.states[t.initial_state].loc) {
      const PlaceGeom& g = code < t.locations.size() ? t.location_geom[code] : t.else_samples[s++ % t.else_samples.size()];
      poses.push_back({g.xyz, g.quat});
    }
    q = t.home;
  }
  /// The observation into `o` (no allocation once `o` has its sizes).
  void observe_into(ContinuousObs& o) const {
    o.objects = poses;
    o.joints = q;
    o.held_object = held;
    o.held_grasp = grasp;
  }
  ContinuousObs obs() const {
    ContinuousObs o;
    o.objects = poses;
    o.joints = q;
    o.held_object = held;
    o.held_grasp = grasp;
    return o;
  }
  void start(const Decision& d) {
    act = d.action;
    path.assign(1, q);  // from where the arm is (within the tolerances of the motion's start)
    path.insert(path.end(), d.motion.begin(), d.motion.end());
    seg = 0;
    phase = act.kind == ActionKind::Grab || act.kind == ActionKind::Drop ? 0 : -1;
    phase_t = 0;
    rest = q;
  }
  // Advances the world by dt.
  void step(double dt) {
    if (!path.empty() && seg + 1 < path.size()) {
      double budget = speed * dt;
      while (budget > 0 && seg + 1 < path.size()) {
        const auto& b = path[seg + 1];
        double d = 0;
        for (std::size_t j = 0; j < q.size(); ++j) d = std::max(d, std::fabs(b[j] - q[j]));
        if (d <= budget) {
          q = b, budget -= d, ++seg;
        } else {
          for (std::size_t j = 0; j < q.size(); ++j) q[j] += (b[j] - q[j]) * budget / d;
          budget = 0;
        }
      }
      return;
    }
    if (phase < 0 || phase > 2) return;
    phase_t += dt;
    if (phase == 0) {  // approach
      q = rest;
      q[1] += 0.1 * std::min(1.0, phase_t / 0.1);
      if (phase_t >= 0.1) phase = 1, phase_t = 0;
    } else if (phase == 1) {  // gripper
      if (act.kind == ActionKind::Grab) held = static_cast<int>(act.object), grasp = static_cast<int>(act.grasp);
      else {
        poses[act.object] = {t.location_geom[act.location].xyz, t.location_geom[act.location].quat};
        held = grasp = -1;
      }
      phase = 2, phase_t = 0;
    } else {  // retreat
      q = rest;
      q[1] += 0.1 * std::max(0.0, 1.0 - phase_t / 0.1);
      if (phase_t >= 0.1) q = rest, phase = 3;
    }
  }
};

}  // namespace rsc::rt::tick
