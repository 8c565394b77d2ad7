// What a controller embedding the runtime relies on, each found missing when the runtime was
// embedded with continuous, noisy observations: the witness motion chosen by both ends
// (Else samples), planning requests instead of a silent wrong motion, no-progress
// detection, γ hysteresis under ±5 mm noise, refusal of non-unit quaternions, no executive
// on an invalid table, an honest answer for an arm just off home, and the C API contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "rsc/executive.hpp"
#include "rsc/rules.hpp"
#include "rsc_runtime.h"
#include "sample_game.hpp"

namespace rsc::rt {
namespace {

double max_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

// The sample table with a second Else sample (position 4, pre-grasp (-1,-1) with top) and
// the start row rewritten to transit(b, top) with one witness per Else sample, in sample
// order: home -> pre-grasp of sample 0, home -> pre-grasp of sample 1.
struct TwoSamples {
  StrategyTable t = sample::make_table();
  int row = -1;
  std::vector<double> pre0, pre1;
  TwoSamples() {
    t.else_samples.push_back({{-0.3, 0.0, 0.0}, {0, 0, 0, 1}, 0.03, sample::kInf});
    pre1 = {-1.0, -1.0};
    t.grasp_configs.push_back({4, 0, kAnyObject, pre1});
    for (const auto& c : t.grasp_configs)
      if (c.position == 3 && c.grasp == 0) pre0 = c.q;
    Executive probe(t);
    const int s = probe.state_index(t.states[t.initial_state]);
    for (std::size_t i = 0; i < t.rows.size(); ++i)
      if (t.rows[i].state == static_cast<std::uint32_t>(s) && t.rows[i].q == probe.dfa_state() && t.rows[i].h == t.human_moves)
        row = static_cast<int>(i);
    Row& r = t.rows[static_cast<std::size_t>(row)];
    r.action = Action::transit(1, 0);
    r.paths = {add_path({t.home, {-0.5, 0.1}, pre0}), add_path({t.home, {-0.5, -0.4}, pre1})};
  }
  std::uint32_t add_path(std::vector<std::vector<double>> wp) {
    t.paths.push_back({std::move(wp)});
    return static_cast<std::uint32_t>(t.paths.size() - 1);
  }
  // a at l0, b at `b`, the joints `q`, hand empty
  static ContinuousObs obs(std::array<double, 3> b, std::vector<double> q) {
    ContinuousObs o;
    o.objects = {{{0.5, 0.0, 0.0}, {0, 0, 0, 1}}, {b, {0, 0, 0, 1}}};
    o.joints = std::move(q);
    return o;
  }
};

TEST(Motion, TransitEndsAtThePreGraspOfTheObservedElseSample) {
  TwoSamples f;
  for (int s = 0; s < 2; ++s) {
    Executive ex(f.t);
    ASSERT_TRUE(ex.observe_continuous(TwoSamples::obs(f.t.else_samples[static_cast<std::size_t>(s)].xyz, f.t.home)).ok);
    const Decision& d = ex.next();
    ASSERT_EQ(d.status, DecisionStatus::Ok) << d.reason;
    ASSERT_EQ(d.row, f.row);
    ASSERT_FALSE(d.motion.empty());
    EXPECT_LE(max_norm(d.motion.front(), f.t.home), f.t.joint_tolerance);
    EXPECT_EQ(d.motion.back(), s == 0 ? f.pre0 : f.pre1) << "Else sample " << s;
  }
}

TEST(Motion, NoWitnessForTheObservedPositionIsNeverOk) {
  TwoSamples f;
  {  // b at an Else pose that is no sample: plan for it, with the pose
    Executive ex(f.t);
    ASSERT_TRUE(ex.observe_continuous(TwoSamples::obs({0.0, -0.7, 0.0}, f.t.home)).ok);
    const Decision& d = ex.next();
    EXPECT_EQ(d.status, DecisionStatus::NeedsPlanning);
    EXPECT_TRUE(d.guaranteed);
    EXPECT_EQ(d.plan.kind, PlanKind::Target);
    EXPECT_EQ(d.plan.object, 1u);
    EXPECT_EQ(d.plan.grasp, 0u);
    EXPECT_DOUBLE_EQ(d.plan.pose.xyz[1], -0.7);
    EXPECT_TRUE(d.motion.empty());
    EXPECT_NE(d.reason.find("no sample"), std::string::npos) << d.reason;
  }
  {  // b on sample 1 but the row has only the witness to sample 0
    StrategyTable t = f.t;
    t.rows[static_cast<std::size_t>(f.row)].paths.resize(1);
    Executive ex(t);
    ASSERT_TRUE(ex.observe_continuous(TwoSamples::obs(t.else_samples[1].xyz, t.home)).ok);
    const Decision& d = ex.next();
    EXPECT_EQ(d.status, DecisionStatus::NeedsPlanning);
    EXPECT_EQ(d.plan.kind, PlanKind::Target);
    ASSERT_EQ(d.plan.target.size(), 2u);
    EXPECT_EQ(std::vector<double>(d.plan.target.begin(), d.plan.target.end()), f.pre1);
  }
  {  // b 2.5 cm from sample 0 (within its 3 cm tolerance, beyond grasp_position_tolerance)
    Executive ex(f.t);
    std::array<double, 3> p = f.t.else_samples[0].xyz;
    p[0] += 0.025;
    ASSERT_TRUE(ex.observe_continuous(TwoSamples::obs(p, f.t.home)).ok);
    const Decision& d = ex.next();
    EXPECT_EQ(d.status, DecisionStatus::NeedsPlanning);
    EXPECT_EQ(d.plan.kind, PlanKind::Target);
    EXPECT_NE(d.reason.find("grasp_position_tolerance"), std::string::npos) << d.reason;
  }
  {  // b on sample 0, turned by 90 degrees: the canonical pre-grasp does not fit
    Executive ex(f.t);
    ContinuousObs o = TwoSamples::obs(f.t.else_samples[0].xyz, f.t.home);
    o.objects[1].quat = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};
    ASSERT_TRUE(ex.observe_continuous(o).ok);
    EXPECT_EQ(ex.next().status, DecisionStatus::NeedsPlanning);
    EXPECT_EQ(ex.next().plan.kind, PlanKind::Target);
  }
}

TEST(Motion, RepeatedDecisionWithoutProgressIsReported) {
  // The arm does not reach the target (the observation stays the same): the same transit
  // must not be answered `ok` forever.
  TwoSamples f;
  Executive ex(f.t);
  const ContinuousObs o = TwoSamples::obs(f.t.else_samples[0].xyz, f.t.home);
  int ok = 0;
  DecisionStatus last = DecisionStatus::Ok;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(ex.observe_continuous(o).ok);
    last = ex.next().status;
    if (last == DecisionStatus::Ok) ++ok;
    else break;
  }
  EXPECT_EQ(last, DecisionStatus::NoProgress);
  EXPECT_EQ(ok, static_cast<int>(ex.options().max_repeats) + 1);
  EXPECT_NE(ex.next().reason.find("no progress"), std::string::npos);
}

