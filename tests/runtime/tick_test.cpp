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

// A controller that follows every decision, as docs/runtime.md "The tick model" says: a
// NeedsPlanning decision is "planned" as straight segments (to the witness's start and along
// it, or to plan.target) and reported with set_planned_motion; a grab / drop is executed from
// the end of that motion.
struct Controller {
  tick::Cell& c;
  Executive& ex;
  Decision cur;
  bool on = false;
  void command(const Decision& d) {
    cur = d;
    on = true;
    if (d.status != DecisionStatus::NeedsPlanning) {
      c.start(d);
      return;
    }
    std::vector<std::vector<double>> path{c.q};
    if (!d.motion.empty()) path.insert(path.end(), d.motion.begin(), d.motion.end());
    else path.emplace_back(d.plan.target.begin(), d.plan.target.end());
    EXPECT_TRUE(ex.set_planned_motion(path)) << d.name;
    c.act = d.action;
    c.path = path;
    c.seg = 0;
    const bool gripper = d.action.kind == ActionKind::Grab || d.action.kind == ActionKind::Drop;
    c.phase = gripper ? 0 : -1;
    c.phase_t = 0;
    c.rest = path.back();
  }
  bool is_new(const Decision& d) const {
    if (d.status != DecisionStatus::Ok && d.status != DecisionStatus::NotGuaranteed &&
        d.status != DecisionStatus::NeedsPlanning)
      return false;
    return !on || d.confirmed || !(d.action == cur.action) || d.row != cur.row ||
           (d.status == DecisionStatus::NeedsPlanning) != (cur.status == DecisionStatus::NeedsPlanning);
  }
  // Ticks from `time` on until Done (true) or a failure status / the time limit (false).
  bool finish(double& time, std::map<DecisionStatus, int>* seen = nullptr, double limit = 120) {
    for (; time < limit; time += 0.01) {
      const Decision& d = ex.tick(c.obs(), time);
      if (seen) ++(*seen)[d.status];
      if (d.status == DecisionStatus::Done) return true;
      if (d.status == DecisionStatus::Stalled || d.status == DecisionStatus::Diverged ||
          d.status == DecisionStatus::NoAction || d.status == DecisionStatus::ObservationRefused) {
        ADD_FAILURE() << to_string(d.status) << " at " << time << " during " << cur.name << ": " << d.reason;
        return false;
      }
      if (is_new(d)) command(d);
      c.step(0.01);
    }
    return false;
  }
};

// Every human move (an object to a free location) halfway along each transit / transfer of
// the nominal play whose new decision is a grab / drop: the hand still counts where the
// motion started (docs/runtime.md "The tick model"), so the grab / drop is at that motion's
// start while the arm is halfway. The executive asks for a Connect to that pre-grasp /
// pre-place (NeedsPlanning, plan.target the table's configuration) — never an Ok grab / drop
// the arm cannot execute from where it is — confirms it with the arm back at the pre-grasp,
// counts the move once, and the play finishes guaranteed.
TEST(Tick, AGrabOrDropDecidedMidMotionFirstBringsTheArmToItsPreGrasp) {
  const StrategyTable t = sample::make_table();
  int found = 0;
  for (int m = 0; m < 8; ++m)
    for (std::uint32_t o = 0; o < 2; ++o)
      for (std::uint32_t l = 0; l <= 3; ++l)  // l = 3: the Else sample
        for (double at : {0.25, 0.5, 0.75}) {
        tick::Cell c(t);
        Executive ex(t);
        Controller ctl{c, ex, {}, false};
        int motions = 0;
        double time = 0;
        bool moved = false;
        for (; time < 60 && !moved; time += 0.01) {
          const Decision& d = ex.tick(c.obs(), time);
          if (d.status == DecisionStatus::Done) break;
          if (ctl.is_new(d)) {
            ctl.command(d);
            if (d.action.kind == ActionKind::Transit || d.action.kind == ActionKind::Transfer) ++motions;
          }
          if (motions == m + 1 && d.status == DecisionStatus::Executing && d.progress >= at &&
              (ctl.cur.action.kind == ActionKind::Transit || ctl.cur.action.kind == ActionKind::Transfer) &&
              static_cast<int>(o) != c.held && ex.state().loc[o] != l) {
            bool free = true;
            for (std::uint32_t j = 0; j < 2; ++j) free = free && (j == o || ex.state().loc[j] != l);
            if (!free) break;
            const PlaceGeom& g = l < 3 ? t.location_geom[l] : t.else_samples[0];
            c.poses[o] = {g.xyz, g.quat};  // the human move, mid-motion
            moved = true;
          }
          c.step(0.01);
        }
        if (!moved) continue;
        const Decision d = ex.tick(c.obs(), time);
        ASSERT_EQ(d.new_human_moves, 1u);
        ++found;
        if ((d.action.kind == ActionKind::Grab || d.action.kind == ActionKind::Drop) &&
            d.status != DecisionStatus::Executing) {  // decided away from the arm: a Connect first
          EXPECT_EQ(d.status, DecisionStatus::NeedsPlanning) << d.name << ": " << d.reason;
          EXPECT_EQ(d.plan.kind, PlanKind::Connect);
        }
        time += 0.01;
        if (ctl.is_new(d)) ctl.command(d);
        c.step(0.01);
        const std::uint32_t moves = ex.human_moves();
        std::map<DecisionStatus, int> seen;
        EXPECT_TRUE(ctl.finish(time, &seen)) << "motion " << m << ", object " << o << " to " << l << " at " << at;
        EXPECT_EQ(ex.human_moves(), moves);  // counted once
        EXPECT_FALSE(ex.guarantee_lost());
      }
  EXPECT_GT(found, 20);
}

