// World::build and the world model's accessors. build() runs the steps of build_steps.hpp in
// order: the robot from its URDF (robot_model.cpp), the scene's geometry (scene_geometry.cpp),
// the locations with their grasp geometry (grasps.cpp), the Else samples (else_sampling.cpp);
// kinematics.cpp holds FK/IK (paper Sec. IV-B/C; docs/semantics.md "Costmap conditions").
#include <algorithm>

#include "compiler/world/build_steps.hpp"

namespace rsc {

World::World() : impl_(std::make_unique<Impl>()) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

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
double World::gripper_reach() const {
  const Impl& w = *impl_;
  if (w.ee_link < 0) return 0;
  std::vector<Eigen::Isometry3d> poses;
  w.link_poses(w.home.data(), poses);
  const Eigen::Isometry3d to_tcp = (poses[static_cast<std::size_t>(w.ee_link)] * w.tcp).inverse();
  const int body = w.links[static_cast<std::size_t>(w.ee_link)].body;
  double reach = 0;
  for (std::size_t l = 0; l < w.links.size(); ++l) {
    if (w.links[l].body != body) continue;
    for (const Part& part : w.links[l].parts) {
      if (!part.geom) continue;
      const fcl::AABBd& box = part.geom->aabb_local;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1) ? box.max_.x() : box.min_.x(), (c & 2) ? box.max_.y() : box.min_.y(),
                                     (c & 4) ? box.max_.z() : box.min_.z());
        reach = std::max(reach, (to_tcp * poses[l] * part.offset * corner).z());
      }
    }
  }
  return reach;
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
bool World::grasp_applies(int i, int g) const {
  return impl_->grasp_applies[static_cast<std::size_t>(i)][static_cast<std::size_t>(g)] != 0;
}
bool World::shape_grasp_applies(int s, int g) const {
  for (std::size_t i = 0; i < impl_->object_shape.size(); ++i)
    if (impl_->object_shape[i] == s && grasp_applies(static_cast<int>(i), g)) return true;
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

std::optional<World> World::build(const Scene& scene, Diagnostics& diags, const WorldOptions& opts) {
  namespace step = world_build;
  std::optional<World> world(World{});
  Impl& w = *world->impl_;
  w.scene = scene;
  w.opts = opts;
  const std::size_t errors_before = diags.error_count();
  const MeshLimits mesh_limits = MeshLimits::from(opts);

  // The robot.
  if (!step::read_urdf(w, diags, mesh_limits)) return std::nullopt;
  if (!step::planning_joints(w, diags, errors_before)) return std::nullopt;
  step::collision_pairs(w, diags);
  // The scene's obstacles, object shapes and grasps.
  step::scene_geometry(w, diags, mesh_limits);
  if (diags.error_count() > errors_before) return std::nullopt;
  step::check_home(w, diags);

  // Positions: the locations, then the Else samples, with their grasp geometry.
  step::place_locations(w);
  if (!opts.compute_grasps) return world;
  if (!step::location_grasps(*world, w, diags)) return std::nullopt;
  step::explain_unreachable(*world, w);
  if (!step::sample_else(*world, w, diags)) return std::nullopt;
  return world;
}

}  // namespace rsc
