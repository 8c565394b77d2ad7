// Resource limits of the scene loader (lang/scene.hpp `limits`, docs/rscene.md
// "Limits"): each count is accepted at its limit and refused one past it, huge files are
// refused by size before anything parses them (sparse files, so the test writes nothing
// big), and the errors carry kResourceLimitPrefix. The golden tests limit_* show the
// messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "lang/scene.hpp"

namespace rsc {
namespace {

namespace fs = std::filesystem;

const std::string kGolden = RSC_GOLDEN_LANG_DIR;

struct Loaded {
  std::optional<Scene> scene;
  Diagnostics diags;
  SourceMap sources;
};

/// A valid scene over the golden tests' 2-joint robot, with `planner`/`else`/`task` parts
/// replaced by the arguments.
std::string scene_text(const std::string& planner, const std::string& else_region = "",
                       const std::string& human_moves = "0", const std::string& urdf = "robot2.urdf",
                       const std::string& object_shape = "{box: [0.05, 0.05, 0.1]}") {
  return "rscene: 1\nrobot:\n  urdf: " + urdf +
         "\n  ee_link: tool0\n  joints: [shoulder, elbow]\n  home: [0, 0]\n"
         "objects:\n  - {name: b1, shape: " + object_shape + ", at: l1}\n"
         "locations:\n  - {name: l1, pose: {xyz: [0.4, 0, 0]}}\n  - {name: l2, pose: {xyz: [0, 0.4, 0]}}\n" +
         else_region + "grasps:\n  - {name: top, frame: {}}\ntask:\n  formula: F(at(b1, l2))\n  budget: 100\n"
         "  human_moves: " + human_moves + "\n" + (planner.empty() ? "" : "planner: {" + planner + "}\n");
}

Loaded load(const std::string& text, const std::string& dir = kGolden) {
  Loaded l;
  FormulaManager fm;
  l.scene = load_scene_text(text, "t.rscene", dir, fm, l.diags, l.sources);
  return l;
}

void expect_ok(const std::string& text, const std::string& what) {
  Loaded l = load(text);
  EXPECT_TRUE(l.scene) << what << "\n" << l.diags.render(l.sources);
}

void expect_limit(const std::string& text, const std::string& what) {
  Loaded l = load(text);
  EXPECT_FALSE(l.scene) << what;
  EXPECT_TRUE(has_resource_limit_error(l.diags)) << what << "\n" << l.diags.render(l.sources);
  EXPECT_EQ(l.diags.error_count(), 1u) << what << "\n" << l.diags.render(l.sources);
}

TEST(LoadLimits, CountsAreAcceptedAtTheLimitAndRefusedPastIt) {
  const auto at = [](long long v) { return std::to_string(v); };
  expect_ok(scene_text("milestones: " + at(limits::kMaxMilestones)), "milestones at the limit");
  expect_limit(scene_text("milestones: " + at(limits::kMaxMilestones + 1)), "milestones past the limit");
  expect_limit(scene_text("milestones: 1000000000000000"), "milestones far past the limit");
  expect_ok(scene_text("neighbors: " + at(limits::kMaxNeighbors)), "neighbors at the limit");
  expect_limit(scene_text("neighbors: " + at(limits::kMaxNeighbors + 1)), "neighbors past the limit");
  expect_ok(scene_text("threads: " + at(limits::kMaxThreads)), "threads at the limit");
  expect_limit(scene_text("threads: " + at(limits::kMaxThreads + 1)), "threads past the limit");
  expect_ok(scene_text("resolution: 0.0001"), "resolution at the limit");
  expect_limit(scene_text("resolution: 0.0000999"), "resolution past the limit");
  expect_ok(scene_text("ik_timeout: 60"), "ik_timeout at the limit");
  expect_limit(scene_text("ik_timeout: 60.5"), "ik_timeout past the limit");
  const std::string region = "else:\n  pose: {xyz: [0, -0.4, 0]}\n  size: [0.3, 0.2]\n  samples: ";
  expect_ok(scene_text("", region + at(limits::kMaxElseSamples) + "\n"), "else samples at the limit");
  expect_limit(scene_text("", region + at(limits::kMaxElseSamples + 1) + "\n"), "else samples past the limit");
  expect_ok(scene_text("", "", at(limits::kMaxHumanMoves)), "k at the limit");
  expect_limit(scene_text("", "", at(limits::kMaxHumanMoves + 1)), "k past the limit");
}

TEST(LoadLimits, OrdinaryErrorsAreNotResourceLimits) {
  Loaded l = load(scene_text("milestones: 0", "", "-1"));
  EXPECT_FALSE(l.scene);
  EXPECT_EQ(l.diags.error_count(), 2u);
  EXPECT_FALSE(has_resource_limit_error(l.diags)) << l.diags.render(l.sources);
}

TEST(LoadLimits, TooManyObstaclesAreRefusedAtTheSection) {
  auto with_obstacles = [](std::size_t n) {
    std::string w = "world:\n";
    for (std::size_t i = 0; i < n; ++i) w += "  - {name: o" + std::to_string(i) + ", shape: {box: [0.1, 0.1, 0.1]}}\n";
    return scene_text("") + w;
  };
  expect_ok(with_obstacles(limits::kMaxObstacles), "obstacles at the limit");
  Loaded l = load(with_obstacles(limits::kMaxObstacles + 1));
  EXPECT_FALSE(l.scene);
  ASSERT_EQ(l.diags.error_count(), 1u) << l.diags.render(l.sources);
  EXPECT_TRUE(has_resource_limit_error(l.diags));
  EXPECT_EQ(l.diags.items()[0].loc.line, 18);  // the `world:` key, after the 17 lines of scene_text
  EXPECT_EQ(l.diags.items()[0].loc.col, 1);
}

/// A sparse file of `size` bytes (no disk space used).
fs::path sparse(const fs::path& dir, const std::string& name, std::uintmax_t size) {
  const fs::path p = dir / name;
  { std::ofstream(p, std::ios::binary | std::ios::trunc); }
  fs::resize_file(p, size);
  return p;
}

TEST(LoadLimits, HugeMeshAndUrdfAreRefusedBySizeAtTheReference) {
  const fs::path dir = fs::temp_directory_path() / "rsc_lang_limits_test";
  fs::create_directories(dir);
  fs::copy_file(kGolden + "/robot2.urdf", dir / "robot2.urdf", fs::copy_options::overwrite_existing);
  sparse(dir, "exact.stl", limits::kMaxMeshBytes);
  sparse(dir, "big.stl", limits::kMaxMeshBytes + 1);
  sparse(dir, "big.urdf", limits::kMaxUrdfBytes + 1);
  {
    Loaded l = load(scene_text("", "", "0", "robot2.urdf", "{mesh: exact.stl}"), dir.string());
    EXPECT_TRUE(l.scene) << l.diags.render(l.sources);  // at the limit: the loader accepts it
  }
  {
    Loaded l = load(scene_text("", "", "0", "robot2.urdf", "{mesh: big.stl}"), dir.string());
    ASSERT_EQ(l.diags.error_count(), 1u) << l.diags.render(l.sources);
    const Diagnostic& d = l.diags.items()[0];
    EXPECT_TRUE(has_resource_limit_error(l.diags));
    EXPECT_EQ(d.loc.line, 8);  // `  - {name: b1, shape: {mesh: big.stl}, at: l1}`: the file name
    EXPECT_EQ(d.loc.col, 30);
    EXPECT_NE(d.message.find(std::to_string(limits::kMaxMeshBytes + 1) + " bytes"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("the limit is " + std::to_string(limits::kMaxMeshBytes) + " bytes (64 MiB)"),
              std::string::npos)
        << d.message;
    EXPECT_NE(d.hint.find("decimate"), std::string::npos);
  }
  {
    Loaded l = load(scene_text("", "", "0", "big.urdf"), dir.string());
    EXPECT_FALSE(l.scene);
    ASSERT_TRUE(has_resource_limit_error(l.diags)) << l.diags.render(l.sources);
    EXPECT_EQ(l.diags.items()[0].loc.line, 3);
    EXPECT_EQ(l.diags.items()[0].loc.col, 9);
  }
  fs::remove_all(dir);
}

TEST(LoadLimits, DocumentedValuesMatchTheConstants) {
  std::ifstream in(RSC_DOCS_DIR "/rscene.md");
  ASSERT_TRUE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto row = [&](const std::string& what, long long value) {
    const std::string cell = "| " + what + " | " + std::to_string(value) + " |";
    EXPECT_NE(doc.find(cell), std::string::npos) << "docs/rscene.md lacks the row " << cell;
  };
  row("`planner.milestones`", limits::kMaxMilestones);
  row("`planner.neighbors`", limits::kMaxNeighbors);
  row("`planner.threads`", limits::kMaxThreads);
  row("`else.samples`", limits::kMaxElseSamples);
  row("`task.human_moves` (k)", limits::kMaxHumanMoves);
  row("entries of `objects`", static_cast<long long>(limits::kMaxObjects));
  row("entries of `locations`", static_cast<long long>(limits::kMaxLocations));
  row("entries of `grasps`", static_cast<long long>(limits::kMaxGrasps));
  row("entries of `world`", static_cast<long long>(limits::kMaxObstacles));
  row("roadmap endpoints 1 + (locations + Else samples) × grasps", static_cast<long long>(limits::kMaxEndpoints));
  row("triangles of one mesh (after import)", static_cast<long long>(limits::kMaxMeshTriangles));
  row("vertices of one mesh (after import)", static_cast<long long>(limits::kMaxMeshVertices));
  EXPECT_NE(doc.find("| size of a mesh file (scene shapes) | " + std::to_string(limits::kMaxMeshBytes >> 20) + " MiB |"),
            std::string::npos);
  EXPECT_NE(doc.find("| size of the URDF file | " + std::to_string(limits::kMaxUrdfBytes >> 20) + " MiB |"),
            std::string::npos);
  EXPECT_NE(doc.find(std::to_string(limits::kSampleAttemptsPerMilestone) + " × milestones + " +
                     std::to_string(limits::kSampleAttemptsBase)),
            std::string::npos);
  EXPECT_NE(doc.find("| " + std::to_string(limits::kMaxIkIterations) + " (the `arch`"), std::string::npos);
}

}  // namespace
}  // namespace rsc

namespace rsc {
namespace {

// A generated scene far over the location limit, whose objects, supports and formula refer
// to names it does not declare: refused with the limit error, every reference resolved in
// linear time (name index, no suggestions among thousands of names) and every hint short
// ("and N more") instead of listing all names.
TEST(LoadLimits, HostileLongListsGiveShortErrors) {
  const int n = 20000;
  std::string locs = "locations:\n";
  for (int i = 0; i < n; ++i)
    locs += "  - {name: l" + std::to_string(i) + ", pose: {xyz: [0.4, 0, 0]}, supported_by: [l" +
            std::to_string((i + 1) % n) + "]}\n";
  const std::string text = "rscene: 1\nrobot:\n  urdf: robot2.urdf\n  ee_link: tool0\n  joints: [shoulder, elbow]\n"
                           "  home: [0, 0]\nobjects:\n  - {name: b1, shape: {box: [0.05, 0.05, 0.1]}, at: nowhere}\n" +
                           locs + "grasps:\n  - {name: top, frame: {}}\ntask:\n  formula: F(at(b1, missing))\n"
                           "  budget: 100\n  human_moves: 0\n";
  Loaded l = load(text);
  EXPECT_FALSE(l.scene);
  EXPECT_TRUE(has_resource_limit_error(l.diags));
  const std::string out = l.diags.render(l.sources);
  EXPECT_LT(out.size(), 20000u) << "diagnostics list every name";
  EXPECT_NE(out.find("and 19988 more"), std::string::npos) << out.substr(0, 4000);
  EXPECT_NE(out.find("unknown location `nowhere`"), std::string::npos) << out.substr(0, 4000);
}

}  // namespace
}  // namespace rsc

namespace rsc {
namespace {

// Found by fuzz_scene: yaml-cpp reads text with NUL bytes as UTF-16/32 ("\0[" is `[`), which
// the byte-level depth scan cannot see. Scenes are UTF-8: a NUL byte is refused first, with
// its place.
TEST(LoadLimits, NulByteIsRefusedWithItsPlace) {
  const std::string crash("\0[  #LA \0MAn ", 13);
  Loaded a = load(crash);
  EXPECT_FALSE(a.scene);
  const std::string out = a.diags.render(a.sources);
  EXPECT_NE(out.find("t.rscene:1:1: error: the scene file contains a NUL byte"), std::string::npos) << out;
  Loaded b = load(std::string("rscene: 1\nname: x\0y\n", 20));
  EXPECT_FALSE(b.scene);
  EXPECT_NE(b.diags.render(b.sources).find("t.rscene:2:8: error: the scene file contains a NUL byte"), std::string::npos)
      << b.diags.render(b.sources);
}

}  // namespace
}  // namespace rsc
