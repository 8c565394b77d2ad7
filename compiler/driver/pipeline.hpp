// The pipeline of docs/semantics.md, composed in one place (STYLE.md 6):
//   scene -> world -> costmap -> DFA -> abstraction -> game -> outputs.
// Never prints and never exits: returns a result with a status the `rsc` tool maps to an
// exit code, the outputs to write, and a report.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "compiler/game/game_emit.hpp"
#include "compiler/motion/costmap.hpp"
#include "compiler/motion/motion.hpp"
#include "compiler/world/world.hpp"
#include "lang/diag.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"

namespace rsc {

/// Task automata drawn (NAME.dfa.dot, NAME.dfa.svg, the viewer's DFA picture) up to this many
/// states: six eventualities `F a1 & ... & F a6` give 64.
inline constexpr std::uint32_t kMaxDfaPictureStates = 64;

/// Where `compile_in_memory` / `compile_scene` stop: after the costmap stage (outputs:
/// the costmap files and the report), or after the whole pipeline.
enum class StopAfter : std::uint8_t { Costmap, All };

struct CompileOptions {
  std::string out_dir;              ///< where outputs go (created)
  StopAfter stop_after = StopAfter::All;
  int threads = -1;                 ///< -1: the scene's planner.threads
  std::optional<std::string> algorithm;  ///< override planner.algorithm
  std::optional<std::uint64_t> seed;     ///< override planner.seed
  std::optional<int> milestones;         ///< override planner.milestones
  std::optional<int> human_moves;        ///< override task.human_moves (k)
  std::optional<double> budget;          ///< override task.budget (E)
  bool allow_losing = false;        ///< write outputs even when no winning strategy exists
  bool abstraction_json = true;     ///< write NAME.abstraction.json (size-guarded)
  bool force_abstraction_json = false;
  std::uint64_t max_abstraction_json_states = kMaxAbstractionJsonStates;
  std::uint64_t max_game_nodes = GameOptions{}.max_game_nodes;  ///< the game's resource limit
  GameOptions::Solver solver = GameOptions::Solver::Auto;        ///< docs/game.md "Solvers"
  bool symmetry = true;             ///< solve on canonical states (docs/semantics.md "Symmetry")
  bool svg = true;                  ///< render SVGs next to the DOT files
  std::size_t max_dot_nodes = 2000; ///< nodes of the strategy graph in NAME.strategy.dot
  std::uint32_t max_dfa_picture_states = kMaxDfaPictureStates;  ///< NAME.dfa.dot/.svg only up to this many DFA states
  std::size_t max_costmap_svg_edges = 100;  ///< position pairs drawn in NAME.costmap.svg (NAME.costmap.dot has all)
  std::size_t max_svg_nodes = 120;  ///< node budget of the play tree drawn in NAME.strategy.svg (and NAME.play.dot)
  int play_deviations = 1;          ///< play tree: worst human moves drawn at each step
  int play_depth = 2;               ///< play tree: robot steps drawn after each deviation
  int scene_svg_step = 0;           ///< NAME.scene.svg: step of the nominal play whose motion is swept (0 = the costliest)
  bool density_check = false;       ///< rebuild the costmap with 2x milestones, report change
  /// Progress of long stages (stage name, done, total); called from the calling thread.
  std::function<void(std::string_view, std::size_t, std::size_t)> progress;
};

struct StageFigure {
  std::string stage;
  double seconds = 0;
  std::string sizes;  ///< e.g. "5 roadmaps, 10000 milestones"
};

struct CompileResult {
  enum class Status : std::uint8_t { Ok, InputError, NotWinning, ResourceLimit, OutputError };
  Status status = Status::InputError;
  std::vector<StageFigure> stages;
  std::string report;          ///< NAME.report.txt: sizes, times, E_p vs E, parameters
  std::string summary;         ///< a few lines for the terminal
  std::string why;             ///< when not winning: reason and spoiling play
  std::vector<std::string> written;  ///< paths of the files written
  double value = 0;
  bool winning = false;
};

/// Everything the pipeline computed, in memory (for `rsc explain`, `rsc simulate`, tests).
/// Members are filled stage by stage; a failed stage leaves the later ones empty.
struct Compiled {
  FormulaManager fm;
  std::optional<Scene> scene;
  std::optional<Dfa> dfa;
  std::optional<World> world;
  std::optional<Costmap> costmap;
  CostmapStats costmap_stats;
  std::optional<Abstraction> abstraction;
  std::optional<GameSolution> solution;
  std::vector<StageFigure> stages;
  /// Else sample draws skipped because they were traps (WorldOptions::else_excluded).
  std::vector<std::array<double, 3>> else_excluded;
  CompileResult::Status status = CompileResult::Status::InputError;
};

/// The status of a failed stage, from the codes of the errors in `diags`: ResourceLimit when
/// one of them is a resource limit (DiagCode::ResourceLimit), InputError otherwise.
[[nodiscard]] CompileResult::Status failure_status(const Diagnostics& diags);

/// Runs the stages up to opts.stop_after without writing anything.
std::unique_ptr<Compiled> compile_in_memory(const std::string& path, const CompileOptions& opts,
                                            Diagnostics& diags, SourceMap& sources);

/// Runs the pipeline on the scene at `path`. Diagnostics (errors and warnings) go to
/// `diags`; `sources` receives the scene text for rendering them.
CompileResult compile_scene(const std::string& path, const CompileOptions& opts, Diagnostics& diags,
                            SourceMap& sources);

}  // namespace rsc
