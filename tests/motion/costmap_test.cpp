// The costmap of examples/line.rscene through the real world model (UR5, FCL): witnesses
// re-checked with the world's own motion validator at a finer resolution, Algorithm 3 never
// worse than Algorithm 2, conditions that really block, and byte-identical output for 1 and
// 2 threads. Roadmaps are smaller than the scene's (300 milestones) to keep the test short.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compiler/motion/motion.hpp"
#include "compiler/world/world.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"

namespace rsc {
namespace {

struct Fixture {
  FormulaManager fm;
  SourceMap sources;
  std::optional<Scene> scene;
  std::optional<World> world;
  std::optional<Costmap> sg, rec;
};

Fixture& line() {
  static Fixture* f = [] {
    auto* fx = new Fixture;
    Diagnostics d;
    fx->scene = load_scene(RSC_EXAMPLES_DIR "/line.rscene", fx->fm, d, fx->sources);
    if (!fx->scene) return fx;
    fx->scene->planner.milestones = 300;
    fx->world = World::build(*fx->scene, d);
    if (!fx->world) return fx;
    CostmapOptions o;
    o.threads = 2;
    fx->scene->planner.algorithm = PlannerSpec::Algorithm::StartGoal;
    fx->sg = build_costmap(*fx->scene, *fx->world, d, o);
    fx->scene->planner.algorithm = PlannerSpec::Algorithm::Recursive;
    fx->rec = build_costmap(*fx->scene, *fx->world, d, o);
    return fx;
  }();
  return *f;
}

#define REQUIRE_LINE()                                   \
  Fixture& f = line();                                   \
  ASSERT_TRUE(f.scene && f.world) << "line.rscene world"; \
  ASSERT_TRUE(f.sg && f.rec) << "costmaps"

std::vector<std::uint32_t> complement(const Costmap& cm, std::uint32_t a, std::uint32_t b,
                                      const std::vector<std::uint32_t>& cond) {
  auto pos = [&](std::uint32_t e) { return e == 0 ? -1 : static_cast<int>((e - 1) / cm.num_grasps); };
  std::vector<std::uint32_t> out;
  for (std::uint32_t p = 0; p < cm.num_positions; ++p)
    if (static_cast<int>(p) != pos(a) && static_cast<int>(p) != pos(b) && !std::binary_search(cond.begin(), cond.end(), p))
      out.push_back(p);
  return out;
}

std::unique_ptr<CollisionChecker> checker_for(const World& w, const Costmap& cm, std::size_t r) {
  auto c = w.make_checker();
  if (cm.roadmaps[r].shape >= 0) c->set_attached(cm.roadmaps[r].shape, cm.roadmaps[r].grasp);
  return c;
}

double max_step(const Config& a, const Config& b) {
  double d = 0;
  for (std::size_t j = 0; j < a.size(); ++j) d = std::max(d, std::abs(b[j] - a[j]));
  return d;
}

bool path_free(CollisionChecker& c, const std::vector<Config>& path, double res) {
  for (std::size_t i = 1; i < path.size(); ++i)
    if (!c.motion_valid(path[i - 1].data(), path[i].data(), res)) return false;
  return path.size() > 1 || c.valid(path.front());
}

TEST(LineCostmap, ShapeAndEndpoints) {
  REQUIRE_LINE();
  for (const Costmap* cm : {&*f.sg, &*f.rec}) {
    EXPECT_EQ(cm->num_positions, f.world->num_positions());
    EXPECT_EQ(cm->roadmaps.size(), 3u);  // free, and one box shape with two grasps
    EXPECT_EQ(cm->rules.size(), cm->roadmaps.size() * cm->endpoints() * cm->endpoints());
    // The scene's cost metric, written out independently of CostMetric.
    const CostSpec& cs = f.scene->costs;
    auto metric = [&cs](const double* x, const double* y, std::uint32_t dof) {
      double l2 = 0, l1 = 0, mx = 0;
      for (std::uint32_t j = 0; j < dof; ++j) {
        const double d = (cs.joint_weights.empty() ? 1.0 : cs.joint_weights[j]) * std::abs(x[j] - y[j]);
        l2 += d * d;
        l1 += d;
        mx = std::max(mx, d);
      }
      switch (cs.metric) {
        case CostSpec::Metric::L2: return cs.per_radian * std::sqrt(l2);
        case CostSpec::Metric::L1: return cs.per_radian * l1;
        case CostSpec::Metric::Max: return cs.per_radian * mx;
      }
      return 0.0;
    };
    for (std::size_t r = 0; r < cm->roadmaps.size(); ++r)
      for (std::uint32_t a = 0; a < cm->endpoints(); ++a)
        for (std::uint32_t b = 0; b < cm->endpoints(); ++b)
          for (const CostRule& rule : cm->at(r, a, b)) {
            ASSERT_LT(rule.path, cm->paths.size());
            const auto& path = cm->paths[rule.path];
            ASSERT_FALSE(path.empty());
            const Config& qa = a == 0 ? cm->home : *cm->pregrasp[a - 1];
            const Config& qb = b == 0 ? cm->home : *cm->pregrasp[b - 1];
            EXPECT_EQ(path.front(), qa);
            EXPECT_EQ(path.back(), qb);
            // The cost is the scene metric summed along the witness (recomputed here).
            double len = 0;
            for (std::size_t i = 1; i < path.size(); ++i) len += metric(path[i - 1].data(), path[i].data(), cm->dof);
            EXPECT_NEAR(rule.cost, len, 1e-9);
            EXPECT_GE(rule.cost, metric(qa.data(), qb.data(), cm->dof) - 1e-9);
            if (cm->algorithm == PlannerSpec::Algorithm::StartGoal) {
              EXPECT_TRUE(rule.cond.empty());
            }
          }
  }
}

TEST(LineCostmap, RecursiveNeverWorseThanStartGoal) {
  REQUIRE_LINE();
  const Costmap& sg = *f.sg;
  const Costmap& rec = *f.rec;
  std::size_t compared = 0;
  for (std::size_t r = 0; r < sg.roadmaps.size(); ++r)
    for (std::uint32_t a = 0; a < sg.endpoints(); ++a)
      for (std::uint32_t b = 0; b < sg.endpoints(); ++b) {
        const auto& r2 = sg.at(r, a, b);
        if (r2.empty()) continue;
        ASSERT_EQ(r2.size(), 1u);
        const auto& r3 = rec.at(r, a, b);
        ASSERT_FALSE(r3.empty());
        double best = r3.front().cost;
        for (const auto& x : r3) best = std::min(best, x.cost);
        EXPECT_LE(best, r2[0].cost + 1e-12);
        ++compared;
      }
  EXPECT_GT(compared, 50u);
}

/// Witnesses hold under their condition: the world's motion validator at an eighth of the
/// planner resolution, with obstacles at every position outside the condition and the
/// pair's, finds no collision. And a condition is really needed: with its positions'
/// obstacles added, the same witness collides.
TEST(LineCostmap, WitnessesValidAndConditionsBlock) {
  REQUIRE_LINE();
  const Costmap& cm = *f.rec;
  const double res = f.scene->planner.resolution / 8;
  std::size_t checked = 0, conditional = 0;
  std::size_t seen = 0;
  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
    auto c = checker_for(*f.world, cm, r);
    for (std::uint32_t a = 0; a < cm.endpoints(); ++a)
      for (std::uint32_t b = 0; b < cm.endpoints(); ++b) {
        if (a == b) continue;
        for (const CostRule& rule : cm.at(r, a, b)) {
          // A spread-out sample of the rules keeps the test short.
          if (seen++ % 5 != 0) continue;
          const auto& path = cm.paths[rule.path];
          c->set_obstacles(complement(cm, a, b, rule.cond));
          EXPECT_TRUE(path_free(*c, path, res)) << cm.roadmaps[r].name << " " << a << "->" << b;
          ++checked;
          if (!rule.cond.empty()) {
            for (std::uint32_t p : rule.cond) {
              c->set_obstacles({p});
              EXPECT_FALSE(path_free(*c, path, f.scene->planner.resolution))
                  << "condition position " << p << " does not block the witness";
            }
            ++conditional;
          }
        }
      }
  }
  EXPECT_GT(checked, 20u);
  EXPECT_GT(conditional, 0u);
}

// A motion's ends may have objects standing there: the free hand at a pre-grasp is aligned
// with the object at that position, and a transfer may pass through the pre-place of an
// occupied location (found by `rsc simulate`: a free-hand motion leaving the pre-place of l4
// swept through the block just placed there, and a transfer leaving the pre-place of an
// occupied l4 hit the block standing there). Every object that the end configuration itself
// is clear of (Costmap::end_hits) can stand at the end's position while the robot is there,
// so every rule's witness must avoid it, for both algorithms; the objects the end overlaps
// are excluded by the abstraction and must be exactly what the world's checker says.
TEST(LineCostmap, WitnessesAvoidTheObjectsAtTheirEnds) {
  REQUIRE_LINE();
  const double res = f.scene->planner.resolution / 8;
  const auto n = static_cast<std::uint32_t>(f.scene->objects.size());
  for (const Costmap* cmp : {&*f.sg, &*f.rec}) {
    const Costmap& cm = *cmp;
    std::size_t checked = 0, with_end_objects = 0;
    for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
      auto c = checker_for(*f.world, cm, r);
      auto pos = [&](std::uint32_t e) { return e == 0 ? -1 : static_cast<int>((e - 1) / cm.num_grasps); };
      // end_hits agrees with a direct query at every endpoint of this roadmap.
      for (std::uint32_t e = 1; e < cm.endpoints(); ++e) {
        const auto& cfg = cm.pregrasp[(e - 1)];
        if (!cfg || cm.at(r, e, e).empty()) continue;
        for (std::uint32_t p = 0; p < cm.num_positions; ++p)
          EXPECT_EQ(cm.end_hit(r, e, p), c->colliding_objects(cfg->data(), p)) << cm.roadmaps[r].name << " " << e;
      }
      for (std::uint32_t a = 0; a < cm.endpoints(); ++a)
        for (std::uint32_t b = 0; b < cm.endpoints(); ++b) {
          if (a == b) continue;
          for (const CostRule& rule : cm.at(r, a, b)) {
            // Outside the ends: the usual complement of the condition, whole positions.
            c->set_obstacles(complement(cm, a, b, rule.cond));
            EXPECT_TRUE(path_free(*c, cm.paths[rule.path], res)) << cm.roadmaps[r].name << " " << a << "->" << b;
            // At the ends: every object the end configuration is clear of, object by object;
            // at the goal's position (a location), not those the robot at the start overlaps
            // there (they cannot stand there when the motion begins; the start at home or a
            // location's pre-grasp).
            for (std::uint32_t e : {a, b}) {
              const int p = pos(e);
              if (p < 0) continue;
              EXPECT_FALSE(std::binary_search(rule.cond.begin(), rule.cond.end(), static_cast<std::uint32_t>(p)))
                  << "an end became a condition";
              std::uint64_t may_stand = ~cm.end_hit(r, e, static_cast<std::uint32_t>(p)) & ((std::uint64_t{1} << n) - 1);
              if (cm.algorithm == PlannerSpec::Algorithm::Recursive && e == b && p < static_cast<int>(cm.num_locations) &&
                  pos(a) < static_cast<int>(cm.num_locations) && pos(a) != p)
                may_stand &= ~cm.end_hit(r, a, static_cast<std::uint32_t>(p));
              if (may_stand != 0) ++with_end_objects;
              const auto& path = cm.paths[rule.path];
              for (std::size_t i = 0; i < path.size(); ++i) {
                const std::size_t steps = i == 0 ? 1 : 1 + static_cast<std::size_t>(max_step(path[i - 1], path[i]) / res);
                for (std::size_t k = 1; k <= steps; ++k) {
                  Config q = path[i];
                  if (i > 0)
                    for (std::size_t j = 0; j < q.size(); ++j)
                      q[j] = path[i - 1][j] + (path[i][j] - path[i - 1][j]) * static_cast<double>(k) / static_cast<double>(steps);
                  ASSERT_EQ(c->colliding_objects(q.data(), static_cast<std::uint32_t>(p)) & may_stand, 0u)
                      << cm.roadmaps[r].name << " " << a << "->" << b << " meets an object at its end " << p;
                }
              }
            }
            ++checked;
          }
        }
    }
    EXPECT_GT(checked, 50u);
    EXPECT_GT(with_end_objects, 50u);
  }
}

