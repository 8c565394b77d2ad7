// World::build: robot from URDF (urdfdom), collision geometry, kinematics (Eigen), positions
// L+ and the GRASP/PLACE primitive geometry (paper Sec. IV-B/C; docs/semantics.md "Costmap conditions").
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numeric>
#include <random>

#include "compiler/world/world_impl.hpp"

namespace rsc {

namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kIkTol = 1e-7;

Eigen::Isometry3d from_urdf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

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

/// Collects console_bridge messages (urdfdom's logging) instead of printing them.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  std::vector<std::string> errors;
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
};

/// Uniform double in [0, 1) from a 64-bit engine, identical on every platform.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string resolve_mesh(const std::string& filename, const std::string& urdf_dir) {
  std::string f = filename;
  if (f.rfind("file://", 0) == 0) return f.substr(7);
  if (f.rfind("package://", 0) == 0) {
    // package://<pkg>/<rest>: resolved against the URDF's directory and its ancestors.
    std::string rest = f.substr(10);
    auto slash = rest.find('/');
    rest = slash == std::string::npos ? rest : rest.substr(slash + 1);
    std::filesystem::path dir(urdf_dir);
    for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
      if (std::filesystem::exists(dir / rest)) return (dir / rest).string();
      if (dir == dir.parent_path()) break;
    }
    return (std::filesystem::path(urdf_dir) / rest).string();
  }
  if (!f.empty() && f[0] == '/') return f;
  return (std::filesystem::path(urdf_dir) / f).lexically_normal().string();
}

}  // namespace

// ------------------------------------------------------------------------------------------
// kinematics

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

World::World() : impl_(std::make_unique<Impl>()) {}
World::~World() = default;

const Scene& World::scene() const { return impl_->scene; }
const WorldOptions& World::options() const { return impl_->opts; }
std::size_t World::dof() const { return impl_->dof; }
const Config& World::home() const { return impl_->home; }
const Config& World::lower() const { return impl_->lower; }
const Config& World::upper() const { return impl_->upper; }
bool World::within_limits(const double* q) const {
  for (std::size_t k = 0; k < impl_->dof; ++k)
    if (!(q[k] >= impl_->lower[k] && q[k] <= impl_->upper[k])) return false;
  return true;
}
Eigen::Isometry3d World::fk(const double* q) const { return impl_->fk(q); }
const std::vector<std::string>& World::link_names() const { return impl_->link_names; }
std::vector<Eigen::Isometry3d> World::link_poses(const double* q) const {
  std::vector<Eigen::Isometry3d> out;
  impl_->link_poses(q, out);
  return out;
}
Eigen::MatrixXd World::jacobian(const double* q) const { return impl_->jacobian(q); }