TEST(Motion, PathChosenByMaxNormLikeGamma) {
  // Two witnesses to the same target from starts within joint_tolerance of home: A at
  // (0.04, 0.04) (max-norm 0.04, L2 0.057), B at (0.05, 0) (max-norm 0.05, L2 0.05).
  TwoSamples f;
  Row& r = f.t.rows[static_cast<std::size_t>(f.row)];
  const std::uint32_t b = f.add_path({{0.05, 0.0}, {-0.5, 0.1}, f.pre0});
  const std::uint32_t a = f.add_path({{0.04, 0.04}, {-0.5, 0.1}, f.pre0});
  r.paths = {b, a};
  Executive ex(f.t);
  ASSERT_TRUE(ex.observe_continuous(TwoSamples::obs(f.t.else_samples[0].xyz, f.t.home)).ok);
  EXPECT_EQ(ex.next().path, static_cast<int>(a));
}

TEST(Motion, OffHomeStartAsksForAConnectingMotion) {
  // The arm 0.05 rad outside joint_tolerance from home: never an `ok` motion that starts
  // away from the arm, and the reason says where the arm is.
  TwoSamples f;
  Executive ex(f.t);
  std::vector<double> q = f.t.home;
  q[0] += f.t.joint_tolerance + 0.05;
  ASSERT_TRUE(ex.observe_continuous(TwoSamples::obs(f.t.else_samples[0].xyz, q)).ok);
  EXPECT_EQ(ex.state().ee, Ee::elsewhere());
  const Decision& d = ex.next();
  EXPECT_NE(d.status, DecisionStatus::Ok);
  if (!d.motion.empty()) {
    const double gap = max_norm(d.motion.front(), q);
    if (gap > f.t.joint_tolerance) {
      EXPECT_EQ(d.status, DecisionStatus::NeedsPlanning);
      EXPECT_EQ(d.plan.kind, PlanKind::Connect);
      EXPECT_DOUBLE_EQ(d.plan.start_gap, gap);
    }
  }
  EXPECT_NE(d.reason.find("outside joint_tolerance"), std::string::npos) << d.reason;
  EXPECT_NE(d.reason.find("from home"), std::string::npos) << d.reason;
}

