// Regression tests of issue 19 that are written against the API that existed before it (so
// they compile on the code that had the defects, and failed there): never `ok` when the
// executive cannot know, an unexplained change voids the guarantee, physically impossible
// observations are refused, action_done() keeps no stale joints, reason texts agree with
// their numbers, older table formats are refused with the command that rewrites them, and
// the default joint hysteresis holds an arm resting near a configuration under noise.
// The tick API has its own tests (tick_test.cpp); allocations are in alloc_test.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "rsc/executive.hpp"
#include "sample_game.hpp"

namespace rsc::rt {
namespace {

// a at l0, b on the Else sample, the arm at `q`, `held` in the gripper (its pose unused).
ContinuousObs sample_obs(const StrategyTable& t, std::vector<double> q, int held = -1, int grasp = -1) {
  ContinuousObs o;
  o.objects = {{t.location_geom[0].xyz, {0, 0, 0, 1}}, {t.else_samples[0].xyz, {0, 0, 0, 1}}};
  o.joints = std::move(q);
  o.held_object = held;
  o.held_grasp = grasp;
  return o;
}

TEST(Contract, NoOkBeforeTheFirstObservation) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  const Decision& d = ex.next();
  EXPECT_NE(d.status, DecisionStatus::Ok) << "a decision from an assumed state, before anything was observed";
  EXPECT_FALSE(d.guaranteed);
  EXPECT_NE(d.reason.find("observ"), std::string::npos) << d.reason;
  ex.reset();
  EXPECT_NE(ex.next().status, DecisionStatus::Ok) << "after reset()";
  ASSERT_TRUE(ex.observe_continuous(sample_obs(t, t.home)).ok);
  EXPECT_EQ(ex.next().status, DecisionStatus::Ok);
}

TEST(Contract, NoOkAfterARefusedObservation) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  ASSERT_TRUE(ex.observe_continuous(sample_obs(t, t.home)).ok);
  ContinuousObs bad = sample_obs(t, t.home);
  bad.joints[0] = NAN;
  ASSERT_FALSE(ex.observe_continuous(bad).ok);
  const Decision& d = ex.next();
  EXPECT_NE(d.status, DecisionStatus::Ok);
  EXPECT_NE(d.reason.find("not finite"), std::string::npos) << "the reason names the refusal: " << d.reason;
  ASSERT_TRUE(ex.observe_continuous(sample_obs(t, t.home)).ok);
  EXPECT_EQ(ex.next().status, DecisionStatus::Ok) << "an accepted observation again";
}

TEST(Contract, AnObjectTakenFromTheHandVoidsTheGuarantee) {
  // The robot holds b; a human takes it out of the gripper and puts it back, 7 times
  // (k = 2): no move of the game does that, so the guarantee cannot stand.
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);
  AbstractState holding;
  for (int step = 0; step < 10; ++step) {  // the nominal play until something is held
    const Decision& d = ex.next();
    ASSERT_EQ(d.status, DecisionStatus::Ok) << d.reason;
    ASSERT_TRUE(ex.action_done());
    bool held = false;
    for (std::uint32_t l : ex.state().loc) held = held || l > t.locations.size();
    if (held) break;
  }
  holding = ex.state();
  int obj = -1;
  for (std::uint32_t i = 0; i < holding.loc.size(); ++i)
    if (holding.loc[i] > t.locations.size()) obj = static_cast<int>(i);
  ASSERT_GE(obj, 0);
  const std::uint32_t g = holding.loc[static_cast<std::size_t>(obj)] - static_cast<std::uint32_t>(t.locations.size()) - 1;
  for (int k = 0; k < 7; ++k) {
    AbstractState out = holding;
    out.loc[static_cast<std::size_t>(obj)] = static_cast<std::uint32_t>(t.locations.size());  // ELSE: out of the hand
    out.ee = Ee::home();
    ASSERT_TRUE(ex.observe_state(out).ok);
    ASSERT_TRUE(ex.observe_state(holding).ok);
  }
  EXPECT_TRUE(ex.guarantee_lost());
  const Decision& d = ex.next();
  EXPECT_NE(d.status, DecisionStatus::Ok) << d.name;
  EXPECT_FALSE(d.guaranteed);
  EXPECT_NE(d.reason.find("void"), std::string::npos) << d.reason;
  (void)g;
}

