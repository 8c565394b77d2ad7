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
#include "compiler/sim/runner.hpp"
#include "tests/sim/compiled_scene.hpp"
#include "compiler/sim/sim.hpp"
#include "compiler/world/world.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {
namespace {

using test::compile_scene;
using test::CompiledScene;

// Simulates `c` (with table `t` instead of its own if given; with the game's values unless
// `with_solution` is false).
SimReport simulate_scene(const CompiledScene& c, const SimOptions& o, std::shared_ptr<const rt::StrategyTable> t = nullptr,
                         bool with_solution = true) {
  Diagnostics diags;
  auto rep = simulate(*c.compiled->scene, *c.compiled->world, t ? t : c.table,
                      with_solution ? &*c.compiled->solution : nullptr, o, diags);
  EXPECT_TRUE(rep.has_value()) << diags.render(SourceMap{});
  return rep ? *rep : SimReport{};
}

// One run with the scripted human of `text` (a script of `scene`).
SimOptions scripted(const Scene& scene, const std::string& text) {
  Diagnostics diags;
  auto script = parse_human_script(text, "s.txt", scene, diags);
  EXPECT_TRUE(script) << diags.render(SourceMap{});
  SimOptions o;
  o.runs = 1;
  o.human.kind = HumanModel::Kind::Scripted;
  if (script) o.human.script = *script;
  return o;
}

class SimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/tiny.rscene");
    compiled_ = scene_.compiled.get();
    table_ = scene_.table;
    ASSERT_TRUE(table_);
  }
  static void TearDownTestSuite() {
    table_.reset();
    scene_ = {};
  }

  static SimReport run(const SimOptions& o, std::shared_ptr<const rt::StrategyTable> t = nullptr,
                       bool with_solution = true) {
    return simulate_scene(scene_, o, std::move(t), with_solution);
  }
  static int count(const SimReport& r, SimIssue k) {
    int n = 0;
    for (const SimRun& run : r.runs)
      for (const SimIssueRecord& i : run.issues) n += i.kind == k ? 1 : 0;
    return n;
  }

  static CompiledScene scene_;
  static Compiled* compiled_;
  static std::shared_ptr<const rt::StrategyTable> table_;
};

