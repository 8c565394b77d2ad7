// Real-time use: in the steady state (the observation maps to the current state, the same
// decision is answered) observe + next allocate nothing, in C++ and through the C API.
// This binary replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "rsc/executive.hpp"
#include "rsc_runtime.h"
#include "sample_game.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rsc::rt {
namespace {

ContinuousObs start_obs(const StrategyTable& t, double noise_x) {
  ContinuousObs o;
  o.objects = {{{0.5 + noise_x, 0.0, 0.0}, {0, 0, 0, 1}}, {t.else_samples[0].xyz, {0, 0, 0, 1}}};
  o.joints = t.home;
  return o;
}

TEST(Allocations, SteadyStateObserveAndNextAllocateNothing) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  const ContinuousObs a = start_obs(t, 0.003), b = start_obs(t, -0.004);  // noise within tolerance
  ASSERT_TRUE(ex.observe_continuous(a).ok);
  const Decision& first = ex.next();
  ASSERT_EQ(first.status, DecisionStatus::Ok) << first.reason;
  ExecutiveOptions o = ex.options();
  o.max_repeats = 1u << 30;  // the loop repeats one decision on purpose
  ASSERT_TRUE(ex.set_options(o));
  const long before = rsc::support::heap_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    const ObserveResult& r = ex.observe_continuous(i % 2 ? a : b);
    const Decision& d = ex.next();
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(d.status, DecisionStatus::Ok);
  }
  EXPECT_EQ(rsc::support::heap_allocations.load() - before, 0) << "allocations in 1000 steady-state cycles";
}

TEST(Allocations, SteadyStateThroughTheCApi) {
  const std::string bytes = write_table(sample::make_table());
  rsc_table* t = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
  ASSERT_NE(t, nullptr);
  rsc_exec* e = rsc_exec_create(t, nullptr);
  rsc_exec_options o = RSC_EXEC_OPTIONS_INIT;
  rsc_exec_get_options(e, &o);
  o.max_repeats = 1u << 30;
  rsc_exec_set_options(e, &o);
  double poses[14] = {0.5, 0, 0, 0, 0, 0, 1, 0.2, -0.4, 0, 0, 0, 0, 1};
  double q[2] = {0, 0};
  rsc_decision d = RSC_DECISION_INIT;
  ASSERT_EQ(rsc_exec_observe_continuous(e, poses, 2, q, 2, -1, -1, nullptr), RSC_OK);
  ASSERT_EQ(rsc_exec_next(e, &d), RSC_OK);
  const long before = rsc::support::heap_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    poses[0] = 0.5 + (i % 2 ? 0.003 : -0.004);
    ASSERT_EQ(rsc_exec_observe_continuous(e, poses, 2, q, 2, -1, -1, nullptr), RSC_OK);
    ASSERT_EQ(rsc_exec_next(e, &d), RSC_OK);
    ASSERT_EQ(d.status, RSC_STATUS_OK);
  }
  EXPECT_EQ(rsc::support::heap_allocations.load() - before, 0);
  rsc_exec_free(e);
  rsc_table_free(t);
}

}  // namespace
}  // namespace rsc::rt
