// Tests of the campaign's parts (bench/scenegen.hpp, bench/direct_search.hpp): the
// generator is deterministic and its scenes are valid and physically sensible (objects do
// not overlap at their start, supports carry what rests on them); the direct search finds
// the plan of the issue's `hop` scene (carry a over b) and proves an out-of-reach goal
// impossible; the adversarial human of the simulator puts objects on the worst Else sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "bench/direct_search.hpp"
#include "bench/scenegen.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/sim/sim.hpp"
#include "compiler/world/world.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"

namespace rsc {
namespace {

const std::string kExamples = std::string(RSC_SOURCE_DIR) + "/examples";

std::optional<Scene> load(const std::string& text, FormulaManager& fm, Diagnostics& diags) {
  SourceMap sources;
  return load_scene_text(text, "generated.rscene", kExamples, fm, diags, sources);
}

TEST(Scenegen, Deterministic) {
  for (scenegen::Family f : scenegen::kFamilies) {
    const auto a = scenegen::generate(f, 17, kExamples);
    const auto b = scenegen::generate(f, 17, kExamples);
    const auto c = scenegen::generate(f, 18, kExamples);
    EXPECT_EQ(a.text, b.text);
    EXPECT_NE(a.text, c.text);
    EXPECT_EQ(a.name, std::string(scenegen::to_string(f)) + "_17");
  }
}

TEST(Scenegen, ScenesAreValidAndSensible) {
  std::set<int> ks;
  std::set<std::string> algorithms;
  for (scenegen::Family f : scenegen::kFamilies) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const auto g = scenegen::generate(f, seed, kExamples);
      FormulaManager fm;
      Diagnostics diags;
      auto scene = load(g.text, fm, diags);
      ASSERT_TRUE(scene) << g.name << "\n" << diags.render(SourceMap{}) << "\n" << g.text;
      EXPECT_EQ(diags.error_count(), 0u);
      ks.insert(scene->task.human_moves);
      algorithms.insert(g.algorithm);
      ASSERT_FALSE(g.goal.empty());
      // Objects at their start: no two closer than their footprints allow unless one rests
      // on the other (a stack or the arch top), and every support of an occupied location
      // is occupied.
      std::vector<int> at;
      for (const Object& o : scene->objects) at.push_back(o.initial);
      for (std::size_t i = 0; i < at.size(); ++i) {
        ASSERT_GE(at[i], 0);
        const Location& li = scene->locations[static_cast<std::size_t>(at[i])];
        for (int s : li.supported_by) EXPECT_NE(std::find(at.begin(), at.end(), s), at.end()) << g.name;
        for (std::size_t j = i + 1; j < at.size(); ++j) {
          const Location& lj = scene->locations[static_cast<std::size_t>(at[j])];
          const double dz = std::abs(li.pose.xyz[2] - lj.pose.xyz[2]);
          if (dz > 1e-9) continue;  // one above the other
          const double dxy = std::hypot(li.pose.xyz[0] - lj.pose.xyz[0], li.pose.xyz[1] - lj.pose.xyz[1]);
          const auto& a = scene->objects[i].shape.size;
          const auto& b = scene->objects[j].shape.size;
          // The footprints' inner radii: they cannot overlap when farther apart than the
          // sum of the half-diagonals; require at least the sum of the half-widths.
          EXPECT_GT(dxy, std::min(a[0], a[1]) / 2 + std::min(b[0], b[1]) / 2) << g.name;
        }
      }
      // The world builds (URDF, mesh, IK) without errors.
      Diagnostics wd;
      WorldOptions wo;
      wo.compute_grasps = false;
      EXPECT_TRUE(World::build(*scene, wd, wo)) << g.name << "\n" << wd.render(SourceMap{});
    }
  }
  EXPECT_EQ(ks, (std::set<int>{0, 1, 2, 3}));
  EXPECT_EQ(algorithms, (std::set<std::string>{"recursive", "start-goal"}));
}

