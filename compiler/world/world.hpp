// The world model (docs/semantics.md pipeline "Scene ─▶ World"; paper Sec. IV-C): the robot from its
// URDF (urdfdom) with FCL collision geometry (meshes through assimp), forward and inverse
// kinematics (Eigen), the static obstacles, the movable objects' shapes, the positions L+
// (locations of interest, then sampled Else positions), and the GRASP/PLACE primitive
// geometry per (object, position, grasp).
//
// Consumes: a resolved Scene (lang/scene.hpp). Produces: World (read-only after build, safe
// to share between threads) and CollisionChecker (one per thread). The motion stage copies
// the grasp geometry into its Costmap (compute_grasps in compiler/motion/motion.hpp).
//
// Conventions (docs: see the comment of each declaration):
// * Joint configurations are the scene's planning joints in scene order (Config, size dof()).
// * The TCP is  T_world(ee_link) * scene.robot.tcp.
// * An object's frame is its bottom centre (lang/scene.hpp); its shape centre is
//   object frame * Object::shape_pose. A grasp frame is the TCP pose relative to the shape
//   centre, so a held object's shape centre is  TCP * grasp.frame^-1.
// * Position p of L+: position_pose(p) is the pose of an object's frame standing there.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "compiler/world/config.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"

namespace rsc {

/// Tuning of World::build. The defaults are what `rsc compile` uses.
struct WorldOptions {
  double approach_step = 0.005;  ///< m between IK checks along a GRASP/PLACE approach
  double max_joint_step = 0.25;  ///< rad: largest joint change allowed between two approach steps
  double place_lift = 0.002;     ///< m: a placed object is checked lifted by this along the surface normal
  double pregrasp_lift = 0.01;   ///< m: pre-grasps are raised by this along the surface normal too, so
                                 ///< that an object held there clears its support (side grasps)
  int ik_restarts = 24;          ///< deterministic random restarts of one ik() query
  int canonical_restarts = 64;   ///< restarts of canonical_ik() (solutions collected over all)
  int else_max_draws = 400;      ///< Else region samples drawn at most
  /// Else sample draws to skip (world positions of an object frame, matched to 1e-9 m):
  /// samples the motion stage found to be traps (compile_in_memory; docs/architecture.md
  /// "Else samples"). The draws still count, so the other samples stay where they were.
  std::vector<std::array<double, 3>> else_excluded;
  bool compute_grasps = true;    ///< false: skip pre-grasp/primitive/Else computation (`rsc check`)
  // Resource limits (lang/scene.hpp `limits`, docs/rscene.md "Limits"); exceeding one is an
  // error whose message starts with kResourceLimitPrefix. Tests lower them.
  std::uintmax_t max_urdf_bytes = limits::kMaxUrdfBytes;      ///< URDF file size
  std::uintmax_t max_mesh_bytes = limits::kMaxMeshBytes;      ///< one mesh file (scene or URDF)
  std::size_t max_mesh_triangles = limits::kMaxMeshTriangles; ///< one mesh after import
  std::size_t max_mesh_vertices = limits::kMaxMeshVertices;   ///< one mesh after import
  /// Damped-least-squares iterations that build() may spend on IK in total (pre-grasps,
  /// GRASP/PLACE sweeps, Else sampling): deterministic, so results never depend on time.
  std::uint64_t max_ik_iterations = limits::kMaxIkIterations;
  int ik_iterations = 200;       ///< iterations of one damped-least-squares solve (ik, canonical_ik)
  int sweep_iterations = 100;    ///< iterations per step of a GRASP/PLACE approach sweep
};

class CollisionChecker;

/// The Else sample draws a table was compiled without (WorldOptions::else_excluded, kept in
/// the table parameter kElseExcludedParameter by compile_in_memory): "x,y,z;x,y,z" with
/// round-trip precision. `decode` returns nullopt on malformed text.
[[nodiscard]] std::string encode_else_excluded(const std::vector<std::array<double, 3>>& xs);
[[nodiscard]] std::optional<std::vector<std::array<double, 3>>> decode_else_excluded(const std::string& text);
/// Name of the table parameter that holds them.
inline constexpr std::string_view kElseExcludedParameter = "else_excluded";

/// The robot, the static world and the positions L+. Immutable after build().
class World {
 public:
  /// Loads the URDF (chain root → robot.ee_link; planning joints = scene joints; other movable
  /// joints fixed at 0), the collision geometry of every link, the static obstacles and the
  /// object shapes; then (unless opts.compute_grasps is false) computes the canonical
  /// pre-grasp configurations, GRASP/PLACE feasibility and samples the Else positions.
  /// Errors (unreadable URDF or mesh, unknown link/joint, home outside limits; a URDF or mesh
  /// over the size limits of `opts`; the IK work budget opts.max_ik_iterations spent) go to
  /// `diags` and give nullopt; warnings (home in collision, robot base touching an obstacle, unknown
  /// allowed-collision links) go to `diags` too. Never prints.
  /// Else samples (paper Alg. 1 line 4) are drawn uniformly on the Else rectangle from an
  /// engine seeded by planner.seed; a draw is kept when it is at least min_separation from
  /// every location and every kept sample, every object standing there is clear of the static
  /// obstacles, and every object has a grasp whose GRASP/PLACE is feasible there. Drawing
  /// stops at `samples` kept or opts.else_max_draws draws (then a warning).
  static std::optional<World> build(const Scene& scene, Diagnostics& diags, const WorldOptions& opts = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  /// Movable (the model lives behind a pointer, so collision checkers made before a move stay
  /// valid); a moved-from World may only be destroyed or assigned to.
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  [[nodiscard]] const Scene& scene() const;
  [[nodiscard]] const WorldOptions& options() const;

  // --- kinematics -----------------------------------------------------------------------
  [[nodiscard]] std::size_t dof() const;
  [[nodiscard]] const Config& home() const;
  [[nodiscard]] const Config& lower() const;  ///< joint lower limits (continuous joints: -2π)
  [[nodiscard]] const Config& upper() const;  ///< joint upper limits (continuous joints: +2π)
  [[nodiscard]] bool within_limits(const double* q) const;

  /// TCP pose in the world at configuration q (dof() values).
  [[nodiscard]] Eigen::Isometry3d fk(const double* q) const;
  [[nodiscard]] Eigen::Isometry3d fk(const Config& q) const { return fk(q.data()); }
  /// Names of every link of the URDF, in a fixed (depth-first, children by name) order.
  [[nodiscard]] const std::vector<std::string>& link_names() const;
  /// World pose of every link (link_names() order) at q.
  [[nodiscard]] std::vector<Eigen::Isometry3d> link_poses(const double* q) const;
  /// How far the robot's collision geometry rigidly attached to the TCP (the links of
  /// ee_link's rigid body: flange, gripper, fingers) reaches beyond the TCP along its z axis,
  /// the approach direction of the examples' grasps (m; the fingertips; 0 if nothing does).
  [[nodiscard]] double gripper_reach() const;
  /// Geometric Jacobian (6 x dof: linear rows then angular rows, world frame) of the TCP.
  [[nodiscard]] Eigen::MatrixXd jacobian(const double* q) const;

  /// Inverse kinematics of the TCP: damped least squares from `seed`, then deterministic
  /// random restarts (seeded by planner.seed), joint limits respected, bounded by
  /// options().ik_restarts restarts of options().ik_iterations iterations each, and by
  /// planner.ik_timeout (a wall-clock stop between restarts, reached only on a machine far
  /// slower than the ~10 ms the restarts take). Collision is NOT checked. Tolerance
  /// 1e-7 m / 1e-7 rad. Deterministic: same arguments, same result.
  [[nodiscard]] std::optional<Config> ik(const Eigen::Isometry3d& tcp, const Config& seed) const;
  /// The canonical solution (docs/semantics.md "each (position, grasp) has one canonical joint
  /// configuration"): among all IK solutions found from home and options().canonical_restarts
  /// deterministic seeds (each joint also tried shifted by ±2π within limits), the one
  /// collision-free (self + static obstacles; with the object of shape `attached_shape` held
  /// with `attached_grasp` if both ≥ 0) that is closest to home in the weighted L2 joint
  /// metric; ties broken lexicographically. nullopt if none.
  [[nodiscard]] std::optional<Config> canonical_ik(const Eigen::Isometry3d& tcp, int attached_shape = -1,
                                                   int attached_grasp = -1) const;

  // --- positions L+ (locations first, then Else samples) -----------------------------------
  [[nodiscard]] std::uint32_t num_locations() const;
  [[nodiscard]] std::uint32_t num_positions() const;
  [[nodiscard]] std::uint32_t num_grasps() const;
  /// Pose of an object's frame (bottom centre) standing at position p.
  [[nodiscard]] const Eigen::Isometry3d& position_pose(std::uint32_t p) const;
  /// "location `top`" or "Else sample 2" — for diagnostics.
  [[nodiscard]] std::string position_name(std::uint32_t p) const;

  // --- shapes ------------------------------------------------------------------------------
  /// Distinct object shapes (deduplicated by Shape equality), in order of first use.
  [[nodiscard]] const std::vector<Shape>& shapes() const;
  /// Index into shapes() of object i's shape.
  [[nodiscard]] int object_shape(int i) const;
  /// Shape centre of object i when its frame is at `object_frame`.
  [[nodiscard]] Eigen::Isometry3d object_shape_pose(int i, const Eigen::Isometry3d& object_frame) const;
  /// True if grasp g applies to object i (Grasp::classes empty, or naming i or one of its classes).
  [[nodiscard]] bool grasp_applies(int i, int g) const;
  /// True if grasp g applies to some object of shape s (i.e. a holding roadmap (s, g) exists).
  [[nodiscard]] bool shape_grasp_applies(int s, int g) const;
  /// Shapes s and t (shapes() indices) with their centres at `a` and `b` intersect (FCL on
  /// the collision geometry, meshes as loaded). For simulation: where a human may put an object.
  [[nodiscard]] bool shapes_intersect(int s, const Eigen::Isometry3d& a, int t, const Eigen::Isometry3d& b) const;
  /// The vertices of a mesh as the world loaded it (within the mesh limits, scaled, in the
  /// shape's own frame): of shape s (shapes() index); empty for a primitive shape.
  [[nodiscard]] std::vector<Eigen::Vector3d> shape_mesh_vertices(int s) const;
  /// The same for the static obstacle scene().world[k], in the obstacle's frame.
  [[nodiscard]] std::vector<Eigen::Vector3d> obstacle_mesh_vertices(std::size_t k) const;

  // --- grasp geometry (computed by build) ----------------------------------------------------
  /// TCP pose of the canonical pre-grasp (= pre-place) of grasp g at position p. Shared by
  /// every object g applies to: it is the pre-grasp of the reference object of g (the
  /// lowest-indexed object g applies to), i.e. the grasp pose moved back by grasp.distance
  /// along -approach and raised by options().pregrasp_lift along the position's z axis.
  [[nodiscard]] Eigen::Isometry3d pregrasp_tcp(std::uint32_t p, int g) const;
  /// TCP pose when object i standing at position p is held with grasp g.
  [[nodiscard]] Eigen::Isometry3d grasp_tcp(int i, std::uint32_t p, int g) const;
  /// Canonical pre-grasp configuration of (p, g), collision-free with the free hand;
  /// nullopt if there is none.
  [[nodiscard]] const std::optional<Config>& pregrasp(std::uint32_t p, int g) const;
  /// GRASP / PLACE primitive feasible for object i at position p with grasp g: the straight
  /// TCP line pregrasp_tcp(p,g) → grasp_tcp(i,p,g) followed by IK at approach_step steps with
  /// joint jumps ≤ max_joint_step, collision-free against self and static obstacles with the
  /// free hand (the grasped object itself may be touched) and with the object held (the
  /// object lifted by place_lift so its support contact does not count). GRASP (approach
  /// free, lift out held) and PLACE (approach held, retreat free) need the same two sweeps,
  /// so the two flags are equal here; both are false if the grasp does not apply to i.
  [[nodiscard]] bool grasp_ok(int i, std::uint32_t p, int g) const;
  [[nodiscard]] bool place_ok(int i, std::uint32_t p, int g) const;
  /// Joint waypoints of the primitive's approach (pre-grasp → grasp) for (i, p, g); empty if
  /// infeasible.
  [[nodiscard]] const std::vector<Config>& approach_path(int i, std::uint32_t p, int g) const;

  /// The warnings of the grasp computation (unreachable locations, infeasible grasps, a
  /// short Else sampling), reported by the motion stage's compute_grasps.
  [[nodiscard]] const Diagnostics& grasp_diagnostics() const;

  /// A new collision checker (one per thread; each owns its FCL objects).
  [[nodiscard]] std::unique_ptr<CollisionChecker> make_checker() const;

  struct Impl;
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  World();
  std::unique_ptr<Impl> impl_;
};

/// Collision queries for one thread (paper Alg. 2 line 2: roadmaps against static obstacles;
/// the position obstacles of docs/semantics.md "Costmap conditions" on demand). Not thread-safe;
/// create one per thread with World::make_checker().
class CollisionChecker {
 public:
  explicit CollisionChecker(const World& world);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// The object of shape `shape` (World::shapes index) is held with grasp `grasp`: its shape
  /// centre follows the TCP as TCP * grasp.frame^-1. It is checked against static obstacles,
  /// active position obstacles, set_objects objects and robot links other than the hand
  /// (the links rigidly connected to ee_link, e.g. wrist_3_link, tool0, gripper_link).
  void set_attached(int shape, int grasp);
  void clear_attached();
  /// A world-frame displacement applied to the held object's pose (identity by default);
  /// World uses it to check a placed object lifted off its support.
  void set_attached_offset(const Eigen::Isometry3d& world_offset);
  /// Which position obstacles (positions of L+) are present for valid()/motion_valid().
  void set_obstacles(const std::vector<std::uint32_t>& positions);
  /// For simulation: actual objects, (shape index, pose of the shape centre), checked in
  /// valid() and motion_valid() as well. Replaces the previous set.
  void set_objects(std::vector<std::pair<int, Eigen::Isometry3d>> shape_and_pose);