std::optional<Config> World::ik(const Eigen::Isometry3d& tcp, const Config& seed) const {
  const Impl& w = *impl_;
  if (seed.size() != w.dof) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  Config q = seed;
  if (w.solve(tcp, q, w.opts.ik_iterations)) return q;
  std::mt19937_64 rng(w.scene.planner.seed);
  for (int r = 0; r < w.opts.ik_restarts; ++r) {
    for (std::size_t k = 0; k < w.dof; ++k) {
      const double lo = std::max(w.lower[k], -M_PI), hi = std::min(w.upper[k], M_PI);
      q[k] = lo + (hi - lo) * unit(rng);
    }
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
      for (std::size_t k = 0; k < w.dof; ++k) {
        const double lo = std::max(w.lower[k], -M_PI), hi = std::min(w.upper[k], M_PI);
        q[k] = lo + (hi - lo) * unit(rng);
      }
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

// ------------------------------------------------------------------------------------------
// positions, shapes, grasps

std::uint32_t World::num_locations() const { return impl_->num_locations; }
std::uint32_t World::num_positions() const { return static_cast<std::uint32_t>(impl_->positions.size()); }
std::uint32_t World::num_grasps() const { return static_cast<std::uint32_t>(impl_->scene.grasps.size()); }
const Eigen::Isometry3d& World::position_pose(std::uint32_t p) const { return impl_->positions[p]; }
std::string World::position_name(std::uint32_t p) const {
  if (p < impl_->num_locations) return "location `" + impl_->scene.locations[p].name + "`";
  return "Else sample " + std::to_string(p - impl_->num_locations);
}
const std::vector<Shape>& World::shapes() const { return impl_->shapes; }
int World::object_shape(int i) const { return impl_->object_shape[static_cast<std::size_t>(i)]; }
Eigen::Isometry3d World::object_shape_pose(int i, const Eigen::Isometry3d& object_frame) const {
  return object_frame * impl_->object_shape_pose[static_cast<std::size_t>(i)];
}
bool World::shape_grasp_applies(int s, int g) const {
  for (std::size_t i = 0; i < impl_->object_shape.size(); ++i)
    if (impl_->object_shape[i] == s && impl_->grasp_applies[i][static_cast<std::size_t>(g)]) return true;
  return false;
}

Eigen::Isometry3d World::pregrasp_tcp(std::uint32_t p, int g) const {
  const Impl& w = *impl_;
  const auto gi = static_cast<std::size_t>(g);
  const int ref = std::max(w.grasp_reference[gi], 0);
  Eigen::Isometry3d back = Eigen::Isometry3d::Identity();
  back.translation() = -w.scene.grasps[gi].distance * w.grasp_approach[gi];
  Eigen::Isometry3d raise = Eigen::Isometry3d::Identity();
  raise.translation() = w.positions[p].linear() * Eigen::Vector3d(0, 0, w.opts.pregrasp_lift);
  return raise * w.positions[p] * w.object_shape_pose[static_cast<std::size_t>(ref)] * w.grasp_frame[gi] * back;
}

Eigen::Isometry3d World::grasp_tcp(int i, std::uint32_t p, int g) const {
  const Impl& w = *impl_;
  return w.positions[p] * w.object_shape_pose[static_cast<std::size_t>(i)] * w.grasp_frame[static_cast<std::size_t>(g)];
}

const std::optional<Config>& World::pregrasp(std::uint32_t p, int g) const {
  return impl_->pregrasp[static_cast<std::size_t>(p) * impl_->scene.grasps.size() + static_cast<std::size_t>(g)];
}
bool World::grasp_ok(int i, std::uint32_t p, int g) const { return impl_->feasible[impl_->flag_index(i, p, g)] != 0; }
bool World::place_ok(int i, std::uint32_t p, int g) const { return impl_->feasible[impl_->flag_index(i, p, g)] != 0; }
const std::vector<Config>& World::approach_path(int i, std::uint32_t p, int g) const {
  return impl_->approach[impl_->flag_index(i, p, g)];
}
const Diagnostics& World::grasp_diagnostics() const { return impl_->grasp_diags; }

std::unique_ptr<CollisionChecker> World::make_checker() const { return std::make_unique<CollisionChecker>(*this); }

// ------------------------------------------------------------------------------------------
// build

namespace {

/// GRASP/PLACE sweep of (i, p, g) from the canonical pre-grasp (see World::grasp_ok).
bool sweep(const World& world, const World::Impl& w, CollisionChecker& checker, int i, std::uint32_t p, int g,
           std::vector<Config>& path, std::string* why = nullptr) {
  path.clear();
  const std::optional<Config>& pre = world.pregrasp(p, g);
  if (!pre) return false;
  const int s = w.object_shape[static_cast<std::size_t>(i)];
  const Eigen::Isometry3d obj = world.object_shape_pose(i, w.positions[p]);
  // At the pre-grasp the hand must clear the object standing there, and with the object
  // held the pre-place configuration must be free.
  checker.clear_attached();
  checker.set_objects({{s, obj}});
  const bool clear_of_object = checker.valid(*pre);
  if (!clear_of_object && why != nullptr)
    *why = "at the pre-grasp " + checker.describe_collision(pre->data()) + " (a longer approach `distance` clears it)";
  checker.set_objects({});
  if (!clear_of_object) return false;
  checker.set_attached(s, g);
  const bool held_ok = checker.valid(*pre);
  if (!held_ok && why != nullptr) *why = "holding it at the pre-place, " + checker.describe_collision(pre->data());
  checker.clear_attached();
  if (!held_ok) return false;

  const Eigen::Isometry3d a = world.pregrasp_tcp(p, g), b = world.grasp_tcp(i, p, g);
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  const double len = (b.translation() - a.translation()).norm();
  const double ang = qa.angularDistance(qb);
  const int n = std::max({1, static_cast<int>(std::ceil(len / w.opts.approach_step)),
                          static_cast<int>(std::ceil(ang / 0.05))});
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = w.positions[p].linear() * Eigen::Vector3d(0, 0, w.opts.place_lift);
  path.push_back(*pre);
  Config q = *pre;
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = (1 - t) * a.translation() + t * b.translation();
    target.linear() = qa.slerp(t, qb).toRotationMatrix();
    Config next = q;
    char at[96];
    std::snprintf(at, sizeof at, "at step %d of %d of the approach (%.1f cm from the pre-grasp)", k, n, 100 * t * len);
    if (!w.solve(target, next, w.opts.sweep_iterations)) {
      if (why != nullptr) *why = std::string("no IK solution ") + at;
      return false;
    }
    for (std::size_t j = 0; j < w.dof; ++j)
      if (std::abs(next[j] - q[j]) > w.opts.max_joint_step) {
        if (why != nullptr) *why = "joint `" + w.scene.robot.joints[j] + "` jumps by more than " +
                                   std::to_string(w.opts.max_joint_step).substr(0, 4) + " rad " + at + " (a singularity)";
        return false;
      }
    checker.clear_attached();
    if (!checker.valid(next)) {
      if (why != nullptr) *why = "the free hand collides " + std::string(at) + ": " + checker.describe_collision(next.data());
      return false;
    }
    checker.set_attached(s, g);
    checker.set_attached_offset(lift);
    const bool ok = checker.valid(next);
    if (!ok && why != nullptr) *why = "holding it, " + std::string(at) + ": " + checker.describe_collision(next.data());
    checker.set_attached_offset(Eigen::Isometry3d::Identity());
    checker.clear_attached();
    if (!ok) return false;
    path.push_back(next);
    q = next;
  }
  return true;
}

}  // namespace


namespace {

/// Canonical pre-grasps of position p and the primitive flags of every (object, grasp) there.
/// Returns false, with `what` naming the query, when the IK work budget of the build
/// (WorldOptions::max_ik_iterations) is spent before a query; it is checked before every
/// query, so it is exceeded by at most one query's iterations, and deterministically.
bool compute_position(const World& world, World::Impl& w, CollisionChecker& checker, std::uint32_t p,
                      std::string& what) {
  const std::size_t G = w.scene.grasps.size();
  auto spent = [&] { return w.ik_iterations_spent.load(std::memory_order_relaxed) > w.opts.max_ik_iterations; };
  for (std::size_t g = 0; g < G; ++g) {
    auto& slot = w.pregrasp[p * G + g];
    slot.reset();
    if (w.grasp_reference[g] < 0) continue;
    if (spent()) {
      what = "the pre-grasp of " + world.position_name(p) + " with grasp `" + w.scene.grasps[g].name + "`";
      return false;
    }
    slot = world.canonical_ik(world.pregrasp_tcp(p, static_cast<int>(g)));
  }
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    for (std::size_t g = 0; g < G; ++g) {
      const std::size_t f = w.flag_index(static_cast<int>(i), p, static_cast<int>(g));
      w.feasible[f] = 0;
      w.approach[f].clear();
      if (!w.grasp_applies[i][g]) continue;
      if (spent()) {
        what = "the GRASP/PLACE approach of object `" + w.scene.objects[i].name + "` at " + world.position_name(p) +
               " with grasp `" + w.scene.grasps[g].name + "`";
        return false;
      }
      std::vector<Config> path;
      if (sweep(world, w, checker, static_cast<int>(i), p, static_cast<int>(g), path)) {
        w.feasible[f] = 1;
        w.approach[f] = std::move(path);
      }
    }
  }
  return true;
}

/// The error of an exhausted IK work budget (compute_position returned false).
void ik_budget_error(const World::Impl& w, const SrcLoc& where, const std::string& what, Diagnostics& diags) {
  diags.limit_error(where,
              "inverse kinematics used more than " +
                  std::to_string(w.opts.max_ik_iterations) + " solver iterations; stopped before " + what,
              "the IK work grows with (locations + Else draws) x grasps x objects; use fewer locations, grasps or "
              "Else samples");
}

/// Every object could be grasped and placed at p with some grasp.
bool every_object_graspable(const World::Impl& w, std::uint32_t p) {
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    bool any = false;
    for (std::size_t g = 0; g < w.scene.grasps.size() && !any; ++g)
      any = w.feasible[w.flag_index(static_cast<int>(i), p, static_cast<int>(g))] != 0;
    if (!any) return false;
  }
  return true;
}