// A still block 1.8 cm from l0 (tolerance 2 cm), seen 20 times with noise in a 5 mm ball.
std::uint32_t moves_for_still_noisy_block(const ExecutiveOptions& opt) {
  const StrategyTable t = sample::make_table();
  Executive ex(t, opt);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    std::array<double, 3> n{};
    do n = {u(rng), u(rng), u(rng)};
    while (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 1);
    ContinuousObs o;
    o.objects = {{{0.518 + 0.005 * n[0], 0.005 * n[1], 0.005 * n[2]}, {0, 0, 0, 1}},
                 {t.else_samples[0].xyz, {0, 0, 0, 1}}};
    o.joints = t.home;
    EXPECT_TRUE(ex.observe_continuous(o).ok);
  }
  return ex.human_moves();
}

TEST(Gamma, HysteresisKeepsANoisyStillObjectInPlace) {
  EXPECT_EQ(moves_for_still_noisy_block(ExecutiveOptions{}), 0u);
  ExecutiveOptions none;
  none.position_hysteresis = 0;
  EXPECT_GT(moves_for_still_noisy_block(none), 2u);  // the flapping the hysteresis removes
}

TEST(Gamma, HysteresisLeavesAndEntersAtItsThresholds) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);  // a at l0 (tolerance 0.02, hysteresis 0.005)
  auto at = [&](double dx) {
    ContinuousObs o;
    o.objects = {{{0.5 + dx, 0, 0}, {0, 0, 0, 1}}, {t.else_samples[0].xyz, {0, 0, 0, 1}}};
    o.joints = t.home;
    return ex.observe_continuous(o).state.loc[0];
  };
  EXPECT_EQ(at(0.024), 0u);  // within tolerance + hysteresis: stays
  EXPECT_EQ(at(0.026), 3u);  // beyond: leaves (ELSE)
  EXPECT_EQ(at(0.024), 3u);  // back within tolerance + hysteresis but not tolerance: stays out
  EXPECT_EQ(at(0.019), 0u);  // within tolerance: enters
  EXPECT_EQ(ex.human_moves(), 2u);
}

