// Internals of the world model shared by the files of compiler/world (not a public header).
#pragma once

#include <fcl/fcl.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "compiler/world/world.hpp"

namespace rsc {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

/// One piece of collision geometry at a fixed offset in its owner's frame.
struct Part {
  Geometry geom;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  std::string description;  ///< "cylinder r 0.06 l 0.425", "mesh gripper.stl (36 triangles)"
  bool is_mesh = false;
  std::size_t triangles = 0;
  /// A cylinder, capsule or sphere is a radius around a segment along its z axis (the
  /// "core", half length `core_half`): pairs of such parts are tested without FCL when the
  /// segment distance decides (collision.cpp).
  enum class Core : std::uint8_t { None, Cylinder, Capsule } core = Core::None;
  double core_radius = 0, core_half = 0;
};

struct LinkInfo {
  std::string name;
  int parent_joint = -1;  ///< index into World::Impl::joints, -1 for the root
  int body = 0;           ///< rigid body: links joined by fixed (or non-planning) joints share one
  std::vector<Part> parts;
};

struct JointInfo {
  enum class Type : std::uint8_t { Fixed, Revolute, Continuous, Prismatic };
  std::string name;
  Type type = Type::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int planning = -1;  ///< index into the configuration, -1 if not a planning joint
  double lower = 0, upper = 0;
};

/// Object shapes standing at one position: (shape index, shape-centre pose), deduplicated.
struct PlacedShape {
  int shape = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::uint64_t objects = 0;  ///< bit i: object i standing at the position has this placed shape
};

struct World::Impl {
  Scene scene;
  WorldOptions opts;

  // robot
  std::vector<LinkInfo> links;    ///< parents before children
  std::vector<JointInfo> joints;
  int ee_link = -1;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  std::vector<int> chain;         ///< joints from the root to ee_link (root first)
  std::size_t dof = 0;
  Config home, lower, upper, weights;
  std::vector<std::string> link_names;
  /// Link pairs (a < b) checked for self-collision.
  std::vector<std::pair<int, int>> self_pairs;
  /// Links checked against static obstacles (not in the root body).
  std::vector<char> link_vs_static;
  /// Links checked against the held object (not in the hand body).
  std::vector<char> link_vs_attached;

  // world
  std::vector<Part> obstacles;  ///< one per scene obstacle, offset = its world pose
  std::vector<Shape> shapes;
  std::vector<Geometry> shape_geoms;
  std::vector<int> object_shape;
  std::vector<Eigen::Isometry3d> object_shape_pose;  ///< Object::shape_pose
  std::vector<Eigen::Isometry3d> grasp_frame;
  std::vector<Eigen::Vector3d> grasp_approach;
  std::vector<std::vector<char>> grasp_applies;  ///< [object][grasp]
  std::vector<int> grasp_reference;              ///< lowest object a grasp applies to, -1 none

  // positions
  std::vector<Eigen::Isometry3d> positions;
  std::vector<std::vector<PlacedShape>> position_shapes;
  std::uint32_t num_locations = 0;

  // grasps
  std::vector<std::optional<Config>> pregrasp;  ///< [p*G + g]
  std::vector<std::uint8_t> feasible;           ///< [(i*P + p)*G + g]
  std::vector<std::vector<Config>> approach;    ///< [(i*P + p)*G + g]
  Diagnostics grasp_diags;
  /// Damped-least-squares iterations done so far by solve() (the IK work budget of build(),
  /// WorldOptions::max_ik_iterations). Counted, never used to decide a result otherwise.
  mutable std::atomic<std::uint64_t> ik_iterations_spent{0};

