// Tick mode of the closed-loop simulation (`rsc simulate --tick-rate`, docs/simulate.md "Tick
// mode"): the executive ticked every cycle at 100 Hz with default ExecutiveOptions and ±5 mm
// perception noise, the arm following each motion at the control rate. On the tiny scene and
// the arch and line examples: no violation, every run completed (random humans, at rest or
// mid-motion: completed or stopped at a reported unreachable Else pose), no Stalled / Diverged /
// NoProgress while the arm follows its motions, the same seed gives the same report; an arm
// that stops gives Stalled, one that leaves the tube Diverged, a run without Done by the time
// limit is not completed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>

#include "compiler/sim/sim.hpp"
#include "rsc/executive.hpp"
#include "tests/sim/compiled_scene.hpp"

namespace rsc {
namespace {

using test::compile_scene;
using test::CompiledScene;

#ifdef RSC_SANITIZED
constexpr int kRuns = 2;  // ASan / UBSan: a few runs only
#else
constexpr int kRuns = 6;
#endif

SimOptions tick_options(HumanModel::Kind h, int runs) {
  SimOptions o;
  o.runs = runs;
  o.human.kind = h;  // Scripted with no script: no human (nominal)
  o.tick.rate = 100;
  o.tick.noise = 0.005;
  o.tick.joint_noise = 0.002;
  return o;
}

SimReport simulate_scene(const CompiledScene& c, const SimOptions& o) {
  Diagnostics diags;
  auto rep = simulate(*c.compiled->scene, *c.compiled->world, c.table, &*c.compiled->solution, o, diags);
  EXPECT_TRUE(rep.has_value()) << diags.render(SourceMap{});
  return rep ? *rep : SimReport{};
}

long status_ticks(const SimReport& r, rt::DecisionStatus s) {
  long n = 0;
  for (const SimRun& run : r.runs) n += run.tick.by_status[static_cast<std::size_t>(s)];
  return n;
}

// No violation, and for `all_complete` every run completed; the tick model's failures 0.
void expect_clean(const SimReport& r, bool all_complete, const std::string& what) {
  EXPECT_EQ(r.violations, 0) << what << "\n" << r.text;
  int completed = 0;
  for (const SimRun& run : r.runs) {
    completed += run.completed ? 1 : 0;
    EXPECT_EQ(run.tick.stalled, 0) << what;
    EXPECT_EQ(run.tick.diverged, 0) << what;
    EXPECT_EQ(run.tick.no_progress, 0) << what;
    EXPECT_GT(run.tick.ticks, 0) << what;
  }
  // Runs stopped by an unreachable Else pose (not a violation) are the only others.
  if (all_complete) EXPECT_EQ(completed, static_cast<int>(r.runs.size())) << what << "\n" << r.text;
  else EXPECT_EQ(completed + r.unreachable + r.plan_failed, static_cast<int>(r.runs.size())) << what << "\n" << r.text;
  EXPECT_GT(status_ticks(r, rt::DecisionStatus::Executing), 0) << what;
  EXPECT_EQ(status_ticks(r, rt::DecisionStatus::Stalled) + status_ticks(r, rt::DecisionStatus::Diverged) +
                status_ticks(r, rt::DecisionStatus::NoProgress) + status_ticks(r, rt::DecisionStatus::ObservationRefused),
            0)
      << what;
  EXPECT_NE(r.text.find("ticks by status:"), std::string::npos);
  EXPECT_FALSE(r.timing_text.empty());
}

class TickSim : public ::testing::TestWithParam<const char*> {
 protected:
  static const CompiledScene& scene(const std::string& name) {
    static std::map<std::string, CompiledScene> cache;
    auto it = cache.find(name);
    if (it == cache.end()) {
      const std::string path = name == "tiny" ? std::string(RSC_SIM_TEST_DIR) + "/tiny.rscene"
                                              : std::string(RSC_SIM_TEST_DIR) + "/../../examples/" + name + ".rscene";
      it = cache.emplace(name, compile_scene(path)).first;
    }
    return it->second;
  }
};

TEST_P(TickSim, NominalAdversarialAndRandomAt100HzWithNoise) {
  const CompiledScene& c = scene(GetParam());
  ASSERT_TRUE(c.table);
  expect_clean(simulate_scene(c, tick_options(HumanModel::Kind::Scripted, 2)), true, "nominal");
  const SimReport adv = simulate_scene(c, tick_options(HumanModel::Kind::Adversarial, kRuns));
  expect_clean(adv, true, "adversarial");
  int moves = 0;
  for (const SimRun& run : adv.runs) moves += run.human_moves;
  EXPECT_GT(moves, 0);
  // The adversary reaches the bound within the tick mode too (never above it).
  for (const SimRun& run : adv.runs) EXPECT_LE(run.cost, adv.bound + 1e-6);
  SimOptions rnd = tick_options(HumanModel::Kind::Random, kRuns);
  rnd.tick.human_mid_motion = false;
  expect_clean(simulate_scene(c, rnd), false, "random, at rest");
}

// Random humans whose moves land mid-motion (the default of the tick mode): a grab / drop
// decided after a motion the executive replaced part-way is brought to its pre-grasp first
// (a Connect, docs/runtime.md "The tick model"), planned motions are tracked like witnesses;
// no violation, every run completes or stops at a reported unreachable Else pose.
TEST_P(TickSim, RandomHumanMidMotion) {
  const CompiledScene& c = scene(GetParam());
  ASSERT_TRUE(c.table);
  SimOptions rnd = tick_options(HumanModel::Kind::Random, kRuns * 2);
  ASSERT_TRUE(rnd.tick.human_mid_motion);
  const SimReport r = simulate_scene(c, rnd);
  expect_clean(r, false, "random, mid-motion");
  EXPECT_EQ(r.plan_failed, 0) << r.text;
  int mid = 0;
  for (const SimRun& run : r.runs) mid += run.tick.human_mid_motion;
  EXPECT_GT(mid, 0);
}

TEST_P(TickSim, SameSeedSameReport) {
  const CompiledScene& c = scene(GetParam());
  ASSERT_TRUE(c.table);
  SimOptions o = tick_options(HumanModel::Kind::Random, 3);
  o.seed = 7;
  const SimReport a = simulate_scene(c, o);
  o.threads = 2;
  const SimReport b = simulate_scene(c, o);
  EXPECT_EQ(a.text, b.text);
  EXPECT_EQ(a.runs_json, b.runs_json);
  EXPECT_NE(a.runs_json.find("\"ticks\""), std::string::npos);
  EXPECT_NE(a.runs_json.find("samples_per_action"), std::string::npos);
  o.seed = 8;
  EXPECT_NE(simulate_scene(c, o).text, a.text);  // the noise and the human depend on the seed
}

INSTANTIATE_TEST_SUITE_P(Scenes, TickSim, ::testing::Values("tiny", "arch", "line"));

// Runs of 100-run campaigns on arch (random humans mid-motion, ±5 mm noise) that had a
// violation, replayed alone (SimOptions::first_run), each for what it found:
//  - seed 7 run 73: a grab decided after a motion elsewhere was replaced, for an object at
//    an off-sample Else pose whose run-time pre-grasp the executive had forgotten (Ok with
//    the arm 0.43 rad away; now a Connect back to it);
//  - seed 1 run 52: a connecting motion planned on the noisy pose of an object just put at
//    a location grazed its true pose (the planning library's location_snap);
//  - seed 2 run 86: the noisy pose of an object near an Else sample flickered into the
//    sample's tolerance: a Connect to the sample's pre-grasp, the arm at the run-time one;
//  - seed 4 run 71: a connecting motion out and back, taken for its return at the start
//    (96 % progress), then Stalled;
//  - seed 8 run 97: a transit whose object a human moved to a location mid-motion was kept
//    on its way to the old Else pose (the same end was judged by the motions only), Stalled;
//  - line, seed 4 run 69: a side pre-grasp planned at run time on the noisy pose of an
//    object in Else touched its true pose (now planned clear of the perception error,
//    PlannerOptions::pose_uncertainty, or refused: an unreachable Else pose, no violation);
//  - a generated shelf scene (tests/sim/shelves_301.rscene), seed 1 run 10: a human put an
//    object where the arm had just left with the held one; the hand still counted there,
//    no node of the game has that, and the executive asked the nearest row (not
//    guaranteed, a violation) instead of counting the move at the transfer's arrival.
TEST(TickSimReplay, RunsThatOnceFailed) {
  const CompiledScene arch = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/../../examples/arch.rscene");
  const CompiledScene line = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/../../examples/line.rscene");
  const CompiledScene shelves = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/shelves_301.rscene");
  ASSERT_TRUE(arch.table);
  ASSERT_TRUE(line.table);
  ASSERT_TRUE(shelves.table);
  struct Case {
    const CompiledScene* scene;
    std::uint64_t seed;
    int run;  // 1-based, as the report numbers them
    double joint_noise;
  };
  for (const Case& k : {Case{&arch, 7, 73, 0.0}, Case{&arch, 1, 52, 0.002}, Case{&arch, 2, 86, 0.002},
                        Case{&arch, 4, 71, 0.002}, Case{&arch, 8, 97, 0.002}, Case{&line, 4, 69, 0.0},
                        Case{&shelves, 1, 10, 0.002}}) {
    const CompiledScene& c = *k.scene;
    SimOptions o = tick_options(HumanModel::Kind::Random, 1);
    o.seed = k.seed;
    o.first_run = k.run - 1;
    o.tick.joint_noise = k.joint_noise;
    const SimReport r = simulate_scene(c, o);
    const std::string what = "seed " + std::to_string(k.seed) + " run " + std::to_string(k.run);
    ASSERT_EQ(r.runs.size(), 1u);
    EXPECT_NE(r.text.find("play of run " + std::to_string(k.run) + ":"), std::string::npos) << what;
    EXPECT_EQ(r.violations, 0) << what << "\n" << r.text;
    EXPECT_TRUE(r.runs[0].completed || r.unreachable == 1) << what << "\n" << r.text;
    EXPECT_GT(r.runs[0].human_moves, 0) << what;
  }
}

class TickSimTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/tiny.rscene"); }
  static void TearDownTestSuite() { scene_ = {}; }
  static int count(const SimReport& r, SimIssue k) {
    int n = 0;
    for (const SimRun& run : r.runs)
      for (const SimIssueRecord& i : run.issues) n += i.kind == k ? 1 : 0;
    return n;
  }
  static CompiledScene scene_;
};
CompiledScene TickSimTiny::scene_;

TEST_F(TickSimTiny, AnArmThatStopsIsStalled) {
  SimOptions o = tick_options(HumanModel::Kind::Scripted, 1);
  o.tick.fault = TickOptions::Fault::StopArm;
  const SimReport r = simulate_scene(scene_, o);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.violations, 1);
  EXPECT_FALSE(r.runs[0].completed);
  EXPECT_EQ(r.runs[0].tick.stalled, 1);
  EXPECT_EQ(r.runs[0].tick.diverged, 0);
  EXPECT_EQ(count(r, SimIssue::TickStatus), 1);
  EXPECT_NE(r.text.find("the executive said stalled"), std::string::npos) << r.text;
  // Stalled after stall_timeout (1 s) without progress: about 100 ticks at 100 Hz after the stop.
  EXPECT_GT(r.runs[0].tick.by_status[static_cast<std::size_t>(rt::DecisionStatus::Executing)], 100);
}