TEST(Gamma, NonUnitQuaternionsAreRefused) {
  const StrategyTable t = sample::make_table();
  Executive ex(t);
  ContinuousObs o;
  o.objects = {{{0.5, 0, 0}, {0, 0, 0, 0}}, {{0.2, -0.4, 0}, {0, 0, 0, 1}}};  // a: zero quaternion
  o.joints = t.home;
  const ObserveResult& r = ex.observe_continuous(o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("quaternion"), std::string::npos) << r.error;
  o.objects[0].quat = {0, 0, 0, 1.1};
  EXPECT_FALSE(ex.observe_continuous(o).ok);
  o.objects[0].quat = {0, 0, 0, 1};
  EXPECT_TRUE(ex.observe_continuous(o).ok);
  // All-zero poses through the C API: refused.
  const std::string bytes = write_table(t);
  rsc_table* ct = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
  ASSERT_NE(ct, nullptr);
  rsc_exec* ce = rsc_exec_create(ct, nullptr);
  double zeros[14] = {};
  double q[2] = {0, 0};
  EXPECT_EQ(rsc_exec_observe_continuous(ce, zeros, 2, q, 2, -1, -1, nullptr), RSC_ERR_BAD_OBSERVATION);
  rsc_exec_free(ce);
  rsc_table_free(ct);
}

TEST(Executive, NoExecutiveOnAnInvalidTable) {
  EXPECT_THROW(Executive(std::shared_ptr<const StrategyTable>()), std::invalid_argument);
  StrategyTable t = sample::make_table();
  t.dfa.accepting.clear();
  EXPECT_THROW(Executive{t}, std::invalid_argument);
  std::string why;
  EXPECT_FALSE(Executive::create(std::make_shared<const StrategyTable>(t), &why));
  EXPECT_NE(why.find("invalid"), std::string::npos) << why;
  StrategyTable t2 = sample::make_table();
  t2.dfa.edges.clear();
  EXPECT_THROW(Executive{t2}, std::invalid_argument);
  EXPECT_TRUE(Executive::create(std::make_shared<const StrategyTable>(sample::make_table()), &why));
  ExecutiveOptions bad;
  bad.position_hysteresis = -1;
  EXPECT_THROW(Executive(sample::make_table(), bad), std::invalid_argument);
}

TEST(CApiContract, PathReadableAfterTheTableIsFreed) {
  TwoSamples f;
  const std::string bytes = write_table(f.t);
  rsc_table* t = rsc_table_load_bytes(bytes.data(), bytes.size(), nullptr);
  ASSERT_NE(t, nullptr);
  rsc_exec* e = rsc_exec_create(t, nullptr);
  ASSERT_NE(e, nullptr);
  rsc_table_free(t);
  double poses[14] = {0.5, 0, 0, 0, 0, 0, 1, -0.3, 0, 0, 0, 0, 0, 1};  // b on sample 1
  ASSERT_EQ(rsc_exec_observe_continuous(e, poses, 2, f.t.home.data(), 2, -1, -1, nullptr), RSC_OK);
  rsc_decision d = RSC_DECISION_INIT;
  ASSERT_EQ(rsc_exec_next(e, &d), RSC_OK);
  EXPECT_EQ(d.status, RSC_STATUS_OK);
  EXPECT_EQ(d.guaranteed, 1);
  ASSERT_EQ(d.num_waypoints, 3u);
  EXPECT_EQ(rsc_exec_path_num_waypoints(e, d.path), 3u);
  const double* last = rsc_exec_path_waypoint(e, d.path, 2);
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last[0], f.pre1[0]);
  EXPECT_EQ(last[1], f.pre1[1]);
  EXPECT_EQ(rsc_table_num_rows(rsc_exec_table(e)), f.t.rows.size());
  rsc_observation ob = RSC_OBSERVATION_INIT;
  ASSERT_EQ(rsc_exec_last_observation(e, &ob), RSC_OK);
  EXPECT_EQ(ob.human_moves, 0u);
  int32_t locs[2];
  rsc_ee ee;
  ASSERT_EQ(rsc_exec_state(e, locs, 2, &ee), RSC_OK);
  EXPECT_EQ(locs[0], 0);
  EXPECT_EQ(locs[1], 3);
  EXPECT_EQ(ee.kind, RSC_EE_HOME);
  EXPECT_EQ(rsc_exec_state(e, locs, 1, &ee), RSC_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(rsc_exec_state_name(e), state_name(f.t, f.t.states[f.t.initial_state]).c_str());
  EXPECT_EQ(rsc_exec_guarantee_lost(e), 0);
  rsc_exec_options o = RSC_EXEC_OPTIONS_INIT;
  ASSERT_EQ(rsc_exec_get_options(e, &o), RSC_OK);
  EXPECT_EQ(o.position_hysteresis, ExecutiveOptions{}.position_hysteresis);
  o.position_hysteresis = -1;
  EXPECT_EQ(rsc_exec_set_options(e, &o), RSC_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(rsc_status_string(RSC_STATUS_NEEDS_PLANNING), "needs planning");
  rsc_exec_free(e);
}

// The sample table with its identity: joints j0 (revolute, ±2) and j1 (continuous), grasp
// frames, shape poses, supported_by (l2 rests on l0), fingerprints.
StrategyTable with_identity() {
  StrategyTable t = sample::make_table();
  t.scene_fingerprint = fingerprint("scene bytes");
  t.robot_fingerprint = fingerprint("robot bytes");
  t.joints = {{"j0", -2.0, 2.0, false}, {"j1", -6.3, 6.3, true}};
  t.grasp_frames = {{{{0, 0, 0.02}, {1, 0, 0, 0}}, {0, 0, 1}, 0.1}, {{{0, 0, 0.025}, {0.5, 0.5, 0.5, 0.5}}, {0, 0, 1}, 0.1}};
  t.object_shape_poses = {{{0, 0, 0.05}, {0, 0, 0, 1}}, {{0, 0, 0.05}, {0, 0, 0, 1}}};
  t.supported_by = {{}, {}, {0}};
  return t;
}

TEST(Identity, RoundTripAndVersion) {
  const StrategyTable t = with_identity();
  ASSERT_EQ(validate_table(t).first, LoadError::Ok) << validate_table(t).second;
  const std::string bytes = write_table(t);
  LoadResult r = load_table(bytes);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.table, t);
  EXPECT_EQ(kFormatVersion, 5u);
  EXPECT_EQ(fingerprint(""), 0xcbf29ce484222325ull);  // FNV-1a 64 offset basis
  EXPECT_EQ(fingerprint("a"), 0xaf63dc4c8601ec8cull);
}