const char* kHop = R"yaml(rscene: 1
name: hop
robot:
  urdf: robots/ur5/ur5.urdf
  ee_link: tool0
  tcp: {xyz: [0, 0, 0.07]}
  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
  allowed_collisions: [[forearm_link, wrist_2_link], [wrist_1_link, wrist_3_link]]
world:
  - {name: table, shape: {mesh: meshes/table.stl}, pose: {xyz: [0.3, 0, 0]}}
objects:
  - {name: a, shape: {box: [0.04, 0.04, 0.15]}, at: l1}
  - {name: b, shape: {box: [0.04, 0.04, 0.15]}, at: l2}
locations:
  - {name: l1, pose: {xyz: [0.55, -0.08, 0]}}
  - {name: l2, pose: {xyz: [0.55,  0.00, 0]}}
  - {name: l3, pose: {xyz: [LX3, 0.08, 0]}}
grasps:
  - {name: top, frame: {xyz: [0, 0, 0.04], rpy: [3.141592653589793, 0, 0]}, approach: [0, 0, 1], distance: 0.12}
costs: {grasp: 5, place: 5, per_radian: 1}
task: {formula: "F(at(a, l3))", budget: 100, human_moves: 0}
planner: {algorithm: recursive, seed: 1, milestones: 600}
)yaml";

campaign::DirectSearchResult search_hop(const std::string& l3_x) {
  std::string text = kHop;
  text.replace(text.find("LX3"), 3, l3_x);
  FormulaManager fm;
  Diagnostics diags;
  auto scene = load(text, fm, diags);
  EXPECT_TRUE(scene) << diags.render(SourceMap{});
  if (!scene) return {};
  auto world = World::build(*scene, diags);
  EXPECT_TRUE(world);
  if (!world) return {};
  campaign::DirectSearchOptions o;
  o.milestones = 600;
  return campaign::direct_search(*scene, *world, {{0, 2}}, o);
}

TEST(DirectSearch, CarriesAOverB) {
  const auto r = search_hop("0.55");
  EXPECT_TRUE(r.solvable);
  EXPECT_FALSE(r.exhausted);
  ASSERT_EQ(r.plan.size(), 2u);
  EXPECT_EQ(r.plan[0], "pick a at l1 with top");
  EXPECT_EQ(r.plan[1], "place a at l3");
}

TEST(DirectSearch, OutOfReachGoalIsImpossible) {
  // l3 two metres away: no pre-place configuration, so no plan, and the search says so
  // without running out of budget.
  const auto r = search_hop("2.0");
  EXPECT_FALSE(r.solvable);
  EXPECT_FALSE(r.exhausted);
  EXPECT_TRUE(r.plan.empty());
}

