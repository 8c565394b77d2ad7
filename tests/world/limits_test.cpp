// Resource limits of the world stage (lang/scene.hpp `limits`, docs/rscene.md
// "Limits"): huge meshes and URDFs are refused with the reason at the scene's place of the
// reference, corrupt meshes are errors (never crashes), and IK work is bounded by a
// deterministic iteration budget whose message names the query it stopped before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "compiler/world/world_impl.hpp"
#include "test_util.hpp"

namespace rsc {
namespace {

namespace fs = std::filesystem;

Shape mesh(const std::string& rel, const SrcLoc& loc = {"scene.rscene", 7, 19}) {
  Shape s;
  s.kind = Shape::Kind::Mesh;
  s.mesh = std::string(RSC_EXAMPLES_DIR) + "/" + rel;
  s.loc = loc;
  return s;
}

/// Triangles of an ASCII STL counted independently of assimp: one `endfacet` each.
std::uint32_t ascii_stl_triangles(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  std::uint32_t n = 0;
  while (in >> word) n += word == "endfacet" ? 1 : 0;
  return n;
}

bool is_limit_error(const Diagnostic& d) {
  return d.severity == Severity::Error && d.message.rfind(std::string(kResourceLimitPrefix), 0) == 0;
}

Scene scene_with_obstacle(const Shape& shape) {
  Scene s = test::ur5_scene();
  Obstacle o;
  o.name = "thing";
  o.shape = shape;
  o.pose = test::pose(0.6, 0, -0.5);
  o.loc = {"scene.rscene", 6, 5};
  s.world.push_back(o);
  return s;
}

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("rsc_world_limits_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(d);
  return d;
}

TEST(MeshLimits, TrianglesOverTheLimitAreRefusedWithCountAndPlace) {
  const Shape table = mesh("meshes/table.stl");
  const std::uint32_t n = ascii_stl_triangles(table.mesh);
  ASSERT_GT(n, 2u);
  // Within the limit (exactly at it): loads, with the same triangle count.
  {
    Diagnostics d;
    std::size_t tris = 0;
    MeshLimits lim;
    lim.max_triangles = n;
    EXPECT_TRUE(make_geometry(table, d, &tris, lim));
    EXPECT_EQ(tris, n);
    EXPECT_FALSE(d.has_errors());
  }
  // One below: refused (also when the mesh is already cached).
  Diagnostics d;
  MeshLimits lim;
  lim.max_triangles = n - 1;
  EXPECT_FALSE(make_geometry(table, d, nullptr, lim));
  ASSERT_EQ(d.items().size(), 1u);
  const Diagnostic& e = d.items()[0];
  EXPECT_TRUE(is_limit_error(e));
  EXPECT_EQ(e.loc, table.loc);
  EXPECT_NE(e.message.find("has " + std::to_string(n) + " triangles; the limit is " + std::to_string(n - 1)),
            std::string::npos)
      << e.message;
  EXPECT_NE(e.hint.find("decimate"), std::string::npos);
  EXPECT_NE(e.hint.find("primitive"), std::string::npos);
}

TEST(MeshLimits, VerticesAndBytesOverTheLimitAreRefused) {
  const Shape table = mesh("meshes/table.stl");
  {
    Diagnostics d;
    MeshLimits lim;
    lim.max_vertices = 3;
    EXPECT_FALSE(make_geometry(table, d, nullptr, lim));
    ASSERT_TRUE(d.has_errors());
    EXPECT_TRUE(is_limit_error(d.items()[0]));
    EXPECT_NE(d.items()[0].message.find("vertices; the limit is 3"), std::string::npos) << d.items()[0].message;
  }
  {
    // A fresh file (not in the mesh cache): the size is checked before assimp reads it.
    const fs::path p = temp_dir() / "copy_of_table.stl";
    fs::copy_file(table.mesh, p, fs::copy_options::overwrite_existing);
    Shape s = table;
    s.mesh = p.string();
    Diagnostics d;
    MeshLimits lim;
    lim.max_bytes = fs::file_size(p) - 1;
    EXPECT_FALSE(make_geometry(s, d, nullptr, lim));
    ASSERT_TRUE(d.has_errors());
    EXPECT_TRUE(is_limit_error(d.items()[0]));
    EXPECT_NE(d.items()[0].message.find("the file has " + std::to_string(fs::file_size(p)) + " bytes"),
              std::string::npos)
        << d.items()[0].message;
  }
}

TEST(MeshLimits, WorldBuildRefusesAHugeObstacleMeshAtItsPlace) {
  Scene s = scene_with_obstacle(mesh("meshes/table.stl"));
  WorldOptions o;
  o.compute_grasps = false;
  o.max_mesh_triangles = 40;  // the robot's largest mesh (the gripper) has 36, the table 60
  Diagnostics d;
  EXPECT_FALSE(World::build(s, d, o));
  ASSERT_TRUE(has_resource_limit_error(d));
  bool at_place = false;
  for (const Diagnostic& x : d.items()) at_place = at_place || (is_limit_error(x) && x.loc == s.world[0].shape.loc);
  EXPECT_TRUE(at_place) << d.render({});
  // The default limits accept the example meshes.
  Diagnostics ok;
  o.max_mesh_triangles = limits::kMaxMeshTriangles;
  EXPECT_TRUE(World::build(s, ok, o)) << ok.render({});
}

TEST(MeshLimits, RobotMeshesAndUrdfAreLimitedToo) {
  Scene s = test::ur5_scene();
  s.robot.loc = {"scene.rscene", 2, 1};
  {
    WorldOptions o;
    o.compute_grasps = false;
    o.max_urdf_bytes = fs::file_size(s.robot.urdf) - 1;
    Diagnostics d;
    EXPECT_FALSE(World::build(s, d, o));
    ASSERT_TRUE(has_resource_limit_error(d));
    EXPECT_EQ(d.items()[0].loc, s.robot.loc);
    EXPECT_NE(d.items()[0].message.find("URDF"), std::string::npos);
  }
  {
    WorldOptions o;
    o.compute_grasps = false;
    o.max_mesh_triangles = 1;  // every link mesh of the UR5 has more
    Diagnostics d;
    EXPECT_FALSE(World::build(s, d, o));
    EXPECT_TRUE(has_resource_limit_error(d)) << d.render({});
  }
}

// Every failed World::build leaves an error whose code says why (docs/architecture.md "How a
// stage fails"): an unreadable mesh is an input error, a mesh over the limits a resource limit.
TEST(StageFailure, WorldBuildFailuresCarryTheirCode) {
  {
    Scene s = scene_with_obstacle(mesh("meshes/no_such_mesh.stl"));
    WorldOptions o;
    o.compute_grasps = false;
    Diagnostics d;
    EXPECT_FALSE(World::build(s, d, o));
    EXPECT_TRUE(d.has_error(DiagCode::Input)) << d.render({});
    EXPECT_FALSE(has_resource_limit_error(d)) << d.render({});
  }
  {
    Scene s = scene_with_obstacle(mesh("meshes/table.stl"));
    WorldOptions o;
    o.compute_grasps = false;
    o.max_mesh_triangles = 40;
    Diagnostics d;
    EXPECT_FALSE(World::build(s, d, o));
    EXPECT_TRUE(d.has_error(DiagCode::ResourceLimit)) << d.render({});
  }
  {
    // And a world that builds is movable: it keeps working after the move.
    Scene s = scene_with_obstacle(mesh("meshes/table.stl"));
    WorldOptions o;
    o.compute_grasps = false;
    Diagnostics d;
    std::optional<World> built = World::build(s, d, o);
    ASSERT_TRUE(built) << d.render({});
    const Eigen::Isometry3d tcp = built->fk(built->home());
    World moved = std::move(*built);
    EXPECT_TRUE(moved.fk(moved.home()).isApprox(tcp, 0));
    auto checker = moved.make_checker();
    ASSERT_TRUE(checker);
  }
}

/// A corrupt mesh must give an error naming the mesh, never a crash or a world built from
/// garbage.
void expect_refused(const fs::path& p, const char* what) {
  Scene s = scene_with_obstacle(mesh("meshes/table.stl"));
  s.world[0].shape.mesh = p.string();
  WorldOptions o;
  o.compute_grasps = false;
  Diagnostics d;
  auto w = World::build(s, d, o);
  EXPECT_FALSE(w) << what;
  EXPECT_TRUE(d.has_errors()) << what;
  bool named = false;
  for (const Diagnostic& x : d.items()) named = named || x.message.find(p.filename().string()) != std::string::npos;
  EXPECT_TRUE(named) << what << ": " << d.render({});
}

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string binary_stl(std::uint32_t claimed, const std::vector<std::array<float, 12>>& facets) {
  std::string b(80, ' ');
  b.append(reinterpret_cast<const char*>(&claimed), 4);
  for (const auto& f : facets) {
    b.append(reinterpret_cast<const char*>(f.data()), 48);
    b.append(2, '\0');
  }
  return b;
}

TEST(MeshLimits, TruncatedOrGarbageStlIsAnErrorNotACrash) {
  const fs::path dir = temp_dir();
  const std::array<float, 12> facet{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  // Binary header claiming a million triangles, two present.
  write(dir / "truncated_binary.stl", binary_stl(1'000'000, {facet, facet}));
  expect_refused(dir / "truncated_binary.stl", "truncated binary STL");
  // Cut in the middle of the header.
  write(dir / "short_header.stl", std::string(50, 'x'));
  expect_refused(dir / "short_header.stl", "short header");
  // Empty file.
  write(dir / "empty.stl", "");
  expect_refused(dir / "empty.stl", "empty file");
  // ASCII STL cut in the middle of a facet.
  write(dir / "truncated_ascii.stl", "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0");
  expect_refused(dir / "truncated_ascii.stl", "truncated ASCII STL");
  // Pseudo-random bytes (fixed seed) after a plausible header.
  std::string junk(4000, '\0');
  std::uint32_t x = 12345;
  for (char& c : junk) {
    x = x * 1664525u + 1013904223u;
    c = static_cast<char>(x >> 24);
  }
  write(dir / "junk.stl", junk);
  expect_refused(dir / "junk.stl", "junk");
  // A well-formed binary STL whose coordinates are NaN.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  write(dir / "nan.stl", binary_stl(1, {{0, 0, 1, nan, 0, 0, 1, 0, 0, 0, 1, 0}}));
  expect_refused(dir / "nan.stl", "NaN vertex");
  fs::remove_all(dir);
}

TEST(IkBudget, ExhaustedBudgetStopsTheBuildAndNamesTheQuery) {
  Scene s = test::ur5_scene();
  Location l;
  l.name = "l1";
  l.pose = test::pose(0.5, 0.1, 0.0);
  l.loc = {"scene.rscene", 12, 5};
  s.locations.push_back(l);
  s.objects.push_back(test::box_object("b1", 0.04, 0.04, 0.08, 0));
  for (const char* n : {"top", "top2"}) {
    Grasp g;
    g.name = n;
    g.frame = test::pose(0, 0, 0, 3.14159265358979, 0, 0);
    s.grasps.push_back(g);
  }
  // Unbounded enough: builds, and the same budget is reported used deterministically.
  Diagnostics ok;
  auto w = World::build(s, ok);
  ASSERT_TRUE(w) << ok.render({});
  const std::uint64_t used = w->impl().ik_iterations_spent.load();
  ASSERT_GT(used, 0u);
  {
    Diagnostics again;
    auto w2 = World::build(s, again);
    ASSERT_TRUE(w2);
    EXPECT_EQ(w2->impl().ik_iterations_spent.load(), used);
  }
  // A budget below what the first query needs: the second query is refused, by name.
  WorldOptions o;
  o.max_ik_iterations = 1;
  Diagnostics d;
  EXPECT_FALSE(World::build(s, d, o));
  ASSERT_TRUE(has_resource_limit_error(d)) << d.render({});
  const Diagnostic& e = d.items().back();
  EXPECT_EQ(e.loc, l.loc);
  EXPECT_NE(e.message.find("more than 1 solver iterations"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("location `l1` with grasp `top2`"), std::string::npos) << e.message;
  // A budget just large enough for everything the build needs: identical result.
  WorldOptions exact;
  exact.max_ik_iterations = used;
  Diagnostics d2;
  auto w3 = World::build(s, d2, exact);
  ASSERT_TRUE(w3) << d2.render({});
  for (int g = 0; g < 2; ++g) EXPECT_EQ(w3->pregrasp(0, g), w->pregrasp(0, g));
}

}  // namespace
}  // namespace rsc
