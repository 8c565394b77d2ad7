// Kinematics of the world model: forward kinematics and the Jacobian along the chain to the
// end-effector (Eigen), damped-least-squares inverse kinematics with seeded random restarts,
// and the canonical IK solution closest to home (docs/semantics.md "Costmap conditions").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "compiler/world/build_steps.hpp"

namespace rsc {

using world_build::kTwoPi;

namespace {

constexpr double kIkTol = 1e-7;

Eigen::Isometry3d joint_motion(const JointInfo& j, double v) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  switch (j.type) {
    case JointInfo::Type::Fixed:
      break;
    case JointInfo::Type::Revolute:
    case JointInfo::Type::Continuous:
      m.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
      break;
    case JointInfo::Type::Prismatic:
      m.translation() = v * j.axis;
      break;
  }
  return m;
}

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& cur, const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - cur.translation();
  Eigen::AngleAxisd aa(target.linear() * cur.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

}  // namespace

void World::Impl::link_poses(const double* q, std::vector<Eigen::Isometry3d>& out) const {
  out.resize(links.size());
  for (std::size_t l = 0; l < links.size(); ++l) {
    const int pj = links[l].parent_joint;
    if (pj < 0) {
      out[l] = base;
      continue;
    }
    const JointInfo& j = joints[static_cast<std::size_t>(pj)];
    const double v = j.planning >= 0 ? q[j.planning] : 0.0;
    out[l] = out[static_cast<std::size_t>(j.parent_link)] * j.origin * joint_motion(j, v);
  }
}

Eigen::Isometry3d World::Impl::fk(const double* q) const {
  Eigen::Isometry3d t = base;
  for (int ji : chain) {
    const JointInfo& j = joints[static_cast<std::size_t>(ji)];
    t = t * j.origin * joint_motion(j, j.planning >= 0 ? q[j.planning] : 0.0);
  }
  return t * tcp;
}

Eigen::MatrixXd World::Impl::jacobian(const double* q) const {
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(dof));
  std::vector<std::pair<int, Eigen::Isometry3d>> frames;
  Eigen::Isometry3d t = base;
  for (int ji : chain) {
    const JointInfo& j = joints[static_cast<std::size_t>(ji)];
    t = t * j.origin;
    if (j.planning >= 0) frames.emplace_back(ji, t);
    t = t * joint_motion(j, j.planning >= 0 ? q[j.planning] : 0.0);
  }
  const Eigen::Vector3d p = (t * tcp).translation();
  for (const auto& [ji, f] : frames) {
    const JointInfo& j = joints[static_cast<std::size_t>(ji)];
    const Eigen::Vector3d a = f.linear() * j.axis;
    const auto c = static_cast<Eigen::Index>(j.planning);
    if (j.type == JointInfo::Type::Prismatic) {
      jac.block<3, 1>(0, c) = a;
    } else {
      jac.block<3, 1>(0, c) = a.cross(p - f.translation());
      jac.block<3, 1>(3, c) = a;
    }
  }
  return jac;
}

bool World::Impl::solve(const Eigen::Isometry3d& target, Config& q, int max_iter) const {
  for (std::size_t k = 0; k < dof; ++k) q[k] = std::clamp(q[k], lower[k], upper[k]);
  Eigen::Matrix<double, 6, 1> e = pose_error(fk(q.data()), target);
  double en = e.norm();
  double lambda = 1e-2;
  Config qn(dof);
  const Eigen::Matrix<double, 6, 6> eye = Eigen::Matrix<double, 6, 6>::Identity();
  for (int it = 0; it < max_iter; ++it) {
    if (e.head<3>().norm() < kIkTol && e.tail<3>().norm() < kIkTol) return true;
    ik_iterations_spent.fetch_add(1, std::memory_order_relaxed);
    const Eigen::MatrixXd jac = jacobian(q.data());
    const Eigen::Matrix<double, 6, 6> a = jac * jac.transpose() + lambda * lambda * eye;
    Eigen::VectorXd dq = jac.transpose() * a.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.5) dq *= 0.5 / step;
    for (std::size_t k = 0; k < dof; ++k)
      qn[k] = std::clamp(q[k] + dq[static_cast<Eigen::Index>(k)], lower[k], upper[k]);
    const Eigen::Matrix<double, 6, 1> e2 = pose_error(fk(qn.data()), target);
    const double en2 = e2.norm();
    if (en2 < en) {
      q = qn;
      e = e2;
      en = en2;
      lambda = std::max(lambda * 0.3, 1e-9);
    } else {
      lambda *= 5;
      if (lambda > 1e3) return false;
    }
  }
  return e.head<3>().norm() < kIkTol && e.tail<3>().norm() < kIkTol;
}

