// The example scenes: every location reachable with a feasible grasp, pre-grasps valid and
// where they should be, approach sweeps continuous and straight, Else sampling seeded and
// separated, costmap fields filled, unreachable locations reported by name.
#include <gtest/gtest.h>

#include <cmath>

#include "compiler/motion/motion.hpp"
#include "tests/world/test_util.hpp"

namespace rsc {
namespace {

struct Loaded {
  FormulaManager fm;
  SourceMap sources;
  std::optional<Scene> scene;
  // With_grasps() only: the world and the grasp geometry the motion stage copies from it.
  std::optional<World> world;
  Costmap cm;
  Diagnostics grasp_diags;
};

std::unique_ptr<Loaded> load(const std::string& name) {
  auto l = std::make_unique<Loaded>();
  Diagnostics d;
  l->scene = load_scene(std::string(RSC_EXAMPLES_DIR) + "/" + name, l->fm, d, l->sources);
  EXPECT_TRUE(l->scene) << d.render(l->sources);
  return l;
}

/// The example scene `name`, its world, and compute_grasps into l->cm (l->world is null if
/// the scene or the world failed).
std::unique_ptr<Loaded> with_grasps(const std::string& name) {
  auto l = load(name);
  if (!l->scene) return l;
  Diagnostics d;
  l->world = World::build(*l->scene, d);
  EXPECT_TRUE(l->world) << d.render(l->sources);
  if (l->world) compute_grasps(*l->world, l->cm, l->grasp_diags);
  return l;
}

class ExampleScene : public ::testing::TestWithParam<const char*> {};

TEST_P(ExampleScene, EveryLocationReachableAndPrimitivesSound) {
  auto l = load(GetParam());
  ASSERT_TRUE(l->scene);
  Diagnostics d;
  auto w = World::build(*l->scene, d);
  ASSERT_TRUE(w) << d.render(l->sources);
  EXPECT_FALSE(d.has_errors());
  const Scene& s = *l->scene;
  auto c = w->make_checker();
  for (std::uint32_t p = 0; p < w->num_positions(); ++p) {
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      bool some = false;
      for (std::uint32_t g = 0; g < w->num_grasps(); ++g) some = some || w->grasp_ok(static_cast<int>(i), p, g);
      EXPECT_TRUE(some) << GetParam() << ": object " << s.objects[i].name << " cannot be grasped at "
                        << w->position_name(p);
    }
    for (std::uint32_t g = 0; g < w->num_grasps(); ++g) {
      const auto& pre = w->pregrasp(p, static_cast<int>(g));
      if (!pre) continue;
      c->clear_attached();
      EXPECT_TRUE(c->valid(*pre));
      const Eigen::Isometry3d want = w->pregrasp_tcp(p, static_cast<int>(g));
      EXPECT_LE((w->fk(*pre).translation() - want.translation()).norm(), 1e-6);
      EXPECT_LE(Eigen::AngleAxisd(w->fk(*pre).linear() * want.linear().transpose()).angle(), 1e-6);
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const int ii = static_cast<int>(i);
        if (!w->grasp_ok(ii, p, static_cast<int>(g))) continue;
        EXPECT_EQ(w->grasp_ok(ii, p, static_cast<int>(g)), w->place_ok(ii, p, static_cast<int>(g)));
        const auto& path = w->approach_path(ii, p, static_cast<int>(g));
        ASSERT_GE(path.size(), 2u);
        EXPECT_EQ(path.front(), *pre);
        // ends at the grasp pose, every waypoint on the straight line, small joint steps,
        // collision-free with the free hand
        const Eigen::Vector3d a = w->pregrasp_tcp(p, static_cast<int>(g)).translation();
        const Eigen::Vector3d b = w->grasp_tcp(ii, p, static_cast<int>(g)).translation();
        EXPECT_LE((w->fk(path.back()).translation() - b).norm(), 1e-6);
        for (std::size_t k = 0; k < path.size(); ++k) {
          const Eigen::Vector3d x = w->fk(path[k]).translation();
          const Eigen::Vector3d ab = (b - a).normalized();
          EXPECT_LE(((x - a) - (x - a).dot(ab) * ab).norm(), 1e-6);
          EXPECT_TRUE(c->valid(path[k]));
          if (k == 0) continue;
          for (std::size_t j = 0; j < w->dof(); ++j)
            EXPECT_LE(std::abs(path[k][j] - path[k - 1][j]), w->options().max_joint_step);
        }
      }
    }
  }
}