TEST(Identity, ValidatorRefusesBadIdentity) {
  auto refused = [](void (*mutate)(StrategyTable&), LoadError want) {
    StrategyTable t = with_identity();
    mutate(t);
    auto [e, m] = validate_table(t);
    EXPECT_EQ(e, want) << m;
    // and the loader refuses the bytes with the same code
    EXPECT_EQ(load_table(write_table(t)).error, want);
  };
  refused([](StrategyTable& t) { t.joints.pop_back(); }, LoadError::BadCount);
  refused([](StrategyTable& t) { t.joints[1].name = "j0"; }, LoadError::BadValue);
  refused([](StrategyTable& t) { t.joints[0].lower = 3; }, LoadError::BadValue);
  refused([](StrategyTable& t) { t.grasp_frames[0].tcp.quat = {0, 0, 0, 0}; }, LoadError::BadValue);
  refused([](StrategyTable& t) { t.grasp_frames[1].approach = {0, 0, 0}; }, LoadError::BadValue);
  refused([](StrategyTable& t) { t.grasp_frames.pop_back(); }, LoadError::BadCount);
  refused([](StrategyTable& t) { t.supported_by[2] = {2}; }, LoadError::BadIndex);
  refused([](StrategyTable& t) { t.supported_by[2] = {1, 0}; }, LoadError::BadValue);
  refused([](StrategyTable& t) { t.object_shape_poses[0].xyz[0] = NAN; }, LoadError::BadValue);
}

