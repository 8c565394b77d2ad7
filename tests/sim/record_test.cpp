// The run record of `rsc simulate` (compiler/sim/record.hpp, docs/simulate.md "Run record").
// Checks what a record means: a colliding segment is recorded at the first colliding
// configuration along it (the one before is free), with the part that collides and what it
// hits as the collision checker sees them; the events replay to the run's cost and final
// poses; the selection (run 1 and violating runs, capped) and the bytes do not depend on
// the worker threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/sim/record.hpp"
#include "compiler/sim/sim.hpp"
#include "tests/sim/compiled_scene.hpp"
#include "compiler/world/world.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {
namespace {

using Json = nlohmann::json;

using SimSetup = test::CompiledScene;

SimSetup compile(const std::string& path) { return test::compile_scene(path); }

SimOptions scripted(const SimSetup& s, const std::string& text) {
  Diagnostics diags;
  auto script = parse_human_script(text, "script.txt", *s.compiled->scene, diags);
  EXPECT_TRUE(script) << diags.render(SourceMap{});
  SimOptions o;
  o.human.kind = HumanModel::Kind::Scripted;
  o.human.script = *script;
  return o;
}

// hop: k = 0; b is moved onto l3 while the robot carries a there, so the transfer's witness
// (planned for b at l2) ends with a inside b.
class HopRecordTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { s_ = new SimSetup(compile(std::string(RSC_E2E_SCENES) + "/hop.rscene")); }
  static void TearDownTestSuite() {
    delete s_;
    s_ = nullptr;
  }
  static SimReport sim(const SimOptions& o) {
    Diagnostics diags;
    auto rep = simulate(*s_->compiled->scene, *s_->compiled->world, s_->table, &*s_->compiled->solution, o, diags);
    EXPECT_TRUE(rep) << diags.render(SourceMap{});
    return rep ? *rep : SimReport{};
  }
  static SimSetup* s_;
};
SimSetup* HopRecordTest::s_ = nullptr;

TEST_F(HopRecordTest, CollisionOfTheHeldObjectIsRecordedWhereItHappens) {
  SimOptions o = scripted(*s_, "before 3: move b l3\n");
  o.runs = 1;
  SimReport rep = sim(o);
  ASSERT_EQ(rep.violations, 1) << rep.text;
  ASSERT_TRUE(rep.runs[0].record);
  const RunRecord& rec = *rep.runs[0].record;
  ASSERT_EQ(rec.events.size(), rep.runs[0].play.size());  // one event per play line
  const RecordedEvent* hit = nullptr;
  for (const RecordedEvent& e : rec.events)
    if (e.collision) hit = &e;
  ASSERT_NE(hit, nullptr);
  EXPECT_EQ(hit->action, "transfer(l3)");
  const RecordedCollision& c = *hit->collision;
  const Scene& scene = *s_->compiled->scene;
  const World& world = *s_->compiled->world;
  // The held object a (not a link) touches the object b.
  EXPECT_EQ(c.contact.link, -1);
  EXPECT_EQ(c.held, 0);
  EXPECT_EQ(c.contact.kind, CollisionChecker::Contact::Kind::Object);
  EXPECT_EQ(c.hit_object, 1);
  EXPECT_EQ(c.text, "the held object `a` touches object `b`");
  // q lies on the segment at t, it collides there, and the configuration checked before it
  // (one resolution step back) does not.
  ASSERT_LT(static_cast<std::size_t>(c.segment + 1), hit->path.size());
  const auto& a = hit->path[static_cast<std::size_t>(c.segment)];
  const auto& b = hit->path[static_cast<std::size_t>(c.segment) + 1];
  double span = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(c.q[k], a[k] + c.t * (b[k] - a[k]), 1e-12);
    span = std::max(span, std::abs(b[k] - a[k]));
  }
  const int n = static_cast<int>(std::ceil(span / scene.planner.resolution));
  ASSERT_GT(c.t, 0);
  auto checker = world.make_checker();
  checker->set_attached(world.object_shape(0), 0);
  checker->set_objects({{world.object_shape(1), world.object_shape_pose(1, world.position_pose(2))}});  // b at l3
  EXPECT_NE(checker->first_contact(c.q.data()).kind, CollisionChecker::Contact::Kind::None);
  EXPECT_FALSE(checker->describe_collision(c.q.data()).empty());
  std::vector<double> before(a.size());
  const double tb = c.t - 1.0 / n;
  for (std::size_t k = 0; k < a.size(); ++k) before[k] = a[k] + tb * (b[k] - a[k]);
  EXPECT_TRUE(checker->valid(before)) << "t " << c.t << ", n " << n;
  EXPECT_EQ(checker->first_contact(before.data()).kind, CollisionChecker::Contact::Kind::None);
  EXPECT_EQ(checker->describe_collision(before.data()), "");
  // Without b the held a is free there: b is what it hits.
  checker->set_objects({});
  EXPECT_TRUE(checker->valid(c.q));

  // The JSON says the same.
  const Json j = Json::parse(rep.runs_json);
  EXPECT_EQ(j["format"], "rsc-runs/1");
  EXPECT_EQ(j["scene"], "hop");
  ASSERT_EQ(j["runs"].size(), 1u);
  const Json& run = j["runs"][0];
  EXPECT_TRUE(run["violation"].get<bool>());
  const Json* cj = nullptr;
  for (const Json& e : run["events"])
    if (e.contains("collision")) cj = &e["collision"];
  ASSERT_NE(cj, nullptr);
  EXPECT_TRUE((*cj)["link"].is_null());
  EXPECT_EQ((*cj)["held_object"], 0);
  EXPECT_EQ((*cj)["what"], "b");
  EXPECT_EQ((*cj)["hits"], "object");
  const Eigen::Vector3d tcp = world.fk(c.q).translation();
  EXPECT_NEAR((*cj)["tcp"]["p"][0].get<double>(), tcp.x(), 1e-6);
  EXPECT_NEAR((*cj)["tcp"]["p"][2].get<double>(), tcp.z(), 1e-6);
  (void)scene;
}