TEST_P(ExampleScene, ElseSamplesDeterministicAndSeparated) {
  auto l = load(GetParam());
  ASSERT_TRUE(l->scene);
  Diagnostics d1, d2;
  auto w1 = World::build(*l->scene, d1);
  auto w2 = World::build(*l->scene, d2);
  ASSERT_TRUE(w1 && w2);
  ASSERT_TRUE(l->scene->else_region);
  const ElseRegion& er = *l->scene->else_region;
  EXPECT_EQ(w1->num_positions(), w1->num_locations() + static_cast<std::uint32_t>(er.samples));
  ASSERT_EQ(w1->num_positions(), w2->num_positions());
  for (std::uint32_t p = 0; p < w1->num_positions(); ++p) {
    EXPECT_TRUE(w1->position_pose(p).isApprox(w2->position_pose(p), 0));  // identical
    for (std::uint32_t g = 0; g < w1->num_grasps(); ++g) EXPECT_EQ(w1->pregrasp(p, g), w2->pregrasp(p, g));
  }
  const Eigen::Vector3d centre(er.pose.xyz[0], er.pose.xyz[1], er.pose.xyz[2]);
  for (std::uint32_t p = w1->num_locations(); p < w1->num_positions(); ++p) {
    const Eigen::Vector3d x = w1->position_pose(p).translation();
    EXPECT_LE(std::abs(x.x() - centre.x()), er.size[0] / 2 + 1e-12);  // the region is axis aligned here
    EXPECT_LE(std::abs(x.y() - centre.y()), er.size[1] / 2 + 1e-12);
    for (std::uint32_t q = 0; q < p; ++q)
      EXPECT_GE((w1->position_pose(q).translation() - x).norm(), er.min_separation);
  }
  // A different seed gives different samples.
  Scene other = *l->scene;
  other.planner.seed += 1;
  Diagnostics d3;
  auto w3 = World::build(other, d3);
  ASSERT_TRUE(w3);
  EXPECT_FALSE(w3->position_pose(w3->num_locations()).isApprox(w1->position_pose(w1->num_locations())));
}

