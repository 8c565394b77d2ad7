// A closed-loop controller over the rsc runtime (docs/runtime.md), against a scripted world
// built from the table's own geometry: perceive (object poses with ±2 mm noise, the joints,
// what the gripper holds), observe, decide, execute the decision's motion, handle human
// moves and planning requests.
//
//   controller TABLE.rstrat [STEP:OBJECT:PLACE ...]
//
// Each STEP:OBJECT:PLACE is a human move made before robot step STEP (PLACE is a location
// name, or "else": a free Else sample). The robot executes the witness motion of each
// decision (its joints end at the last waypoint), grab attaches the object to the hand, drop
// puts it at the location. A NeedsPlanning decision of kind Connect is served with a direct
// connecting motion (this world has no obstacles; a real controller plans it, e.g. with the
// planning library rsc/planning.hpp: see controller_planning.cpp). Exit 0 when the task is
// done, 1 otherwise.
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
  for (int i = 2; i < argc; ++i) {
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
  for (int step = 0; step < 100; ++step) {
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
        std::printf("step %d: human move of %s skipped (held, or no free place there)\n", step, t.objects[m.object].c_str());
        continue;
      }
      w.poses[m.object] = {target->xyz, target->quat};
      std::printf("step %d: a human puts %s at %s\n", step, t.objects[m.object].c_str(),
                  m.place < L ? t.locations[m.place].c_str() : "an Else sample");
    }
    // perceive and observe
    obs.objects = w.poses;
    for (auto& p : obs.objects)
      for (double& x : p.xyz) x += noise(rng);
    obs.joints = w.joints;
    obs.held_object = w.held;
    obs.held_grasp = w.grasp;
    const rsc::rt::ObserveResult& r = ex.observe_continuous(obs);
    if (!r.ok) {
      std::printf("step %d: observation refused: %s\n", step, r.error.c_str());
      return 1;
    }
    if (r.human_moves > 0)
      for (const HumanMove& m : script)
        if (m.step == step)
          std::printf("step %d: human moved %s; human moves so far %u (now %s)\n", step, t.objects[m.object].c_str(),
                      ex.human_moves(), rsc::rt::state_name(t, ex.state()).c_str());
    // decide
    const rsc::rt::Decision& d = ex.next();
    std::printf("step %d: %s %s  bound %.4g  humans %u  q %u%s%s\n", step, rsc::rt::to_string(d.status),
                d.name.c_str(), d.value, d.human_moves, d.q, d.reason.empty() ? "" : "  -- ", d.reason.c_str());
    switch (d.status) {
      case rsc::rt::DecisionStatus::Done: std::printf("result: done\n"); return 0;
      case rsc::rt::DecisionStatus::NoAction:
      case rsc::rt::DecisionStatus::NoProgress: std::printf("result: stopped (%s)\n", rsc::rt::to_string(d.status)); return 1;
      case rsc::rt::DecisionStatus::NeedsPlanning:
        if (d.plan.kind != rsc::rt::PlanKind::Connect) {
          std::printf("result: stopped (a motion to an off-sample pose must be planned)\n");
          return 1;
        }
        std::printf("        connecting motion of %.3g rad to the witness's start\n", d.plan.start_gap);
        w.joints = d.motion.front();
        break;
      case rsc::rt::DecisionStatus::Ok:
      case rsc::rt::DecisionStatus::NotGuaranteed: break;
    }
    // execute
    switch (d.action.kind) {
      case rsc::rt::ActionKind::Transit:
      case rsc::rt::ActionKind::Transfer:
        if (!d.motion.empty()) {
          std::printf("        witness motion: %zu waypoints\n", d.motion.size());
          w.joints = d.motion.back();
        }
        break;
      case rsc::rt::ActionKind::Grab:
        w.held = static_cast<int>(d.action.object);
        w.grasp = static_cast<int>(d.action.grasp);
        break;
      case rsc::rt::ActionKind::Drop:
        w.poses[d.action.object] = {t.location_geom[d.action.location].xyz, t.location_geom[d.action.location].quat};
        w.held = w.grasp = -1;
        break;
    }
  }
  std::printf("result: step limit\n");
  return 1;
}
