// Tests of the palletising/kitting generator of the scaling benchmark (bench/palletgen.hpp,
// docs/scale.md): its scenes load as `rsc check` loads them (scene and world, no errors);
// the "any" task names the boxes only through the class atom `box`, the "fixed" task names
// every box once and each to its own slot; kitting uses class atoms of its three shapes; the
// layout keeps parts apart and within reach up to N = 12; the same parameters give the same
// bytes; and examples/palletise_*.rscene are exactly what bench_palletgen writes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "bench/palletgen.hpp"
#include "compiler/world/world.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"

namespace rsc {
namespace {

const std::string kExamples = std::string(RSC_SOURCE_DIR) + "/examples";

palletgen::Params params(palletgen::Variant v, int n, int k) {
  palletgen::Params p;
  p.variant = v;
  p.n = n;
  p.k = k;
  return p;
}

// Loads like `rsc check` (the scene, then the world), and further: the world with its
// pre-grasps, primitives and the three Else samples, as `rsc compile` builds it.
std::optional<Scene> check(const std::string& text, FormulaManager& fm, const std::string& what) {
  Diagnostics diags;
  SourceMap sources;
  auto scene = load_scene_text(text, what + ".rscene", kExamples, fm, diags, sources);
  EXPECT_TRUE(scene) << what << "\n" << diags.render(sources) << "\n" << text;
  if (!scene) return scene;
  EXPECT_EQ(diags.error_count(), 0u) << diags.render(sources);
  EXPECT_EQ(scene->else_region ? scene->else_region->samples : 0, 3);
  WorldOptions wo;
  wo.compute_grasps = false;
  EXPECT_TRUE(World::build(*scene, diags, wo)) << what << "\n" << diags.render(sources);
  auto world = World::build(*scene, diags);
  EXPECT_TRUE(world) << what << "\n" << diags.render(sources);
  if (world) {
    EXPECT_EQ(world->num_locations(), scene->locations.size());
    EXPECT_EQ(world->num_positions() - world->num_locations(), 3u) << what << ": three Else samples";
  }
  EXPECT_EQ(diags.error_count(), 0u) << diags.render(sources);
  return scene;
}

TEST(Palletgen, AnyTaskUsesOnlyTheClassAtom) {
  FormulaManager fm;
  const auto c = palletgen::generate(params(palletgen::Variant::Any, 2, 2), kExamples);
  EXPECT_EQ(c.formula, "F(at(box, s1) & at(box, s2))");
  auto scene = check(c.text, fm, c.name);
  ASSERT_TRUE(scene);
  ASSERT_EQ(scene->objects.size(), 2u);
  EXPECT_EQ(scene->task.human_moves, 2);
  ASSERT_EQ(scene->propositions.size(), 2u);
  std::set<int> slots;
  for (const Proposition& p : scene->propositions) {
    EXPECT_EQ(p.kind, Proposition::Kind::At);
    EXPECT_EQ(p.subject, "box") << p.atom;
    EXPECT_EQ(p.objects, (std::vector<int>{0, 1})) << p.atom << " covers every box";
    slots.insert(p.location);
  }
  EXPECT_EQ(slots.size(), 2u);
  for (const Object& o : scene->objects) {
    EXPECT_EQ(o.classes, (std::vector<std::string>{"box"}));
    EXPECT_EQ(c.formula.find(o.name), std::string::npos) << "the any task must not name " << o.name;
  }
}

TEST(Palletgen, FixedTaskNamesEveryBoxOnce) {
  FormulaManager fm;
  const auto c = palletgen::generate(params(palletgen::Variant::Fixed, 2, 1), kExamples);
  EXPECT_EQ(c.formula, "F(at(b1, s1) & at(b2, s2))");
  auto scene = check(c.text, fm, c.name);
  ASSERT_TRUE(scene);
  ASSERT_EQ(scene->objects.size(), 2u);
  std::set<int> named, slots;
  for (const Proposition& p : scene->propositions) {
    ASSERT_EQ(p.objects.size(), 1u) << p.atom << " must name one box";
    EXPECT_EQ(p.subject, scene->objects[static_cast<std::size_t>(p.objects[0])].name) << p.atom;
    named.insert(p.objects[0]);
    slots.insert(p.location);
  }
  EXPECT_EQ(named, (std::set<int>{0, 1}));
  EXPECT_EQ(slots.size(), 2u);
  // The same cell as "any": the same objects, locations and grasps, only the task differs.
  const auto a = palletgen::generate(params(palletgen::Variant::Any, 2, 1), kExamples);
  FormulaManager fm2;
  auto any = check(a.text, fm2, a.name);
  ASSERT_TRUE(any);
  ASSERT_EQ(any->locations.size(), scene->locations.size());
  for (std::size_t l = 0; l < scene->locations.size(); ++l)
    EXPECT_EQ(any->locations[l].pose.xyz, scene->locations[l].pose.xyz);
  EXPECT_EQ(any->grasps.size(), 1u);
  EXPECT_EQ(scene->grasps.size(), 1u);
}

TEST(Palletgen, KittingUsesClassAtomsOfItsShapes) {
  FormulaManager fm;
  const auto c = palletgen::generate(params(palletgen::Variant::Kitting, 4, 1), kExamples);
  EXPECT_EQ(c.formula, "F(at(cube, s1) & at(pillar, s2) & at(brick, s3) & at(cube, s4))");
  auto scene = check(c.text, fm, c.name);
  ASSERT_TRUE(scene);
  for (const Proposition& p : scene->propositions) {
    const std::string& cls = p.subject;
    EXPECT_TRUE(cls == "cube" || cls == "pillar" || cls == "brick") << p.atom;
    for (int o : p.objects) EXPECT_EQ(scene->objects[static_cast<std::size_t>(o)].classes, (std::vector<std::string>{cls}));
  }
  EXPECT_EQ(scene->grasps.size(), 2u) << "one top grasp per part height";
}

// Up to N = 12: the pick row's neighbours 10 cm apart, every two locations at least 8 cm
// apart (a finger 1.8 cm clear of the neighbour's box), every location 0.3-0.6 m from the base.
TEST(Palletgen, LayoutStaysApartAndInReach) {
  const auto c = palletgen::generate(params(palletgen::Variant::Fixed, palletgen::kMaxParts, 1), kExamples);
  FormulaManager fm;
  Diagnostics diags;
  SourceMap sources;
  auto scene = load_scene_text(c.text, "p12.rscene", kExamples, fm, diags, sources);
  ASSERT_TRUE(scene) << diags.render(sources);
  ASSERT_EQ(scene->locations.size(), 2u * palletgen::kMaxParts);
  for (std::size_t i = 0; i < scene->locations.size(); ++i) {
    const auto& a = scene->locations[i].pose.xyz;
    const double r = std::hypot(a[0], a[1]);
    EXPECT_GT(r, 0.3) << scene->locations[i].name;
    EXPECT_LT(r, 0.6) << scene->locations[i].name;
    for (std::size_t j = i + 1; j < scene->locations.size(); ++j) {
      const auto& b = scene->locations[j].pose.xyz;
      EXPECT_GE(std::hypot(a[0] - b[0], a[1] - b[1]), 0.08 - 1e-4) << scene->locations[i].name << " " << scene->locations[j].name;
    }
  }
  for (int i = 0; i + 1 < palletgen::kMaxParts; ++i) {
    const auto& a = scene->locations[static_cast<std::size_t>(i)].pose.xyz;
    const auto& b = scene->locations[static_cast<std::size_t>(i + 1)].pose.xyz;
    EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), 0.10, 2e-4);
  }
  EXPECT_EQ(scene->task.budget, palletgen::budget_rule(palletgen::kMaxParts, 1));
  EXPECT_EQ(scene->task.budget, 30.0 * (12 + 2 + 1));
}

