// The world side of run-time planning (compiler/motion/online_world.hpp).
#include "compiler/motion/online_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace rsc::motion {

namespace {

double max_norm(const Config& a, const Config& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) d = std::max(d, std::fabs(a[k] - b[k]));
  return d;
}

std::string fmt2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  return s == "-0.00" ? "0.00" : s;
}

// A checker of the static world only (the roadmap's milestones).
class StaticSpaceChecker : public SpaceChecker {
 public:
  StaticSpaceChecker(const World& world, int shape, int grasp) : checker_(world.make_checker()) {
    if (shape >= 0 && grasp >= 0) checker_->set_attached(shape, grasp);
  }
  bool valid(const Config& q) override { return checker_->valid(q); }
  std::vector<std::uint32_t> colliding_positions(const Config&, const std::vector<std::uint32_t>&) override { return {}; }
  [[nodiscard]] std::size_t checks() const override { return static_cast<std::size_t>(checker_->checks()); }

 private:
  std::unique_ptr<CollisionChecker> checker_;
};

Eigen::Isometry3d raised(const Eigen::Isometry3d& f, double lift) {
  Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
  r.translation() = f.linear() * Eigen::Vector3d(0, 0, lift);
  return r * f;
}

}  // namespace

Eigen::Isometry3d pregrasp_tcp_at(const World& world, const Eigen::Isometry3d& frame, int g) {
  const double lift = world.options().pregrasp_lift;
  return raised(frame, lift) * raised(world.position_pose(0), lift).inverse() * world.pregrasp_tcp(0, g);
}

Eigen::Isometry3d grasp_tcp_at(const World& world, int i, const Eigen::Isometry3d& frame, int g) {
  return frame * world.position_pose(0).inverse() * world.grasp_tcp(i, 0, g);
}

void set_observed_objects(const World& world, CollisionChecker& checker, const ObservedObjects& obs, int except) {
  std::vector<std::pair<int, Eigen::Isometry3d>> objs;
  for (std::size_t j = 0; j < obs.frame.size(); ++j) {
    const int jj = static_cast<int>(j);
    if (jj != except && jj != obs.held) objs.emplace_back(world.object_shape(jj), world.object_shape_pose(jj, obs.frame[j]));
  }
  checker.set_objects(std::move(objs));
  checker.set_attached_offset(Eigen::Isometry3d::Identity());
  if (obs.held >= 0 && obs.grasp >= 0) checker.set_attached(world.object_shape(obs.held), obs.grasp);
  else checker.clear_attached();
}

std::string object_at(const World& world, const ObservedObjects& obs, int i) {
  const Eigen::Vector3d p = obs.frame[static_cast<std::size_t>(i)].translation();
  return world.scene().objects[static_cast<std::size_t>(i)].name + " at (" + fmt2(p.x()) + ", " + fmt2(p.y()) + ")";
}

std::string culprit(const World& world, CollisionChecker& checker, const ObservedObjects& obs, const double* a,
                    const double* b, double resolution) {
  set_observed_objects(world, checker, obs);
  if (checker.motion_valid(a, b, resolution)) return {};
  std::string who;
  checker.set_objects({});
  if (!checker.motion_valid(a, b, resolution)) {
    who = "a static obstacle or the robot itself";
  } else {
    for (std::size_t j = 0; j < obs.frame.size(); ++j) {
      const int jj = static_cast<int>(j);
      if (jj == obs.held) continue;
      checker.set_objects({{world.object_shape(jj), world.object_shape_pose(jj, obs.frame[j])}});
      if (!checker.motion_valid(a, b, resolution)) who += (who.empty() ? "" : ", ") + object_at(world, obs, jj);
    }
    if (who.empty()) who = "the objects together";
  }
  set_observed_objects(world, checker, obs);
  return who;
}