CompiledScene SimTest::scene_;
Compiled* SimTest::compiled_ = nullptr;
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
    // Every run completes, or stops at an object whose actual Else pose the robot cannot
    // grasp (or reach); runs without run-time planned motions stay within the bound.
    bool excused = false;
    for (const SimIssueRecord& i : run.issues)
      excused = excused || i.kind == SimIssue::UnreachableElse || i.kind == SimIssue::PlanFailed;
    EXPECT_TRUE(run.completed || excused) << r.text;
    if (run.completed && run.planned_motions == 0) {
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
  EXPECT_EQ(r.planned_runs, 0);  // the adversary places Else objects at the samples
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
  const SimOptions o = scripted(*compiled_->scene,
                                "# three moves, k = 2\n"
                                "before 1: move o2 l3\n"
                                "before 2: move o2 else\n"
                                "before 3: move o2 l3   # the third\n");
  ASSERT_EQ(o.human.script.size(), 3u);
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
  const SimOptions o = scripted(*compiled_->scene, "before 1: move o2 l3\nbefore 3: move o1 else\n");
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

TEST_F(SimTest, AWitnessBlockedOffTheSamplesIsNotExecuted) {
  // o2 is put (off the Else samples, so the abstraction only knows "o2 in Else") exactly
  // where the finger stands at the pre-grasp of o1 at l1 (TCP 0.075 m short of l1 along x).
  // The simulated controller sees that the witness would hit o2 and plans at run time; the
  // target configuration itself is blocked, so no motion is made: "planning failed", no
  // collision and no violation.
  const SimOptions o = scripted(*compiled_->scene, "before 1: move o2 else 0.375 0\n");
  SimReport r = run(o);
  const std::string play = r.text;
  if (play.find("transit(o1,side)") == std::string::npos) GTEST_SKIP() << "the strategy fetched o2 first: " << play;
  EXPECT_EQ(count(r, SimIssue::Collision), 0) << play;
  EXPECT_EQ(count(r, SimIssue::PlanFailed), 1) << play;
  // The planning library's verdict (Planner::plan_to): the target itself collides with o2.
  EXPECT_NE(play.find("the witness is blocked by o2"), std::string::npos) << play;
  EXPECT_NE(play.find("run-time planning failed (target collides)"), std::string::npos) << play;
  EXPECT_NE(play.find("collides in the observed world (with o2 at"), std::string::npos) << play;
  EXPECT_EQ(r.plan_failed, 1);
  EXPECT_EQ(r.violations, 0);
}

TEST_F(SimTest, CollisionWithAStaticObstacleIsDetected) {
  // The same table simulated in a world with an extra sphere around the TCP halfway along
  // the first witness motion: following that witness must be reported as a collision.
  SimOptions o;
  o.runs = 1;
  o.human.move_probability = 0;
  SimReport clean = run(o);
  ASSERT_EQ(clean.violations, 0) << clean.text;
  ASSERT_FALSE(clean.runs[0].tcp_trace.empty());
  const auto& tr = clean.runs[0].tcp_trace.front();
  const auto mid = tr[tr.size() / 2];
  Scene scene = *compiled_->scene;
  Obstacle ball;
  ball.name = "ball";
  ball.shape.kind = Shape::Kind::Sphere;
  ball.shape.radius = 0.02;
  ball.pose.xyz = {mid[0], mid[1], mid[2]};
  scene.world.push_back(ball);
  Diagnostics diags;
  auto world = World::build(scene, diags);
  ASSERT_TRUE(world) << diags.render(SourceMap{});
  auto rep = simulate(scene, *world, table_, &*compiled_->solution, o, diags);
  ASSERT_TRUE(rep) << diags.render(SourceMap{});
  EXPECT_GE(count(*rep, SimIssue::Collision), 1) << rep->text;
  EXPECT_NE(rep->text.find("a static obstacle or the robot itself"), std::string::npos) << rep->text;
  EXPECT_EQ(rep->violations, 1);
}


TEST_F(SimTest, OffSampleElseIsFetchedWithARunTimePlannedMotion) {
  // o1 (the object of the task F at(o1, l3)) is dropped at an Else pose that is no sample.
  const Scene& scene = *compiled_->scene;
  const World& world = *compiled_->world;
  const double x = 0.03, y = -0.42;
  const SimOptions o = scripted(scene, "before 1: move o1 else 0.03 -0.42\n");
  SimReport r = run(o);
  ASSERT_EQ(r.runs.size(), 1u);
  const SimRun& run0 = r.runs[0];
  EXPECT_TRUE(run0.completed) << r.text;
  EXPECT_EQ(r.violations, 0) << r.text;
  EXPECT_EQ(r.planned_runs, 1);
  ASSERT_GE(run0.planned.size(), 1u) << r.text;
  EXPECT_EQ(run0.planned_motions, static_cast<int>(run0.planned.size()));

  // The pose really is off the samples.
  const Eigen::Isometry3d frame = to_iso(scene.else_region->pose) * Eigen::Translation3d(0, 0, 0);
  Eigen::Isometry3d f = frame;
  f.translation().x() = x;
  f.translation().y() = y;
  for (std::uint32_t p = world.num_locations(); p < world.num_positions(); ++p)
    EXPECT_GT((world.position_pose(p).translation() - f.translation()).norm(), 1e-3);

  // The first planned motion is the transit to o1, from home, ending where FK puts the TCP at
  // the pre-grasp of o1's actual pose: the grasp frame moved back by `distance` along the
  // approach and raised by the pre-grasp lift (world.hpp), computed here from the scene.
  const PlannedMotion& transit = run0.planned.front();
  EXPECT_EQ(transit.target_object, 0);
  ASSERT_GE(transit.target_grasp, 0);
  EXPECT_TRUE(transit.target_frame.isApprox(f, 1e-9));
  const Grasp& g = scene.grasps[static_cast<std::size_t>(transit.target_grasp)];
  Eigen::Vector3d approach(g.approach[0], g.approach[1], g.approach[2]);
  approach.normalize();
  const Eigen::Isometry3d pregrasp = Eigen::Translation3d(f.linear() * Eigen::Vector3d(0, 0, world.options().pregrasp_lift)) *
                                     f * to_iso(scene.objects[0].shape_pose) * to_iso(g.frame) *
                                     Eigen::Translation3d(-g.distance * approach);
  ASSERT_GE(transit.path.size(), 2u);
  const Eigen::Isometry3d tcp = world.fk(transit.path.back());
  EXPECT_LT((tcp.translation() - pregrasp.translation()).norm(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(tcp.rotation().transpose() * pregrasp.rotation()).angle(), 1e-5);
  for (std::size_t j = 0; j < world.dof(); ++j) EXPECT_NEAR(transit.path.front()[j], world.home()[j], 1e-9);

  // Every planned motion is collision-free in the world it was planned in, re-checked here
  // independently at a quarter of the planner resolution; the motions chain up.
  auto checker = world.make_checker();
  const double fine = scene.planner.resolution / 4;
  for (const PlannedMotion& pm : run0.planned) {
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (const auto& [i, s, pose] : pm.objects) objs.emplace_back(s, pose);
    checker->set_objects(objs);
    if (pm.held_shape >= 0) checker->set_attached(pm.held_shape, pm.held_grasp);
    else checker->clear_attached();
    for (std::size_t k = 0; k + 1 < pm.path.size(); ++k)
      EXPECT_TRUE(checker->motion_valid(pm.path[k].data(), pm.path[k + 1].data(), fine)) << pm.action << " segment " << k;
  }
  // After the grab, the transfer to l3 is planned too (no witness starts at the run-time
  // pre-grasp) and ends at the canonical pre-place of l3.
  ASSERT_GE(run0.planned.size(), 2u) << r.text;
  const PlannedMotion& transfer = run0.planned[1];
  EXPECT_EQ(transfer.held_shape, world.object_shape(0));
  EXPECT_EQ(transfer.path.front(), transit.path.back());
  const auto& place = world.pregrasp(2, transit.target_grasp);  // l3 is location 2
  ASSERT_TRUE(place);
  for (std::size_t j = 0; j < world.dof(); ++j) EXPECT_NEAR(transfer.path.back()[j], (*place)[j], 1e-6);
}

TEST_F(SimTest, CostOverBoundWithRunTimeMotionsIsCountedApart) {
  // With a bound below any executed cost: a run that used run-time planned motions is
  // "over E_p with run-time planned motions" (E_p holds for the samples only), a run
  // without them is a violation.
  auto t = std::make_shared<rt::StrategyTable>(*table_);
  t->value = 1.0;
  const SimOptions o = scripted(*compiled_->scene, "before 1: move o1 else 0.03 -0.42\n");
  SimReport r = run(o, t);
  ASSERT_TRUE(r.runs[0].completed) << r.text;
  ASSERT_GT(r.runs[0].planned_motions, 0);
  EXPECT_EQ(count(r, SimIssue::PlannedOverBound), 1) << r.text;
  EXPECT_EQ(count(r, SimIssue::CostOverBound), 0);
  EXPECT_EQ(r.planned_over_bound, 1);
  EXPECT_EQ(r.violations, 0);
  EXPECT_NE(r.text.find("over E_p: 1), unreachable Else: 0"), std::string::npos) << r.text;
}

TEST_F(SimTest, UnreachableElsePoseIsReported) {
  // 1.5 m from the base: beyond the arm's reach (no IK solution at all), so the robot cannot
  // fetch o1 there. That is its own outcome, not a violation and not silent.
  const Scene& scene = *compiled_->scene;
  const World& world = *compiled_->world;
  Eigen::Isometry3d f = to_iso(scene.else_region->pose);
  f.translation().x() = 1.5;
  f.translation().y() = 0;
  for (int gi = 0; gi < static_cast<int>(scene.grasps.size()); ++gi)
    EXPECT_FALSE(world.ik(f * world.position_pose(0).inverse() * world.grasp_tcp(0, 0, gi), world.home()));
  const SimOptions o = scripted(scene, "before 1: move o1 else 1.5 0\n");
  SimReport r = run(o);
  EXPECT_FALSE(r.runs[0].completed);
  EXPECT_EQ(count(r, SimIssue::UnreachableElse), 1) << r.text;
  EXPECT_EQ(r.unreachable, 1);
  EXPECT_EQ(r.violations, 0) << r.text;
  EXPECT_NE(r.text.find("unreachable Else: 1"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("o1 is at else (1.500, 0.000)"), std::string::npos) << r.text;
}

TEST_F(SimTest, RunTimePlanningIsDeterministicAcrossThreads) {
  SimOptions o;
  o.runs = 60;
  o.seed = 11;
  o.human.move_probability = 0.6;
  SimReport a = run(o);
  o.threads = 2;
  SimReport b = run(o);
  ASSERT_GT(a.planned_runs, 0) << a.text;
  EXPECT_EQ(a.text, b.text);
  EXPECT_EQ(a.scene_svg, b.scene_svg);
  EXPECT_EQ(a.cost_svg, b.cost_svg);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    ASSERT_EQ(a.runs[i].planned.size(), b.runs[i].planned.size());
    for (std::size_t k = 0; k < a.runs[i].planned.size(); ++k) EXPECT_EQ(a.runs[i].planned[k].path, b.runs[i].planned[k].path);
  }
}

TEST_F(SimTest, CostOverBoundIsDetected) {
  auto t = std::make_shared<rt::StrategyTable>(*table_);
  t->value = 1.0;  // far below any executed cost
  SimOptions o;
  o.runs = 5;
  o.human.move_probability = 0;
  SimReport r = run(o, t);
  EXPECT_EQ(r.planned_runs, 0);  // the human never moves: every motion is a witness
  EXPECT_EQ(count(r, SimIssue::CostOverBound), 5);
  EXPECT_EQ(r.violations, 5);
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

// The human models on the paper's arch (examples/arch.rscene: `top` rests on both supports).
class ArchSimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/../../examples/arch.rscene");
    compiled_ = scene_.compiled.get();
    ASSERT_TRUE(scene_.table);
  }
  static void TearDownTestSuite() { scene_ = {}; }
  static SimReport run(const SimOptions& o) { return simulate_scene(scene_, o); }
  static CompiledScene scene_;
  static Compiled* compiled_;
};
CompiledScene ArchSimTest::scene_;
Compiled* ArchSimTest::compiled_ = nullptr;

TEST_F(ArchSimTest, ScriptedHumanRespectsSupports) {
  // black starts on support_1, w1 and w2 on the table. Putting black on `top` would leave
  // top over two empty supports; taking w1 from support_2 once w2 rests on top would pull
  // a support from under it: both are skipped with a note, the other two moves are made.
  const SimOptions o = scripted(*compiled_->scene,
                                "before 1: move black top\nbefore 1: move w1 support_2\nbefore 1: move w2 top\n"
                                "before 1: move w1 else\n");
  SimReport r = run(o);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.runs[0].human_moves, 2) << r.text;
  EXPECT_NE(r.text.find("script line 1 skipped: top is supported by support_1, which would be empty"), std::string::npos)
      << r.text;
  EXPECT_NE(r.text.find("script line 4 skipped: moving w1 away from support_2 would leave the object at top unsupported"),
            std::string::npos)
      << r.text;
  EXPECT_EQ(r.violations, 0) << r.text;
  EXPECT_TRUE(r.runs[0].completed) << r.text;
}

