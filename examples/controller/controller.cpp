// A closed-loop controller over the rsc runtime at a fixed control rate (docs/runtime.md
// "The tick model"), against a scripted world built from the table's own geometry. Every
// cycle (100 Hz, simulated time): perceive (object poses with ±2 mm noise, the joints, what
// the gripper holds), Executive::tick, and advance the arm: it follows each decision's
// witness motion at 1 rad/s from where it is; grab / drop approach, close / open the gripper
// and retreat (0.1 s each).
//
//   controller TABLE.rstrat [STEP:OBJECT:PLACE ...] [--rate HZ]
//
// Each STEP:OBJECT:PLACE is a human move made before robot step STEP (PLACE is a location
// name, or "else": a free Else sample), while the arm is on its way. A NeedsPlanning
// decision of kind Connect is served with a direct connecting motion (this world has no
// obstacles; a real controller plans it, e.g. with the planning library rsc/planning.hpp:
// see controller_planning.cpp). Exit 0 when the task is done, 1 otherwise (Stalled,
// Diverged, NoAction, a refused observation...).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "rsc/executive.hpp"

namespace {

struct HumanMove {
  int step = 0;
  std::uint32_t object = 0;
  std::uint32_t place = 0;  // location, or L for a free Else sample
};

bool parse_move(const rsc::rt::StrategyTable& t, const std::string& s, HumanMove* m) {
  const auto a = s.find(':'), b = s.rfind(':');
  if (a == std::string::npos || a == b) return false;
  m->step = std::atoi(s.substr(0, a).c_str());
  const std::string obj = s.substr(a + 1, b - a - 1), place = s.substr(b + 1);
  bool found = false;
  for (std::uint32_t i = 0; i < t.objects.size(); ++i)
    if (t.objects[i] == obj) m->object = i, found = true;
  if (!found) return false;
  if (place == "else") {
    m->place = static_cast<std::uint32_t>(t.locations.size());
    return true;
  }
  for (std::uint32_t l = 0; l < t.locations.size(); ++l)
    if (t.locations[l] == place) return m->place = l, true;
  return false;
}

// The scripted world: true object poses, joints, the gripper.
struct World {
  std::vector<rsc::rt::ObjPose> poses;
  std::vector<double> joints;
  int held = -1, grasp = -1;
};

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// A place (location or Else sample) no object but `except` stands on.
bool free_place(const World& w, const rsc::rt::PlaceGeom& g, std::uint32_t except) {
  for (std::uint32_t j = 0; j < w.poses.size(); ++j)
    if (j != except && static_cast<int>(j) != w.held && dist(w.poses[j].xyz, g.xyz) <= g.tolerance) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s TABLE.rstrat [STEP:OBJECT:PLACE ...]\n", argv[0]);
    return 2;
  }
  rsc::rt::LoadResult loaded = rsc::rt::load_table_file(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "error: %s (%s)\n", loaded.message.c_str(), rsc::rt::to_string(loaded.error));
    return 2;
  }
  const rsc::rt::StrategyTable& t = loaded.table;
  if (t.dof == 0 || t.else_samples.empty()) {
    std::fprintf(stderr, "error: the table has no geometry for continuous observations\n");
    return 2;
  }
  std::vector<HumanMove> script;
  double rate = 100;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--rate" && i + 1 < argc) {
      rate = std::atof(argv[++i]);
      if (!(rate >= 1 && rate <= 100000)) {
        std::fprintf(stderr, "error: --rate takes a control rate in Hz (1..100000)\n");
        return 2;
      }
      continue;
    }
    HumanMove m;
    if (!parse_move(t, argv[i], &m)) {
      std::fprintf(stderr, "error: bad human move '%s' (STEP:OBJECT:PLACE)\n", argv[i]);
      return 2;
    }
    script.push_back(m);
  }
  std::printf("%s", rsc::rt::describe_table(t).c_str());
  const auto L = static_cast<std::uint32_t>(t.locations.size());

  // The world starts where the table's initial state says (Else objects on the samples).
  World w;
  std::size_t next_sample = 0;
  for (std::uint32_t code : t.states[t.initial_state].loc) {
    const rsc::rt::PlaceGeom& g = code < L ? t.location_geom[code] : t.else_samples[next_sample++ % t.else_samples.size()];
    w.poses.push_back({g.xyz, g.quat});
  }
  w.joints = t.home;

  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> noise(-0.002, 0.002);
  rsc::rt::ContinuousObs obs;  // reused every cycle
  rsc::rt::Executive ex(t);
  const double dt = 1.0 / rate;
  // The action being executed: the joint path (from where the arm was), or a grab / drop phase.
  std::vector<std::vector<double>> path;
  std::size_t seg = 0;
  rsc::rt::Action act;
  int phase = -1;  // grab / drop: 0 approach, 1 gripper, 2 retreat, 3 back
  double phase_t = 0;
  std::vector<double> rest;
  int step = 0;  // robot actions started
  std::string moved;  // the objects the script moved last
  for (long k = 0; k < static_cast<long>(600 * rate); ++k) {
    const double now = k * dt;
    // perceive and tick
    obs.objects = w.poses;
    for (auto& p : obs.objects)
      for (double& x : p.xyz) x += noise(rng);
    obs.joints = w.joints;
    obs.held_object = w.held;
    obs.held_grasp = w.grasp;
    const rsc::rt::Decision& d = ex.tick(obs, now);
    if (d.new_human_moves > 0)
      std::printf("%.2f s: human moved %s; human moves so far %u (now %s)\n", now, moved.c_str(), ex.human_moves(),
                  rsc::rt::state_name(t, ex.state()).c_str());
    const bool new_end = !d.motion.empty() && !path.empty() && d.motion.back() != path.back();
    const bool fresh = d.status != rsc::rt::DecisionStatus::Executing &&
                       (d.confirmed || step == 0 || !(d.action == act) || new_end);
    switch (d.status) {
      case rsc::rt::DecisionStatus::Done: std::printf("%.2f s: done\nresult: done\n", now); return 0;
      case rsc::rt::DecisionStatus::Executing: break;
      case rsc::rt::DecisionStatus::ObservationRefused:
        std::printf("%.2f s: observation refused: %s\n", now, d.reason.c_str());
        return 1;
      case rsc::rt::DecisionStatus::NoAction:
      case rsc::rt::DecisionStatus::NoProgress:
      case rsc::rt::DecisionStatus::Stalled:
      case rsc::rt::DecisionStatus::Diverged:
      case rsc::rt::DecisionStatus::NotObserved:
        std::printf("%.2f s: %s: %s\nresult: stopped (%s)\n", now, rsc::rt::to_string(d.status), d.reason.c_str(),
                    rsc::rt::to_string(d.status));
        return 1;
      case rsc::rt::DecisionStatus::NeedsPlanning:
        if (d.plan.kind != rsc::rt::PlanKind::Connect) {
          std::printf("result: stopped (a motion to an off-sample pose must be planned)\n");
          return 1;
        }
        [[fallthrough]];
      case rsc::rt::DecisionStatus::Ok:
      case rsc::rt::DecisionStatus::NotGuaranteed:
        if (!fresh) break;
        ++step;
        std::printf("step %d (%.2f s): %s %s  bound %.4g  humans %u  q %u%s%s\n", step, now, rsc::rt::to_string(d.status),
                    d.name.c_str(), d.value, d.human_moves, d.q, d.reason.empty() ? "" : "  -- ", d.reason.c_str());
        act = d.action;
        path.assign(1, w.joints);  // a connecting segment from where the arm is (within the tolerances)
        path.insert(path.end(), d.motion.begin(), d.motion.end());
        seg = 0;
        phase = act.kind == rsc::rt::ActionKind::Grab || act.kind == rsc::rt::ActionKind::Drop ? 0 : -1;
        phase_t = 0;
        rest = w.joints;
        if (!d.motion.empty()) std::printf("        witness motion: %zu waypoints\n", d.motion.size());
        // human moves scripted before this step, made while the arm moves
        for (const HumanMove& m : script) {
          if (m.step != step) continue;
          const rsc::rt::PlaceGeom* target = nullptr;
          if (m.place < L) {
            if (free_place(w, t.location_geom[m.place], m.object)) target = &t.location_geom[m.place];
          } else {
            for (const auto& s : t.else_samples)
              if (!target && free_place(w, s, m.object) && dist(w.poses[m.object].xyz, s.xyz) > s.tolerance) target = &s;
          }
          if (static_cast<int>(m.object) == w.held || !target) {
            std::printf("step %d: human move of %s skipped (held, or no free place there)\n", step,
                        t.objects[m.object].c_str());
            continue;
          }
          w.poses[m.object] = {target->xyz, target->quat};
          moved = t.objects[m.object];
          std::printf("step %d: a human puts %s at %s\n", step, t.objects[m.object].c_str(),
                      m.place < L ? t.locations[m.place].c_str() : "an Else sample");
        }
        break;
    }
    // advance the world by dt
    if (seg + 1 < path.size()) {
      double budget = 1.0 * dt;  // 1 rad/s, max-norm
      while (budget > 0 && seg + 1 < path.size()) {
        const auto& b = path[seg + 1];
        double gap = 0;
        for (std::size_t j = 0; j < w.joints.size(); ++j) gap = std::max(gap, std::fabs(b[j] - w.joints[j]));
        if (gap <= budget) {
          w.joints = b, budget -= gap, ++seg;
        } else {
          for (std::size_t j = 0; j < w.joints.size(); ++j) w.joints[j] += (b[j] - w.joints[j]) * budget / gap;
          budget = 0;
        }
      }
    } else if (phase >= 0 && phase <= 2) {
      phase_t += dt;
      const double a = phase == 0 ? std::min(1.0, phase_t / 0.1) : phase == 2 ? std::max(0.0, 1.0 - phase_t / 0.1) : 1.0;
      w.joints = rest;
      w.joints.back() += 0.1 * a;  // the approach, in the last joint (a stand-in for the Cartesian one)
      if (phase == 1) {
        if (act.kind == rsc::rt::ActionKind::Grab) {
          w.held = static_cast<int>(act.object);
          w.grasp = static_cast<int>(act.grasp);
        } else {
          w.poses[act.object] = {t.location_geom[act.location].xyz, t.location_geom[act.location].quat};
          w.held = w.grasp = -1;
        }
        phase = 2, phase_t = 0;
      } else if (phase_t >= 0.1) {
        if (phase == 0) phase = 1;
        else w.joints = rest, phase = 3;
        phase_t = 0;
      }
    }
  }
  std::printf("result: time limit\n");
  return 1;
}
