// The tick model (docs/runtime.md "The tick model", issue 19): one Executive::tick(obs, t)
// per control cycle. A controller at a fixed rate drives the sample workcell: the arm follows
// each witness motion at a joint speed, grab and drop approach, close / open the gripper and
// retreat; the executive is ticked every cycle. Idempotent at rest, Executing with progress
// along a motion, arrival confirms, grab / drop confirmed from the gripper, Stalled after a
// timeout in seconds, Diverged outside the tube; the C API gives the same decisions.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "rsc/executive.hpp"
#include "rsc_runtime.h"
#include "sample_game.hpp"
#include "tick_cell.hpp"

namespace rsc::rt {
namespace {

bool new_action(DecisionStatus s) { return s == DecisionStatus::Ok || s == DecisionStatus::NotGuaranteed; }

struct PlayRun {
  bool done = false;
  int actions = 0;
  std::map<DecisionStatus, int> statuses;
  std::vector<std::string> names;
};

PlayRun run_at(double hz, const StrategyTable& t, double seconds = 60) {
  tick::Cell c(t);
  Executive ex(t);
  PlayRun r;
  const double dt = 1.0 / hz;
  for (int k = 0; k * dt < seconds; ++k) {
    const Decision& d = ex.tick(c.obs(), k * dt);
    ++r.statuses[d.status];
    if (d.status == DecisionStatus::Done) {
      r.done = true;
      break;
    }
    if (new_action(d.status) && (r.names.empty() || d.confirmed || r.actions == 0)) {
      if (r.actions == 0 || d.confirmed) {
        ++r.actions;
        r.names.push_back(d.name);
        c.start(d);
      }
    }
    c.step(dt);
  }
  return r;
}

TEST(Tick, NominalPlayFinishesAtAFixedRate) {
  const StrategyTable t = sample::make_table();
  for (double hz : {100.0, 1000.0}) {
    const PlayRun r = run_at(hz, t);
    EXPECT_TRUE(r.done) << hz << " Hz";
    EXPECT_EQ(r.statuses.count(DecisionStatus::NoProgress), 0u);
    EXPECT_EQ(r.statuses.count(DecisionStatus::Stalled), 0u);
    EXPECT_EQ(r.statuses.count(DecisionStatus::Diverged), 0u);
    EXPECT_EQ(r.statuses.count(DecisionStatus::NeedsPlanning), 0u);
    EXPECT_GT(r.statuses.at(DecisionStatus::Executing), 10);
    EXPECT_GE(r.actions, 4);
  }
  // the same play at either rate
  EXPECT_EQ(run_at(100, t).names, run_at(1000, t).names);
}

TEST(Tick, IdempotentAtRest) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const Decision first = ex.tick(c.obs(), 0.0);
  ASSERT_EQ(first.status, DecisionStatus::Ok) << first.reason;
  for (int k = 1; k < 5000; ++k) {  // 50 s at 100 Hz: no timeout while the arm has not left its start
    const Decision& d = ex.tick(c.obs(), 0.01 * k);
    ASSERT_EQ(d.status, DecisionStatus::Ok) << k << ": " << d.reason;
    ASSERT_EQ(d.row, first.row);
    ASSERT_EQ(d.path, first.path);
    ASSERT_EQ(d.name, first.name);
    ASSERT_EQ(d.reason, first.reason);
  }
}

TEST(Tick, ExecutingWithProgressAndArrivalConfirms) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const Decision first = ex.tick(c.obs(), 0.0);
  ASSERT_EQ(first.status, DecisionStatus::Ok);
  ASSERT_EQ(first.action.kind, ActionKind::Transit);
  c.start(first);
  double last = 0, time = 0;
  int executing = 0;
  for (int k = 1; k < 1000; ++k) {
    c.step(0.01);
    time = 0.01 * k;
    const Decision& d = ex.tick(c.obs(), time);
    if (d.status == DecisionStatus::Ok && !d.confirmed && executing == 0) {  // not yet off its start
      EXPECT_EQ(d.name, first.name);
      continue;
    }
    if (d.status == DecisionStatus::Executing) {
      ++executing;
      EXPECT_GE(d.progress, last - 1e-9);
      EXPECT_LE(d.progress, 1.0);
      EXPECT_LE(d.tube_distance, 1e-9);
      EXPECT_NEAR(d.elapsed, time, 1e-9);
      EXPECT_EQ(d.name, first.name);
      last = d.progress;
      continue;
    }
    ASSERT_TRUE(d.confirmed) << to_string(d.status) << ": " << d.reason;
    EXPECT_EQ(d.status, DecisionStatus::Ok);
    EXPECT_EQ(d.action.kind, ActionKind::Grab);
    EXPECT_TRUE(d.guaranteed);
    break;
  }
  EXPECT_GT(executing, 50);
  EXPECT_GT(last, 0.9);
}

