// Unit tests of the scene loader: rotation conventions, defaults, propositions, error
// collection and robustness. Golden files (tests/golden/lang) cover each diagnostic.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "lang/pose.hpp"
#include "lang/scene.hpp"
#include "lang/summary.hpp"

namespace rsc {
namespace {

using Mat = std::array<std::array<double, 3>, 3>;

Mat mul(const Mat& a, const Mat& b) {
  Mat c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
Mat rx(double a) { return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}}; }
Mat ry(double a) { return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}}; }
Mat rz(double a) { return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}}; }
Mat from_quat(const std::array<double, 4>& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
           {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
           {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

const std::string kGolden = RSC_GOLDEN_LANG_DIR;

/// A valid scene over the golden tests' 2-joint robot; `extra` is appended.
std::string base_scene(const std::string& objects_and_task) {
  return "rscene: 1\n"
         "robot:\n"
         "  urdf: robot2.urdf\n"
         "  ee_link: tool0\n"
         "  joints: [shoulder, elbow]\n"
         "  home: [0, 0]\n" +
         objects_and_task;
}

const std::string kObjects =
    "objects:\n"
    "  - {name: w1, classes: [white, block], shape: {box: [0.05, 0.05, 0.1]}, at: s1}\n"
    "  - {name: w2, classes: [block, white], shape: {cylinder: {radius: 0.02, length: 0.3}}, at: s2}\n"
    "  - {name: k, classes: [black, block], shape: {capsule: {radius: 0.01, length: 0.1}}, at: else, pose: {xyz: [1, 2, 0]}}\n"
    "  - {name: ball, shape: {sphere: {radius: 0.04}}, at: top}\n"
    "  - {name: part, shape: {mesh: block.stl}, at: else, pose: {xyz: [0, 1, 0]}}\n"
    "locations:\n"
    "  - {name: s1, pose: {xyz: [0.5, -0.07, 0]}}\n"
    "  - {name: s2, pose: {xyz: [0.5, 0.07, 0], rpy: [0.1, 0.2, 0.3]}, tolerance: 0.05}\n"
    "  - {name: top, pose: {xyz: [0.5, 0, 0.1], quat: [0, 0, 0.6, 0.8]}}\n"
    "grasps:\n"
    "  - {name: top, frame: {rpy: [3.14159265, 0, 0]}, classes: [block]}\n"
    "  - {name: pinch, frame: {}, classes: [ball, white]}\n"
    "  - {name: any, frame: {}}\n";

struct Loaded {
  FormulaManager fm;
  Diagnostics diags;
  SourceMap sources;
  std::optional<Scene> scene;
};

void load(Loaded& l, const std::string& text, const LoadOptions& opts = {}) {
  l.scene = load_scene_text(text, "test.rscene", kGolden, l.fm, l.diags, l.sources, opts);
}

TEST(Pose, RpyIsFixedAxisXyzPerRep103) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.2, 3.2);
  for (int t = 0; t < 200; ++t) {
    const double r = angle(rng), p = angle(rng), y = angle(rng);
    const Mat want = mul(rz(y), mul(ry(p), rx(r)));
    const std::array<double, 4> q = quat_from_rpy(r, p, y);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
    const Mat got = from_quat(q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[i][j], want[i][j], 1e-12) << "r=" << r << " p=" << p << " y=" << y;
  }
}

TEST(Pose, SingleAxisRotations) {
  // A yaw of +90 degrees turns x into y (right-handed, about z).
  const Mat m = from_quat(quat_from_rpy(0, 0, M_PI / 2));
  EXPECT_NEAR(m[1][0], 1.0, 1e-12);
  EXPECT_NEAR(m[0][1], -1.0, 1e-12);
  const Mat r = from_quat(quat_from_rpy(M_PI / 2, 0, 0));  // roll: y into z
  EXPECT_NEAR(r[2][1], 1.0, 1e-12);
}

TEST(Pose, ParsedFromTheScene) {
  Loaded l;
  load(l, base_scene(kObjects + "task: {formula: \"F(at(w1, s2))\", budget: 10}\n"));
  ASSERT_TRUE(l.scene) << l.diags.render(l.sources);
  const Scene& s = *l.scene;
  EXPECT_EQ(s.locations[1].pose.quat, quat_from_rpy(0.1, 0.2, 0.3));
  EXPECT_EQ(s.locations[1].pose.xyz, (std::array<double, 3>{0.5, 0.07, 0}));
  const auto& q = s.locations[2].pose.quat;
  EXPECT_NEAR(q[2], 0.6, 1e-15);
  EXPECT_NEAR(q[3], 0.8, 1e-15);
  // Missing rotation and translation: identity.
  EXPECT_EQ(s.grasps[1].frame.quat, (std::array<double, 4>{0, 0, 0, 1}));
  EXPECT_EQ(s.grasps[1].frame.xyz, (std::array<double, 3>{0, 0, 0}));
}

TEST(Pose, BothRpyAndQuatIsAnError) {
  Loaded l;
  std::string objs = kObjects;
  objs.replace(objs.find("quat: [0, 0, 0.6, 0.8]"), 22, "quat: [0, 0, 0.6, 0.8], rpy: [0, 0, 1]");
  load(l, base_scene(objs + "task: {formula: \"F(at(w1, s2))\", budget: 10}\n"));
  EXPECT_FALSE(l.scene);
  ASSERT_EQ(l.diags.error_count(), 1u) << l.diags.render(l.sources);
  EXPECT_NE(l.diags.items()[0].message.find("both `rpy` and `quat`"), std::string::npos);
}

TEST(Defaults, AsDocumented) {
  Loaded l;
  load(l, base_scene(kObjects + "task: {formula: \"F(at(w1, s2))\", budget: 10}\n"));
  ASSERT_TRUE(l.scene) << l.diags.render(l.sources);
  const Scene& s = *l.scene;
  EXPECT_EQ(s.name, "test");
  EXPECT_TRUE(std::filesystem::path(s.dir).is_absolute());
  EXPECT_EQ(std::filesystem::path(s.robot.urdf), std::filesystem::path(kGolden) / "robot2.urdf");
  EXPECT_EQ(s.robot.base.quat, (std::array<double, 4>{0, 0, 0, 1}));
  EXPECT_EQ(s.robot.tcp.xyz, (std::array<double, 3>{0, 0, 0}));
  EXPECT_TRUE(s.world.empty());
  EXPECT_FALSE(s.else_region);
  EXPECT_DOUBLE_EQ(s.locations[0].tolerance, 0.02);
  EXPECT_DOUBLE_EQ(s.locations[1].tolerance, 0.05);
  EXPECT_DOUBLE_EQ(s.locations[0].angle_tolerance, 0.2);
  EXPECT_EQ(s.grasps[0].approach, (std::array<double, 3>{0, 0, 1}));
  EXPECT_DOUBLE_EQ(s.grasps[0].distance, 0.1);
  EXPECT_DOUBLE_EQ(s.costs.grasp, 5);
  EXPECT_DOUBLE_EQ(s.costs.place, 5);
  EXPECT_DOUBLE_EQ(s.costs.per_radian, 1);
  EXPECT_EQ(s.costs.metric, CostSpec::Metric::L2);
  EXPECT_TRUE(s.costs.joint_weights.empty());
  EXPECT_EQ(s.task.human_moves, 0);
  EXPECT_EQ(s.planner.algorithm, PlannerSpec::Algorithm::Recursive);
  EXPECT_EQ(s.planner.milestones, 2000);
  EXPECT_EQ(s.planner.neighbors, 12);
  EXPECT_EQ(s.planner.seed, 1u);
  EXPECT_DOUBLE_EQ(s.planner.resolution, 0.01);
  EXPECT_EQ(s.planner.threads, 0);
  EXPECT_DOUBLE_EQ(s.planner.ik_timeout, 1.0);
}

TEST(Defaults, ShapePoseIsTheShapeCentreAboveTheBottom) {
  Loaded l;
  load(l, base_scene(kObjects + "task: {formula: \"F(at(w1, s2))\", budget: 10}\n"));
  ASSERT_TRUE(l.scene) << l.diags.render(l.sources);
  const auto& o = l.scene->objects;
  EXPECT_DOUBLE_EQ(o[0].shape_pose.xyz[2], 0.05);         // box 0.1 high
  EXPECT_DOUBLE_EQ(o[1].shape_pose.xyz[2], 0.15);         // cylinder 0.3 long
  EXPECT_DOUBLE_EQ(o[2].shape_pose.xyz[2], 0.05 + 0.01);  // capsule: half length + radius
  EXPECT_DOUBLE_EQ(o[3].shape_pose.xyz[2], 0.04);         // sphere: radius
  EXPECT_EQ(o[4].shape_pose.xyz, (std::array<double, 3>{0, 0, 0}));  // mesh: identity
  EXPECT_TRUE(std::filesystem::path(o[4].shape.mesh).is_absolute());
  for (const Object& x : o) EXPECT_EQ(x.shape_pose.quat, (std::array<double, 4>{0, 0, 0, 1}));
  EXPECT_EQ(o[0].initial, 0);
  EXPECT_EQ(o[2].initial, -1);
  ASSERT_TRUE(o[2].else_pose);
  EXPECT_EQ(o[2].else_pose->xyz, (std::array<double, 3>{1, 2, 0}));
  EXPECT_EQ(o[1].classes, (std::vector<std::string>{"block", "white"}));  // sorted
}

TEST(Scene, ClassesAndGrasps) {
  Loaded l;
  load(l, base_scene(kObjects + "task: {formula: \"F(at(w1, s2))\", budget: 10}\n"));
  ASSERT_TRUE(l.scene) << l.diags.render(l.sources);
  const Scene& s = *l.scene;
  EXPECT_EQ(s.classes(), (std::vector<std::string>{"black", "block", "white"}));
  // grasps: 0 top -> block, 1 pinch -> ball or white, 2 any -> everything.
  EXPECT_EQ(s.grasps_for(0), (std::vector<int>{0, 1, 2}));  // w1: block, white
  EXPECT_EQ(s.grasps_for(2), (std::vector<int>{0, 2}));     // k: block
  EXPECT_EQ(s.grasps_for(3), (std::vector<int>{1, 2}));     // ball (by name)
  EXPECT_EQ(s.grasps_for(4), (std::vector<int>{2}));        // part
  EXPECT_TRUE(s.grasps_for(99).empty());
}

TEST(Propositions, CoverObjectsByNameOrClass) {
  Loaded l;
  load(l, base_scene(kObjects +
                     "task:\n  formula: \"F(at(block, top) & at(white, s1)) & G(!holding(ball) | at(k, s2))\"\n"
                     "  budget: 10\n"));
  ASSERT_TRUE(l.scene) << l.diags.render(l.sources);
  const Scene& s = *l.scene;
  ASSERT_EQ(s.propositions.size(), 4u);
  std::vector<std::string> atoms;
  for (const Proposition& p : s.propositions) atoms.push_back(p.atom);
  EXPECT_EQ(atoms, atoms_of(s.task.formula));
  EXPECT_TRUE(std::is_sorted(atoms.begin(), atoms.end()));
  for (const Proposition& p : s.propositions) {
    // Independent oracle: an object is covered iff its name or one of its classes is the subject.
    std::vector<int> want;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Object& o = s.objects[i];
      bool cov = o.name == p.subject;
      for (const std::string& c : o.classes) cov = cov || c == p.subject;
      if (cov) want.push_back(static_cast<int>(i));
    }
    EXPECT_EQ(p.objects, want) << p.atom;
    if (p.kind == Proposition::Kind::At) {
      ASSERT_GE(p.location, 0);
      EXPECT_NE(p.atom.find(s.locations[static_cast<std::size_t>(p.location)].name), std::string::npos);
    } else {
      EXPECT_EQ(p.location, -1);
    }
  }
  const auto find = [&](const std::string& subject) {
    for (const Proposition& p : s.propositions)
      if (p.subject == subject) return p;
    return Proposition{};
  };
  EXPECT_EQ(find("block").objects, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(find("white").objects, (std::vector<int>{0, 1}));
  EXPECT_EQ(find("ball").kind, Proposition::Kind::Holding);
  EXPECT_EQ(find("k").location, 1);
}

TEST(Diagnostics, AllErrorsCollectedAndSorted) {
  Loaded l;
  std::string text = base_scene(kObjects + "task: {formula: \"F(at(w9, s2))\", budget: -1, human_moves: -2}\n");
  text += "planner: {seed: x, algorithm: fast}\n";
  load(l, text);
  EXPECT_FALSE(l.scene);
  EXPECT_EQ(l.diags.error_count(), 5u) << l.diags.render(l.sources);
  for (std::size_t i = 1; i < l.diags.items().size(); ++i) {
    const SrcLoc& a = l.diags.items()[i - 1].loc;
    const SrcLoc& b = l.diags.items()[i].loc;
    EXPECT_TRUE(a.line < b.line || (a.line == b.line && a.col <= b.col));
  }
  for (const Diagnostic& d : l.diags.items()) {
    EXPECT_EQ(d.loc.file, "test.rscene");
    EXPECT_GT(d.loc.line, 0) << d.message;
    EXPECT_GT(d.loc.col, 0) << d.message;
  }
}

TEST(Diagnostics, FormulaColumnIsInsideTheString) {
  // The error is at the second `&` of `& &`; find its column independently.
  const std::string line = "task: {budget: 1, formula: \"F(at(w1, s1)) & & G(at(w2, s2))\"}";
  Loaded l;
  load(l, base_scene(kObjects + line + "\n"));
  ASSERT_FALSE(l.scene);
  ASSERT_GE(l.diags.error_count(), 1u);
  const Diagnostic& d = l.diags.items()[0];
  const int want_col = static_cast<int>(line.find("& G")) + 1;
  const std::string head = base_scene(kObjects);
  const int want_line = 1 + static_cast<int>(std::count(head.begin(), head.end(), '\n'));
  EXPECT_EQ(d.loc.line, want_line);
  EXPECT_EQ(d.loc.col, want_col) << l.diags.render(l.sources);
}

TEST(Diagnostics, FormulaInBlockScalarPointsIntoTheBlock) {
  Loaded l;
  std::string head = base_scene(kObjects);
  load(l, head + "task:\n  budget: 1\n  formula: |\n    F(at(w1, s1))\n      & G(at(w2, s2) &)\n");
  ASSERT_FALSE(l.scene);
  ASSERT_GE(l.diags.error_count(), 1u);
  const Diagnostic& d = l.diags.items()[0];
  const int lines = static_cast<int>(std::count(head.begin(), head.end(), '\n'));
  EXPECT_EQ(d.loc.line, lines + 5) << l.diags.render(l.sources);
  EXPECT_EQ(d.loc.col, static_cast<int>(std::string("      & G(at(w2, s2) &)").find(')', 20)) + 1)
      << l.diags.render(l.sources);
}

TEST(Robustness, MutatedScenesNeverCrash) {
  // Deterministic random byte edits of a valid scene: every outcome is either a scene with
  // no errors or no scene with at least one error that has a place in the file.
  const std::string valid = base_scene(kObjects + "task: {formula: \"F(at(block, top)) & G(!holding(ball))\", budget: 10}\n");
  const std::string alphabet = "{}[]:,-#&|!()\"' \n\tabc01.e";
  std::mt19937 rng(12345);
  LoadOptions opts;
  opts.check_files = false;
  for (int t = 0; t < 300; ++t) {
    std::string text = valid;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(at, 1 + rng() % 5); break;
        default: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    Loaded l;
    load(l, text, opts);
    if (l.scene) {
      EXPECT_FALSE(l.diags.has_errors());
    } else {
      EXPECT_TRUE(l.diags.has_errors()) << text;
    }
  }
}

TEST(Robustness, DeepNestingAndSizeAreRefused) {
  Loaded a;
  load(a, "rscene: 1\nrobot: " + std::string(100000, '[') + "\n");
  EXPECT_FALSE(a.scene);
  EXPECT_EQ(a.diags.error_count(), 1u);
  Loaded b;
  std::string deep = "rscene: 1\n";
  for (int i = 0; i < 80; ++i) deep += std::string(static_cast<std::size_t>(i) * 2, ' ') + "k" + std::to_string(i) + ":\n";
  load(b, deep);
  EXPECT_FALSE(b.scene);
  ASSERT_EQ(b.diags.error_count(), 1u);
  EXPECT_NE(b.diags.items()[0].message.find("nests too deeply"), std::string::npos);
  Loaded c;
  LoadOptions small;
  small.max_file_bytes = 64;
  load(c, base_scene(kObjects), small);
  EXPECT_FALSE(c.scene);
  EXPECT_NE(c.diags.items()[0].message.find("too large"), std::string::npos);
  Loaded d;  // an alias cycle is a wrong type, not an infinite walk
  load(d, "rscene: 1\nrobot: &r [*r]\n", small);
  EXPECT_FALSE(d.scene);
}

TEST(Summary, DeterministicAndFreeOfAbsolutePaths) {
  Loaded a, b;
  const std::string text = base_scene(kObjects + "task: {formula: \"F(at(w1, s2))\", budget: 10}\n");
  load(a, text);
  load(b, text);
  ASSERT_TRUE(a.scene && b.scene);
  const std::string s = describe_scene(*a.scene);
  EXPECT_EQ(s, describe_scene(*b.scene));
  EXPECT_EQ(s.find(kGolden), std::string::npos);
  EXPECT_NE(s.find("robot2.urdf"), std::string::npos);
  EXPECT_NE(s.find("at(w1,s2)"), std::string::npos);
}

TEST(Examples, DocumentationExampleIsValid) {
  // The complete example of docs/rscene.md, loaded against examples/ (robot and meshes).
  std::ifstream in(RSC_DOCS_DIR "/rscene.md");
  ASSERT_TRUE(in);
  std::string line, yaml;
  bool inside = false, done = false;
  while (!done && std::getline(in, line)) {
    if (!inside && line == "```yaml") inside = true;
    else if (inside && line == "```") done = true;
    else if (inside) yaml += line + "\n";
  }
  ASSERT_TRUE(done);
  FormulaManager fm;
  Diagnostics diags;
  SourceMap sources;
  auto s = load_scene_text(yaml, "rscene.md", RSC_EXAMPLES_DIR, fm, diags, sources);
  ASSERT_TRUE(s) << diags.render(sources);
  EXPECT_EQ(s->name, "arch");
  EXPECT_EQ(s->objects.size(), 3u);
  EXPECT_EQ(s->locations.size(), 5u);
  EXPECT_EQ(s->task.human_moves, 5);
  EXPECT_EQ(s->propositions.size(), 6u);
}

TEST(Examples, LoadWithoutErrors) {
  for (const char* name : {"arch.rscene", "line.rscene"}) {
    const std::filesystem::path p = std::filesystem::path(RSC_EXAMPLES_DIR) / name;
    if (!std::filesystem::exists(p)) {
      GTEST_SKIP() << p << " not written yet";
    }
    FormulaManager fm;
    Diagnostics diags;
    SourceMap sources;
    auto s = load_scene(p.string(), fm, diags, sources);
    EXPECT_TRUE(s) << diags.render(sources);
    EXPECT_TRUE(diags.empty()) << diags.render(sources);
  }
}

}  // namespace
}  // namespace rsc