TEST(Contract, PhysicallyImpossibleObservationsAreRefused) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  ASSERT_TRUE(ex.observe_continuous(sample_obs(t, t.home)).ok);
  const AbstractState before = ex.state();
  auto refused = [&](ContinuousObs o, const char* word) {
    const ObserveResult& r = ex.observe_continuous(o);
    EXPECT_FALSE(r.ok) << "accepted: " << state_name(t, r.state);
    EXPECT_NE(r.error.find(word), std::string::npos) << r.error;
    EXPECT_EQ(ex.state(), before);
    EXPECT_EQ(ex.human_moves(), 0u);
  };
  ContinuousObs o = sample_obs(t, t.home);
  o.objects[1].xyz = {0.503, 0.0, 0.0};  // b 3 mm from a
  refused(o, "apart");
  o = sample_obs(t, t.home);
  o.objects[1].xyz = {50.0, 0.0, 0.0};  // 50 m away
  refused(o, "outside");
  o = sample_obs(t, t.home);
  o.objects[0].xyz[2] += 1.5;  // 1.5 m above its location
  refused(o, "above");
}

TEST(Contract, ActionDoneLeavesTheArmAtTheMotionsEnd) {
  // Continuous observation at the start, then the nominal play by action_done(): every
  // motion starts where the previous one ended (no Connect for a gap the arm does not have).
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  ASSERT_TRUE(ex.observe_continuous(sample_obs(t, t.home)).ok);
  std::vector<double> arm = t.home;
  int motions = 0;
  for (int step = 0; step < 20; ++step) {
    const Decision& d = ex.next();
    if (d.status == DecisionStatus::Done) break;
    ASSERT_EQ(d.status, DecisionStatus::Ok) << step << ": " << d.name << ": " << d.reason;
    if (!d.motion.empty()) {
      double gap = 0;
      for (std::size_t j = 0; j < arm.size(); ++j) gap = std::max(gap, std::fabs(d.motion.front()[j] - arm[j]));
      EXPECT_LE(gap, t.joint_tolerance) << d.name;
      arm = d.motion.back();
      ++motions;
    }
    ASSERT_TRUE(ex.action_done());
  }
  EXPECT_GE(motions, 3);
  EXPECT_TRUE(t.dfa.accepting[ex.dfa_state()]);
}

TEST(Contract, ReasonsNeverContradictTheirNumbers) {
  // The robot holds b, picked from the Else sample, its arm at that sample's pre-grasp; the
  // humans have exceeded k, so the decision is not ok and the reason explains the hand.
  // Holding an object picked from Else is ELSE by the game wherever the arm is: the text
  // must not say the joints are "outside joint_tolerance" while they are within it.
  const StrategyTable t = sample::make_table();
  const auto L = static_cast<std::uint32_t>(t.locations.size());
  Executive ex(t);
  ASSERT_TRUE(ex.observe_continuous(sample_obs(t, t.home)).ok);
  for (int k = 0; k < 3; ++k) {  // a: l0 -> l2 -> l0 -> l2 (3 human moves > k = 2)
    ContinuousObs o = sample_obs(t, t.home);
    if (k % 2 == 0) o.objects[0].xyz = t.location_geom[2].xyz;
    ASSERT_TRUE(ex.observe_continuous(o).ok);
  }
  ASSERT_TRUE(ex.guarantee_lost());
  std::vector<double> pre;
  for (const GraspConfig& c : t.grasp_configs)
    if (c.position == L && c.grasp == 0) pre = c.q;
  ASSERT_FALSE(pre.empty());
  pre[0] += 0.00135;
  ContinuousObs o = sample_obs(t, pre, 1, 0);
  o.objects[0].xyz = t.location_geom[2].xyz;
  ASSERT_TRUE(ex.observe_state(AbstractState{{2, L + 1}, Ee::elsewhere()}).ok);
  ASSERT_TRUE(ex.observe_continuous(o).ok);
  ASSERT_EQ(ex.state().ee, Ee::elsewhere());
  const Decision& d = ex.next();
  ASSERT_NE(d.status, DecisionStatus::Ok);
  const std::string& r = d.reason;
  const auto at = r.find("joints are ");
  const auto out = r.find("outside joint_tolerance ");
  if (at != std::string::npos && out != std::string::npos) {
    const double dist = std::atof(r.c_str() + at + 11);
    const double tol = std::atof(r.c_str() + out + 24);
    EXPECT_GT(dist, tol) << "self-contradicting reason: " << r;
  }
}