TEST(Tick, GrabAndDropConfirmedFromTheGripper) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  Decision d = ex.tick(c.obs(), 0.0);
  c.start(d);
  double time = 0;
  bool saw_grab = false, saw_half = false;
  for (int k = 1; k < 5000 && !saw_grab; ++k) {
    c.step(0.01);
    time = 0.01 * k;
    const Decision& e = ex.tick(c.obs(), time);
    if (e.confirmed) {
      if (d.action.kind == ActionKind::Grab) {
        saw_grab = true;
        EXPECT_EQ(c.held, static_cast<int>(d.action.object));
        EXPECT_EQ(e.action.kind, ActionKind::Transfer);
        EXPECT_EQ(e.status, DecisionStatus::Ok) << "the transfer starts where the grab retreated to: " << e.reason;
      }
      d = e;
      c.start(d);
    } else if (d.action.kind == ActionKind::Grab && c.held >= 0) {
      EXPECT_EQ(e.status, DecisionStatus::Executing) << e.reason;  // closed, not yet back
      saw_half = saw_half || e.progress == 0.5;
    }
  }
  EXPECT_TRUE(saw_grab);
  EXPECT_TRUE(saw_half);
}

// The arm leaves its start and stops halfway: Executing, then Stalled once stall_timeout
// seconds have passed — the same time at 100 Hz and at 1 kHz (not a number of calls).
double stall_time(double hz) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const Decision first = ex.tick(c.obs(), 0.0);
  c.start(first);
  const double dt = 1.0 / hz;
  for (int k = 1; k * dt < 10; ++k) {
    if (k * dt < 0.3) c.step(dt);  // moves for 0.3 s, then stops
    const Decision& d = ex.tick(c.obs(), k * dt);
    if (d.status == DecisionStatus::Stalled) {
      EXPECT_NE(d.reason.find("stall_timeout"), std::string::npos) << d.reason;
      EXPECT_GT(d.progress, 0.0);
      return k * dt;
    }
    if (k * dt > 0.1) {
      EXPECT_EQ(d.status, DecisionStatus::Executing) << d.reason;  // off its start
    }
  }
  return -1;
}

TEST(Tick, StalledAfterATimeoutInSeconds) {
  const double t100 = stall_time(100), t1k = stall_time(1000);
  const double timeout = ExecutiveOptions{}.stall_timeout;
  EXPECT_GT(t100, 0.3 + timeout - 0.02);
  EXPECT_LT(t100, 0.3 + timeout + 0.05);
  EXPECT_NEAR(t100, t1k, 0.02);
}

