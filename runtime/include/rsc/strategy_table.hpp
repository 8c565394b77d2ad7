// The in-memory strategy table of the runtime: what a `.rstrat` file holds (docs/rstrat.md).
// The compiler fills it from the solved game (docs/semantics.md "The game"); the runtime loads it
// and the executive (rsc/executive.hpp) answers from it. C++ standard library only.
//
// Abstract states follow docs/semantics.md "Abstract states": v = (loc_1 .. loc_n, ee). Object
// locations are encoded as one integer (see `LocCode`), the end-effector as `Ee`.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rsc::rt {

/// Version of the `.rstrat` format written by `write_table` and accepted by `load_table`.
inline constexpr std::uint32_t kFormatVersion = 5;

/// "any object" in `GraspConfig::object`.
inline constexpr std::uint32_t kAnyObject = 0xFFFFFFFFu;

/// Object location code (per object in an abstract state), with L locations and G grasps:
///   0 .. L-1   at location l;
///   L          ELSE (somewhere else);
///   L+1+g      HAND(g): in the hand, held with grasp g (g < G).
/// Helpers below build and decode it.
struct LocCode {
  static constexpr std::uint32_t at(std::uint32_t l) { return l; }
  static constexpr std::uint32_t elsewhere(std::uint32_t num_locations) { return num_locations; }
  static constexpr std::uint32_t hand(std::uint32_t num_locations, std::uint32_t g) {
    return num_locations + 1 + g;
  }
};

/// What the end-effector abstract value is (docs/semantics.md "Abstract states").
enum class EeKind : std::uint8_t {
  Home = 0,      ///< hand empty, at the home configuration
  At = 1,        ///< hand empty, at the pre-grasp of grasp `grasp` for object `object`
  Else = 2,      ///< holding: where it picked its object from Else. Hand empty (never in a
                 ///< table): at no configuration of the table, as the executive classifies it
  Location = 3,  ///< holding: at the pre-place configuration of location `location`
  Hover = 4,     ///< hand empty: at the pre-grasp of grasp `grasp` at `location` (0..L-1, or L
                 ///< = an Else sample), aligned with no object: a human moved that object away
};

/// The end-effector part of an abstract state. Fields not used by `kind` are 0.
struct Ee {
  EeKind kind = EeKind::Home;
  std::uint32_t object = 0;    ///< At
  std::uint32_t grasp = 0;     ///< At, Hover
  std::uint32_t location = 0;  ///< Location; Hover (L = an Else sample)
  static Ee home() { return {}; }
  static Ee at(std::uint32_t i, std::uint32_t g) { return {EeKind::At, i, g, 0}; }
  static Ee elsewhere() { return {EeKind::Else, 0, 0, 0}; }
  static Ee at_location(std::uint32_t l) { return {EeKind::Location, 0, 0, l}; }
  static Ee hover(std::uint32_t p, std::uint32_t g) { return {EeKind::Hover, 0, g, p}; }
  friend bool operator==(const Ee&, const Ee&) = default;
  friend auto operator<=>(const Ee&, const Ee&) = default;
};

/// An abstract state v = (loc_1 .. loc_n, ee); `loc` uses the `LocCode` encoding.
struct AbstractState {
  std::vector<std::uint32_t> loc;
  Ee ee;
  friend bool operator==(const AbstractState&, const AbstractState&) = default;
  friend auto operator<=>(const AbstractState&, const AbstractState&) = default;
};

/// A robot action (docs/semantics.md "Robot actions"). Canonical field use, checked by the loader:
///   transit(i,g): object = i, grasp = g, location = 0;
///   grab:         object, grasp = those of the state's ee = AT(i,g), location = 0;
///   transfer(l):  object, grasp = the held object and its grasp, location = l;
///   drop:         object, grasp = the held object and its grasp, location = the ee's l.
enum class ActionKind : std::uint8_t { Transit = 0, Grab = 1, Transfer = 2, Drop = 3 };

