// Collision geometry and the collision checker: known contacts and near misses of the shape
// pairs the scenes use (box, sphere, cylinder, capsule via libccd GJK, meshes), self-collision,
// position obstacles, held objects and swept motions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compiler/world/world_impl.hpp"
#include "tests/world/test_util.hpp"

namespace rsc {
namespace {

constexpr double kPi = 3.14159265358979323846;

Shape sphere(double r) {
  Shape s;
  s.kind = Shape::Kind::Sphere;
  s.radius = r;
  return s;
}
Shape cylinder(double r, double l) {
  Shape s;
  s.kind = Shape::Kind::Cylinder;
  s.radius = r;
  s.length = l;
  return s;
}
Shape capsule(double r, double l) {
  Shape s = cylinder(r, l);
  s.kind = Shape::Kind::Capsule;
  return s;
}
Shape mesh(const std::string& rel) {
  Shape s;
  s.kind = Shape::Kind::Mesh;
  s.mesh = std::string(RSC_EXAMPLES_DIR) + "/" + rel;
  return s;
}

Eigen::Isometry3d at(double x, double y, double z, const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

bool hits(const Shape& a, const Eigen::Isometry3d& pa, const Shape& b, const Eigen::Isometry3d& pb) {
  Diagnostics d;
  Geometry ga = make_geometry(a, d), gb = make_geometry(b, d);
  EXPECT_TRUE(ga && gb) << d.render({});
  fcl::CollisionObjectd oa(ga, pa), ob(gb, pb);
  oa.computeAABB();
  ob.computeAABB();
  return collide(oa, ob);
}

const Eigen::Isometry3d kOrigin = Eigen::Isometry3d::Identity();

// Each pair: a 1 mm overlap collides, a 1 mm gap does not (distances worked out by hand).
TEST(Shapes, BoxBox) {
  const Shape b = test::box(0.1, 0.1, 0.1);
  EXPECT_TRUE(hits(b, kOrigin, b, at(0.099, 0, 0)));
  EXPECT_FALSE(hits(b, kOrigin, b, at(0.101, 0, 0)));
  // turned by 45 degrees about z: its corner reaches 0.05 * sqrt(2) = 0.0707 from its centre
  const Eigen::Matrix3d r = Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(hits(b, kOrigin, b, at(0.05 + 0.0707 - 0.001, 0, 0, r)));
  EXPECT_FALSE(hits(b, kOrigin, b, at(0.05 + 0.0708 + 0.001, 0, 0, r)));
}

TEST(Shapes, SphereBox) {
  const Shape s = sphere(0.05), b = test::box(0.1, 0.1, 0.1);
  EXPECT_TRUE(hits(s, kOrigin, b, at(0.099, 0, 0)));
  EXPECT_FALSE(hits(s, kOrigin, b, at(0.101, 0, 0)));
  // towards a corner: the box's nearest corner is at (0.04, 0.04): 0.0566 > 0.05 although
  // the bounding boxes overlap
  EXPECT_FALSE(hits(s, kOrigin, b, at(0.09, 0.09, 0)));
  EXPECT_TRUE(hits(s, kOrigin, b, at(0.08, 0.08, 0)));  // corner at 0.042 from the centre
}

TEST(Shapes, CylinderBox) {
  const Shape c = cylinder(0.05, 0.2), b = test::box(0.1, 0.1, 0.1);
  EXPECT_TRUE(hits(c, kOrigin, b, at(0.099, 0, 0)));
  EXPECT_FALSE(hits(c, kOrigin, b, at(0.101, 0, 0)));
  EXPECT_TRUE(hits(c, kOrigin, b, at(0, 0, 0.149)));   // flat end at z = 0.1
  EXPECT_FALSE(hits(c, kOrigin, b, at(0, 0, 0.151)));
  EXPECT_FALSE(hits(c, kOrigin, b, at(0.09, 0.09, 0)));  // round side: corner at 0.0566
  EXPECT_TRUE(hits(c, kOrigin, b, at(0.08, 0.08, 0)));
}

TEST(Shapes, CapsuleBox) {
  const Shape c = capsule(0.05, 0.2), b = test::box(0.1, 0.1, 0.1);
  EXPECT_TRUE(hits(c, kOrigin, b, at(0.099, 0, 0)));
  EXPECT_FALSE(hits(c, kOrigin, b, at(0.101, 0, 0)));
  EXPECT_TRUE(hits(c, kOrigin, b, at(0, 0, 0.199)));   // cap apex at z = 0.15
  EXPECT_FALSE(hits(c, kOrigin, b, at(0, 0, 0.201)));
  // near the rounded cap: nearest box corner (0.04, 0, 0.14) is 0.0566 from the cap centre
  EXPECT_FALSE(hits(c, kOrigin, b, at(0.09, 0, 0.19)));
  EXPECT_TRUE(hits(c, kOrigin, b, at(0.07, 0, 0.17)));  // corner (0.02, 0, 0.12): 0.028
  // lying along x
  const Eigen::Matrix3d r = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(hits(c, at(0, 0, 0, r), b, at(0.199, 0, 0)));
  EXPECT_FALSE(hits(c, at(0, 0, 0, r), b, at(0.201, 0, 0)));
  EXPECT_FALSE(hits(c, at(0, 0, 0, r), b, at(0, 0, 0.101)));
}

TEST(Shapes, GripperMeshHoldsABlock) {
  // The gripper (tool0 frame): finger inner faces at x = +-0.027, from z = 0.03 to 0.11.
  const Shape g = mesh("robots/ur5/meshes/gripper.stl");
  EXPECT_FALSE(hits(g, kOrigin, test::box(0.05, 0.05, 0.10), at(0, 0, 0.08)));   // between the fingers
  EXPECT_TRUE(hits(g, kOrigin, test::box(0.056, 0.05, 0.10), at(0, 0, 0.08)));   // too wide
  EXPECT_TRUE(hits(g, kOrigin, test::box(0.05, 0.05, 0.10), at(0.003, 0, 0.08)));  // off centre
  EXPECT_TRUE(hits(g, kOrigin, test::box(0.05, 0.05, 0.05), at(0, 0, 0.054)));   // pressed into the palm
  EXPECT_FALSE(hits(g, kOrigin, test::box(0.05, 0.05, 0.05), at(0, 0, 0.056)));
  EXPECT_FALSE(hits(g, kOrigin, sphere(0.01), at(0, 0, 0.121)));  // below the fingertips
  EXPECT_TRUE(hits(g, kOrigin, sphere(0.01), at(0.032, 0, 0.119)));
}

TEST(Shapes, TableMeshSurface) {
  // The table's top surface is at z = 0 of its frame.
  const Shape t = mesh("meshes/table.stl");
  EXPECT_FALSE(hits(t, kOrigin, cylinder(0.03, 0.1), at(0.1, 0.1, 0.051)));
  EXPECT_TRUE(hits(t, kOrigin, cylinder(0.03, 0.1), at(0.1, 0.1, 0.049)));
  EXPECT_FALSE(hits(t, kOrigin, capsule(0.03, 0.1), at(0.1, 0.1, 0.081)));
  EXPECT_TRUE(hits(t, kOrigin, capsule(0.03, 0.1), at(0.1, 0.1, 0.079)));
  EXPECT_TRUE(hits(t, kOrigin, mesh("robots/ur5/meshes/gripper.stl"), at(0, 0, -0.01)));
  EXPECT_FALSE(hits(t, kOrigin, mesh("robots/ur5/meshes/gripper.stl"), at(0, 0, 0.001)));
}

TEST(Shapes, MissingMeshIsAnError) {
  Diagnostics d;
  Shape s = mesh("meshes/no_such_file.stl");
  EXPECT_FALSE(make_geometry(s, d));
  EXPECT_TRUE(d.has_errors());
}

// --- the checker ---------------------------------------------------------------------------

std::optional<World> build(const Scene& s) {
  Diagnostics d;
  WorldOptions o;
  o.compute_grasps = false;
  auto w = World::build(s, d, o);
  EXPECT_TRUE(w) << d.render({});
  return w;
}

Scene with_table(Scene s) {
  Obstacle t;
  t.name = "table";
  t.shape = mesh("meshes/table.stl");
  t.pose = test::pose(0.3, 0, 0);
  s.world.push_back(t);
  return s;
}

TEST(Checker, SelfCollisionWhenFolded) {
  Scene s = test::ur5_scene();
  auto w = build(s);
  ASSERT_TRUE(w);
  auto c = w->make_checker();
  EXPECT_TRUE(c->valid(w->home()));
  // Elbow folded to 3 rad: the forearm lies back along the upper arm and the wrist ends up
  // in the shoulder.
  const Config folded = {0, -1.5708, 3.0, -1.5708, -1.5708, 0};
  EXPECT_FALSE(c->valid(folded));
  // With every link pair allowed, the same configuration is valid: the cause was
  // self-collision.
  for (const auto& a : w->link_names())
    for (const auto& b : w->link_names()) s.robot.allowed_collisions.emplace_back(a, b);
  auto w2 = build(s);
  EXPECT_TRUE(w2->make_checker()->valid(folded));
}

TEST(Checker, StaticObstacleAndLimits) {
  auto free_world = build(test::ur5_scene());
  auto table_world = build(with_table(test::ur5_scene()));
  ASSERT_TRUE(free_world && table_world);
  // Upper arm pointing down-forward through the table top.
  const Config down = {0, 0.6, 0.3, -1.5708, -1.5708, 0};
  EXPECT_TRUE(free_world->make_checker()->valid(down));
  EXPECT_FALSE(table_world->make_checker()->valid(down));
  EXPECT_TRUE(table_world->make_checker()->valid(table_world->home()));
  // Outside the elbow's +-pi limit.
  const Config beyond = {0, -1.5708, 3.2, -1.5708, -1.5708, 0};
  EXPECT_FALSE(free_world->make_checker()->valid(beyond));
}

/// A scene with one location right under the TCP at home (a block would be in the hand).
Scene location_at_home_tcp(const World& w) {
  Scene s = test::ur5_scene();
  const Eigen::Vector3d p = w.fk(w.home()).translation();
  s.locations.push_back(test::location("here", test::pose(p.x(), p.y(), p.z() - 0.05)));  // a 0.1 tall block centred on the TCP
  s.locations.push_back(test::location("far", test::pose(-0.5, -0.5, 0)));
  s.objects.push_back(test::box_object("b", 0.05, 0.05, 0.10, 1));
  Grasp g;
  g.name = "top";
  g.frame = test::pose(0, 0, 0.02, kPi, 0, 0);
  s.grasps.push_back(g);
  return s;
}

TEST(Checker, PositionObstacles) {
  auto w0 = build(test::ur5_scene());
  auto w = build(location_at_home_tcp(*w0));
  ASSERT_TRUE(w);
  auto c = w->make_checker();
  const Config& home = w->home();
  EXPECT_TRUE(c->valid(home));  // no position obstacle active
  EXPECT_EQ(c->colliding_positions(home.data(), {0, 1}), std::vector<std::uint32_t>{0});
  c->set_obstacles({1});
  EXPECT_TRUE(c->valid(home));
  c->set_obstacles({0, 1});
  EXPECT_FALSE(c->valid(home));
  EXPECT_EQ(c->colliding_positions(home.data(), {1}), std::vector<std::uint32_t>{});
  c->set_obstacles({});
  EXPECT_TRUE(c->valid(home));
}

TEST(Checker, HeldObjectFollowsTheGrasp) {
  auto w0 = build(test::ur5_scene());
  Scene s = location_at_home_tcp(*w0);
  // A thin plate 3 cm under the held block's bottom (block: 0.1 tall, TCP 0.02 above its
  // centre, so its bottom is 0.07 under the TCP), clear of the fingertips (0.04 under it).
  const Eigen::Vector3d tcp = w0->fk(w0->home()).translation();
  Obstacle plate;
  plate.name = "plate";
  plate.shape = test::box(0.2, 0.2, 0.01);
  plate.pose = test::pose(tcp.x(), tcp.y(), tcp.z() - 0.07 - 0.03);
  s.world.push_back(plate);
  auto w = build(s);
  ASSERT_TRUE(w);
  auto c = w->make_checker();
  EXPECT_TRUE(c->valid(w->home()));
  c->set_attached(w->object_shape(0), 0);
  EXPECT_TRUE(c->valid(w->home()));
  // Moved 3 cm down (a world offset), the held block reaches into the plate.
  Eigen::Isometry3d down = Eigen::Isometry3d::Identity();
  down.translation() = Eigen::Vector3d(0, 0, -0.03);
  c->set_attached_offset(down);
  EXPECT_FALSE(c->valid(w->home()));
  c->set_attached_offset(Eigen::Isometry3d::Identity());
  c->clear_attached();
  EXPECT_TRUE(c->valid(w->home()));
}

TEST(Checker, MotionThroughAnObstacle) {
  auto w0 = build(test::ur5_scene());
  // A post where the TCP passes half way through a pan of the shoulder from 0 to 1 rad.
  Config mid = w0->home();
  mid[0] = 0.5;
  const Eigen::Vector3d p = w0->fk(mid).translation();
  Scene s = test::ur5_scene();
  s.locations.push_back(test::location("post", test::pose(p.x(), p.y(), p.z() - 0.05)));
  s.objects.push_back(test::box_object("b", 0.03, 0.03, 0.10, 0));
  auto w = build(s);
  ASSERT_TRUE(w);
  auto c = w->make_checker();
  Config b = w->home();
  b[0] = 1.0;
  c->set_obstacles({0});
  EXPECT_TRUE(c->valid(w->home()));
  EXPECT_TRUE(c->valid(b));
  EXPECT_FALSE(c->motion_valid(w->home().data(), b.data(), 0.01));
  const std::uint64_t before = c->checks();
  c->set_obstacles({});
  EXPECT_TRUE(c->motion_valid(w->home().data(), b.data(), 0.01));
  EXPECT_GE(c->checks() - before, 100u);  // 1 rad at 0.01 rad per step
  EXPECT_EQ(c->motion_colliding_positions(w->home().data(), b.data(), 0.01, {0}), std::vector<std::uint32_t>{0});
  // The simulated object does the same as the position obstacle.
  c->set_objects({{w->object_shape(0), w->object_shape_pose(0, w->position_pose(0))}});
  EXPECT_FALSE(c->motion_valid(w->home().data(), b.data(), 0.01));
  c->set_objects({});
  EXPECT_TRUE(c->motion_valid(w->home().data(), b.data(), 0.01));
}

}  // namespace
}  // namespace rsc

namespace rsc {
namespace {

// The checker's segment shortcut for cylinder/sphere pairs must agree with FCL wherever it
// decides (random poses, many near contacts).
TEST(Shapes, CoreShortcutAgreesWithFcl) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  Diagnostics d;
  int decided = 0, total = 0;
  for (int t = 0; t < 4000; ++t) {
    Part parts[2];
    Segment segs[2];
    fcl::CollisionObjectd* objs[2];
    std::unique_ptr<fcl::CollisionObjectd> hold[2];
    for (int k = 0; k < 2; ++k) {
      const bool sph = u(rng) > 0.6;
      Shape s = sph ? sphere(0.03 + 0.03 * std::abs(u(rng))) : cylinder(0.03 + 0.03 * std::abs(u(rng)), 0.05 + 0.2 * std::abs(u(rng)));
      parts[k].geom = make_geometry(s, d);
      parts[k].core = sph ? Part::Core::Capsule : Part::Core::Cylinder;
      parts[k].core_radius = s.radius;
      parts[k].core_half = sph ? 0 : s.length / 2;
      Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
      const Eigen::Isometry3d pose = at(0.15 * u(rng), 0.15 * u(rng), 0.15 * u(rng), q.normalized().toRotationMatrix());
      hold[k] = std::make_unique<fcl::CollisionObjectd>(parts[k].geom, pose);
      hold[k]->computeAABB();
      objs[k] = hold[k].get();
      const Eigen::Vector3d h = pose.linear().col(2) * parts[k].core_half;
      segs[k] = {pose.translation() - h, pose.translation() + h};
    }
    const int fast = core_test(parts[0], segs[0], parts[1], segs[1]);
    ++total;
    if (fast < 0) continue;
    ++decided;
    EXPECT_EQ(fast == 1, collide(*objs[0], *objs[1])) << "trial " << t;
  }
  EXPECT_GT(decided, total / 2);
}

}  // namespace
}  // namespace rsc
