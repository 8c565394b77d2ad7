// Palletising and kitting scenes for the scaling benchmark (bench/scale.cpp, docs/scale.md):
// a UR5 on the table of examples/ moves N parts from a pick row into N slots on a tray.
//
//   fixed    N boxes 5 x 5 x 6 cm, all of class `box`; task F(at(b1,s1) & ... & at(bN,sN)):
//            every box named, each to its own slot.
//   any      the same cell; task F(at(box,s1) & ... & at(box,sN)): class atoms only, any box
//            in any slot (the boxes are interchangeable).
//   kitting  N parts of three shapes, cycling cube (5 x 5 x 5 cm), pillar (4 x 4 x 9 cm) and
//            brick (5 x 6.5 x 5 cm), each its own class; kit slot si takes the class of
//            part i; task F(at(cube,s1) & at(pillar,s2) & ...): class atoms only.
//
// Geometry (one rule for every N up to kMaxParts; the rows are centred, so positions shift
// by half a step as N grows): the pick row is an arc of radius 0.58 m about
// the robot's base, centred in front of it, with 10 cm between neighbouring parts; the tray
// is two rows along y at x = 0.36 m and x = 0.44 m in front of the base, slots 8 cm apart in
// both directions (slot s1 first row, s2 second row, s3 first row, ...), ceil(N/2) slots
// per row centred on y = 0. 8 cm leaves 1.8 cm between a finger and the neighbouring box. The
// Else region is a 0.3 x 0.2 m rectangle at (0.02, -0.5), behind the pick row's right end,
// with 3 samples 10 cm apart and from every location. The pick row's locations are yawed
// to face the base (the fingers close radially); the tray's are not. One top grasp per
// part height (palletising: one grasp, `top`), pre-grasp 10 cm above; `recursive`.
//
// Budget: unless given, E = budget_rule(N, k) = 30 * (N + 2k + 1): a box move costs
// 10 (grasp + place) plus two arm motions of at most about 5 rad each at the scene's
// per_radian 1, so 30 per move covers the N moves of the task, two more per human move (put
// back the box the human moved, and clear the slot it was put in) and one spare; docs/scale.md.
//
// Deterministic: the same parameters give the same text, byte for byte (fixed number
// formatting). The seed is `planner.seed` (roadmap sampling and the Else samples); the
// geometry does not depend on it. Never prints.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rsc::palletgen {

enum class Variant : std::uint8_t { Fixed, Any, Kitting };

inline constexpr Variant kVariants[] = {Variant::Fixed, Variant::Any, Variant::Kitting};

/// The most parts (and slots) a cell can have: the pick row and the tray stay within the
/// UR5's reach up to this.
inline constexpr int kMaxParts = 12;

/// "fixed", "any", "kitting".
const char* to_string(Variant v);
/// The inverse of to_string; nullopt for anything else.
std::optional<Variant> variant_from_string(std::string_view s);

struct Params {
  Variant variant = Variant::Fixed;
  int n = 4;                ///< parts and slots, 1 ... kMaxParts
  int k = 1;                ///< task.human_moves, 0 ... 1000
  double budget = 0;        ///< task.budget E; 0 = budget_rule(n, k)
  std::uint64_t seed = 1;   ///< planner.seed
  int milestones = 0;       ///< planner.milestones; 0 = the scene default (the key is left out)
  std::string name;         ///< the scene's `name:`; empty = scene_name()
};

/// The budget used when Params::budget is 0: 30 * (n + 2k + 1).
double budget_rule(int n, int k);

/// Empty when `p` is valid, else what is wrong and the allowed range.
std::string check(const Params& p);

/// The default scene name: palletise_N_kK (fixed), palletise_any_N_kK, kitting_N_kK.
std::string scene_name(const Params& p);

/// A generated cell.
struct Cell {
  std::string name;     ///< Params::name, or scene_name(params)
  std::string text;     ///< the .rscene file
  std::string formula;  ///< task.formula
  double budget = 0;    ///< task.budget as written
};

/// The scene for `p` (which must pass check()). Robot and table paths are `examples_dir` +
/// "/robots/ur5/ur5.urdf" and + "/meshes/table.stl"; with an empty `examples_dir` they are
/// relative ("robots/ur5/ur5.urdf"), for a scene file stored in examples/. `header` is
/// written as comment lines at the top (each line prefixed with "# "), after the
/// generator's own description line.
Cell generate(const Params& p, const std::string& examples_dir, const std::string& header = "");

/// The bench_palletgen command line that writes the scene of `p` (every parameter spelled
/// out) to `out` (nothing when empty), with --relative when `relative`.
std::string command_line(const Params& p, bool relative, const std::string& out);

/// The header bench_palletgen writes: the command that regenerates the file, and where the
/// generator is built. A scene in examples/ is generate(p, "", example_header(p, out)).
std::string example_header(const Params& p, bool relative, const std::string& out);

}  // namespace rsc::palletgen