TEST(Tick, DivergedOutsideTheTube) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const Decision first = ex.tick(c.obs(), 0.0);
  c.start(first);
  for (int k = 1; k <= 20; ++k) {
    c.step(0.01);
    const DecisionStatus s = ex.tick(c.obs(), 0.01 * k).status;
    ASSERT_EQ(s, k <= 5 ? s : DecisionStatus::Executing);  // Ok while within joint_tolerance of the start
  }
  c.q[1] += ExecutiveOptions{}.tube_radius + 0.05;  // pushed off the motion
  const Decision& d = ex.tick(c.obs(), 0.21);
  EXPECT_EQ(d.status, DecisionStatus::Diverged) << d.reason;
  EXPECT_GT(d.tube_distance, ExecutiveOptions{}.tube_radius);
  EXPECT_NE(d.reason.find("tube_radius"), std::string::npos) << d.reason;
  c.q[1] -= ExecutiveOptions{}.tube_radius + 0.05;  // back on it
  EXPECT_EQ(ex.tick(c.obs(), 0.22).status, DecisionStatus::Executing);
}

TEST(Tick, AHumanMoveMidMotionIsCountedAndTheActionGoesOn) {
  // The first transit goes to a (at l0); mid-way a human moves b from the Else sample to
  // l2: one move, and the transit to a goes on (its target did not change).
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const Decision first = ex.tick(c.obs(), 0.0);
  ASSERT_EQ(first.action, Action::transit(0, 0)) << first.name;
  c.start(first);
  for (int k = 1; k <= 20; ++k) {
    c.step(0.01);
    const DecisionStatus s = ex.tick(c.obs(), 0.01 * k).status;
    ASSERT_EQ(s, k <= 5 ? s : DecisionStatus::Executing);  // Ok while within joint_tolerance of the start
  }
  c.poses[1] = {t.location_geom[2].xyz, t.location_geom[2].quat};
  c.step(0.01);
  const Decision& d = ex.tick(c.obs(), 0.21);
  EXPECT_EQ(d.new_human_moves, 1u);
  EXPECT_EQ(d.human_moves, 1u);
  EXPECT_EQ(ex.human_moves(), 1u);
  if (d.action == first.action) {
    EXPECT_EQ(d.status, DecisionStatus::Executing) << d.reason;
    EXPECT_GT(d.progress, 0.0);
  } else {
    EXPECT_TRUE(d.status == DecisionStatus::Ok || d.status == DecisionStatus::NeedsPlanning) << d.reason;
  }
}

TEST(Tick, AHumanMovingTheObjectAtTheHandLeavesItHovering) {
  // After drop(a at l1) the hand is AT(a, top) at l1's pre-grasp and the next action starts;
  // a human then moves a to l2: the hand hovers at l1 (HOVER(l1, top)), as in the game —
  // not AT(a) with a elsewhere (which would answer a grab at the wrong place).
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  Decision d = ex.tick(c.obs(), 0.0);
  c.start(d);
  double now = 0;
  for (int k = 1; k < 20000; ++k) {
    c.step(0.01);
    now = 0.01 * k;
    const Decision& e = ex.tick(c.obs(), now);
    if (!e.confirmed) continue;
    const bool after_drop = d.action.kind == ActionKind::Drop;
    d = e;
    c.start(d);
    if (after_drop) break;
  }
  ASSERT_EQ(ex.state().ee.kind, EeKind::At) << state_name(t, ex.state());
  const std::uint32_t i = ex.state().ee.object, from = ex.state().loc[i];
  const std::uint32_t to = from == 2 ? 1 : 2;
  ASSERT_EQ(find_object(t, "a"), static_cast<int>(i));
  c.poses[i] = {t.location_geom[to].xyz, t.location_geom[to].quat};
  const Decision& e = ex.tick(c.obs(), now + 0.01);
  EXPECT_EQ(e.new_human_moves, 1u);
  EXPECT_EQ(ex.state().loc[i], to);
  EXPECT_EQ(ex.state().ee, Ee::hover(from, 0)) << state_name(t, ex.state());
  EXPECT_NE(e.action.kind, ActionKind::Grab) << e.name;
}