TEST_F(HopRecordTest, EventsReplayToTheRunsCostAndPoses) {
  SimOptions o;
  o.runs = 1;
  o.human.move_probability = 0;
  SimReport rep = sim(o);
  ASSERT_EQ(rep.violations, 0) << rep.text;
  const Json j = Json::parse(rep.runs_json);
  ASSERT_EQ(j["runs"].size(), 1u);  // run 1 is always recorded
  const Json& run = j["runs"][0];
  double sum = 0;
  std::vector<double> q = run["start"]["q"].get<std::vector<double>>();
  int held = -1;
  Json a_pose;
  for (const Json& e : run["events"]) {
    if (e["kind"] != "robot") continue;
    sum += e["cost"].get<double>();
    EXPECT_NEAR(e["total"].get<double>(), sum, 1e-9);
    if (e.contains("path")) {
      const auto path = e["path"].get<std::vector<std::vector<double>>>();
      ASSERT_FALSE(path.empty());
      for (std::size_t k = 0; k < q.size(); ++k) EXPECT_NEAR(path.front()[k], q[k], 1e-6);  // starts where the arm is
      q = path.back();
      EXPECT_EQ(e["held"], held);
    } else if (e["primitive"] == "grab") {
      held = e["object"];
    } else {
      EXPECT_EQ(e["primitive"], "drop");
      held = -1;
      a_pose = e["pose"];
    }
  }
  EXPECT_NEAR(sum, run["cost"].get<double>(), 1e-9);
  EXPECT_NEAR(sum, rep.runs[0].cost, 1e-9);
  // The task F at(a, l3): a was dropped at l3's pose.
  const Eigen::Vector3d l3 = s_->compiled->world->position_pose(2).translation();
  ASSERT_TRUE(a_pose.is_object());
  EXPECT_NEAR(a_pose["p"][0].get<double>(), l3.x(), 1e-6);
  EXPECT_NEAR(a_pose["p"][1].get<double>(), l3.y(), 1e-6);
}

TEST_F(HopRecordTest, SelectionAndBytesDoNotDependOnThreads) {
  SimOptions o = scripted(*s_, "before 3: move b l3\n");
  o.runs = 6;
  o.record_runs = 3;
  SimReport a = sim(o);
  o.threads = 2;
  SimReport b = sim(o);
  EXPECT_EQ(a.runs_json, b.runs_json);
  const Json j = Json::parse(a.runs_json);
  ASSERT_EQ(j["runs"].size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(j["runs"][static_cast<std::size_t>(i)]["run"], i + 1);
  EXPECT_EQ(j["runs_simulated"], 6);
  o.record_runs = 0;
  EXPECT_TRUE(sim(o).runs_json.empty());
}

TEST(RecordTest, CollisionWithAStaticObstacleNamesTheLinkAndTheObstacle) {
  // tiny: a sphere put on the TCP's path halfway along the first witness motion.
  SimSetup s = compile(std::string(RSC_SIM_TEST_DIR) + "/tiny.rscene");
  SimOptions o;
  o.runs = 1;
  o.human.move_probability = 0;
  Diagnostics diags;
  auto clean = simulate(*s.compiled->scene, *s.compiled->world, s.table, &*s.compiled->solution, o, diags);
  ASSERT_TRUE(clean);
  const auto& tr = clean->runs[0].tcp_trace.front();
  const auto mid = tr[tr.size() / 2];
  Scene scene = *s.compiled->scene;
  Obstacle ball;
  ball.name = "ball";
  ball.shape.kind = Shape::Kind::Sphere;
  ball.shape.radius = 0.02;
  ball.pose.xyz = {mid[0], mid[1], mid[2]};
  scene.world.push_back(ball);
  auto world = World::build(scene, diags);
  ASSERT_TRUE(world) << diags.render(SourceMap{});
  auto rep = simulate(scene, *world, s.table, &*s.compiled->solution, o, diags);
  ASSERT_TRUE(rep);
  ASSERT_EQ(rep->violations, 1) << rep->text;
  const RecordedCollision* c = nullptr;
  for (const RecordedEvent& e : rep->runs[0].record->events)
    if (e.collision) c = &*e.collision;
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->contact.kind, CollisionChecker::Contact::Kind::Obstacle);
  EXPECT_EQ(c->contact.other_name, "ball");
  ASSERT_GE(c->contact.link, 0);  // the arm itself, not a held object (the hand is empty)
  const auto& links = world->link_names();
  EXPECT_EQ(links[static_cast<std::size_t>(c->contact.link)], c->contact.link_name);
  EXPECT_EQ(c->text, "link `" + c->contact.link_name + "` touches obstacle `ball`");
  // The checker's own words for that configuration name the same pair.
  auto checker = world->make_checker();
  EXPECT_EQ(checker->describe_collision(c->q.data()), c->text.substr(0, c->text.find(" touches")) + " touches obstacle `ball`");
}

}  // namespace
}  // namespace rsc
