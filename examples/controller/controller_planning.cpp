// A closed-loop controller that serves the executive's planning requests with the companion
// planning library (rsc/planning.hpp, docs/runtime.md "The planning library"), against a
// scripted world: a human has left OBJECT at an Else pose the table has no motion for
// (x, y, turned by yaw about the vertical), and the arm starts DQ rad off home on its first
// joint. Perceive (exact poses, the joints, what the gripper holds), observe, decide; an Ok
// decision's witness motion is executed, a NeedsPlanning one is planned — collision-checked
// against the objects where they are — and executed. Exit 0 when the task is done.
//
//   controller_planning TABLE.rstrat SCENE.rscene [OBJECT X Y YAW [DQ]]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "rsc/executive.hpp"
#include "rsc/planning.hpp"

namespace rt = rsc::rt;

int main(int argc, char** argv) {
  if (argc != 3 && argc != 7 && argc != 8) {
    std::fprintf(stderr, "usage: %s TABLE.rstrat SCENE.rscene [OBJECT X Y YAW [DQ]]\n", argv[0]);
    return 2;
  }
  rt::LoadResult loaded = rt::load_table_file(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "error: %s (%s)\n", loaded.message.c_str(), rt::to_string(loaded.error));
    return 2;
  }
  auto table = std::make_shared<const rt::StrategyTable>(std::move(loaded.table));
  const rt::StrategyTable& t = *table;
  std::string diag;
  std::unique_ptr<rsc::planning::Planner> planner = rsc::planning::Planner::load(argv[2], table, &diag);
  if (!planner) {
    std::fprintf(stderr, "%s", diag.c_str());
    return 2;
  }
  std::string error;
  std::optional<rt::Executive> made = rt::Executive::create(table, &error);
  if (!made) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 2;
  }
  rt::Executive& ex = *made;

  // The world: every object at the location the table's initial state has it (the scene's
  // start), the hand empty at home; then the human's leftover and the arm's offset.
  rt::ContinuousObs w;
  const rt::AbstractState& v0 = t.states[t.initial_state];
  for (std::uint32_t i = 0; i < t.objects.size(); ++i) {
    const std::uint32_t l = v0.loc[i];
    const rt::PlaceGeom& g = l < t.locations.size() ? t.location_geom[l] : t.else_samples[0];
    w.objects.push_back({g.xyz, g.quat});
  }
  w.joints = t.home;
  if (argc >= 7) {
    std::uint32_t i = 0;
    while (i < t.objects.size() && t.objects[i] != argv[3]) ++i;
    if (i == t.objects.size()) {
      std::fprintf(stderr, "error: no object `%s` in the table\n", argv[3]);
      return 2;
    }
    const double yaw = std::atof(argv[6]);
    w.objects[i] = {{std::atof(argv[4]), std::atof(argv[5]), 0}, {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)}};
    std::printf("human left %s at (%s, %s) turned by %s rad\n", argv[3], argv[4], argv[5], argv[6]);
  }
  if (argc == 8) w.joints[0] += std::atof(argv[7]);
  std::printf("scene: %s, %zu objects, planner loaded\n", t.scene.c_str(), t.objects.size());

  bool at_planned_pregrasp = false;  // the hand stands at a pre-grasp planned at run time
  for (int step = 0; step < 40; ++step) {
    // Perceive and observe. A run-time pre-grasp is no configuration of the table (γ would
    // call it ELSE): give the hand's value with the continuous observation. AT the object
    // planned for while it is still in Else; if a human took it away, the hand hovers at
    // an Else pre-grasp, as the game has it (docs/runtime.md "After a Target motion").
    const rt::ObserveResult* r = nullptr;
    if (at_planned_pregrasp) {
      std::optional<rt::AbstractState> s = ex.classify(w, &error);
      if (!s) {
        std::fprintf(stderr, "observation refused: %s\n", error.c_str());
        return 1;
      }
      const auto L = static_cast<std::uint32_t>(t.locations.size());
      rt::Ee ee = ex.state().ee;
      if (ee.kind == rt::EeKind::At && s->loc[ee.object] != L) ee = rt::Ee::hover(L, ee.grasp);
      r = &ex.observe_continuous(w, ee);
    } else {
      r = &ex.observe_continuous(w);
    }
    if (!r->ok) {
      std::fprintf(stderr, "observation refused: %s\n", r->error.c_str());
      return 1;
    }
    const rt::Decision& d = ex.next();
    if (d.status == rt::DecisionStatus::Done) {
      std::printf("result: done after %d steps\n", step);
      return 0;
    }
    std::vector<std::vector<double>> motion(d.motion.begin(), d.motion.end());
    switch (d.status) {
      case rt::DecisionStatus::Ok:
      case rt::DecisionStatus::NotGuaranteed: break;
      case rt::DecisionStatus::NeedsPlanning: {
        const rsc::planning::PlanResult p = planner->plan(d, w);
        std::printf("step %d: %s needs planning (%s): %s: %s\n", step, d.name.c_str(),
                    d.plan.kind == rt::PlanKind::Target ? "target" : "connect", rsc::planning::to_string(p.status),
                    p.reason.c_str());
        if (!p.ok()) return 1;
        motion = p.path;
        break;
      }
      case rt::DecisionStatus::Done:
      case rt::DecisionStatus::NoAction:
      case rt::DecisionStatus::NoProgress:
      case rt::DecisionStatus::NotObserved:
      case rt::DecisionStatus::ObservationRefused:
      case rt::DecisionStatus::Executing:  // tick() only: this controller observes at rest
      case rt::DecisionStatus::Stalled:
      case rt::DecisionStatus::Diverged:
        std::printf("result: %s: %s\n", rt::to_string(d.status), d.reason.c_str());
        return 1;
    }
    // Execute (a perfect robot: the joints follow the motion; the gripper grabs and drops).
    const rt::Action& a = d.action;
    switch (a.kind) {
      case rt::ActionKind::Transit:
      case rt::ActionKind::Transfer:
        if (!motion.empty()) w.joints = motion.back();
        std::printf("step %d: %s, %zu waypoints\n", step, d.name.c_str(), motion.size());
        break;
      case rt::ActionKind::Grab:
        w.held_object = static_cast<int>(a.object);
        w.held_grasp = static_cast<int>(a.grasp);
        std::printf("step %d: %s\n", step, d.name.c_str());
        break;
      case rt::ActionKind::Drop:
        w.objects[a.object] = {t.location_geom[a.location].xyz, t.location_geom[a.location].quat};
        w.held_object = w.held_grasp = -1;
        std::printf("step %d: %s\n", step, d.name.c_str());
        break;
    }
    // The executive is told the action is done (the planned pre-grasp cannot be perceived as AT).
    at_planned_pregrasp = a.kind == rt::ActionKind::Transit && d.status == rt::DecisionStatus::NeedsPlanning &&
                          d.plan.kind == rt::PlanKind::Target && d.plan.target.empty();
    if (at_planned_pregrasp) ex.action_done();
  }
  std::printf("result: not done after 40 steps\n");
  return 1;
}
