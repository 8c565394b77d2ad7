// The resolved scene: what a valid `.rscene` file declares, with names resolved to
// indices, units checked, file paths made absolute, and the source place of every part.
// Produced by `load_scene` (lang/scene_load.cpp); consumed by every compiler stage.
// Units: metres, radians; poses are fixed-axis X-Y-Z rpy (REP 103) or unit quaternions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/diag.hpp"
#include "lang/ltlf.hpp"

namespace rsc {

/// A rigid transform: translation (m) and unit quaternion stored as [x, y, z, w].
struct Pose {
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quat{0, 0, 0, 1};
};

/// Collision geometry, centred on its frame's origin (a cylinder/capsule along its z axis;
/// a mesh in its file's own coordinates, scaled).
struct Shape {
  enum class Kind : std::uint8_t { Box, Cylinder, Sphere, Capsule, Mesh };
  Kind kind = Kind::Box;
  std::array<double, 3> size{0, 0, 0};  ///< Box: full extents x, y, z
  double radius = 0;                     ///< Cylinder, Sphere, Capsule
  double length = 0;                     ///< Cylinder, Capsule: length of the axis
  std::string mesh;                      ///< Mesh: absolute path to STL/OBJ/DAE
  std::array<double, 3> scale{1, 1, 1};  ///< Mesh
  SrcLoc loc;
  friend bool operator==(const Shape& a, const Shape& b) {
    return a.kind == b.kind && a.size == b.size && a.radius == b.radius && a.length == b.length &&
           a.mesh == b.mesh && a.scale == b.scale;
  }
};

struct RobotSpec {
  std::string urdf;                 ///< absolute path
  Pose base;                        ///< pose of the URDF root link in the world
  std::string ee_link;              ///< link the tool frame is attached to
  Pose tcp;                         ///< tool centre point relative to ee_link (default identity)
  std::vector<std::string> joints;  ///< planning joints, base to tip order
  std::vector<double> home;         ///< one value per planning joint (rad or m)
  std::vector<std::pair<std::string, std::string>> allowed_collisions;  ///< link pairs
  SrcLoc loc;
};

struct Obstacle {
  std::string name;
  Shape shape;
  Pose pose;
  SrcLoc loc;
};

struct Location {
  std::string name;
  Pose pose;               ///< pose of an object's frame when it stands here
  double tolerance = 0.02; ///< m: an object whose origin is within this counts as here
  double angle_tolerance = 0.2; ///< rad, rotation about the vertical
  /// Locations this one rests on (extension of docs/semantics.md, docs/architecture.md): an object
  /// can stand here only while each of them holds an object. Indices into Scene::locations.
  std::vector<int> supported_by;
  SrcLoc loc;
};

/// Where objects are "somewhere else": a rectangle on a support surface, sampled.
struct ElseRegion {
  Pose pose;                    ///< centre of the rectangle; its z axis is the surface normal
  std::array<double, 2> size{0, 0};  ///< full extents along the region's x and y
  int samples = 4;              ///< how many Else positions to keep
  double min_separation = 0.1;  ///< m, between samples and from every location
  SrcLoc loc;
};

/// An object's frame is the centre of its bottom face (the point touching the support),
/// z up: location poses are points on support surfaces. Its shape (and the reference of
/// every grasp frame) sits at `shape_pose` in that frame: by default (0, 0, half height)
/// for primitives (box: size z / 2; cylinder: length / 2; capsule: length / 2 + radius;
/// sphere: radius), identity for meshes unless given.
struct Object {
  std::string name;
  std::vector<std::string> classes;  ///< sorted, unique
  Shape shape;
  Pose shape_pose;
  /// Index into Scene::locations, or -1 when the object starts in Else at `else_pose`.
  int initial = -1;
  std::optional<Pose> else_pose;
  SrcLoc loc;
};

struct Grasp {
  std::string name;
  Pose frame;                          ///< TCP pose relative to the object's shape centre (Object::shape_pose) when grasped
  std::array<double, 3> approach{0, 0, 1};  ///< unit direction of the approach, in the TCP frame
  double distance = 0.1;               ///< m, pre-grasp = grasp frame moved back by this along -approach
  std::vector<std::string> classes;    ///< classes/names it applies to; empty = every object
  SrcLoc loc;
};

struct CostSpec {
  double grasp = 5;       ///< cost of one GRASP primitive
  double place = 5;       ///< cost of one PLACE primitive
  double per_radian = 1;  ///< cost per unit of joint-space distance
  enum class Metric : std::uint8_t { L2, L1, Max };
  Metric metric = Metric::L2;
  std::vector<double> joint_weights;  ///< one per planning joint; empty = all 1
  SrcLoc loc;
};

struct TaskSpec {
  std::string formula_text;
  SrcLoc formula_loc;  ///< place of the formula's first character in the scene file
  Formula formula;     ///< parsed and canonical
  double budget = 0;   ///< E > 0
  int human_moves = 0; ///< k >= 0
  SrcLoc loc;
};

struct PlannerSpec {
  enum class Algorithm : std::uint8_t { StartGoal, Recursive };
  Algorithm algorithm = Algorithm::Recursive;
  int milestones = 2000;       ///< roadmap size (milestones) per roadmap
  int neighbors = 12;          ///< k of k-nearest connection
  std::uint64_t seed = 1;
  double resolution = 0.01;    ///< rad: validity-checking step along edges
  int threads = 0;             ///< 0 = all cores
  double ik_timeout = 1.0;     ///< s per IK query
  SrcLoc loc;
};

/// A proposition of the task: `at(X, l)` or `holding(X)`, X an object name or a class.
struct Proposition {
  enum class Kind : std::uint8_t { At, Holding };
  Kind kind = Kind::At;
  std::string subject;            ///< object name or class, as written
  std::vector<int> objects;       ///< indices of the objects it covers (sorted)
  int location = -1;              ///< At: index into Scene::locations
  std::string atom;               ///< canonical atom text, e.g. "at(white,support_1)"
};

struct Scene {
  std::string name;  ///< file stem, used for output names
  std::string path;  ///< as given on the command line
  std::string dir;   ///< absolute directory of the scene file
  RobotSpec robot;
  std::vector<Obstacle> world;
  std::vector<Object> objects;
  std::vector<Location> locations;
  std::optional<ElseRegion> else_region;
  std::vector<Grasp> grasps;
  CostSpec costs;
  TaskSpec task;
  PlannerSpec planner;
  /// The task's propositions, in the order of Formula atoms (sorted by atom text).
  std::vector<Proposition> propositions;