TEST(Tick, ARefusedTickIsNotOkAndTheActionResumes) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const Decision first = ex.tick(c.obs(), 0.0);
  c.start(first);
  c.step(0.1);
  ASSERT_EQ(ex.tick(c.obs(), 0.05).status, DecisionStatus::Executing);
  ContinuousObs bad = c.obs();
  bad.objects[0].quat = {0, 0, 0, 0};  // perception not ready
  const Decision& r = ex.tick(bad, 0.06);
  EXPECT_EQ(r.status, DecisionStatus::ObservationRefused);
  EXPECT_NE(r.reason.find("quaternion"), std::string::npos) << r.reason;
  c.step(0.01);
  const Decision& d = ex.tick(c.obs(), 0.07);
  EXPECT_EQ(d.status, DecisionStatus::Executing) << d.reason;
  EXPECT_EQ(d.name, first.name);
  // time going backwards is refused too
  EXPECT_EQ(ex.tick(c.obs(), 0.01).status, DecisionStatus::ObservationRefused);
}

TEST(Tick, NamesLookUpObjects) {
  const StrategyTable t = sample::make_table();
  EXPECT_EQ(find_object(t, "b"), 1);
  EXPECT_EQ(find_object(t, "c"), -1);
  EXPECT_EQ(find_location(t, "l2"), 2);
  EXPECT_EQ(find_grasp(t, "side"), 1);
  const std::string bytes = write_table(t);
  rsc_table* ct = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
  ASSERT_NE(ct, nullptr);
  EXPECT_EQ(rsc_table_object_index(ct, "a"), 0);
  EXPECT_EQ(rsc_table_object_index(ct, "zz"), -1);
  EXPECT_EQ(rsc_table_object_index(ct, nullptr), -1);
  EXPECT_EQ(rsc_table_location_index(ct, "l1"), 1);
  EXPECT_EQ(rsc_table_grasp_index(ct, "top"), 0);
  rsc_table_free(ct);
}

TEST(Tick, TheCApiTicksTheSameDecisions) {
  const StrategyTable t = sample::make_table();
  const std::string bytes = write_table(t);
  rsc_table* ct = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
  ASSERT_NE(ct, nullptr);
  rsc_exec* ce = rsc_exec_create(ct, nullptr);
  EXPECT_STREQ(rsc_version(), RSC_VERSION_STRING);
  EXPECT_EQ(rsc_format_version(), kFormatVersion);
  tick::Cell c(t);
  Executive ex(t);
  rsc_decision cd = RSC_DECISION_INIT;
  rsc_decision small = cd;
  small.size = 8;
  double poses[14];
  bool done = false;
  int actions = 0;
  for (int k = 0; k < 6000 && !done; ++k) {
    const ContinuousObs o = c.obs();
    for (std::size_t i = 0; i < 2; ++i) {
      for (int a = 0; a < 3; ++a) poses[7 * i + a] = o.objects[i].xyz[a];
      for (int a = 0; a < 4; ++a) poses[7 * i + 3 + a] = o.objects[i].quat[a];
    }
    ASSERT_EQ(rsc_exec_tick(ce, poses, 2, o.joints.data(), 2, o.held_object, o.held_grasp, 0.01 * k, &cd), RSC_OK);
    if (k == 0) {
      EXPECT_EQ(rsc_exec_tick(ce, poses, 2, o.joints.data(), 2, -1, -1, 0.0, &small), RSC_ERR_INVALID_ARGUMENT);
    }
    const Decision& d = ex.tick(o, 0.01 * k);
    ASSERT_EQ(cd.status, static_cast<int>(d.status)) << k;
    EXPECT_EQ(cd.row, d.row);
    EXPECT_EQ(cd.progress, d.progress);
    EXPECT_EQ(cd.confirmed, d.confirmed ? 1 : 0);
    EXPECT_STREQ(cd.reason, d.reason.c_str());
    done = d.status == DecisionStatus::Done;
    if (new_action(d.status) && (actions == 0 || d.confirmed)) ++actions, c.start(d);
    c.step(0.01);
  }
  EXPECT_TRUE(done);
  rsc_exec_free(ce);
  rsc_table_free(ct);
}

}  // namespace
}  // namespace rsc::rt