// A grab decided while the arm is not at its pre-grasp (the hand counts AT(a, top), as after
// a motion a human move replaced part-way, but the joints are elsewhere): NeedsPlanning with a
// Connect to the table's pre-grasp — never an Ok grab the arm cannot execute from where it
// is — idempotent at rest; the arm goes there (reported or not), grabs and is back at the
// pre-grasp: confirmed there (not where the grab was decided), and the play finishes.
TEST(Tick, AGrabDecidedAwayFromItsPreGraspFirstBringsTheArmThere) {
  const StrategyTable t = sample::make_table();
  for (bool report : {true, false}) {
    tick::Cell c(t);
    Executive ex(t);
    Controller ctl{c, ex, {}, false};
    c.q = {0.4, 0.5};  // far from every configuration
    const Decision d = ex.tick(c.obs(), Ee::at(0, 0), 0.0);
    ASSERT_EQ(d.action, Action::grab(0, 0)) << d.name << ": " << d.reason;
    ASSERT_EQ(d.status, DecisionStatus::NeedsPlanning) << d.reason;
    EXPECT_EQ(d.plan.kind, PlanKind::Connect);
    const std::vector<double> pre{1.0, 0.0};  // the top pre-grasp at l0, where a stands
    ASSERT_EQ(d.plan.target.size(), 2u);
    EXPECT_EQ(std::vector<double>(d.plan.target.begin(), d.plan.target.end()), pre);
    EXPECT_NEAR(d.plan.start_gap, 0.6, 1e-12);
    EXPECT_TRUE(d.motion.empty());
    EXPECT_NE(d.reason.find("from the pre-grasp of a"), std::string::npos) << d.reason;
    for (int k = 1; k < 300; ++k) EXPECT_EQ(ex.tick(c.obs(), 0.01 * k).status, DecisionStatus::NeedsPlanning);
    if (report) {
      ctl.command(d);
    } else {
      ctl.cur = d, ctl.on = true;
      c.act = d.action;
      c.path = {c.q, pre};
      c.seg = 0;
      c.phase = 0, c.phase_t = 0;
      c.rest = pre;
    }
    double time = 3.0;
    bool grabbed = false;
    for (; time < 10 && !grabbed; time += 0.01) {
      c.step(0.01);
      const Decision& e = ex.tick(c.obs(), time);
      if (e.confirmed) {
        grabbed = true;
        EXPECT_EQ(c.held, 0);
        EXPECT_LE(ex.jdist(c.q, pre), t.joint_tolerance + ExecutiveOptions{}.joint_hysteresis);
        EXPECT_EQ(e.action.kind, ActionKind::Transfer) << e.name;
        EXPECT_EQ(e.status, DecisionStatus::Ok) << "the transfer starts at the pre-grasp: " << e.reason;
        ctl.command(e);
      } else {  // (NeedsPlanning until the arm is joint_tolerance off where it was decided)
        ASSERT_TRUE(e.status == DecisionStatus::Executing || (time < 3.1 && e.status == DecisionStatus::NeedsPlanning))
            << to_string(e.status) << ": " << e.reason;
      }
    }
    ASSERT_TRUE(grabbed);
    EXPECT_TRUE(ctl.finish(time));
  }
}