TEST(Palletgen, DeterministicAndChecked) {
  auto p = params(palletgen::Variant::Any, 5, 2);
  const auto a = palletgen::generate(p, kExamples), b = palletgen::generate(p, kExamples);
  EXPECT_EQ(a.text, b.text);
  p.seed = 7;
  const auto c = palletgen::generate(p, kExamples);
  EXPECT_NE(a.text, c.text);
  EXPECT_NE(c.text.find("seed: 7}"), std::string::npos);
  EXPECT_TRUE(palletgen::check(p).empty());
  p.n = 13;
  EXPECT_NE(palletgen::check(p).find("1 ... 12"), std::string::npos);
  p.n = 0;
  EXPECT_FALSE(palletgen::check(p).empty());
  p.n = 3;
  p.name = "bad name";
  EXPECT_FALSE(palletgen::check(p).empty());
}

std::string read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// examples/palletise_4.rscene and examples/palletise_8_any.rscene are what their header's
// command writes, byte for byte, and they load.
TEST(Palletgen, ExamplesAreRegenerable) {
  struct Ex {
    const char* file;
    palletgen::Variant v;
    int n, k;
  };
  for (const Ex& e : {Ex{"palletise_4", palletgen::Variant::Fixed, 4, 1}, Ex{"palletise_8_any", palletgen::Variant::Any, 8, 2}}) {
    auto p = params(e.v, e.n, e.k);
    p.name = e.file;
    const std::string out = std::string("examples/") + e.file + ".rscene";
    const auto c = palletgen::generate(p, "", palletgen::example_header(p, true, out));
    const std::string text = read(kExamples + "/" + e.file + ".rscene");
    EXPECT_EQ(text, c.text) << out << " differs from `" << palletgen::command_line(p, true, out) << "`";
    FormulaManager fm;
    check(text, fm, e.file);
  }
}

}  // namespace
}  // namespace rsc