bool approach_ok(const World& world, CollisionChecker& checker, const ObservedObjects& obs, int i, int g,
                 const Config& pre, std::string& why, std::string* who) {
  const WorldOptions& wo = world.options();
  const int s = world.object_shape(i);
  const Eigen::Isometry3d f = obs.frame[static_cast<std::size_t>(i)];
  // The free hand (a held object is ignored); the target object is an obstacle at the
  // pre-grasp only (the approach may touch it).
  std::vector<std::pair<int, Eigen::Isometry3d>> others;
  std::vector<int> other_ids;
  for (std::size_t j = 0; j < obs.frame.size(); ++j) {
    const int jj = static_cast<int>(j);
    if (jj != i && jj != obs.held) {
      others.emplace_back(world.object_shape(jj), world.object_shape_pose(jj, obs.frame[j]));
      other_ids.push_back(jj);
    }
  }
  // With what the configuration q (the hand free, or object i held lifted by `lift`) collides.
  auto with_whom = [&](const Config& q, bool attached, const Eigen::Isometry3d& lift, bool with_target) {
    checker.set_objects({});
    if (attached) checker.set_attached(s, g), checker.set_attached_offset(lift);
    else checker.clear_attached();
    std::string w;
    if (!checker.valid(q)) {
      w = "a static obstacle or the robot itself";
    } else {
      for (int j : other_ids) {
        checker.set_objects({{world.object_shape(j), world.object_shape_pose(j, obs.frame[static_cast<std::size_t>(j)])}});
        if (!checker.valid(q)) w += (w.empty() ? "" : ", ") + object_at(world, obs, j);
      }
      if (with_target) {
        checker.set_objects({{s, world.object_shape_pose(i, f)}});
        if (!checker.valid(q)) w += (w.empty() ? "" : ", ") + object_at(world, obs, i) + " (the object to grasp)";
      }
      if (w.empty()) w = "the objects together";
    }
    checker.set_attached_offset(Eigen::Isometry3d::Identity());
    checker.clear_attached();
    return w;
  };
  auto fail = [&](std::string what, std::string hit) {
    why = std::move(what);
    if (!hit.empty()) why += " (with " + hit + ")";
    if (who) *who = std::move(hit);
    set_observed_objects(world, checker, obs);
    return false;
  };
  auto with_target = others;
  with_target.emplace_back(s, world.object_shape_pose(i, f));
  checker.set_attached_offset(Eigen::Isometry3d::Identity());
  checker.clear_attached();
  checker.set_objects(with_target);
  if (!checker.valid(pre)) return fail("the hand at the pre-grasp collides", with_whom(pre, false, {}, true));
  checker.set_objects(others);
  checker.set_attached(s, g);
  if (!checker.valid(pre)) return fail("the object held at the pre-grasp collides", with_whom(pre, true, Eigen::Isometry3d::Identity(), false));
  checker.clear_attached();
  const Eigen::Isometry3d a = pregrasp_tcp_at(world, f, g), b = grasp_tcp_at(world, i, f, g);
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  const double len = (b.translation() - a.translation()).norm();
  const int n = std::max({1, static_cast<int>(std::ceil(len / wo.approach_step)),
                          static_cast<int>(std::ceil(qa.angularDistance(qb) / 0.05))});
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = f.linear() * Eigen::Vector3d(0, 0, wo.place_lift);
  Config q = pre;
  for (int k = 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = (1 - u) * a.translation() + u * b.translation();
    target.linear() = qa.slerp(u, qb).toRotationMatrix();
    std::optional<Config> next = world.ik(target, q);
    if (!next) return fail("no IK solution along the approach", "");
    if (max_norm(*next, q) > wo.max_joint_step) return fail("the approach needs a joint jump", "");
    checker.set_objects(others);
    checker.clear_attached();
    if (!checker.valid(*next)) return fail("the approach collides", with_whom(*next, false, {}, false));
    checker.set_attached(s, g);
    checker.set_attached_offset(lift);
    const bool held_ok = checker.valid(*next);
    checker.set_attached_offset(Eigen::Isometry3d::Identity());
    checker.clear_attached();
    if (!held_ok) return fail("the lift with the object collides", with_whom(*next, true, lift, false));
    q = std::move(*next);
  }
  set_observed_objects(world, checker, obs);
  return true;
}

std::optional<Config> runtime_pregrasp(const World& world, CollisionChecker& checker, const ObservedObjects& obs, int i,
                                       int g, std::string& why, bool* no_ik, std::string* who) {
  if (no_ik) *no_ik = false;
  const Eigen::Isometry3d tcp = pregrasp_tcp_at(world, obs.frame[static_cast<std::size_t>(i)], g);
  std::optional<Config> pre = world.canonical_ik(tcp);
  if (!pre) {
    why = "no collision-free IK solution for the pre-grasp";
    if (no_ik) *no_ik = true;
    return std::nullopt;
  }
  if (!approach_ok(world, checker, obs, i, g, *pre, why, who)) return std::nullopt;
  return pre;
}

std::uint64_t online_roadmap_seed(std::uint64_t seed, std::uint64_t planner_seed, int shape, int grasp) {
  // splitmix64 of the mixed seed: one step (the generator `rsc simulate` uses).
  std::uint64_t s = seed ^ (0xA24BAED4963EE407ull * (planner_seed + 1)) ^
                    (0x9FB21C651E98DF25ull * static_cast<std::uint64_t>((shape + 2) * 1024 + grasp + 2));
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Roadmap build_static_roadmap(const World& world, int shape, int grasp, std::size_t milestones, int neighbors,
                             std::uint64_t seed, double resolution, const CostMetric& metric) {
  MotionSpace space;
  space.lower = world.lower();
  space.upper = world.upper();
  space.num_positions = 0;
  space.make_checker = [&world, shape, grasp]() -> std::unique_ptr<SpaceChecker> {
    return std::make_unique<StaticSpaceChecker>(world, shape, grasp);
  };
  RoadmapParams rp;
  rp.milestones = milestones;
  rp.neighbors = neighbors;
  rp.seed = seed;
  rp.resolution = resolution;
  rp.threads = 1;
  rp.metric = metric;
  return build_roadmap(space, {}, rp);
}

}  // namespace rsc::motion