  /// q within limits, no self-collision (non-adjacent links, scene's allowed pairs excepted),
  /// robot and attached object free of static obstacles, active position obstacles and
  /// set_objects objects.
  [[nodiscard]] bool valid(const double* q);
  [[nodiscard]] bool valid(const Config& q) { return valid(q.data()); }
  /// The candidates (in their given order) whose position obstacle collides with the robot
  /// or the attached object at q, regardless of set_obstacles.
  [[nodiscard]] std::vector<std::uint32_t> colliding_positions(const double* q,
                                                               const std::vector<std::uint32_t>& candidates);
  /// What valid(q) finds first, in words ("link `wrist_3_link` touches obstacle `table`",
  /// "the held object touches link `forearm_link`"); "" when q is valid. For diagnostics.
  [[nodiscard]] std::string describe_collision(const double* q);
  /// What collides first at q (the pair describe_collision names): a robot link or the held
  /// object, and what it touches. For the simulator's run record (which link to show red).
  struct Contact {
    enum class Kind : std::uint8_t {
      None,      ///< q is valid
      Limits,    ///< a joint is outside its limits
      Link,      ///< `other_link` (self-collision, or the held object touching that link)
      Obstacle,  ///< static obstacle `index` (Scene::world)
      Position,  ///< the position obstacle of position `index` (set_obstacles)
      Object,    ///< the `index`-th object of set_objects
    };
    Kind kind = Kind::None;
    int link = -1;        ///< the colliding robot link (World link index); -1: the held object
    int other_link = -1;  ///< Kind::Link: the link touched
    int index = -1;       ///< Obstacle, Position, Object: which one
    std::string link_name, other_name;  ///< link names ("" for the held object); obstacle name
  };
  [[nodiscard]] Contact first_contact(const double* q);
  /// The objects (bit i = object i) whose shape, standing at position p, collides with the
  /// robot or the attached object at q, regardless of set_obstacles. Objects of equal shape
  /// and shape pose share one collision object (and so one answer).
  [[nodiscard]] std::uint64_t colliding_objects(const double* q, std::uint32_t p);
  /// Every object that can stand at position p (the bits colliding_objects can set).
  [[nodiscard]] std::uint64_t position_objects(std::uint32_t p) const;
  /// valid() at a, b and at interpolated configurations no more than `resolution` apart in
  /// the max-norm of joint differences.
  [[nodiscard]] bool motion_valid(const double* a, const double* b, double resolution);
  /// Union (ascending) of colliding_positions over the same interpolated configurations as
  /// motion_valid (does not check validity against static obstacles).
  [[nodiscard]] std::vector<std::uint32_t> motion_colliding_positions(const double* a, const double* b,
                                                                      double resolution,
                                                                      const std::vector<std::uint32_t>& candidates);
  /// Number of configurations checked so far (valid, colliding_positions and every
  /// interpolated state).
  [[nodiscard]] std::uint64_t checks() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The pose of a scene Pose (its quaternion normalised).
[[nodiscard]] Eigen::Isometry3d to_iso(const Pose& p);

/// Human-readable summary for `rsc check`: links, joints (type, limits, planning or fixed),
/// collision parts per link (meshes with file and triangle count), static obstacles.
[[nodiscard]] std::string describe_world(const World& world);

/// The file a URDF mesh reference names: `file://` and absolute paths as they are, a path
/// relative to the URDF's directory, and `package://<pkg>/<rest>` as <rest> in that
/// directory or the nearest of its (up to three) ancestors that has it.
[[nodiscard]] std::string resolve_urdf_mesh(const std::string& filename, const std::string& urdf_dir);

}  // namespace rsc