TEST_F(ArchSimTest, AdversaryReachesTheBound) {
  // The game charges a motion from or to ELSE the maximum over the Else samples; the
  // adversary puts objects on the sample where the robot's answer costs most, and reaches
  // E_p: the bound is attained, not only respected.
  SimOptions o;
  o.runs = 2;
  o.human.kind = HumanModel::Kind::Adversarial;
  SimReport r = run(o);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.violations, 0) << r.text;
  bool to_else = false;
  for (const SimRun& run : r.runs) {
    EXPECT_TRUE(run.completed);
    EXPECT_NEAR(run.cost, r.bound, 1e-6) << r.text;
    for (const SimEvent& e : run.play) to_else = to_else || e.text.find(" to else sample ") != std::string::npos;
  }
  EXPECT_TRUE(to_else) << r.text;  // the spoiling play uses Else
}

// The human moves the simulator's adversary enumerates (ValueOracle::moves, the runtime's
// table-level rules rsc/rules.hpp) are the game's, for every state of the tables of arch
// and line: the same (object, target, successor) in the same order, including the moves the
// game leaves out because the robot stands in the way (Abstraction::in_the_way; the table
// carries them as robot_blocks); and the adversary's values recomputed from the table equal
// the game's at every row.
void expect_rules_match_the_game(const CompiledScene& c, bool robot_in_the_way_somewhere) {
  ASSERT_TRUE(c.table);
  const rt::StrategyTable& t = *c.table;
  const Abstraction& abs = *c.compiled->abstraction;
  const GameSolution& sol = *c.compiled->solution;
  const auto L = static_cast<std::uint32_t>(t.locations.size());
  rt::Executive ex(c.table);
  sim::ValueOracle from_table(ex, nullptr), from_game(ex, &sol);
  std::size_t moves = 0, in_the_way = 0;
  std::vector<HumanEdge> all, allowed;
  for (const rt::AbstractState& v : t.states) {
    const StateId s = abs.encode(from_runtime_state(v));
    abs.human_actions(s, all, /*robot_in_the_way=*/false);
    abs.human_actions(s, allowed);
    in_the_way += all.size() - allowed.size();
    const std::vector<rt::HumanMove> got = from_table.moves(v);
    ASSERT_EQ(got.size(), allowed.size()) << rt::state_name(t, v);
    for (std::size_t m = 0; m < got.size(); ++m) {
      EXPECT_EQ(static_cast<int>(got[m].object), allowed[m].object) << rt::state_name(t, v);
      EXPECT_EQ(got[m].target == L ? -1 : static_cast<int>(got[m].target), allowed[m].target) << rt::state_name(t, v);
      EXPECT_EQ(abs.encode(from_runtime_state(got[m].to)), allowed[m].to) << rt::state_name(t, v);
    }
    moves += got.size();
  }
  // The comparison covers moves the robot's place forbids where the scene has such places.
  EXPECT_EQ(in_the_way > 0, robot_in_the_way_somewhere) << in_the_way;
  EXPECT_GT(moves, t.states.size());  // the human has moves in most states
  std::size_t rows = 0;
  for (const rt::Row& r : t.rows) {
    const rt::AbstractState& v = t.states[r.state];
    const int h = static_cast<int>(r.h);
    EXPECT_EQ(from_table.robot(v, r.q, h), r.value);
    EXPECT_NEAR(from_table.robot(v, r.q, h), from_game.robot(v, r.q, h), 1e-9) << rt::state_name(t, v);
    EXPECT_NEAR(from_table.human(v, r.q, h), from_game.human(v, r.q, h), 1e-9) << rt::state_name(t, v) << " h " << h;
    ++rows;
  }
  EXPECT_EQ(rows, t.rows.size());
  ::testing::Test::RecordProperty("in_the_way_moves", static_cast<int>(in_the_way));
}

TEST_F(ArchSimTest, HumanMovesAndValuesAreTheGames) { expect_rules_match_the_game(scene_, false); }

TEST(LineSim, HumanMovesAndValuesAreTheGames) {
  const CompiledScene c = compile_scene(std::string(RSC_SIM_TEST_DIR) + "/../../examples/line.rscene");
  expect_rules_match_the_game(c, true);
}

}  // namespace
}  // namespace rsc
