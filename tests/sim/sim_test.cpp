// Closed-loop simulation (compiler/sim/sim.hpp) on a tiny scene: a planar 3-joint arm, two
// boxes, three locations and an Else region (tests/sim/tiny.rscene). Checks what the
// simulation means: the strategy meets its guarantee against random and adversarial humans,
// a human beyond k voids the guarantee, the table-only adversary agrees with the game's, and
// the checks fire when the table is tampered with.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/sim/sim.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {
namespace {

class SimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Diagnostics diags;
    SourceMap sources;
    CompileOptions o;
    o.threads = 1;
    o.svg = false;
    compiled_ = compile_in_memory(std::string(RSC_SIM_TEST_DIR) + "/tiny.rscene", o, diags, sources);
    ASSERT_EQ(compiled_->status, CompileResult::Status::Ok) << diags.render(sources);
    auto t = make_strategy_table(*compiled_->scene, *compiled_->costmap, compiled_->dfa, *compiled_->solution, {}, diags);
    ASSERT_TRUE(t) << diags.render(sources);
    table_ = std::make_shared<const rt::StrategyTable>(std::move(*t));
  }
  static void TearDownTestSuite() {
    table_.reset();
    compiled_.reset();
  }

  static SimReport run(const SimOptions& o, std::shared_ptr<const rt::StrategyTable> t = nullptr,
                       bool with_solution = true) {
    Diagnostics diags;
    auto rep = simulate(*compiled_->scene, *compiled_->world, t ? t : table_,
                        with_solution ? &*compiled_->solution : nullptr, o, diags);
    EXPECT_TRUE(rep.has_value());
    return rep ? *rep : SimReport{};
  }
  static int count(const SimReport& r, SimIssue k) {
    int n = 0;
    for (const SimRun& run : r.runs)
      for (const SimIssueRecord& i : run.issues) n += i.kind == k ? 1 : 0;
    return n;
  }

  static std::unique_ptr<Compiled> compiled_;
  static std::shared_ptr<const rt::StrategyTable> table_;
};

std::unique_ptr<Compiled> SimTest::compiled_;
std::shared_ptr<const rt::StrategyTable> SimTest::table_;

TEST_F(SimTest, RandomHumanNoViolations) {
  SimOptions o;
  o.runs = 200;
  o.seed = 7;
  SimReport r = run(o);
  ASSERT_EQ(r.runs.size(), 200u);
  EXPECT_EQ(r.violations, 0) << r.text;
  int moved = 0;
  for (const SimRun& run : r.runs) {
    EXPECT_LE(run.human_moves, 2);
    moved += run.human_moves > 0 ? 1 : 0;
    // Every run either completes within the bound or stops at an off-sample Else object.
    bool off = false;
    for (const SimIssueRecord& i : run.issues) off = off || i.kind == SimIssue::OffSampleElse;
    EXPECT_TRUE(run.completed || off) << r.text;
    if (run.completed) {
      EXPECT_LE(run.cost, r.bound + 1e-6);
    }
    EXPECT_FALSE(run.guarantee_lost);
  }
  EXPECT_GT(moved, 20);  // the human did interfere
  EXPECT_NE(r.text.find("violations: 0"), std::string::npos);
}

TEST_F(SimTest, AdversarialHumanNoViolations) {
  SimOptions o;
  o.runs = 50;
  o.human.kind = HumanModel::Kind::Adversarial;
  SimReport r = run(o);
  EXPECT_EQ(r.violations, 0) << r.text;
  EXPECT_EQ(r.off_sample, 0);  // the adversary places Else objects at the samples
  for (const SimRun& run : r.runs) {
    EXPECT_TRUE(run.completed);
    EXPECT_LE(run.cost, r.bound + 1e-6);
    EXPECT_GE(run.human_moves, 1);  // spoiling moves exist in this scene (a blocker for l3)
    EXPECT_LE(run.human_moves, 2);
  }
}

TEST_F(SimTest, TableOnlyAdversaryAgreesWithTheGame) {
  // Values recomputed from the table's rows (a .rstrat without the game) give the same play.
  SimOptions o;
  o.runs = 3;
  o.human.kind = HumanModel::Kind::Adversarial;
  SimReport a = run(o, nullptr, true);
  SimReport b = run(o, nullptr, false);
  EXPECT_EQ(a.text, b.text);
  // Through the file format too.
  rt::LoadResult lr = rt::load_table(rt::write_table(*table_));
  ASSERT_TRUE(lr.ok()) << lr.message;
  SimReport c = run(o, std::make_shared<const rt::StrategyTable>(lr.table), false);
  EXPECT_EQ(a.text, c.text);
}