struct Action {
  ActionKind kind = ActionKind::Transit;
  std::uint32_t object = 0;
  std::uint32_t grasp = 0;
  std::uint32_t location = 0;
  static Action transit(std::uint32_t i, std::uint32_t g) { return {ActionKind::Transit, i, g, 0}; }
  static Action grab(std::uint32_t i, std::uint32_t g) { return {ActionKind::Grab, i, g, 0}; }
  static Action transfer(std::uint32_t i, std::uint32_t g, std::uint32_t l) {
    return {ActionKind::Transfer, i, g, l};
  }
  static Action drop(std::uint32_t i, std::uint32_t g, std::uint32_t l) {
    return {ActionKind::Drop, i, g, l};
  }
  friend bool operator==(const Action&, const Action&) = default;
};

/// A proposition of the task, one per DFA atom, in atom order (docs/semantics.md "Labels").
enum class PropKind : std::uint8_t { At = 0, Holding = 1 };

struct Proposition {
  PropKind kind = PropKind::At;
  std::vector<std::uint32_t> objects;  ///< covered objects (named or classed), sorted, unique, non-empty
  std::uint32_t location = 0;          ///< At: 0..L-1, or L for `else`; Holding: 0
  friend bool operator==(const Proposition&, const Proposition&) = default;
};

/// A conjunction of literals over the atoms: letter matches iff (letter & care) == value.
struct Cube {
  std::uint64_t care = 0;
  std::uint64_t value = 0;
  friend bool operator==(const Cube&, const Cube&) = default;
};

struct DfaEdge {
  std::uint32_t src = 0;
  std::uint32_t dst = 0;
  std::vector<Cube> cubes;  ///< disjunction; the edges of one state partition all letters
  friend bool operator==(const DfaEdge&, const DfaEdge&) = default;
};

/// The task's complete DFA (compiler/dfa/dfa.hpp without the readable guards).
struct Dfa {
  std::uint32_t num_states = 0;
  std::uint32_t initial = 0;
  std::vector<std::uint8_t> accepting;  ///< per state, 0 or 1
  std::vector<DfaEdge> edges;           ///< sorted by (src, dst), (src, dst) unique
  friend bool operator==(const Dfa&, const Dfa&) = default;
};

/// One strategy row: at ROBOT node (state, q, h) play `action` (docs/semantics.md "The game").
struct Row {
  std::uint32_t state = 0;  ///< index into StrategyTable::states
  std::uint32_t q = 0;      ///< DFA state
  std::uint32_t h = 0;      ///< human moves left, 0..k
  Action action;
  double cost = 0;    ///< F(v, a): finite, >= 0
  double value = 0;   ///< the node's value (remaining guaranteed bound): >= 0, may be +inf
  std::vector<std::uint32_t> paths;  ///< witness paths (indices into StrategyTable::paths)
  friend bool operator==(const Row&, const Row&) = default;
};

/// A witness motion: joint waypoints, each of `StrategyTable::dof` values.
struct WitnessPath {
  std::vector<std::vector<double>> waypoints;
  friend bool operator==(const WitnessPath&, const WitnessPath&) = default;
};

/// A place for γ: pose of an object's frame standing there and the tolerances.
struct PlaceGeom {
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quat{0, 0, 0, 1};  ///< [x, y, z, w]
  double tolerance = 0.02;                  ///< m, on the object frame's origin
  double angle_tolerance = std::numeric_limits<double>::infinity();  ///< rad about vertical; inf = unchecked
  friend bool operator==(const PlaceGeom&, const PlaceGeom&) = default;
};

/// The canonical joint configuration of a (position, grasp) pre-grasp (= pre-place).
struct GraspConfig {
  std::uint32_t position = 0;       ///< 0..L-1 a location, L+s the Else sample s
  std::uint32_t grasp = 0;
  std::uint32_t object = kAnyObject;  ///< the object it is for, or kAnyObject
  std::vector<double> q;            ///< dof values
  friend bool operator==(const GraspConfig&, const GraspConfig&) = default;
};

/// A planning joint of the robot, in configuration order (section IDNT).
struct JointInfo {
  std::string name;
  double lower = 0;         ///< rad (or m); for a continuous joint the range the planner used
  double upper = 0;
  bool continuous = false;  ///< no limits: angles equal modulo 2π
  friend bool operator==(const JointInfo&, const JointInfo&) = default;
};

/// A rigid transform: translation and unit quaternion [x, y, z, w].
struct Frame {
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quat{0, 0, 0, 1};
  friend bool operator==(const Frame&, const Frame&) = default;
};

