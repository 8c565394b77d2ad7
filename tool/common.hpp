// Plumbing shared by the `rsc` subcommands: the exit codes (docs/exit-codes.md), printing
// diagnostics, the mapping from a compile status to an exit code, and loading a strategy
// table with the refusal message. Only tool/ prints.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "compiler/driver/pipeline.hpp"
#include "lang/diag.hpp"
#include "rsc/strategy_table.hpp"

namespace CLI {
class App;
}

namespace rsc::tool {

/// The process exit codes of `rsc` (docs/exit-codes.md).
enum class Exit : int {
  Ok = 0,
  Input = 1,       ///< invalid input (scene, formula, trace, a file that cannot be read)
  Usage = 2,       ///< unknown option, missing argument
  NotWinning = 3,  ///< no winning strategy
  Resource = 4,    ///< a resource limit was hit
  Output = 5,      ///< an output could not be written
  BadTable = 6,    ///< the runtime's loader refused a .rstrat
  Violations = 7,  ///< `rsc simulate` found violations
  NoViewer = 8,    ///< `rsc view`: the viewer page template is not available
  Internal = 70,   ///< a bug in rsc
};

/// The process exit code of `e`.
[[nodiscard]] constexpr int code(Exit e) { return static_cast<int>(e); }

/// Sorts and prints `diags` to stderr with source lines and carets, then "N error(s)".
void print_diags(Diagnostics& diags, const SourceMap& sources);

/// The exit code of a compile status: Ok 0, InputError 1, NotWinning 3, ResourceLimit 4,
/// OutputError 5.
[[nodiscard]] Exit exit_for(CompileResult::Status status);

/// The flags that override scene keys, taken by `rsc compile` and `rsc view` with the same
/// names, ranges and limits (lang/scene.hpp `limits`).
struct SceneOverrides {
  std::optional<std::uint64_t> seed;  ///< planner.seed
  std::optional<int> milestones;      ///< planner.milestones
  std::optional<int> k;               ///< task.human_moves
  std::optional<double> budget;       ///< task.budget
  std::string algorithm;              ///< planner.algorithm; empty: the scene's
  int threads = -1;                   ///< worker threads; -1: planner.threads
  std::string game;                   ///< the game solver: auto | on-the-fly | exhaustive; empty: auto
  std::string symmetry;               ///< on | off: solve on canonical states; empty: on
  /// Puts the given overrides into `o`.
  void apply(CompileOptions& o) const;
};
/// Adds --algorithm, --seed, --milestones, -k/--human-moves, -E/--budget, --game, --symmetry and -j/--threads
/// to `cmd`; `note` is appended to the help of each override.
void add_override_options(CLI::App& cmd, SceneOverrides& o, const std::string& note = "");

/// Loads a strategy table with the runtime's loader. On failure prints why and returns
/// nullptr with `exit` set: Input when the file cannot be read (missing, unreadable),
/// BadTable when the loader refused its contents.
std::shared_ptr<const rt::StrategyTable> load_table(const std::string& path, Exit& exit);

}  // namespace rsc::tool