// An Ok transit to where the arm already is (the row has no witness, the target within
// joint_tolerance): a motion of one waypoint, the target configuration, confirmed there.
TEST(Tick, ATransitToWhereTheArmIsHasOneWaypoint) {
  StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex0(t);
  const Decision first = ex0.tick(c.obs(), 0.0);
  ASSERT_EQ(first.action.kind, ActionKind::Transit);
  for (Row& r : t.rows)
    if (r.action == first.action) r.paths.clear();  // no witness for it
  Executive ex(t);
  // Within joint_tolerance of a's top pre-grasp, the hand counted at home (as a hand still
  // counts where a motion replaced part-way started).
  c.q = {1.0 - 0.03, 0.0};
  const Decision d = ex.tick(c.obs(), Ee::home(), 0.0);
  ASSERT_EQ(d.action, first.action) << d.name;
  ASSERT_EQ(d.status, DecisionStatus::Ok) << d.reason;
  ASSERT_EQ(d.motion.size(), 1u);
  EXPECT_EQ(d.motion[0], (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(d.path, -1);
  c.start(d);
  bool confirmed = false;
  for (int k = 1; k < 100 && !confirmed; ++k) {
    c.step(0.01);
    confirmed = ex.tick(c.obs(), 0.01 * k).confirmed;
  }
  EXPECT_TRUE(confirmed);
}

// A motion planned at run time is judged by its progress, not by a fixed timer: a long
// detour reported with set_planned_motion and followed at 1 rad/s (about 9 s, more than
// action_timeout) is Executing all the way with progress, and arrives; an unreported one is
// judged by the arm moving (Stalled only once it stops for stall_timeout s).
double planned_detour(bool report, bool stop_halfway, std::map<DecisionStatus, int>& seen, std::string* why) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  c.q = {0.3, 0.0};  // off home by more than joint_tolerance + joint_hysteresis: a Connect
  const Decision d = ex.tick(c.obs(), 0.0);
  EXPECT_EQ(d.status, DecisionStatus::NeedsPlanning) << d.reason;
  EXPECT_EQ(d.plan.kind, PlanKind::Connect);
  if (d.motion.empty()) return -1;
  // A long way round (16 rad), never near a configuration of the table.
  std::vector<std::vector<double>> path{c.q, {0.3, -2.5}, {2.5, -2.5}, {2.5, 2.5}, {-0.5, 2.5}, {-0.5, 0.0}};
  path.insert(path.end(), d.motion.begin(), d.motion.end());
  if (report) {
    EXPECT_TRUE(ex.set_planned_motion(path));
  }
  c.act = d.action;
  c.path = path;
  c.seg = 0;
  c.phase = -1;
  double last_progress = -1;
  for (int k = 1; k < 3000; ++k) {
    const double time = 0.01 * k;
    if (!stop_halfway || time < 4.0) c.step(0.01);
    const Decision& e = ex.tick(c.obs(), time);
    ++seen[e.status];
    if (e.status == DecisionStatus::Executing && report) {
      EXPECT_GE(e.progress, last_progress - 1e-9);
      EXPECT_LE(e.tube_distance, 1e-9);
      last_progress = e.progress;
    }
    if (e.confirmed || e.status == DecisionStatus::Stalled || e.status == DecisionStatus::Diverged) {
      if (why) *why = e.reason;
      if (e.confirmed) {
        EXPECT_EQ(e.action.kind, ActionKind::Grab);
      }
      return e.confirmed ? time : -time;
    }
  }
  return 0;
}

TEST(Tick, APlannedMotionIsJudgedByItsProgressNotATimer) {
  std::map<DecisionStatus, int> seen;
  std::string why;
  const double arrived = planned_detour(true, false, seen, &why);
  EXPECT_GT(arrived, ExecutiveOptions{}.action_timeout) << why;  // longer than the old fixed timer
  EXPECT_EQ(seen.count(DecisionStatus::Stalled), 0u) << why;
  EXPECT_GT(seen[DecisionStatus::Executing], 500);
  seen.clear();
  const double unreported = planned_detour(false, false, seen, &why);
  EXPECT_GT(unreported, ExecutiveOptions{}.action_timeout) << why;
  EXPECT_EQ(seen.count(DecisionStatus::Stalled), 0u) << why;
  // Stopping halfway: Stalled stall_timeout s later, reported or not.
  for (bool report : {true, false}) {
    seen.clear();
    const double stalled = planned_detour(report, true, seen, &why);
    EXPECT_LT(stalled, 0) << report;
    // (progress is measured in steps of 1 % of the motion: 0.16 s at 1 rad/s here)
    EXPECT_GT(-stalled, 4.0 + ExecutiveOptions{}.stall_timeout - 0.2) << report << ": " << why;
    EXPECT_LT(-stalled, 4.0 + ExecutiveOptions{}.stall_timeout + 0.05) << report << ": " << why;
  }
  // Not accepted without a NeedsPlanning action in progress, or with a wrong size.
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  const std::vector<std::vector<double>> path{{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_FALSE(ex.set_planned_motion(path));
  ex.tick(c.obs(), 0.0);  // an Ok transit from home
  EXPECT_FALSE(ex.set_planned_motion(path));
  c.q = {0.3, 0.0};
  Executive ex2(t);
  ex2.tick(c.obs(), 0.0);
  const std::vector<std::vector<double>> bad{{0.0, 0.0, 0.0}};
  EXPECT_FALSE(ex2.set_planned_motion(bad));
  EXPECT_TRUE(ex2.set_planned_motion(path));
  const double flat[] = {0.3, 0.0, 1.0, 0.0};
  EXPECT_TRUE(ex2.set_planned_motion(flat, 2, 2));
  EXPECT_FALSE(ex2.set_planned_motion(flat, 2, 3));
}

// A reported motion that comes back near where it started (a connecting motion out and back
// to a witness that starts next to the arm): with the joints a little noisy, its return
// is nearer than its start on the first ticks. The progress follows the arm along the
// motion, never jumps to the return, and the arm that keeps moving is never Stalled (found
// by `rsc simulate --tick-rate 100 --joint-noise-mrad 2`: 96 % at the start, then Stalled).
TEST(Tick, AMotionOutAndBackIsFollowedFromItsStart) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  c.q = {0.3, 0.0};
  const Decision d = ex.tick(c.obs(), 0.0);
  ASSERT_EQ(d.status, DecisionStatus::NeedsPlanning) << d.reason;
  ASSERT_FALSE(d.motion.empty());
  std::vector<std::vector<double>> path{c.q, {0.3, -2.0}, {0.31, 0.0}};
  path.insert(path.end(), d.motion.begin(), d.motion.end());
  ASSERT_TRUE(ex.set_planned_motion(path));
  c.act = d.action;
  c.path = path;
  c.seg = 0;
  c.phase = -1;
  double best = 0;
  for (int k = 1; k < 800; ++k) {
    const double time = 0.01 * k;
    c.step(0.01);
    ContinuousObs o = c.obs();
    o.joints[0] += 0.006;  // toward the return leg: nearer to it than to the way out
    const Decision& e = ex.tick(o, time);
    if (e.confirmed) break;
    ASSERT_NE(e.status, DecisionStatus::Stalled) << "t " << time << ": " << e.reason;
    if (e.status != DecisionStatus::Executing) continue;
    if (time < 1.0) {  // on the way out (2 rad at 1 rad/s): before the turn
      EXPECT_LT(e.progress, 0.5) << "t " << time;
      EXPECT_LE(e.tube_distance, 0.006 + 1e-9) << "t " << time;  // the nearest point of the motion
    }
    EXPECT_GE(e.progress, best - 0.02) << "t " << time;
    best = std::max(best, e.progress);
  }
  EXPECT_GT(best, 0.9);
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