/// Algorithm 3 finds a conditional rule cheaper than Algorithm 2's cost (or where Algorithm
/// 2 has none): a location that blocks the best path becomes its condition.
TEST(LineCostmap, BlockedPathBecomesCondition) {
  REQUIRE_LINE();
  const Costmap& sg = *f.sg;
  const Costmap& rec = *f.rec;
  std::size_t cheaper = 0, only_conditional = 0;
  for (std::uint32_t a = 0; a < sg.endpoints(); ++a)
    for (std::uint32_t b = 0; b < sg.endpoints(); ++b) {
      if (a == b) continue;
      const auto& r2 = sg.at(0, a, b);
      for (const auto& x : rec.at(0, a, b)) {
        if (x.cond.empty()) continue;
        if (r2.empty()) {
          ++only_conditional;
        } else if (x.cost < r2[0].cost - 1e-9) {
          ++cheaper;
        }
      }
    }
  EXPECT_GT(cheaper + only_conditional, 0u);
}

TEST(LineCostmap, SameBytesForOneAndTwoThreads) {
  REQUIRE_LINE();
  Diagnostics d;
  CostmapOptions one;
  one.threads = 1;
  f.scene->planner.algorithm = PlannerSpec::Algorithm::Recursive;
  auto c1 = build_costmap(*f.scene, *f.world, d, one);
  ASSERT_TRUE(c1);
  const std::string j1 = costmap_to_json(*c1, *f.scene);
  const std::string j2 = costmap_to_json(*f.rec, *f.scene);
  EXPECT_EQ(j1, j2);
  EXPECT_EQ(costmap_to_dot(*c1, *f.scene), costmap_to_dot(*f.rec, *f.scene));
  // The JSON is well formed and names positions.
  const auto doc = nlohmann::json::parse(j1);
  EXPECT_EQ(doc["format"], "rsc-costmap/1");
  EXPECT_EQ(doc["positions"].size(), f.rec->num_positions);
  EXPECT_EQ(doc["positions"][0], f.scene->locations[0].name);
  EXPECT_EQ(doc["paths"].size(), f.rec->paths.size());
}

TEST(LineCostmap, DensityComparison) {
  REQUIRE_LINE();
  // Comparing a costmap with itself: nothing changes.
  const DensityCheck same = compare_costmaps(*f.rec, *f.rec);
  EXPECT_GT(same.compared, 0u);
  EXPECT_EQ(same.mean_rel_change, 0.0);
  EXPECT_EQ(same.max_rel_change, 0.0);
}

}  // namespace
}  // namespace rsc