  /// Poses of every link in the world at q.
  void link_poses(const double* q, std::vector<Eigen::Isometry3d>& out) const;
  Eigen::Isometry3d fk(const double* q) const;
  Eigen::MatrixXd jacobian(const double* q) const;
  /// Local damped-least-squares solve from q (in place); true if converged.
  bool solve(const Eigen::Isometry3d& target, Config& q, int max_iter) const;
  [[nodiscard]] double distance_to_home(const Config& q) const;
  [[nodiscard]] std::size_t flag_index(int i, std::uint32_t p, int g) const {
    return (static_cast<std::size_t>(i) * positions.size() + p) * scene.grasps.size() + static_cast<std::size_t>(g);
  }
};

using Segment = std::pair<Eigen::Vector3d, Eigen::Vector3d>;

/// Internal checker state (compiler/world/collision.cpp).
struct CollisionChecker::Impl {
  const World::Impl* w = nullptr;
  std::vector<std::vector<fcl::CollisionObjectd>> robot;  ///< [link][part]
  std::vector<fcl::CollisionObjectd> statics;
  std::vector<std::vector<fcl::CollisionObjectd>> positions;  ///< [p][placed shape]
  std::vector<std::vector<std::uint64_t>> position_objects;   ///< [p][placed shape]: objects it stands for
  std::vector<fcl::CollisionObjectd> attached_objs;           ///< one per shape
  std::vector<fcl::CollisionObjectd> sim;
  std::vector<char> active;  ///< [p]
  int attached_shape = -1;
  int attached_grasp = -1;
  /// World-frame displacement applied to the held object (the PLACE lift check).
  Eigen::Isometry3d attached_offset = Eigen::Isometry3d::Identity();
  bool check_positions = true;
  std::uint64_t checks = 0;
  std::vector<Eigen::Isometry3d> poses;
  /// World end points of the core segment of every robot part ([link][part]).
  std::vector<std::vector<Segment>> segs;
  std::uint64_t fast_decisions = 0;

  /// Robot part pair collision, using the core segments when they decide.
  bool parts_hit(std::size_t la, std::size_t ka, std::size_t lb, std::size_t kb);

  /// Moves the robot and the held object to q.
  void update(const double* q);
  /// Collision between the robot/held object and the static world + self at the current
  /// update(); `with_active` adds the active position obstacles and sim objects.
  bool free(bool with_active);
  /// Robot or held object collides with `o`.
  bool robot_hits(const fcl::CollisionObjectd& o, bool include_root);
};

/// Squared distance of segments p1q1, p2q2; `clamped` tells whether each closest point is an
/// end point (Ericson, Real-Time Collision Detection 5.1.9).
double segment_distance2(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                         const Eigen::Vector3d& q2, bool& clamped1, bool& clamped2);
/// Exact collision decision of two cored parts from their world segments: 1 collide, 0 free,
/// -1 undecided (ask FCL).
int core_test(const Part& pa, const Segment& sa, const Part& pb, const Segment& sb);
/// Collision test with an AABB pre-check.
bool collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b);
/// Size limits of one mesh (lang/scene.hpp `limits`; WorldOptions carries the values).
struct MeshLimits {
  std::uintmax_t max_bytes = limits::kMaxMeshBytes;
  std::size_t max_triangles = limits::kMaxMeshTriangles;
  std::size_t max_vertices = limits::kMaxMeshVertices;
  [[nodiscard]] static MeshLimits from(const WorldOptions& o) {
    return {o.max_mesh_bytes, o.max_mesh_triangles, o.max_mesh_vertices};
  }
};
/// Same as below, refusing meshes over `limits` (a resource-limit error, kResourceLimitPrefix,
/// at s.loc: the scene's `mesh:` key, or `robot:` for URDF meshes).
Geometry make_geometry(const Shape& s, Diagnostics& diags, std::size_t* triangles, const MeshLimits& limits);
/// Same as below; a file over limits.max_bytes is refused before assimp reads it, a mesh
/// over the triangle/vertex limits after import. `over_limit` tells which failures were
/// such a refusal. Never throws; a truncated or garbage file is an error, not a crash.
Geometry load_mesh(const std::string& path, const std::array<double, 3>& scale, std::string& error,
                   std::size_t* triangles, const MeshLimits& limits, bool& over_limit);
/// FCL geometry of a scene shape (meshes loaded with assimp); errors go to diags.
Geometry make_geometry(const Shape& s, Diagnostics& diags, std::size_t* triangles = nullptr);
/// A mesh file (STL, OBJ, DAE, ...) as an FCL BVH model, scaled; nullptr on failure.
Geometry load_mesh(const std::string& path, const std::array<double, 3>& scale, std::string& error,
                   std::size_t* triangles);
std::string describe_shape(const Shape& s);

}  // namespace rsc
