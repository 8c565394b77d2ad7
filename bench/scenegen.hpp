// Random but physically sensible pick-and-place scenes for the soundness campaign
// (bench/campaign.cpp, docs/campaign.md): a UR5 on the table of examples/, a few objects
// and locations, a task that rearranges them. Six families:
//   rows     — locations in a row or a cross on the table;
//   stacks   — locations on top of others (`supported_by`), objects of one height;
//   arches   — two supports and a top resting on both (the paper's arch, randomised);
//   bins     — rows split by thin static dividers (bins);
//   shelves  — a static shelf board above part of the row;
//   towers   — a three-level tower position (each level `supported_by` the one below),
//              cubes that start on the table and a task that builds the tower (or part).
// Randomised: object sizes and heights against the grasps' approach distances, top and side
// grasps (side-grasp locations yawed to face the robot), the number of Else samples, k in
// 0..3, the cost-map algorithm. Scenes are small (few objects, 500–900 milestones) so that
// one compiles in seconds.
//
// Consumes: a family and a seed. Produces: the .rscene text and what the task asks (for the
// direct search). Deterministic: same family and seed, same text, on every platform (own
// integer generator, fixed number formatting). Never prints.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rsc::scenegen {

enum class Family : std::uint8_t { Rows, Stacks, Arches, Bins, Shelves, Towers };

/// All families, in report order.
inline constexpr Family kFamilies[] = {Family::Rows, Family::Stacks, Family::Arches,
                                       Family::Bins, Family::Shelves, Family::Towers};

/// "rows", "stacks", ...
const char* to_string(Family f);

/// A generated scene.
struct GenScene {
  Family family = Family::Rows;
  std::uint64_t seed = 0;
  std::string name;     ///< "rows_17"
  std::string text;     ///< the .rscene file (paths absolute, under `examples_dir`)
  int k = 0;            ///< task.human_moves
  std::string algorithm;  ///< planner.algorithm
  /// The task is F(conjunction of these): (object index, location index) pairs.
  std::vector<std::pair<int, int>> goal;
  std::string summary;  ///< one line: objects, locations, grasps, samples, k, algorithm
};

/// The scene of `family` for `seed`. `examples_dir` is the absolute path of examples/ (the
/// UR5 URDF and the table mesh are taken from there).
GenScene generate(Family family, std::uint64_t seed, const std::string& examples_dir);

}  // namespace rsc::scenegen
