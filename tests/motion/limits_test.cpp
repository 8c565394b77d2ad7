// Bounded roadmap growth (lang/scene.hpp `limits`): a joint space whose free part
// is tiny makes the sampler give up after a deterministic number of attempts, and the
// costmap stage reports it as a resource-limit error instead of sampling for a long time.
// Toy spaces give an independent oracle (the free fraction is known analytically).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "compiler/motion/motion.hpp"
#include "compiler/motion/roadmap.hpp"
#include "compiler/world/world.hpp"
#include "lang/scene.hpp"

namespace rsc::motion {
namespace {

/// [0,10]^2 where only the square [x0, x0+side]^2 is free.
class SquareChecker : public SpaceChecker {
 public:
  SquareChecker(double x0, double side) : x0_(x0), side_(side) {}
  bool valid(const Config& q) override {
    ++checks_;
    return q[0] >= x0_ && q[0] <= x0_ + side_ && q[1] >= x0_ && q[1] <= x0_ + side_;
  }
  std::vector<std::uint32_t> colliding_positions(const Config&, const std::vector<std::uint32_t>&) override {
    return {};
  }
  [[nodiscard]] std::size_t checks() const override { return checks_; }

 private:
  double x0_, side_;
  std::size_t checks_ = 0;
};

MotionSpace square_space(double x0, double side) {
  MotionSpace s;
  s.lower = {0, 0};
  s.upper = {10, 10};
  s.make_checker = [x0, side]() -> std::unique_ptr<SpaceChecker> { return std::make_unique<SquareChecker>(x0, side); };
  return s;
}

RoadmapParams params(std::size_t milestones) {
  RoadmapParams p;
  p.milestones = milestones;
  p.neighbors = 5;
  p.seed = 7;
  p.threads = 2;
  return p;
}

std::size_t default_max(std::size_t target) {
  return limits::kSampleAttemptsPerMilestone * target + limits::kSampleAttemptsBase;
}

TEST(RoadmapGrowth, AmpleFreeSpaceReachesTheTarget) {
  // Half of the space is free: ~2 attempts per milestone, far below the bound.
  const MotionSpace s = square_space(0, 10 / 1.41421356);
  const Roadmap rm = build_roadmap(s, {}, params(500));
  EXPECT_FALSE(rm.short_of_target);
  EXPECT_EQ(rm.num_vertices(), 500u);
  EXPECT_EQ(rm.target, 500u);
  EXPECT_EQ(rm.max_attempts, default_max(500));
  EXPECT_GE(rm.attempts, 500u);
  EXPECT_LT(rm.attempts, 10 * 500u);
}

TEST(RoadmapGrowth, NoFreeSpaceGivesUpAfterTheBaseAttempts) {
  const MotionSpace s = square_space(20, 1);  // outside the bounds: nothing is free
  const auto t0 = std::chrono::steady_clock::now();
  const Roadmap rm = build_roadmap(s, {}, params(2000));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(rm.short_of_target);
  EXPECT_EQ(rm.num_vertices(), 0u);
  // Stops at the first batch boundary past kSampleAttemptsBase, far below the bound.
  EXPECT_GE(rm.attempts, limits::kSampleAttemptsBase);
  EXPECT_LT(rm.attempts, limits::kSampleAttemptsBase + 2 * 2000);
  EXPECT_LT(rm.attempts, rm.max_attempts);
  EXPECT_LT(secs, 10.0);
}

TEST(RoadmapGrowth, TinyFreeSpaceStopsEarlyWithOnlyValidMilestones) {
  // 0.5 x 0.5 of 10 x 10 is free: 1 attempt in 400. 1000 milestones would need ~400000
  // attempts, more than twice the bound of 60000, so growth stops after the base attempts.
  const MotionSpace s = square_space(3, 0.5);
  const Roadmap rm = build_roadmap(s, {}, params(1000));
  EXPECT_TRUE(rm.short_of_target);
  EXPECT_LT(rm.attempts, rm.max_attempts);
  EXPECT_GT(rm.num_vertices(), 0u);
  EXPECT_LT(rm.num_vertices(), 1000u);
  // Acceptance matches the free fraction (binomial, 400 expected draws per milestone; 5 sigma).
  const double expected = static_cast<double>(rm.attempts) / 400.0;
  EXPECT_NEAR(static_cast<double>(rm.num_vertices()), expected, 5 * std::sqrt(expected) + 1);
  SquareChecker oracle(3, 0.5);
  for (std::uint32_t v = 0; v < rm.num_vertices(); ++v) EXPECT_TRUE(oracle.valid(rm.config(v)));
  // Deterministic: the same figures again, with another thread count.
  RoadmapParams p1 = params(1000);
  p1.threads = 1;
  const Roadmap again = build_roadmap(s, {}, p1);
  EXPECT_EQ(again.attempts, rm.attempts);
  EXPECT_EQ(again.states, rm.states);
}

TEST(RoadmapGrowth, ExplicitAttemptBoundIsHonoured) {
  // A quarter is free; at most 1000 attempts for 2000 milestones cannot reach the target.
  const MotionSpace s = square_space(0, 5);
  RoadmapParams p = params(2000);
  p.max_attempts = 1000;
  const Roadmap rm = build_roadmap(s, {}, p);
  EXPECT_TRUE(rm.short_of_target);
  EXPECT_EQ(rm.max_attempts, 1000u);
  EXPECT_GE(rm.attempts, 1000u);  // batches are drawn whole
  EXPECT_LT(rm.num_vertices(), 2000u);
}

TEST(RoadmapGrowth, SlowButReachableGrowthIsNotCutShort) {
  // 1 in 25 free: 300 milestones need ~7500 attempts, below the bound of 25000.
  const MotionSpace s = square_space(1, 2);
  const Roadmap rm = build_roadmap(s, {}, params(300));
  EXPECT_FALSE(rm.short_of_target);
  EXPECT_EQ(rm.num_vertices(), 300u);
}

TEST(CostmapLimits, TinyFreeSpaceSceneIsRefusedQuicklyWithTheReason) {
  const auto t0 = std::chrono::steady_clock::now();
  FormulaManager fm;
  Diagnostics diags;
  SourceMap sources;
  auto scene = load_scene(std::string(RSC_MOTION_SCENES_DIR) + "/tiny_free_space.rscene", fm, diags, sources);
  ASSERT_TRUE(scene) << diags.render(sources);
  auto world = World::build(*scene, diags);
  ASSERT_TRUE(world) << diags.render(sources);
  auto cm = build_costmap(*scene, *world, diags);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(cm);
  EXPECT_TRUE(has_resource_limit_error(diags));
  bool found = false;
  for (const Diagnostic& d : diags.items()) {
    if (d.severity != Severity::Error) continue;
    found = d.message.find("roadmap `free`: only 0 of 2000 milestones after") != std::string::npos &&
            d.message.find("the free space is too small") != std::string::npos && d.loc == scene->planner.loc &&
            d.hint.find("planner.milestones") != std::string::npos;
  }
  EXPECT_TRUE(found) << diags.render(sources);
  EXPECT_LT(secs, 30.0);
}

TEST(CostmapLimits, MilestonesOverrideAboveTheLimitIsRefused) {
  FormulaManager fm;
  Diagnostics diags;
  SourceMap sources;
  auto scene = load_scene(std::string(RSC_MOTION_SCENES_DIR) + "/tiny_free_space.rscene", fm, diags, sources);
  ASSERT_TRUE(scene);
  WorldOptions wo;
  wo.compute_grasps = false;
  auto world = World::build(*scene, diags, wo);
  ASSERT_TRUE(world);
  scene->planner.milestones = static_cast<int>(limits::kMaxMilestones) + 1;  // as `--milestones` would
  Diagnostics d;
  EXPECT_FALSE(build_costmap(*scene, *world, d));
  EXPECT_TRUE(has_resource_limit_error(d)) << d.render(sources);
}

}  // namespace
}  // namespace rsc::motion