TEST_F(SimTest, ScriptedHumanBeyondKIsNotGuaranteed) {
  Diagnostics diags;
  auto script = parse_human_script(
      "# three moves, k = 2\n"
      "before 1: move o2 l3\n"
      "before 2: move o2 else\n"
      "before 3: move o2 l3   # the third\n",
      "script.txt", *compiled_->scene, diags);
  ASSERT_TRUE(script) << diags.render(SourceMap{});
  ASSERT_EQ(script->size(), 3u);
  SimOptions o;
  o.runs = 1;
  o.human.kind = HumanModel::Kind::Scripted;
  o.human.script = *script;
  SimReport r = run(o);
  ASSERT_EQ(r.runs.size(), 1u);
  const SimRun& run0 = r.runs[0];
  EXPECT_EQ(run0.human_moves, 3);
  EXPECT_TRUE(run0.guarantee_lost) << r.text;
  EXPECT_NE(r.text.find("not guaranteed"), std::string::npos) << r.text;
  EXPECT_EQ(count(r, SimIssue::Unguaranteed), 0);
  EXPECT_EQ(count(r, SimIssue::Collision), 0) << r.text;
}

TEST_F(SimTest, ScriptedHumanWithinKKeepsTheGuarantee) {
  Diagnostics diags;
  auto script = parse_human_script("before 1: move o2 l3\nbefore 3: move o1 else\n", "s.txt", *compiled_->scene, diags);
  ASSERT_TRUE(script);
  SimOptions o;
  o.runs = 1;
  o.human.kind = HumanModel::Kind::Scripted;
  o.human.script = *script;
  SimReport r = run(o);
  EXPECT_EQ(r.violations, 0) << r.text;
  EXPECT_FALSE(r.runs[0].guarantee_lost);
  EXPECT_TRUE(r.runs[0].completed) << r.text;
}

TEST_F(SimTest, ScriptErrorsHaveLines) {
  Diagnostics diags;
  auto s = parse_human_script("before 1: move o1 l2\nbefore x: move o1 l2\nbefore 2: move nobody l1\n"
                              "before 2: move o1 nowhere\nbefore 2 move o1 l1\nbefore 3: move o1 else 0.1\n",
                              "bad.txt", *compiled_->scene, diags);
  EXPECT_FALSE(s);
  EXPECT_EQ(diags.error_count(), 5u);
  for (const Diagnostic& d : diags.items()) EXPECT_GE(d.loc.line, 2);
}

TEST_F(SimTest, Deterministic) {
  SimOptions o;
  o.runs = 40;
  o.seed = 3;
  SimReport a = run(o);
  SimReport b = run(o);
  o.threads = 2;
  SimReport c = run(o);
  EXPECT_EQ(a.text, b.text);
  EXPECT_EQ(a.scene_svg, b.scene_svg);
  EXPECT_EQ(a.cost_svg, b.cost_svg);
  EXPECT_EQ(a.text, c.text);
  EXPECT_EQ(a.cost_svg, c.cost_svg);
  o.seed = 4;
  o.threads = 1;
  SimReport d = run(o);
  EXPECT_NE(a.cost_svg, d.cost_svg);  // the seed matters
  EXPECT_NE(a.scene_svg.find("<polyline"), std::string::npos);  // the first run's TCP trace
}

TEST_F(SimTest, CollisionWithAnObjectOffTheSamplesIsDetected) {
  // o2 is put (off the Else samples, so the abstraction only knows "o2 in Else") exactly
  // where the finger stands at the pre-grasp of o1 at l1 (TCP 0.075 m short of l1 along x).
  Diagnostics diags;
  auto script = parse_human_script("before 1: move o2 else 0.375 0\n", "s.txt", *compiled_->scene, diags);
  ASSERT_TRUE(script);
  SimOptions o;
  o.runs = 1;
  o.human.kind = HumanModel::Kind::Scripted;
  o.human.script = *script;
  SimReport r = run(o);
  const std::string play = r.text;
  if (play.find("robot transit(o1,side)") == std::string::npos) GTEST_SKIP() << "the strategy fetched o2 first: " << play;
  EXPECT_GE(count(r, SimIssue::Collision), 1) << play;
  EXPECT_NE(play.find("collides with o2"), std::string::npos) << play;
  EXPECT_GE(r.violations, 1);
}

TEST_F(SimTest, CostOverBoundIsDetected) {
  auto t = std::make_shared<rt::StrategyTable>(*table_);
  t->value = 1.0;  // far below any executed cost
  SimOptions o;
  o.runs = 5;
  o.human.move_probability = 0;
  SimReport r = run(o, t);
  EXPECT_EQ(count(r, SimIssue::CostOverBound), 5 - r.off_sample);
  EXPECT_EQ(r.violations, 5 - r.off_sample);
}

TEST_F(SimTest, MissingWitnessIsDetected) {
  auto t = std::make_shared<rt::StrategyTable>(*table_);
  for (rt::WitnessPath& p : t->paths)
    for (auto& w : p.waypoints) w[0] += 0.5;  // no path starts where the robot is any more
  SimOptions o;
  o.runs = 2;
  o.human.move_probability = 0;
  SimReport r = run(o, t);
  EXPECT_EQ(count(r, SimIssue::NoWitness), 2) << r.text;
  EXPECT_EQ(r.violations, 2);
}

}  // namespace
}  // namespace rsc
