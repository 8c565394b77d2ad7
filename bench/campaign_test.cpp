// Tests of the campaign's parts (bench/scenegen.hpp, bench/direct_search.hpp): the
// generator is deterministic and its scenes are valid and physically sensible (objects do
// not overlap at their start, supports carry what rests on them); the direct search finds
// the plan of the issue's `hop` scene (carry a over b) and proves an out-of-reach goal
// impossible.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "bench/direct_search.hpp"
#include "bench/scenegen.hpp"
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

}  // namespace
}  // namespace rsc