/// An object of shape s standing at `frame` (lifted) is clear of every static obstacle.
bool clear_of_statics(const World::Impl& w, std::size_t object, const Eigen::Isometry3d& frame) {
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = frame.linear() * Eigen::Vector3d(0, 0, w.opts.place_lift);
  const Eigen::Isometry3d pose = lift * frame * w.object_shape_pose[object];
  fcl::CollisionObjectd o(w.shape_geoms[static_cast<std::size_t>(w.object_shape[object])], pose);
  o.computeAABB();
  for (const Part& ob : w.obstacles) {
    fcl::CollisionObjectd s(ob.geom, ob.offset);
    s.computeAABB();
    if (collide(o, s)) return false;
  }
  return true;
}

void resize_grasp_tables(World::Impl& w) {
  const std::size_t P = w.positions.size(), G = w.scene.grasps.size(), n = w.scene.objects.size();
  w.pregrasp.resize(P * G);
  // feasible/approach are indexed with P: rebuild them keeping the values of earlier positions.
  std::vector<std::uint8_t> f(n * P * G, 0);
  std::vector<std::vector<Config>> a(n * P * G);
  const std::size_t oldP = G == 0 || n == 0 ? 0 : w.feasible.size() / (n * G);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t p = 0; p < std::min(oldP, P); ++p)
      for (std::size_t g = 0; g < G; ++g) {
        f[(i * P + p) * G + g] = w.feasible[(i * oldP + p) * G + g];
        a[(i * P + p) * G + g] = std::move(w.approach[(i * oldP + p) * G + g]);
      }
  w.feasible = std::move(f);
  w.approach = std::move(a);
}