/// How a grasp is executed (docs/semantics.md "Robot actions": GRASP and PLACE primitives):
/// the TCP pose relative to the object's shape centre when grasped, the approach direction in
/// the TCP frame, and the distance. Pre-grasp = grasp pose moved back by `distance` along
/// −approach; grab = approach from the pre-grasp, close, retreat the same way; drop =
/// approach from the pre-place, open, retreat.
struct GraspFrame {
  Frame tcp;                                   ///< TCP in the object's shape-centre frame
  std::array<double, 3> approach{0, 0, 1};     ///< unit, in the TCP frame
  double distance = 0.1;                       ///< m
  friend bool operator==(const GraspFrame&, const GraspFrame&) = default;
};

/// Where the robot is in the way of a human move (docs/semantics.md "Human moves"): with the
/// hand at `place`, a human cannot set the objects of `objects` (bit i = object i) down at
/// location `target`: the robot, or what it holds, would overlap them there. Section BLCK.
struct RobotBlock {
  enum class Place : std::uint8_t {
    Home = 0,      ///< hand empty at home
    PreGrasp = 1,  ///< hand empty at the pre-grasp `grasp` of location `location` (AT(i, g), i at it)
    PrePlace = 2,  ///< holding object `held` with `grasp` at the pre-place of location `location`
  };
  Place place = Place::Home;
  std::uint32_t location = 0;  ///< PreGrasp / PrePlace (0 for Home)
  std::uint32_t grasp = 0;     ///< PreGrasp / PrePlace (0 for Home)
  std::uint32_t held = 0;      ///< PrePlace (0 otherwise)
  std::uint32_t target = 0;    ///< the location the human cannot use
  std::uint64_t objects = 0;   ///< the objects that cannot be put there, non-zero
  friend bool operator==(const RobotBlock&, const RobotBlock&) = default;
  friend auto operator<=>(const RobotBlock&, const RobotBlock&) = default;
};

/// Everything the runtime knows about one compiled strategy.
struct StrategyTable {
  // --- header: what produced it (echoed by `rsc show`)
  std::string scene;                 ///< scene name
  double budget = 0;                 ///< E
  std::uint32_t human_moves = 0;     ///< k
  std::string algorithm;             ///< "recursive" | "start-goal"
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> parameters;  ///< free key/value list, in order
  double value = 0;                  ///< E_p (>= 0, may be +inf)
  bool winning = false;              ///< E_p <= E

  // --- names
  std::vector<std::string> objects;                ///< n
  std::vector<std::vector<std::string>> object_classes;  ///< per object (size n)
  std::vector<std::string> locations;              ///< L
  std::vector<std::string> grasps;                 ///< G
  std::vector<std::string> atoms;                  ///< DFA atom names (<= 64)

  // --- task
  std::vector<Proposition> propositions;  ///< one per atom, same order
  Dfa dfa;

  // --- strategy
  std::vector<AbstractState> states;  ///< unique; rows refer to them by index
  std::uint32_t initial_state = 0;    ///< index of v0 in `states`
  std::vector<Row> rows;              ///< sorted by (state, q, h), unique
  std::vector<WitnessPath> paths;

  // --- geometry for γ
  std::uint32_t dof = 0;
  std::vector<double> home;                 ///< dof values
  double joint_tolerance = 0.05;            ///< rad: max |Δ| per joint to count as "at" a config
  std::vector<PlaceGeom> location_geom;     ///< size L
  std::vector<PlaceGeom> else_samples;      ///< S sampled Else positions
  std::vector<GraspConfig> grasp_configs;   ///< sorted by (position, grasp, object), unique

  // --- identity and execution (section IDNT; each list empty = unknown)
  std::uint64_t scene_fingerprint = 0;      ///< `fingerprint()` of the .rscene file's bytes, 0 = unknown
  std::uint64_t robot_fingerprint = 0;      ///< `fingerprint()` of the URDF file's bytes, 0 = unknown
  std::vector<JointInfo> joints;            ///< dof entries (or none)
  std::vector<GraspFrame> grasp_frames;     ///< G entries (or none)
  std::vector<Frame> object_shape_poses;    ///< n entries (or none): shape centre in the object's frame
  /// Per location (L entries, or none): the locations something must stand on before an
  /// object can be put there (the scene's `supported_by`), sorted, unique.
  std::vector<std::vector<std::uint32_t>> supported_by;

