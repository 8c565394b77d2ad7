// Run-time motion planning of `rsc simulate` (compiler/sim/runner.hpp; paper Sec. V-B;
// docs/simulate.md): the pre-grasp of an object at an Else pose that is not a sample and
// the GRASP primitive there, witnesses blocked only by such objects, and paths planned over
// a seeded roadmap of the static world (compiler/motion/online_planner.hpp).
#include "compiler/sim/runner.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/motion/online_planner.hpp"
#include "compiler/motion/roadmap.hpp"

namespace rsc::sim {

rt::ObserveResult Runner::observe_world() {
  const rt::ContinuousObs obs = observation();
  if (rt_target_ && w_.held < 0) {
    const RuntimeTarget& rt = *rt_target_;
    std::optional<rt::AbstractState> v = ex_.classify(obs, nullptr);
    if (v && v->ee.kind == rt::EeKind::Else && v->loc[static_cast<std::size_t>(rt.object)] == L_ &&
        same_pose(w_.frame[static_cast<std::size_t>(rt.object)], rt.frame) && max_norm(w_.q, rt.q) <= t_.joint_tolerance) {
      v->ee = rt::Ee::at(static_cast<std::uint32_t>(rt.object), static_cast<std::uint32_t>(rt.grasp));
      return ex_.observe_state(*v);
    }
  }
  return ex_.observe_continuous(obs);
}

// World::pregrasp_tcp(p, g) = raise(p) * pose(p) * X_g with X_g shared by every position
// (world.hpp); the same X_g at another object frame, taken from position 0.
Eigen::Isometry3d Runner::pregrasp_tcp_at(const Eigen::Isometry3d& frame, int g) const {
  const double lift = world_.options().pregrasp_lift;
  auto raised = [&](const Eigen::Isometry3d& f) {
    Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
    r.translation() = f.linear() * Eigen::Vector3d(0, 0, lift);
    return r * f;
  };
  return raised(frame) * raised(world_.position_pose(0)).inverse() * world_.pregrasp_tcp(0, g);
}

Eigen::Isometry3d Runner::grasp_tcp_at(int i, const Eigen::Isometry3d& frame, int g) const {
  return frame * world_.position_pose(0).inverse() * world_.grasp_tcp(i, 0, g);
}

// The GRASP primitive at object i's actual pose, as World checks it at the positions of L+
// (World::grasp_ok: pre-grasp clear of the object, the object held there clear, the straight
// TCP line pre-grasp -> grasp followed by IK at approach_step with joint jumps at most
// max_joint_step, free hand and held object lifted by place_lift collision-free) — here
// against the other objects' actual poses as well.
bool Runner::approach_ok(int i, int g, const Config& pre, std::string& why) {
  const WorldOptions& wo = world_.options();
  const int s = world_.object_shape(i);
  const Eigen::Isometry3d f = w_.frame[static_cast<std::size_t>(i)];
  std::vector<std::pair<int, Eigen::Isometry3d>> others;
  for (int j = 0; j < n_; ++j)
    if (j != i && j != w_.held)
      others.emplace_back(world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
  auto with_target = others;
  with_target.emplace_back(s, world_.object_shape_pose(i, f));
  checker_->clear_attached();
  checker_->set_objects(with_target);
  bool ok = checker_->valid(pre);
  if (!ok) why = "the hand at the pre-grasp collides";
  checker_->set_objects(others);
  if (ok) {
    checker_->set_attached(s, g);
    ok = checker_->valid(pre);
    checker_->clear_attached();
    if (!ok) why = "the object held at the pre-grasp collides";
  }
  const Eigen::Isometry3d a = pregrasp_tcp_at(f, g), b = grasp_tcp_at(i, f, g);
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  const double len = (b.translation() - a.translation()).norm();
  const int n = std::max({1, static_cast<int>(std::ceil(len / wo.approach_step)),
                          static_cast<int>(std::ceil(qa.angularDistance(qb) / 0.05))});
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = f.linear() * Eigen::Vector3d(0, 0, wo.place_lift);
  Config q = pre;
  for (int k = 1; k <= n && ok; ++k) {
    const double u = static_cast<double>(k) / n;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = (1 - u) * a.translation() + u * b.translation();
    target.linear() = qa.slerp(u, qb).toRotationMatrix();
    std::optional<Config> next = world_.ik(target, q);
    if (!next) {
      why = "no IK solution along the approach";
      ok = false;
      break;
    }
    if (max_norm(*next, q) > wo.max_joint_step) {
      why = "the approach needs a joint jump";
      ok = false;
      break;
    }
    // Which part of the world a failed check hits: the other objects or the static world.
    auto with_whom = [&](bool attached) {
      checker_->set_objects({});
      if (attached) checker_->set_attached(s, g), checker_->set_attached_offset(lift);
      const bool static_ok = checker_->valid(*next);
      checker_->set_attached_offset(Eigen::Isometry3d::Identity());
      checker_->clear_attached();
      checker_->set_objects(others);
      return std::string(static_ok ? " (with another object)" : " (with a static obstacle or the robot)");
    };
    checker_->clear_attached();
    if (!checker_->valid(*next)) {
      why = "the approach collides" + with_whom(false);
      ok = false;
      break;
    }
    checker_->set_attached(s, g);
    checker_->set_attached_offset(lift);
    ok = checker_->valid(*next);
    checker_->set_attached_offset(Eigen::Isometry3d::Identity());
    checker_->clear_attached();
    if (!ok) why = "the lift with the object collides" + with_whom(true);
    q = *next;
  }
  set_world_objects(-1);
  return ok;
}

std::optional<Config> Runner::runtime_pregrasp(int i, int g, std::string& why) {
  const Eigen::Isometry3d tcp = pregrasp_tcp_at(w_.frame[static_cast<std::size_t>(i)], g);
  std::optional<Config> pre = world_.canonical_ik(tcp);
  if (!pre) {
    why = "no collision-free IK solution for the pre-grasp";
    return std::nullopt;
  }
  if (!approach_ok(i, g, *pre, why)) return std::nullopt;
  return pre;
}

bool Runner::any_off_sample() const {
  for (int j = 0; j < n_; ++j)
    if (j != w_.held && position_of(w_.frame[static_cast<std::size_t>(j)]) < 0) return true;
  return false;
}

std::string Runner::blocked_off_sample(const std::vector<std::vector<double>>& path) {
  const double res = scene_.planner.resolution;
  auto free_with = [&](bool with_off) {
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (int j = 0; j < n_; ++j) {
      if (j == w_.held) continue;
      const Eigen::Isometry3d& f = w_.frame[static_cast<std::size_t>(j)];
      if (!with_off && position_of(f) < 0) continue;
      objs.emplace_back(world_.object_shape(j), world_.object_shape_pose(j, f));
    }
    checker_->set_objects(std::move(objs));
    bool ok = true;
    for (std::size_t k = 0; k + 1 < path.size() && ok; ++k) ok = checker_->motion_valid(path[k].data(), path[k + 1].data(), res);
    if (path.size() == 1) ok = checker_->valid(path.front());
    return ok;
  };
  set_world_objects(-1);
  std::string who;
  if (!free_with(true) && free_with(false)) {
    for (int j = 0; j < n_; ++j)
      if (j != w_.held && position_of(w_.frame[static_cast<std::size_t>(j)]) < 0)
        who += (who.empty() ? "" : ", ") + scene_.objects[static_cast<std::size_t>(j)].name + " at " + where(j);
  }
  set_world_objects(-1);
  return who;
}

// One roadmap per attachment, valid against the static obstacles (paper Alg. 2 line 2; the
// costmap stage's motion space without position obstacles), seeded from the simulation seed
// and the attachment only: every run and every worker thread sees the same roadmap, so
// results do not depend on the run order or -j.
const motion::Roadmap& Runner::online_roadmap() {
  const int shape = w_.held >= 0 ? world_.object_shape(w_.held) : -1;
  const int grasp = w_.held >= 0 ? w_.grasp : -1;
  const auto key = std::pair(shape, grasp);
  if (auto it = roadmaps_.find(key); it != roadmaps_.end()) return it->second;
  Rng seeder;
  seeder.s = opts_.seed ^ (0xA24BAED4963EE407ull * static_cast<std::uint64_t>(scene_.planner.seed + 1)) ^
             (0x9FB21C651E98DF25ull * static_cast<std::uint64_t>((shape + 2) * 1024 + grasp + 2));
  const std::size_t milestones = static_cast<std::size_t>(
      opts_.online_milestones > 0 ? opts_.online_milestones : std::min(scene_.planner.milestones, 1000));
  const motion::RoadmapParams rp = roadmap_params(scene_, milestones, seeder.next(), 1);
  const motion::MotionSpace space = world_motion_space(world_, shape, grasp, 0);
  return roadmaps_.emplace(key, motion::build_roadmap(space, {}, rp)).first->second;
}

bool Runner::plan_and_follow(const Config& target, const std::string& what, const std::string& reason,
                             int target_object, int target_grasp) {
  const motion::Roadmap& rm = online_roadmap();
  set_world_objects(-1);
  if (!checker_->valid(target)) {
    const std::string who = culprit(target.data(), target.data());
    issue(SimIssue::PlanFailed, what + ": " + reason + "; the target configuration itself collides with " + who);
    return false;
  }
  motion::OnlineParams op;
  op.neighbors = scene_.planner.neighbors;
  op.resolution = planner_resolution(scene_);
  op.recheck_resolution = op.resolution / 4;
  CollisionChecker& c = *checker_;
  auto path = motion::plan_online(
      rm, metric_, w_.q, target, [&c](const double* q) { return c.valid(q); },
      [&c](const double* a, const double* b, double step) { return c.motion_valid(a, b, step); }, op);
  if (!path) {
    issue(SimIssue::PlanFailed, what + ": " + reason + "; run-time planning found no collision-free path (" +
                                    std::to_string(rm.num_vertices()) + " milestones)");
    return false;
  }
  PlannedMotion pm;
  pm.action = what;
  pm.reason = reason;
  pm.path = *path;
  for (std::size_t k = 0; k + 1 < path->size(); ++k)
    pm.cost += metric_((*path)[k].data(), (*path)[k + 1].data(), static_cast<std::uint32_t>(world_.dof()));
  for (int j = 0; j < n_; ++j)
    if (j != w_.held)
      pm.objects.emplace_back(j, world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
  if (w_.held >= 0) pm.held_shape = world_.object_shape(w_.held), pm.held_grasp = w_.grasp;
  pm.target_object = target_object;
  pm.target_grasp = target_grasp;
  if (target_object >= 0) pm.target_frame = w_.frame[static_cast<std::size_t>(target_object)];
  ++run_.planned_motions;
  run_.planned.push_back(std::move(pm));
  return follow(*path, what + " [run-time planned: " + reason + "]");
}

}  // namespace rsc::sim