  /// Grasps applicable to object `i` (indices into grasps), ascending.
  [[nodiscard]] std::vector<int> grasps_for(int object) const;
  /// Every class name used by any object, sorted.
  [[nodiscard]] std::vector<std::string> classes() const;
};

/// Resource limits (docs/rscene.md "Resource limits"): scenes beyond them are refused with
/// a diagnostic naming the place, the value found, the limit and what to reduce, instead
/// of exhausting memory or time. Generous for real workcells (the examples use a small
/// fraction of each). The loader checks the scene's counts and file sizes; the world and
/// motion stages check what only they see (mesh triangles, sampling attempts, IK work).
namespace limits {
/// Bytes of one mesh file (STL/OBJ/DAE, scene or URDF), checked before assimp reads it.
inline constexpr std::uintmax_t kMaxMeshBytes = std::uintmax_t{64} << 20;
/// Triangles of one mesh after import (and triangulation).
inline constexpr std::size_t kMaxMeshTriangles = 2'000'000;
/// Vertices of one mesh after import.
inline constexpr std::size_t kMaxMeshVertices = 2'000'000;
/// Bytes of the robot's URDF file.
inline constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t{16} << 20;
/// `planner.milestones` (also after a --milestones override; the density check doubles it).
inline constexpr long long kMaxMilestones = 100'000;
/// `planner.neighbors` (k of the k-nearest connection).
inline constexpr long long kMaxNeighbors = 100;
/// `planner.threads`.
inline constexpr long long kMaxThreads = 256;
/// The finest `planner.resolution` (rad); witnesses are re-checked at a quarter of it.
inline constexpr double kMinResolution = 1e-4;
/// `planner.ik_timeout` (s).
inline constexpr double kMaxIkTimeout = 60;
/// `else.samples`.
inline constexpr long long kMaxElseSamples = 256;
/// `task.human_moves` (k): the game grows linearly with k + 1.
inline constexpr long long kMaxHumanMoves = 1'000;
/// Entries of `objects`, `locations`, `grasps` and `world`.
inline constexpr std::size_t kMaxObjects = 64;
inline constexpr std::size_t kMaxLocations = 256;
inline constexpr std::size_t kMaxGrasps = 64;
inline constexpr std::size_t kMaxObstacles = 4'096;
/// Roadmap endpoints 1 + (locations + Else samples) x grasps: every roadmap plans between
/// every pair of them, so the motion stage's work grows with its square.
inline constexpr std::size_t kMaxEndpoints = 1'024;
/// Roadmap growth gives up after this many sampling attempts per milestone wanted (plus
/// kSampleAttemptsBase), or earlier once the acceptance rate seen after
/// kSampleAttemptsBase attempts shows that the target cannot be reached within that.
inline constexpr std::size_t kSampleAttemptsPerMilestone = 50;
inline constexpr std::size_t kSampleAttemptsBase = 10'000;
/// Damped-least-squares iterations that World::build may spend on IK in total (canonical
/// pre-grasps, GRASP/PLACE sweeps, Else sampling); deterministic, independent of time.
inline constexpr std::uint64_t kMaxIkIterations = 20'000'000;
}  // namespace limits

/// Everything `load_scene` needs besides the file.
struct LoadOptions {
  bool check_files = true;  ///< require that URDF and mesh files exist and are readable
  std::size_t max_file_bytes = 16u << 20;
  int max_depth = 64;
  /// Largest mesh file referenced by the scene (checked when check_files).
  std::uintmax_t max_mesh_bytes = limits::kMaxMeshBytes;
  /// Largest URDF file (checked when check_files).
  std::uintmax_t max_urdf_bytes = limits::kMaxUrdfBytes;
};

/// Loads, validates and resolves a scene. Never prints, never exits: on any error returns
/// nullopt and fills `diags` with every problem found (sorted); `sources` receives the
/// text of every file read so diagnostics can be rendered with their lines.
std::optional<Scene> load_scene(const std::string& path, FormulaManager& fm, Diagnostics& diags,
                                SourceMap& sources, const LoadOptions& opts = {});

/// Same, from text already in memory (`path` names it in diagnostics; relative file
/// references are resolved against `base_dir`).
std::optional<Scene> load_scene_text(const std::string& text, const std::string& path,
                                     const std::string& base_dir, FormulaManager& fm,
                                     Diagnostics& diags, SourceMap& sources,
                                     const LoadOptions& opts = {});

}  // namespace rsc