// The simulator's adversary on a generated scene where the Else sample matters (stacks_15:
// k = 1, 4 Else samples; the worst sample for the robot's answer is not the first). Should a
// change of the generator or the compiler make the first sample the worst here, choose another
// generated scene whose adversarial play puts an object on a later sample.
TEST(Adversary, PicksTheWorstElseSample) {
  const auto g = scenegen::generate(scenegen::Family::Stacks, 15, kExamples);
  const std::string path = (std::filesystem::temp_directory_path() / "rsc_campaign_test_stacks_15.rscene").string();
  {
    std::ofstream f(path, std::ios::binary);
    f << g.text;
  }
  Diagnostics diags;
  SourceMap sources;
  CompileOptions co;
  co.threads = 1;
  co.svg = false;
  auto c = compile_in_memory(path, co, diags, sources);
  ASSERT_EQ(c->status, CompileResult::Status::Ok) << diags.render(sources);
  auto t = make_strategy_table(*c->scene, *c->costmap, *c->dfa, *c->solution, {}, diags);
  ASSERT_TRUE(t);
  auto table = std::make_shared<const rt::StrategyTable>(std::move(*t));
  auto sim = [&](const SimOptions& o) {
    Diagnostics d;
    auto rep = simulate(*c->scene, *c->world, table, &*c->solution, o, d);
    EXPECT_TRUE(rep);
    return rep ? *rep : SimReport{};
  };
  SimOptions o;
  o.runs = 1;
  o.human.kind = HumanModel::Kind::Adversarial;
  const SimReport adv = sim(o);
  ASSERT_EQ(adv.runs.size(), 1u);
  ASSERT_TRUE(adv.runs[0].completed) << adv.text;
  // The adversary attains the bound.
  EXPECT_NEAR(adv.runs[0].cost, adv.bound, 1e-6) << adv.text;

  // Its last move to Else, replayed by scripted humans that use each other free sample
  // (earlier moves as the adversary made them): none makes the robot pay more, and some
  // make it pay less — the choice matters here, and the first sample is not the worst.
  struct Move {
    int before = 1;
    std::string object, target;  // a location name, or "else sample N"
  };
  std::vector<Move> moves;
  int robot = 0;
  for (const SimEvent& e : adv.runs[0].play) {
    if (e.kind == SimEvent::Kind::Robot) ++robot;
    if (e.kind != SimEvent::Kind::Human) continue;
    const std::string& x = e.text;  // "human moves OBJ from WHERE to TARGET (value V)"
    const std::size_t o0 = std::string("human moves ").size(), o1 = x.find(' ', o0);
    const std::size_t to = x.find(" to ", o1), paren = x.rfind(" (");
    moves.push_back({robot + 1, x.substr(o0, o1 - o0), x.substr(to + 4, paren - to - 4)});
  }
  int last_else = -1;
  for (std::size_t k = 0; k < moves.size(); ++k)
    if (moves[k].target.rfind("else sample ", 0) == 0) last_else = static_cast<int>(k);
  ASSERT_GE(last_else, 0) << adv.text;
  const int chosen = std::stoi(moves[static_cast<std::size_t>(last_else)].target.substr(12));
  EXPECT_NE(chosen, 0) << adv.text;
  const std::uint32_t L = c->world->num_locations();
  auto sample_xy = [&](int s) {
    const Eigen::Vector3d x = c->world->position_pose(L + static_cast<std::uint32_t>(s)).translation();
    char buf[96];
    std::snprintf(buf, sizeof buf, "else %.17g %.17g", x.x(), x.y());
    return std::string(buf);
  };
  int compared = 0, cheaper = 0;
  for (int s = 0; s < static_cast<int>(c->world->num_positions() - L); ++s) {
    if (s == chosen) continue;
    std::string text;
    for (std::size_t k = 0; k < moves.size(); ++k) {
      std::string target = moves[k].target;
      if (target.rfind("else sample ", 0) == 0)
        target = sample_xy(static_cast<int>(k) == last_else ? s : std::stoi(target.substr(12)));
      text += "before " + std::to_string(moves[k].before) + ": move " + moves[k].object + " " + target + "\n";
    }
    Diagnostics d;
    auto script = parse_human_script(text, "alt.txt", *c->scene, d);
    ASSERT_TRUE(script) << text;
    SimOptions so;
    so.runs = 1;
    so.human.kind = HumanModel::Kind::Scripted;
    so.human.script = *script;
    const SimReport alt = sim(so);
    const SimRun& r = alt.runs[0];
    if (!r.completed || r.planned_motions > 0 || r.human_moves != static_cast<int>(moves.size())) continue;
    ++compared;
    EXPECT_LE(r.cost, adv.runs[0].cost + 1e-6) << "sample " << s << " instead of " << chosen << "\n" << alt.text;
    cheaper += r.cost < adv.runs[0].cost - 1e-6 ? 1 : 0;
  }
  EXPECT_GT(compared, 0);
  EXPECT_GT(cheaper, 0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rsc
