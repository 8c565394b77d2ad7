// Real-time use (docs/runtime.md "Real time"): with default options the controller's cycle
// allocates nothing, in C++ and through the C API: tick at rest, along a whole play, off the
// table; observe + next at rest and off the table.
// This binary replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "rsc/executive.hpp"
#include "rsc_runtime.h"
#include "sample_game.hpp"
#include "tick_cell.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rsc::rt {
namespace {

ContinuousObs start_obs(const StrategyTable& t, double noise_x) {
  ContinuousObs o;
  o.objects = {{{0.5 + noise_x, 0.0, 0.0}, {0, 0, 0, 1}}, {t.else_samples[0].xyz, {0, 0, 0, 1}}};
  o.joints = t.home;
  return o;
}

// With DEFAULT options (no max_repeats or other setting changed): a tick allocates nothing on
// any path — at rest, along a whole play with its confirmations and new decisions, and in a
// state off the table (the nearest-row search) — nor does the legacy observe + next.
template <class F>
long allocations_of(F&& f) {
  const long before = rsc::support::heap_allocations.load();
  f();
  return rsc::support::heap_allocations.load() - before;
}

TEST(Allocations, TickAtRestAllocatesNothing) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  const ContinuousObs a = start_obs(t, 0.003), b = start_obs(t, -0.004);  // noise within tolerance
  ASSERT_EQ(ex.tick(a, 0.0).status, DecisionStatus::Ok);
  EXPECT_EQ(allocations_of([&] {
              for (int i = 1; i <= 1000; ++i) ASSERT_EQ(ex.tick(i % 2 ? a : b, 1e-3 * i).status, DecisionStatus::Ok);
            }),
            0);
}

// A reduced table (interchangeable a and b, docs/semantics.md "Symmetry") observed with the
// objects swapped: the canonical lookup and the mapping back allocate nothing either.
TEST(Allocations, SteadyStateOfAReducedTableAllocatesNothing) {
  const StrategyTable t = sample::make_symmetric_table();
  ASSERT_FALSE(t.orbit_of.empty());
  Executive ex(t);
  auto obs = [&](double noise_x) {
    ContinuousObs o;
    o.objects = {{t.else_samples[0].xyz, {0, 0, 0, 1}}, {{0.5 + noise_x, 0.0, 0.0}, {0, 0, 0, 1}}};  // a in Else, b at l0
    o.joints = t.home;
    return o;
  };
  const ContinuousObs a = obs(0.003), b = obs(-0.004);
  ASSERT_TRUE(ex.observe_continuous(a).ok);
  const Decision& first = ex.next();
  ASSERT_EQ(first.status, DecisionStatus::Ok) << first.reason;
  ASSERT_EQ(first.action.kind, ActionKind::Transit);
  const std::string name = first.name;
  ExecutiveOptions o = ex.options();
  o.max_repeats = 1u << 30;
  ASSERT_TRUE(ex.set_options(o));
  const long before = rsc::support::heap_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    const ObserveResult& r = ex.observe_continuous(i % 2 ? a : b);
    const Decision& d = ex.next();
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(d.status, DecisionStatus::Ok);
  }
  EXPECT_EQ(rsc::support::heap_allocations.load() - before, 0) << "allocations in 1000 steady-state cycles";
  EXPECT_EQ(ex.next().name, name);
  EXPECT_EQ(name, action_name(t, ex.next().action));
}

TEST(Allocations, ObserveAndNextAtRestAllocateNothing) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  const ContinuousObs a = start_obs(t, 0.003), b = start_obs(t, -0.004);
  ASSERT_TRUE(ex.observe_continuous(a).ok);
  ASSERT_EQ(ex.next().status, DecisionStatus::Ok);
  EXPECT_EQ(allocations_of([&] {
              for (int i = 0; i < 1000; ++i) {
                ASSERT_TRUE(ex.observe_continuous(i % 2 ? a : b).ok);
                (void)ex.next();  // Ok, then NoProgress (call counting): neither allocates
              }
            }),
            0);
}