TEST_F(TickSimTiny, AnArmThatLeavesTheTubeDiverges) {
  SimOptions o = tick_options(HumanModel::Kind::Scripted, 1);
  o.tick.fault = TickOptions::Fault::LeaveTube;
  const SimReport r = simulate_scene(scene_, o);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_GE(r.violations, 1);
  EXPECT_FALSE(r.runs[0].completed);
  EXPECT_EQ(r.runs[0].tick.diverged, 1);
  EXPECT_NE(r.text.find("the executive said diverged"), std::string::npos) << r.text;
}

TEST_F(TickSimTiny, NoDoneWithinTheTimeLimitIsNotCompleted) {
  SimOptions o = tick_options(HumanModel::Kind::Scripted, 1);
  o.tick.time_limit = 1.0;  // the task takes longer
  const SimReport r = simulate_scene(scene_, o);
  EXPECT_EQ(r.violations, 1);
  EXPECT_FALSE(r.runs[0].completed);
  EXPECT_EQ(count(r, SimIssue::NotCompleted), 1);
  EXPECT_EQ(r.runs[0].tick.ticks, 100);
}

TEST_F(TickSimTiny, HumanMovesComeMidMotion) {
  SimOptions o = tick_options(HumanModel::Kind::Random, kRuns * 2);
  const SimReport r = simulate_scene(scene_, o);
  int mid = 0;
  for (const SimRun& run : r.runs) {
    mid += run.tick.human_mid_motion;
    EXPECT_LE(run.human_moves, static_cast<int>(scene_.table->human_moves));
  }
  EXPECT_GT(mid, 0);
  // The run record gives each human move its time and the action it interrupted, in the
  // order of the play: the times never decrease, and match the play's text.
  o.record_runs = static_cast<int>(o.runs);
  const SimReport rec = simulate_scene(scene_, o);
  const nlohmann::json j = nlohmann::json::parse(rec.runs_json);
  int timed = 0, during = 0;
  for (const nlohmann::json& run : j["runs"]) {
    double last = 0;
    for (const nlohmann::json& e : run["events"]) {
      if (e["kind"] != "human") continue;
      ASSERT_TRUE(e.contains("t")) << e.dump();
      const double t = e["t"].get<double>();
      EXPECT_GE(t, last);
      last = t;
      ++timed;
      if (e.contains("during")) {
        ++during;
        EXPECT_NE(e["text"].get<std::string>().find("during " + e["during"].get<std::string>()), std::string::npos)
            << e.dump();
      }
    }
  }
  EXPECT_GT(timed, 0);
  EXPECT_GT(during, 0);
}

TEST_F(TickSimTiny, BadOptionsAreRefused) {
  SimOptions o = tick_options(HumanModel::Kind::Scripted, 1);
  o.tick.joint_speed = 0;
  Diagnostics diags;
  EXPECT_FALSE(simulate(*scene_.compiled->scene, *scene_.compiled->world, scene_.table, nullptr, o, diags));
  EXPECT_TRUE(diags.has_errors());
}

}  // namespace
}  // namespace rsc
