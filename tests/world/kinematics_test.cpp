// Forward kinematics of the example UR5 against the UR5 Denavit-Hartenberg form, and inverse
// kinematics round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/world/test_util.hpp"

namespace rsc {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Standard DH of the UR5 (Universal Robots' published parameters), flange frame in the DH
/// base frame: T = prod Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
Eigen::Isometry3d ur5_dh(const Config& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.rotate(Eigen::AngleAxisd(q[static_cast<std::size_t>(i)], Eigen::Vector3d::UnitZ()));
    step.translate(Eigen::Vector3d(0, 0, d[i]));
    step.translate(Eigen::Vector3d(a[i], 0, 0));
    step.rotate(Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()));
    t = t * step;
  }
  return t;
}

std::optional<World> flange_world() {
  Diagnostics d;
  WorldOptions o;
  o.compute_grasps = false;
  auto w = World::build(test::ur5_scene(test::pose(0, 0, 0)), d, o);
  EXPECT_TRUE(w) << d.render({});
  return w;
}

double max_diff(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

Config random_config(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-kPi, kPi);
  Config q(6);
  for (double& v : q) v = u(rng);
  return q;
}

// The DH base frame is base_link turned by pi about z (as in Universal Robots' own
// description); tool0 differs from the DH flange frame by a constant rotation, found at q = 0
// and then checked at other configurations.
TEST(Kinematics, ForwardMatchesDenavitHartenberg) {
  auto w = flange_world();
  ASSERT_TRUE(w);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  const Config zero(6, 0.0);
  const Eigen::Isometry3d tool = ur5_dh(zero).inverse() * base.inverse() * w->fk(zero);
  // The constant is a pure rotation by a multiple of pi/2 (no offset along the flange).
  EXPECT_LT(tool.translation().norm(), 1e-12);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const double v = tool.linear()(r, c);
      EXPECT_LT(std::min({std::abs(v), std::abs(v - 1), std::abs(v + 1)}), 1e-12);
    }
  std::mt19937_64 rng(7);
  const std::vector<Config> fixed = {{0.3, -1.2, 1.9, -0.4, 1.1, 2.5},
                                     {0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0},
                                     {-2.9, 0.4, -3.0, 2.2, -0.7, -5.9}};
  std::vector<Config> qs = fixed;
  for (int i = 0; i < 20; ++i) qs.push_back(random_config(rng));
  for (const Config& q : qs) {
    const Eigen::Isometry3d expect = base * ur5_dh(q) * tool;
    EXPECT_LE(max_diff(w->fk(q), expect), 1e-9);
  }
}

TEST(Kinematics, ZeroConfigurationIsStretchedArm) {
  // An independent hand computation: at q = 0 the arm is stretched along base_link +x at the
  // shoulder height, the flange offset by d4 along y and d5 down... (UR5 at zero).
  auto w = flange_world();
  ASSERT_TRUE(w);
  const Eigen::Vector3d p = w->fk(Config(6, 0.0)).translation();
  EXPECT_NEAR(p.x(), 0.425 + 0.39225, 1e-12);
  EXPECT_NEAR(p.y(), 0.10915 + 0.0823, 1e-12);
  EXPECT_NEAR(p.z(), 0.089159 - 0.09465, 1e-12);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  auto w = flange_world();
  ASSERT_TRUE(w);
  std::mt19937_64 rng(3);
  for (int t = 0; t < 5; ++t) {
    Config q = random_config(rng);
    const Eigen::MatrixXd j = w->jacobian(q.data());
    for (std::size_t k = 0; k < 6; ++k) {
      Config a = q, b = q;
      a[k] -= 1e-6;
      b[k] += 1e-6;
      const Eigen::Vector3d dp = (w->fk(b).translation() - w->fk(a).translation()) / 2e-6;
      EXPECT_LE((dp - j.block<3, 1>(0, static_cast<Eigen::Index>(k))).norm(), 1e-6);
    }
  }
}

TEST(Kinematics, InverseRoundTrips) {
  auto w = flange_world();
  ASSERT_TRUE(w);
  std::mt19937_64 rng(11);
  int solved = 0;
  for (int t = 0; t < 30; ++t) {
    const Config q = random_config(rng);  // a reachable pose: the FK of a random configuration
    const Eigen::Isometry3d target = w->fk(q);
    auto sol = w->ik(target, w->home());
    ASSERT_TRUE(sol) << "trial " << t;
    ++solved;
    EXPECT_LE((w->fk(*sol).translation() - target.translation()).norm(), 1e-6);
    EXPECT_LE(Eigen::AngleAxisd(w->fk(*sol).linear() * target.linear().transpose()).angle(), 1e-6);
    EXPECT_TRUE(w->within_limits(sol->data()));
  }
  EXPECT_EQ(solved, 30);
  // Unreachable: 2 m away.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2, 0, 0.3);
  EXPECT_FALSE(w->ik(far, w->home()));
}

TEST(Kinematics, CanonicalIkIsDeterministicAndClosestToHome) {
  Diagnostics d;
  WorldOptions o;
  o.compute_grasps = false;
  auto w1 = World::build(test::ur5_scene(), d, o);
  auto w2 = World::build(test::ur5_scene(), d, o);
  ASSERT_TRUE(w1 && w2);
  std::mt19937_64 rng(5);
  for (int t = 0; t < 5; ++t) {
    Config q = random_config(rng);
    q[1] = -1.0 - 0.5 * (t % 2);  // keep the arm above the base plane
    const Eigen::Isometry3d target = w1->fk(q);
    auto a = w1->canonical_ik(target);
    auto b = w2->canonical_ik(target);
    auto c = w1->canonical_ik(target);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) continue;
    EXPECT_EQ(*a, *b);  // bit for bit
    EXPECT_EQ(*a, *c);
    EXPECT_LE((w1->fk(*a).translation() - target.translation()).norm(), 1e-6);
    // No other valid solution found by plain IK from random seeds is closer to home.
    auto checker = w1->make_checker();
    double da = 0;
    for (std::size_t k = 0; k < 6; ++k) da += (a->at(k) - w1->home()[k]) * (a->at(k) - w1->home()[k]);
    for (int s = 0; s < 10; ++s) {
      auto other = w1->ik(target, random_config(rng));
      if (!other || !checker->valid(*other)) continue;
      double dn = 0;
      for (std::size_t k = 0; k < 6; ++k) {
        // the closest 2pi-equivalent of each joint
        double v = other->at(k);
        double best = v;
        for (int m = -2; m <= 2; ++m) {
          const double x = v + m * 2 * kPi;
          if (x >= w1->lower()[k] && x <= w1->upper()[k] && std::abs(x - w1->home()[k]) < std::abs(best - w1->home()[k]))
            best = x;
        }
        dn += (best - w1->home()[k]) * (best - w1->home()[k]);
      }
      EXPECT_LE(std::sqrt(da), std::sqrt(dn) + 1e-5);  // equal up to the IK tolerance
    }
  }
}

}  // namespace
}  // namespace rsc