TEST(Contract, AnOlderTableFormatIsRefusedWithTheCommandThatRewritesIt) {
  std::string bytes = write_table(sample::make_table());
  const std::uint32_t older = kFormatVersion - 1;
  for (int b = 0; b < 4; ++b) bytes[8 + static_cast<std::size_t>(b)] = static_cast<char>((older >> (8 * b)) & 0xFF);
  const LoadResult r = load_table(bytes);
  EXPECT_EQ(r.error, LoadError::UnsupportedVersion);
  EXPECT_NE(r.message.find("rsc compile"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(std::to_string(older)), std::string::npos) << r.message;
}

TEST(Contract, ConstMembersFromSeveralThreadsAgree) {
  // docs/runtime.md "Threading": const members write nothing, so threads may call them
  // together (classify used to write mutable scratch: a data race). Four threads classify
  // alternating observations of two different states; every answer must be its own.
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  ContinuousObs a = sample_obs(t, t.home), b = sample_obs(t, t.home);
  b.objects[0].xyz = t.location_geom[2].xyz;  // a at l2
  std::string err;
  const AbstractState va = *ex.classify(a, &err), vb = *ex.classify(b, &err);
  ASSERT_NE(va, vb);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      AbstractState v;
      std::string e;
      for (int i = 0; i < 100000; ++i) {
        const bool use_a = (i + k) % 2 == 0;
        if (!ex.classify_into(use_a ? a : b, v, &e) || v != (use_a ? va : vb)) ++wrong;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
}

// An arm resting 0.049 rad off home (joint_tolerance 0.05), seen 500 times with uniform
// noise of ±`noise` rad per joint: the observations γ does not map to HOME (each one a
// non-`Ok` decision: the state is off the table). The measurement behind the default
// joint_hysteresis (docs/runtime.md "Hysteresis"); the test prints the whole table.
int flaps_of_a_noisy_arm_at_rest(double hysteresis, double noise) {
  const StrategyTable t = sample::make_table();
  ExecutiveOptions opt;
  opt.joint_hysteresis = hysteresis;
  Executive ex(t, opt);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-noise, noise);
  int flaps = 0;
  for (int i = 0; i < 500; ++i) {
    std::vector<double> q = t.home;
    q[0] += 0.049 + u(rng);
    q[1] += u(rng);
    if (!ex.observe_continuous(sample_obs(t, q)).ok) return -1;
    if (ex.state().ee != Ee::home()) ++flaps;
  }
  return flaps;
}

TEST(Contract, DefaultJointHysteresisHoldsANoisyArmAtRest) {
  std::printf("observations of 500 off HOME, arm 0.049 rad off home, joint_tolerance 0.05:\n");
  std::printf("%-12s %10s %10s %10s\n", "hysteresis", "±3 mrad", "±5 mrad", "±10 mrad");
  for (double h : {0.0, 0.002, 0.005, 0.01, 0.02})
    std::printf("%-12g %10d %10d %10d\n", h, flaps_of_a_noisy_arm_at_rest(h, 0.003), flaps_of_a_noisy_arm_at_rest(h, 0.005),
                flaps_of_a_noisy_arm_at_rest(h, 0.010));
  const double h = ExecutiveOptions{}.joint_hysteresis;
  EXPECT_GT(h, 0.0);
  EXPECT_EQ(flaps_of_a_noisy_arm_at_rest(h, 0.003), 0);
  EXPECT_EQ(flaps_of_a_noisy_arm_at_rest(h, 0.005), 0);
  EXPECT_GT(flaps_of_a_noisy_arm_at_rest(0.0, 0.003), 50) << "the flapping the hysteresis removes";
}

}  // namespace
}  // namespace rsc::rt