double World::Impl::distance_to_home(const Config& q) const {
  double s = 0;
  for (std::size_t k = 0; k < dof; ++k) {
    const double d = (q[k] - home[k]) * weights[k];
    s += d * d;
  }
  return std::sqrt(s);
}

std::optional<Config> World::ik(const Eigen::Isometry3d& tcp, const Config& seed) const {
  const Impl& w = *impl_;
  if (seed.size() != w.dof) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  Config q = seed;
  if (w.solve(tcp, q, w.opts.ik_iterations)) return q;
  std::mt19937_64 rng(w.scene.planner.seed);
  for (int r = 0; r < w.opts.ik_restarts; ++r) {
    world_build::random_config(w, rng, q);
    if (w.solve(tcp, q, w.opts.ik_iterations)) return q;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (secs > w.scene.planner.ik_timeout) break;
  }
  return std::nullopt;
}

std::optional<Config> World::canonical_ik(const Eigen::Isometry3d& tcp, int attached_shape, int attached_grasp) const {
  const Impl& w = *impl_;
  std::vector<Config> sols;
  std::mt19937_64 rng(w.scene.planner.seed);
  Config q = w.home;
  for (int r = 0; r <= w.opts.canonical_restarts; ++r) {
    if (r > 0) {
      world_build::random_config(w, rng, q);
    } else {
      q = w.home;
    }
    if (!w.solve(tcp, q, w.opts.ik_iterations)) continue;
    // The 2π-equivalent of each joint closest to home (the metric is separable per joint).
    for (std::size_t k = 0; k < w.dof; ++k) {
      const JointInfo* j = nullptr;
      for (const JointInfo& jj : w.joints)
        if (jj.planning == static_cast<int>(k)) j = &jj;
      if (!j || j->type == JointInfo::Type::Prismatic) continue;
      double best = q[k];
      for (int s = -2; s <= 2; ++s) {
        const double v = q[k] + s * kTwoPi;
        if (v < w.lower[k] || v > w.upper[k]) continue;
        if (std::abs(v - w.home[k]) < std::abs(best - w.home[k])) best = v;
      }
      q[k] = best;
    }
    sols.push_back(q);
  }
  std::vector<std::size_t> order(sols.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> dist(sols.size());
  for (std::size_t s = 0; s < sols.size(); ++s) dist[s] = w.distance_to_home(sols[s]);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (dist[a] != dist[b]) return dist[a] < dist[b];
    return sols[a] < sols[b];
  });
  auto checker = make_checker();
  if (attached_shape >= 0 && attached_grasp >= 0) checker->set_attached(attached_shape, attached_grasp);
  const Config* last = nullptr;
  for (std::size_t s : order) {
    // Solutions found twice (to IK tolerance) are checked once.
    if (last) {
      double d = 0;
      for (std::size_t k = 0; k < w.dof; ++k) d = std::max(d, std::abs((*last)[k] - sols[s][k]));
      if (d < 1e-5) continue;
    }
    last = &sols[s];
    if (checker->valid(sols[s])) return sols[s];
  }
  return std::nullopt;
}

namespace world_build {

void random_config(const World::Impl& w, std::mt19937_64& rng, Config& q) {
  for (std::size_t k = 0; k < w.dof; ++k) {
    const double lo = std::max(w.lower[k], -M_PI), hi = std::min(w.upper[k], M_PI);
    q[k] = lo + (hi - lo) * unit(rng);
  }
}

std::optional<Config> any_ik(const World::Impl& w, const Eigen::Isometry3d& target) {
  std::mt19937_64 rng(w.scene.planner.seed);
  Config q = w.home;
  for (int r = 0; r <= w.opts.canonical_restarts; ++r) {
    if (r > 0) random_config(w, rng, q);
    if (w.solve(target, q, w.opts.ik_iterations)) return q;
  }
  return std::nullopt;
}

}  // namespace world_build

}  // namespace rsc