TEST_P(ExampleScene, CostmapFields) {
  auto l = with_grasps(GetParam());
  ASSERT_TRUE(l->world);
  const World* w = l->world ? &*l->world : nullptr;
  const Costmap& cm = l->cm;
  EXPECT_EQ(cm.num_locations, l->scene->locations.size());
  EXPECT_EQ(cm.num_positions, w->num_positions());
  EXPECT_EQ(cm.num_grasps, l->scene->grasps.size());
  EXPECT_EQ(cm.dof, 6u);
  EXPECT_EQ(cm.home, w->home());
  EXPECT_EQ(cm.else_poses.size(), cm.num_positions - cm.num_locations);
  EXPECT_EQ(cm.object_shape.size(), l->scene->objects.size());
  EXPECT_EQ(cm.pregrasp.size(), static_cast<std::size_t>(cm.num_positions) * cm.num_grasps);
  for (std::uint32_t i = 0; i < l->scene->objects.size(); ++i)
    for (std::uint32_t p = 0; p < cm.num_positions; ++p)
      for (std::uint32_t g = 0; g < cm.num_grasps; ++g) {
        EXPECT_EQ(cm.grasp_feasible(i, p, g), w->grasp_ok(static_cast<int>(i), p, static_cast<int>(g)));
        EXPECT_EQ(cm.place_feasible(i, p, g), w->place_ok(static_cast<int>(i), p, static_cast<int>(g)));
      }
  const std::string text = describe_world(*w);
  EXPECT_NE(text.find("gripper.stl (36 triangles)"), std::string::npos) << text;
  EXPECT_NE(text.find("table.stl (60 triangles)"), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(World, ExampleScene,
                         ::testing::Values("arch.rscene", "line.rscene", "line_obstacles_1.rscene",
                                           "line_obstacles_2.rscene", "line_obstacles_3.rscene",
                                           "line_obstacles_4.rscene"));

TEST(Arch, BlackBlockOnTheSupportsIsGraspedFromAbove) {
  auto l = load("arch.rscene");
  ASSERT_TRUE(l->scene);
  Diagnostics d;
  auto w = World::build(*l->scene, d);
  ASSERT_TRUE(w);
  const Scene& s = *l->scene;
  int black = -1, top = -1, top_grasp = -1, side = -1;
  for (std::size_t i = 0; i < s.objects.size(); ++i) if (s.objects[i].name == "black") black = static_cast<int>(i);
  for (std::size_t p = 0; p < s.locations.size(); ++p) if (s.locations[p].name == "top") top = static_cast<int>(p);
  for (std::size_t g = 0; g < s.grasps.size(); ++g) {
    if (s.grasps[g].name == "top") top_grasp = static_cast<int>(g);
    if (s.grasps[g].name == "side") side = static_cast<int>(g);
  }
  ASSERT_GE(black, 0);
  ASSERT_GE(top, 0);
  EXPECT_TRUE(w->grasp_ok(black, static_cast<std::uint32_t>(top), top_grasp));
  EXPECT_FALSE(w->grasp_ok(black, static_cast<std::uint32_t>(top), side));  // side is for white blocks
  // Fingers close across the black block's 5 cm width: TCP x along the block's x.
  const Eigen::Isometry3d g = w->grasp_tcp(black, static_cast<std::uint32_t>(top), top_grasp);
  EXPECT_NEAR(std::abs(g.linear().col(0).dot(w->position_pose(static_cast<std::uint32_t>(top)).linear().col(0))), 1.0, 1e-9);
  EXPECT_TRUE(w->grasp_diagnostics().empty()) << w->grasp_diagnostics().render(l->sources);
}

TEST(Line, UnreachableGraspReportedByName) {
  auto l = with_grasps("line.rscene");
  ASSERT_TRUE(l->world);
  const Diagnostics& gd = l->grasp_diags;
  bool found = false;
  for (const Diagnostic& x : gd.items())
    found = found || (x.severity == Severity::Warning && x.message.find("location `l3` is unreachable with grasp `side`") != std::string::npos);
  EXPECT_TRUE(found) << gd.render(l->sources);
  // A location 2 m away is reported as unreachable with every grasp and as a whole.
  Scene s = *l->scene;
  Location far;
  far.name = "far_away";
  far.pose.xyz = {2.0, 0, 0};
  s.locations.push_back(far);
  Diagnostics d2;
  auto w2 = World::build(s, d2);
  ASSERT_TRUE(w2);
  found = false;
  for (const Diagnostic& x : w2->grasp_diagnostics().items())
    found = found || x.message == "location `far_away` is unreachable: no object can be grasped or placed there";
  EXPECT_TRUE(found);
  EXPECT_FALSE(w2->pregrasp(static_cast<std::uint32_t>(s.locations.size() - 1), 0));
}

TEST(World, BuildErrors) {
  Scene s = test::ur5_scene();
  s.robot.joints[2] = "elbow";
  Diagnostics d;
  EXPECT_FALSE(World::build(s, d));
  ASSERT_TRUE(d.has_errors());
  EXPECT_NE(d.items()[0].message.find("`elbow`"), std::string::npos);
  Scene t = test::ur5_scene();
  t.robot.ee_link = "tool";
  Diagnostics d2;
  EXPECT_FALSE(World::build(t, d2));
  EXPECT_TRUE(d2.has_errors());
  Scene u = test::ur5_scene();
  u.robot.urdf = "/nonexistent.urdf";
  Diagnostics d3;
  EXPECT_FALSE(World::build(u, d3));
  EXPECT_TRUE(d3.has_errors());
}

TEST(World, HomeInCollisionIsReported) {
  Scene s = test::ur5_scene();
  s.robot.allowed_collisions.clear();  // the wrist housings overlap at home without these
  Diagnostics d;
  WorldOptions o;
  o.compute_grasps = false;
  auto w = World::build(s, d, o);
  ASSERT_TRUE(w);
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.items()[0].severity, Severity::Warning);
  EXPECT_NE(d.items()[0].message.find("home configuration is in collision"), std::string::npos);
  EXPECT_FALSE(w->make_checker()->valid(w->home()));
  Diagnostics d2;
  auto w2 = World::build(test::ur5_scene(), d2, o);
  EXPECT_TRUE(d2.empty()) << d2.render({});
}

}  // namespace
}  // namespace rsc