TEST(Allocations, TickAlongAWholePlayAllocatesNothing) {
  const StrategyTable t = sample::make_table();
  tick::Cell c(t);
  Executive ex(t);
  ContinuousObs o;
  c.observe_into(o);
  ASSERT_EQ(ex.tick(o, 0.0).status, DecisionStatus::Ok);
  c.start(ex.tick(o, 0.0));
  long allocs = 0;
  bool done = false;
  int actions = 1;
  for (int k = 1; k < 60000 && !done; ++k) {  // 1 kHz
    c.step(1e-3);
    c.observe_into(o);
    const long before = rsc::support::heap_allocations.load();
    const Decision& d = ex.tick(o, 1e-3 * k);
    allocs += rsc::support::heap_allocations.load() - before;
    done = d.status == DecisionStatus::Done;
    ASSERT_TRUE(done || d.status == DecisionStatus::Ok || d.status == DecisionStatus::Executing)
        << to_string(d.status) << ": " << d.reason;
    if (d.confirmed && d.status == DecisionStatus::Ok) c.start(d), ++actions;
  }
  EXPECT_TRUE(done);
  EXPECT_GE(actions, 4);
  EXPECT_EQ(allocs, 0) << "allocations in a play of " << actions << " actions";
}

TEST(Allocations, OffTheTableAllocatesNothing) {
  // The arm 0.3 rad off home at boot: no row has this state, the nearest one is answered
  // (a Connect request), tick after tick and by observe + next.
  const StrategyTable t = sample::make_table();
  ContinuousObs o = start_obs(t, 0.0);
  o.joints[0] += 0.3;
  Executive ex(t);
  const Decision first = ex.tick(o, 0.0);
  ASSERT_EQ(first.match, RowMatch::Nearest);
  EXPECT_EQ(allocations_of([&] {
              for (int i = 1; i <= 1000; ++i) ASSERT_EQ(ex.tick(o, 1e-3 * i).status, first.status);
            }),
            0);
  Executive ex2(t);
  ASSERT_TRUE(ex2.observe_continuous(o).ok);
  ASSERT_EQ(ex2.next().match, RowMatch::Nearest);
  ContinuousObs o2 = o;
  o2.objects[0].xyz[0] += 0.001;
  EXPECT_EQ(allocations_of([&] {
              for (int i = 0; i < 1000; ++i) {
                ASSERT_TRUE(ex2.observe_continuous(i % 2 ? o : o2).ok);
                (void)ex2.next();
              }
            }),
            0);
}

TEST(Allocations, TickThroughTheCApi) {
  const std::string bytes = write_table(sample::make_table());
  rsc_table* t = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
  ASSERT_NE(t, nullptr);
  rsc_exec* e = rsc_exec_create(t, nullptr);
  double poses[14] = {0.5, 0, 0, 0, 0, 0, 1, 0.2, -0.4, 0, 0, 0, 0, 1};
  double q[2] = {0, 0};
  rsc_decision d = RSC_DECISION_INIT;
  ASSERT_EQ(rsc_exec_tick(e, poses, 2, q, 2, -1, -1, 0.0, &d), RSC_OK);
  ASSERT_EQ(d.status, RSC_STATUS_OK);
  EXPECT_EQ(allocations_of([&] {
              for (int i = 1; i <= 1000; ++i) {
                poses[0] = 0.5 + (i % 2 ? 0.003 : -0.004);
                ASSERT_EQ(rsc_exec_tick(e, poses, 2, q, 2, -1, -1, 1e-3 * i, &d), RSC_OK);
                ASSERT_EQ(d.status, RSC_STATUS_OK);
              }
            }),
            0);
  rsc_exec_free(e);
  rsc_table_free(t);
}

}  // namespace
}  // namespace rsc::rt