  // --- human moves the robot's place forbids (section BLCK)
  /// Sorted by (place, location, grasp, held, target), unique keys; empty = the robot is
  /// never in the way (or the table does not know: tables built by hand).
  std::vector<RobotBlock> robot_blocks;

  // --- interchangeable objects (section SYMM, docs/semantics.md "Symmetry")
  /// Per object (n entries), the smallest object index of its orbit; empty = no symmetry.
  /// With orbits, every row's state is in canonical form and the row's action names objects
  /// in canonical numbering; the executive maps observations and actions (rsc/rules.hpp
  /// `Symmetry`), so a controller sees real object indices.
  std::vector<std::uint32_t> orbit_of;

  friend bool operator==(const StrategyTable&, const StrategyTable&) = default;
};

/// Error codes of loading / validating a table (docs/runtime.md says what a controller
/// should do on each).
enum class LoadError : std::uint8_t {
  Ok = 0,
  Io,                  ///< the file cannot be opened or read
  TooShort,            ///< shorter than the 24-byte header
  BadMagic,            ///< not a .rstrat file
  UnsupportedVersion,  ///< written by another format version
  BadLength,           ///< payload length disagrees with the file size
  BadChecksum,         ///< CRC-32 of the payload does not match
  Truncated,           ///< a section, count or string runs past its end
  BadSection,          ///< missing, misordered or unknown section, or trailing bytes in one
  BadCount,            ///< a count disagrees with another one or exceeds a limit
  BadIndex,            ///< an index out of range
  BadValue,            ///< a non-finite / negative / malformed number or flag
  BadDfa,              ///< DFA edges unsorted, duplicated or not partitioning the letters
  BadState,            ///< an invalid or duplicated abstract state
  BadRow,              ///< rows unsorted / duplicated, or an action not enabled in its state
};

/// FNV-1a 64-bit hash of `bytes`: the table's scene and robot fingerprints are this of the
/// .rscene and URDF files (docs/rstrat.md "IDNT").
std::uint64_t fingerprint(std::string_view bytes);

/// Readable name of an error code ("bad checksum", ...).
const char* to_string(LoadError e);

/// Result of loading: `table` is meaningful only if ok().
struct LoadResult {
  LoadError error = LoadError::Ok;
  std::string message;  ///< what failed and where (section, byte offset), empty if ok
  StrategyTable table;
  [[nodiscard]] bool ok() const { return error == LoadError::Ok; }
};

/// Serialises a table to `.rstrat` bytes (docs/rstrat.md). Deterministic: equal tables give
/// identical bytes. Does not validate; call `validate_table` first to get a reason.
std::string write_table(const StrategyTable& t);

/// Checks every count, index and value of a table (the same checks `load_table` applies
/// after parsing). Returns Ok and an empty message if the table is valid.
std::pair<LoadError, std::string> validate_table(const StrategyTable& t);

/// Parses and validates `.rstrat` bytes. Never throws on bad input, never reads out of
/// bounds, never allocates more than the input size justifies.
LoadResult load_table(std::string_view bytes);

/// Reads the file at `path` and calls `load_table` (files over 1 GiB are refused).
LoadResult load_table_file(const std::string& path);

/// A readable header for `rsc show`: format version, scene, parameters, E_p, sizes.
std::string describe_table(const StrategyTable& t);

/// The index of the object / location / grasp named `name`, or -1 (docs/runtime.md).
int find_object(const StrategyTable& t, std::string_view name);
int find_location(const StrategyTable& t, std::string_view name);
int find_grasp(const StrategyTable& t, std::string_view name);

/// The runtime's release, "MAJOR.MINOR.PATCH" (semver; CHANGELOG.md).
const char* runtime_version();

/// Readable action, e.g. "transit(w1,top)", "grab(w1,top)", "transfer(support_1)", "drop(support_1)".
std::string action_name(const StrategyTable& t, const Action& a);

/// Readable abstract state, e.g. "(table_1, else, hand:top | ee=at:w1:top)".
std::string state_name(const StrategyTable& t, const AbstractState& v);

}  // namespace rsc::rt