TEST(Identity, JointsMappedWrappedAndLimited) {
  const StrategyTable t = with_identity();
  Executive ex(t);
  std::string why;
  auto order = ex.joint_order({"j1", "j0"}, &why);
  ASSERT_TRUE(order) << why;
  EXPECT_EQ(*order, (std::vector<std::uint32_t>{1, 0}));
  EXPECT_FALSE(ex.joint_order({"j1", "jx"}, &why));
  EXPECT_NE(why.find("j0"), std::string::npos);
  EXPECT_FALSE(ex.joint_order({"j0", "j0"}, &why));
  // j1 is continuous: home (0, 0) and (0, 2π) are the same configuration
  ContinuousObs o;
  o.objects = {{{0.5, 0, 0}, {0, 0, 0, 1}}, {{0.2, -0.4, 0}, {0, 0, 0, 1}}};
  o.joints = {0.0, 2 * M_PI + 0.01};
  auto v = ex.classify(o, &why);
  ASSERT_TRUE(v) << why;
  EXPECT_EQ(v->ee, Ee::home());
  // j0 is limited to ±2 (+ joint_tolerance): 2.5 is another robot or another joint order
  o.joints = {2.5, 0.0};
  EXPECT_FALSE(ex.classify(o, &why));
  EXPECT_NE(why.find("outside its limits"), std::string::npos) << why;
}

TEST(Identity, ObservationOfAnotherSceneIsRefused) {
  const StrategyTable t = with_identity();
  Executive ex(t);
  ContinuousObs o;
  o.objects = {{{0.5, 0, 0}, {0, 0, 0, 1}}, {{0.2, -0.4, 0}, {0, 0, 0, 1}}};
  o.joints = t.home;
  o.scene_fingerprint = fingerprint("another scene");
  EXPECT_FALSE(ex.observe_continuous(o).ok);
  EXPECT_NE(ex.last_observation().error.find("another scene"), std::string::npos);
  o.scene_fingerprint = t.scene_fingerprint;
  EXPECT_TRUE(ex.observe_continuous(o).ok);
}

// The runtime's table-level rules against the independently written sample game.
TEST(Rules, HumanMovesAndValuesAgreeWithTheSampleGame) {
  const sample::Game g;
  const StrategyTable& t = g.t;
  Executive ex(t);
  Values values(ex);
  std::size_t compared = 0;
  for (const AbstractState& v : t.states) {
    std::vector<std::tuple<std::uint32_t, std::uint32_t, AbstractState>> a, b;  // as sets
    for (const auto& m : human_moves(t, v)) a.emplace_back(m.object, m.target, m.to);
    for (const auto& m : g.human_moves(v)) b.emplace_back(m.object, m.target, m.next);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_TRUE(a == b) << state_name(t, v);
  }
  for (const Row& r : t.rows) {
    const AbstractState& v = t.states[r.state];
    EXPECT_EQ(values.robot(v, r.q, r.h), r.value);
    EXPECT_EQ(find_row(t, r.state, r.q, r.h), &r);
    // HUMAN value: the game's where every move of the node (and below) is known to the table
    const double want = g.vh.at({g.id.at(v), r.q, r.h});
    const double got = values.human(v, r.q, r.h);
    EXPECT_LE(got, want + 1e-9);  // unknown moves are left out: never more than the game
    if (got == want) ++compared;
  }
  EXPECT_GT(compared * 2, t.rows.size()) << compared << " of " << t.rows.size();
}

TEST(Rules, SupportedByFiltersHumanMoves) {
  StrategyTable t = with_identity();  // l2 rests on l0
  AbstractState v;
  v.loc = {0, 2};  // a on l0, b on l2 (supported)
  v.ee = Ee::home();
  for (const auto& m : human_moves(t, v)) EXPECT_NE(m.object, 0u) << "a cannot leave l0 while b rests on l2";
  v.loc = {3, 3};  // both in Else: nothing can go onto l2 while l0 is empty
  for (const auto& m : human_moves(t, v)) EXPECT_NE(m.target, 2u);
  EXPECT_FALSE(supports_hold(t, AbstractState{{3, 2}, Ee::home()}));
  EXPECT_TRUE(supports_hold(t, AbstractState{{0, 2}, Ee::home()}));
}

}  // namespace
}  // namespace rsc::rt