void update_position_shapes(World::Impl& w) {
  w.position_shapes.assign(w.positions.size(), {});
  for (std::size_t p = 0; p < w.positions.size(); ++p) {
    auto& list = w.position_shapes[p];
    for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
      PlacedShape ps{w.object_shape[i], w.positions[p] * w.object_shape_pose[i], std::uint64_t{1} << (i % 64)};
      bool dup = false;
      for (PlacedShape& o : list)
        if (!dup && o.shape == ps.shape && o.pose.isApprox(ps.pose, 1e-12)) {
          dup = true;
          o.objects |= ps.objects;
        }
      if (!dup) list.push_back(ps);
    }
  }
}

}  // namespace

std::unique_ptr<World> World::build(const Scene& scene, Diagnostics& diags, const WorldOptions& opts) {
  std::unique_ptr<World> world(new World());
  Impl& w = *world->impl_;
  w.scene = scene;
  w.opts = opts;
  const SrcLoc& rloc = scene.robot.loc;
  const std::size_t errors_before = diags.error_count();

  const MeshLimits mesh_limits = MeshLimits::from(opts);
  {
    // The URDF is parsed in memory as a whole: refuse a huge one first.
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(scene.robot.urdf, ec);
    if (!ec && size > opts.max_urdf_bytes) {
      diags.limit_error(rloc,
                  "URDF `" + scene.robot.urdf + "` is too large (" +
                      std::to_string(size) + " bytes; the limit is " + std::to_string(opts.max_urdf_bytes) + ")",
                  "a URDF is a short XML file that references its meshes; check that this is the right file");
      return nullptr;
    }
  }
  urdf::ModelInterfaceSharedPtr model;
  {
    CaptureLog capture;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDFFile(scene.robot.urdf);
    } catch (const std::exception& e) {
      capture.errors.emplace_back(e.what());
      model.reset();
    }
    console_bridge::useOutputHandler(previous);
    if (!model || !model->getRoot()) {
      diags.error(rloc, "cannot load URDF `" + scene.robot.urdf + "`" + (capture.errors.empty() ? "" : ": " + capture.errors.front()));
      return nullptr;
    }
  }
  const std::string urdf_dir = std::filesystem::path(scene.robot.urdf).parent_path().string();

  // Links depth-first from the root, children ordered by name.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent_joint) {
    const int li = static_cast<int>(w.links.size());
    LinkInfo info;
    info.name = link.name;
    info.parent_joint = parent_joint;
    for (const urdf::CollisionSharedPtr& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      Part part;
      part.offset = from_urdf(c->origin);
      Shape shape;
      shape.loc = rloc;
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE:
          shape.kind = Shape::Kind::Sphere;
          shape.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          break;
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          shape.kind = Shape::Kind::Box;
          shape.size = {b.dim.x, b.dim.y, b.dim.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.kind = Shape::Kind::Cylinder;
          shape.radius = cy.radius;
          shape.length = cy.length;
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
          shape.kind = Shape::Kind::Mesh;
          shape.mesh = resolve_mesh(m.filename, urdf_dir);
          shape.scale = {m.scale.x, m.scale.y, m.scale.z};
          break;
        }
        default:
          continue;
      }
      part.geom = make_geometry(shape, diags, &part.triangles, mesh_limits);
      if (!part.geom) continue;
      if (shape.kind == Shape::Kind::Cylinder || shape.kind == Shape::Kind::Sphere) {
        part.core = shape.kind == Shape::Kind::Cylinder ? Part::Core::Cylinder : Part::Core::Capsule;
        part.core_radius = shape.radius;
        part.core_half = shape.kind == Shape::Kind::Cylinder ? shape.length / 2 : 0.0;
      }
      part.is_mesh = shape.kind == Shape::Kind::Mesh;
      part.description = describe_shape(shape);
      if (part.is_mesh) part.description += " (" + std::to_string(part.triangles) + " triangles)";
      info.parts.push_back(std::move(part));
    }
    w.links.push_back(std::move(info));
    std::vector<urdf::JointSharedPtr> kids = link.child_joints;
    std::sort(kids.begin(), kids.end(),
              [](const urdf::JointSharedPtr& a, const urdf::JointSharedPtr& b) { return a->child_link_name < b->child_link_name; });
    for (const urdf::JointSharedPtr& j : kids) {
      urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
      if (!child) continue;
      JointInfo ji;
      ji.name = j->name;
      ji.parent_link = li;
      ji.origin = from_urdf(j->parent_to_joint_origin_transform);
      ji.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      if (ji.axis.norm() > 0) ji.axis.normalize();
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
          ji.type = JointInfo::Type::Revolute;
          break;
        case urdf::Joint::CONTINUOUS:
          ji.type = JointInfo::Type::Continuous;
          break;
        case urdf::Joint::PRISMATIC:
          ji.type = JointInfo::Type::Prismatic;
          break;
        default:
          ji.type = JointInfo::Type::Fixed;  // fixed; floating/planar joints are held at 0
          break;
      }
      if (ji.type == JointInfo::Type::Continuous || !j->limits) {
        ji.lower = -kTwoPi;
        ji.upper = kTwoPi;
      } else {
        ji.lower = j->limits->lower;
        ji.upper = j->limits->upper;
      }
      const int jidx = static_cast<int>(w.joints.size());
      w.joints.push_back(ji);
      w.joints.back().child_link = static_cast<int>(w.links.size());
      visit(*child, jidx);
    }
  };
  visit(*model->getRoot(), -1);
  for (const LinkInfo& l : w.links) w.link_names.push_back(l.name);

  auto link_index = [&](const std::string& name) {
    for (std::size_t l = 0; l < w.links.size(); ++l)
      if (w.links[l].name == name) return static_cast<int>(l);
    return -1;
  };

  // Planning joints.
  w.dof = scene.robot.joints.size();
  w.lower.assign(w.dof, 0);
  w.upper.assign(w.dof, 0);
  std::vector<std::string> joint_names;
  for (const JointInfo& j : w.joints) joint_names.push_back(j.name);
  for (std::size_t k = 0; k < w.dof; ++k) {
    const std::string& name = scene.robot.joints[k];
    auto it = std::find(joint_names.begin(), joint_names.end(), name);
    if (it == joint_names.end()) {
      diags.error(rloc, "joint `" + name + "` is not in URDF `" + scene.robot.urdf + "`", did_you_mean(name, joint_names));
      continue;
    }
    JointInfo& j = w.joints[static_cast<std::size_t>(it - joint_names.begin())];
    if (j.type == JointInfo::Type::Fixed) {
      diags.error(rloc, "joint `" + name + "` is not movable (fixed, floating or planar)");
      continue;
    }
    if (j.planning >= 0) {
      diags.error(rloc, "joint `" + name + "` is listed twice");
      continue;
    }
    j.planning = static_cast<int>(k);
    w.lower[k] = j.lower;
    w.upper[k] = j.upper;
  }
  w.ee_link = link_index(scene.robot.ee_link);
  if (w.ee_link < 0) diags.error(rloc, "link `" + scene.robot.ee_link + "` is not in URDF `" + scene.robot.urdf + "`",
                                 did_you_mean(scene.robot.ee_link, w.link_names));
  if (diags.error_count() > errors_before) return nullptr;
  for (int l = w.ee_link; w.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int j = w.links[static_cast<std::size_t>(l)].parent_joint;
    w.chain.push_back(j);
    l = w.joints[static_cast<std::size_t>(j)].parent_link;
  }
  std::reverse(w.chain.begin(), w.chain.end());
  w.base = to_iso(scene.robot.base);
  w.tcp = to_iso(scene.robot.tcp);
  w.home = scene.robot.home;
  if (w.home.size() != w.dof) {
    diags.error(rloc, "home has " + std::to_string(w.home.size()) + " values for " + std::to_string(w.dof) + " joints");
    return nullptr;
  }
  for (std::size_t k = 0; k < w.dof; ++k)
    if (w.home[k] < w.lower[k] || w.home[k] > w.upper[k])
      diags.error(rloc, "home value " + std::to_string(w.home[k]) + " of joint `" + scene.robot.joints[k] +
                            "` is outside its limits [" + std::to_string(w.lower[k]) + ", " + std::to_string(w.upper[k]) + "]");
  w.weights = scene.costs.joint_weights.size() == w.dof ? scene.costs.joint_weights : Config(w.dof, 1.0);

  // Rigid bodies: links joined by non-planning joints move together.
  for (std::size_t l = 0; l < w.links.size(); ++l) {
    const int pj = w.links[l].parent_joint;
    w.links[l].body = (pj >= 0 && w.joints[static_cast<std::size_t>(pj)].planning < 0)
                          ? w.links[static_cast<std::size_t>(w.joints[static_cast<std::size_t>(pj)].parent_link)].body
                          : static_cast<int>(l);
  }
  std::vector<std::pair<int, int>> adjacent;
  for (const JointInfo& j : w.joints)
    if (j.planning >= 0) {
      const int a = w.links[static_cast<std::size_t>(j.parent_link)].body, b = w.links[static_cast<std::size_t>(j.child_link)].body;
      adjacent.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::vector<std::pair<int, int>> allowed;
  for (const auto& [a, b] : scene.robot.allowed_collisions) {
    const int la = link_index(a), lb = link_index(b);
    if (la < 0 || lb < 0) {
      diags.warning(rloc, "allowed collision pair names a link not in the URDF: `" + (la < 0 ? a : b) + "`",
                    did_you_mean(la < 0 ? a : b, w.link_names));
      continue;
    }
    allowed.emplace_back(std::min(la, lb), std::max(la, lb));
  }
  const int root_body = w.links[0].body;
  const int hand_body = w.links[static_cast<std::size_t>(w.ee_link)].body;
  for (std::size_t a = 0; a < w.links.size(); ++a) {
    for (std::size_t b = a + 1; b < w.links.size(); ++b) {
      const LinkInfo& la = w.links[a];
      const LinkInfo& lb = w.links[b];
      if (la.parts.empty() || lb.parts.empty() || la.body == lb.body) continue;
      const std::pair<int, int> bodies(std::min(la.body, lb.body), std::max(la.body, lb.body));
      if (std::find(adjacent.begin(), adjacent.end(), bodies) != adjacent.end()) continue;
      const std::pair<int, int> pair(static_cast<int>(a), static_cast<int>(b));
      if (std::find(allowed.begin(), allowed.end(), pair) != allowed.end()) continue;
      w.self_pairs.push_back(pair);
    }
  }
  for (const LinkInfo& l : w.links) {
    w.link_vs_static.push_back(l.body != root_body ? 1 : 0);
    w.link_vs_attached.push_back(l.body != hand_body ? 1 : 0);
  }

  // Static obstacles.
  for (const Obstacle& ob : scene.world) {
    Part part;
    part.geom = make_geometry(ob.shape, diags, &part.triangles, mesh_limits);
    part.offset = to_iso(ob.pose);
    part.is_mesh = ob.shape.kind == Shape::Kind::Mesh;
    part.description = ob.name + ": " + describe_shape(ob.shape);
    if (part.is_mesh) part.description += " (" + std::to_string(part.triangles) + " triangles)";
    w.obstacles.push_back(std::move(part));
  }
  // Object shapes, grasps.
  for (const Object& o : scene.objects) {
    auto it = std::find(w.shapes.begin(), w.shapes.end(), o.shape);
    if (it == w.shapes.end()) {
      w.shapes.push_back(o.shape);
      w.shape_geoms.push_back(make_geometry(o.shape, diags, nullptr, mesh_limits));
      it = w.shapes.end() - 1;
    }
    w.object_shape.push_back(static_cast<int>(it - w.shapes.begin()));
    w.object_shape_pose.push_back(to_iso(o.shape_pose));
  }
  if (diags.error_count() > errors_before) return nullptr;
  for (const Grasp& g : scene.grasps) {
    w.grasp_frame.push_back(to_iso(g.frame));
    Eigen::Vector3d a(g.approach[0], g.approach[1], g.approach[2]);
    w.grasp_approach.push_back(a.norm() > 0 ? a.normalized() : Eigen::Vector3d::UnitZ());
  }
  w.grasp_applies.assign(scene.objects.size(), std::vector<char>(scene.grasps.size(), 0));
  w.grasp_reference.assign(scene.grasps.size(), -1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    for (int g : scene.grasps_for(static_cast<int>(i))) {
      w.grasp_applies[i][static_cast<std::size_t>(g)] = 1;
      if (w.grasp_reference[static_cast<std::size_t>(g)] < 0) w.grasp_reference[static_cast<std::size_t>(g)] = static_cast<int>(i);
    }

  // The robot's root body never moves: a collision with a static obstacle there is constant.
  {
    std::vector<Eigen::Isometry3d> poses;
    w.link_poses(w.home.data(), poses);
    for (std::size_t l = 0; l < w.links.size(); ++l) {
      if (w.link_vs_static[l]) continue;
      for (const Part& part : w.links[l].parts) {
        fcl::CollisionObjectd a(part.geom, poses[l] * part.offset);
        a.computeAABB();
        for (std::size_t o = 0; o < w.obstacles.size(); ++o) {
          fcl::CollisionObjectd b(w.obstacles[o].geom, w.obstacles[o].offset);
          b.computeAABB();
          if (collide(a, b))
            diags.warning(scene.world[o].loc, "robot base link `" + w.links[l].name + "` collides with obstacle `" +
                                                  scene.world[o].name + "`; that contact is ignored");
        }
      }
    }
  }

  // A home configuration in collision makes every motion from it impossible: say why.
  {
    std::vector<Eigen::Isometry3d> poses;
    w.link_poses(w.home.data(), poses);
    auto object = [&](std::size_t l, const Part& part) {
      fcl::CollisionObjectd o(part.geom, poses[l] * part.offset);
      o.computeAABB();
      return o;
    };
    std::vector<std::string> hits;
    for (const auto& [a, b] : w.self_pairs)
      for (const Part& pa : w.links[static_cast<std::size_t>(a)].parts)
        for (const Part& pb : w.links[static_cast<std::size_t>(b)].parts)
          if (collide(object(static_cast<std::size_t>(a), pa), object(static_cast<std::size_t>(b), pb)))
            hits.push_back("`" + w.links[static_cast<std::size_t>(a)].name + "` with `" + w.links[static_cast<std::size_t>(b)].name + "`");
    for (std::size_t l = 0; l < w.links.size(); ++l) {
      if (!w.link_vs_static[l]) continue;
      for (const Part& part : w.links[l].parts)
        for (std::size_t o = 0; o < w.obstacles.size(); ++o) {
          fcl::CollisionObjectd b(w.obstacles[o].geom, w.obstacles[o].offset);
          b.computeAABB();
          if (collide(object(l, part), b)) hits.push_back("`" + w.links[l].name + "` with obstacle `" + scene.world[o].name + "`");
        }
    }
    if (!hits.empty()) {
      std::string list;
      for (std::size_t k = 0; k < hits.size(); ++k) list += (k ? ", " : "") + hits[k];
      diags.warning(rloc, "the home configuration is in collision: " + list,
                    "links that always overlap can be listed in `allowed_collisions`");
    }
  }

  // Positions: the locations, then the Else samples.
  for (const Location& l : scene.locations) w.positions.push_back(to_iso(l.pose));
  w.num_locations = static_cast<std::uint32_t>(w.positions.size());
  update_position_shapes(w);
  resize_grasp_tables(w);
  if (!opts.compute_grasps) return world;

  {
    auto checker = world->make_checker();
    for (std::uint32_t p = 0; p < w.num_locations; ++p) {
      std::string what;
      if (!compute_position(*world, w, *checker, p, what)) {
        ik_budget_error(w, scene.locations[p].loc, what, diags);
        return nullptr;
      }
    }
  }
  // Diagnostics for the locations of interest.
  const std::size_t G = scene.grasps.size();
  for (std::uint32_t p = 0; p < w.num_locations; ++p) {
    const Location& loc = scene.locations[p];
    bool any = false;
    for (std::size_t g = 0; g < G; ++g) {
      if (w.grasp_reference[g] < 0) continue;
      if (!w.pregrasp[p * G + g]) {
        // Out of reach, or reachable only in collision: say which.
        // Any IK solution, from the same seeds as canonical_ik.
        std::optional<Config> sol;
        {
          std::mt19937_64 rng(scene.planner.seed);
          Config q = w.home;
          for (int r = 0; r <= w.opts.canonical_restarts && !sol; ++r) {
            if (r > 0)
              for (std::size_t k = 0; k < w.dof; ++k) {
                const double lo = std::max(w.lower[k], -M_PI), hi = std::min(w.upper[k], M_PI);
                q[k] = lo + (hi - lo) * unit(rng);
              }
            if (w.solve(world->pregrasp_tcp(p, static_cast<int>(g)), q, w.opts.ik_iterations)) sol = q;
          }
        }
        std::string why = "the IK solver finds no solution for its pre-grasp within the joint limits (out of reach)";
        if (sol) {
          auto ck = world->make_checker();
          why = "every IK solution of its pre-grasp is in collision, e.g. " + ck->describe_collision(sol->data());
        }
        w.grasp_diags.warning(loc.loc, "location `" + loc.name + "` is unreachable with grasp `" + scene.grasps[g].name +
                                           "`: " + why);
        continue;
      }
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (!w.grasp_applies[i][g]) continue;
        if (w.feasible[w.flag_index(static_cast<int>(i), p, static_cast<int>(g))]) {
          any = true;
        } else {
          auto ck = world->make_checker();
          std::vector<Config> unused;
          std::string why;
          sweep(*world, w, *ck, static_cast<int>(i), p, static_cast<int>(g), unused, &why);
          w.grasp_diags.warning(loc.loc, "location `" + loc.name + "` is unreachable with grasp `" + scene.grasps[g].name +
                                             "` for object `" + scene.objects[i].name + "`" +
                                             (why.empty() ? std::string() : ": " + why));
        }
      }
    }
    if (!any) w.grasp_diags.warning(loc.loc, "location `" + loc.name + "` is unreachable: no object can be grasped or placed there");
  }

  // Else samples (paper Alg. 1 line 4): uniform on the region, seeded; kept when far enough
  // from every location and earlier sample, clear of static obstacles for every object, and
  // every object can be grasped and placed there with some grasp.
  if (scene.else_region) {
    const ElseRegion& er = *scene.else_region;
    const Eigen::Isometry3d centre = to_iso(er.pose);
    std::mt19937_64 rng(scene.planner.seed ^ 0x9e3779b97f4a7c15ull);
    int kept = 0, draws = 0;
    auto checker = world->make_checker();
    // A sample is kept only if no pre-grasp (= pre-place) configuration at it, with the hand
    // free or holding any object its grasp applies to, collides with an object standing at
    // another position, and no other position's such configuration collides with an object
    // standing at it. Otherwise the hand "somewhere else" (docs/semantics.md: every pre-grasp
    // configuration) could only leave under the condition that another Else sample is
    // empty, which never holds once two objects are in Else.
    auto blocks_other_positions = [&](std::uint32_t p) {
      update_position_shapes(w);
      auto ck = world->make_checker();
      std::vector<std::uint32_t> others;
      for (std::uint32_t q = 0; q < w.positions.size(); ++q)
        if (q != p) others.push_back(q);
      const std::vector<std::uint32_t> only_p{p};
      auto collides = [&](std::uint32_t at, int g, const std::vector<std::uint32_t>& candidates) {
        const auto& cfg = w.pregrasp[at * G + static_cast<std::size_t>(g)];
        if (!cfg) return false;
        ck->clear_attached();
        if (!ck->colliding_positions(cfg->data(), candidates).empty()) return true;
        for (int sh = 0; sh < static_cast<int>(w.shapes.size()); ++sh) {
          if (!world->shape_grasp_applies(sh, g)) continue;
          ck->set_attached(sh, g);
          if (!ck->colliding_positions(cfg->data(), candidates).empty()) return true;
        }
        return false;
      };
      for (int g = 0; g < static_cast<int>(G); ++g) {
        if (collides(p, g, others)) return true;
        for (std::uint32_t q : others)
          if (collides(q, g, only_p)) return true;
      }
      // The same for the GRASP/PLACE sweeps (free hand, and holding the object lifted off its
      // support): an object in Else never stands in the way of a primitive elsewhere, and no
      // primitive at the sample meets an object elsewhere (Costmap::primitive_hits; every
      // third waypoint, about 1.5 cm apart: the motion stage checks them all).
      auto sweep_collides = [&](std::uint32_t at, const std::vector<std::uint32_t>& candidates) {
        Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
        lift.translation() = w.positions[at].linear() * Eigen::Vector3d(0, 0, w.opts.place_lift);
        for (std::size_t i = 0; i < scene.objects.size(); ++i)
          for (int g = 0; g < static_cast<int>(G); ++g) {
            const auto& path = w.approach[w.flag_index(static_cast<int>(i), at, g)];
            for (std::size_t k = 0; k < path.size(); k += (k + 3 < path.size() ? 3 : 1)) {
              ck->clear_attached();
              if (!ck->colliding_positions(path[k].data(), candidates).empty()) return true;
              ck->set_attached(w.object_shape[i], g);
              ck->set_attached_offset(lift);
              const bool hit = !ck->colliding_positions(path[k].data(), candidates).empty();
              ck->set_attached_offset(Eigen::Isometry3d::Identity());
              if (hit) return true;
            }
          }
        return false;
      };
      if (sweep_collides(p, others)) return true;
      for (std::uint32_t q : others)
        if (sweep_collides(q, only_p)) return true;
      return false;
    };
    while (kept < er.samples && draws < opts.else_max_draws) {
      ++draws;
      const double u = (unit(rng) - 0.5) * er.size[0], v = (unit(rng) - 0.5) * er.size[1];
      Eigen::Isometry3d pose = centre;
      pose.translation() += centre.linear() * Eigen::Vector3d(u, v, 0);
      bool excluded = false;
      for (const std::array<double, 3>& x : opts.else_excluded)
        excluded = excluded || (pose.translation() - Eigen::Vector3d(x[0], x[1], x[2])).norm() < 1e-9;
      if (excluded) continue;
      bool far = true;
      for (const Eigen::Isometry3d& other : w.positions)
        far = far && (other.translation() - pose.translation()).norm() >= er.min_separation;
      if (!far) continue;
      bool clear = true;
      for (std::size_t i = 0; i < scene.objects.size() && clear; ++i) clear = clear_of_statics(w, i, pose);
      if (!clear) continue;
      w.positions.push_back(pose);
      resize_grasp_tables(w);
      const auto p = static_cast<std::uint32_t>(w.positions.size() - 1);
      // The checker was made for fewer positions; only static geometry is used here.
      std::string what;
      if (!compute_position(*world, w, *checker, p, what)) {
        ik_budget_error(w, er.loc, what, diags);
        return nullptr;
      }
      if (every_object_graspable(w, p) && !blocks_other_positions(p)) {
        ++kept;
      } else {
        w.positions.pop_back();
        resize_grasp_tables(w);
      }
    }
    if (kept < er.samples)
      w.grasp_diags.warning(er.loc, "only " + std::to_string(kept) + " of " + std::to_string(er.samples) +
                                        " Else samples could be placed (" + std::to_string(draws) + " draws)",
                            "make the Else region larger, reachable, or lower `min_separation`");
    update_position_shapes(w);
  }
  return world;
}

}  // namespace rsc
