#include "tool/common.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace rsc::tool {

void print_diags(Diagnostics& diags, const SourceMap& sources) {
  diags.sort();
  const std::string text = diags.render(sources);
  if (!text.empty()) std::fputs(text.c_str(), stderr);
  const std::size_t errors = diags.error_count();
  if (errors > 0) std::fprintf(stderr, "%zu error%s\n", errors, errors == 1 ? "" : "s");
}

Exit exit_for(CompileResult::Status status) {
  switch (status) {
    case CompileResult::Status::Ok: return Exit::Ok;
    case CompileResult::Status::InputError: return Exit::Input;
    case CompileResult::Status::NotWinning: return Exit::NotWinning;
    case CompileResult::Status::ResourceLimit: return Exit::Resource;
    case CompileResult::Status::OutputError: return Exit::Output;
  }
  return Exit::Internal;
}

void SceneOverrides::apply(CompileOptions& o) const {
  if (!algorithm.empty()) o.algorithm = algorithm;
  o.seed = seed;
  o.milestones = milestones;
  o.human_moves = k;
  o.budget = budget;
  o.threads = threads;
  if (game == "exhaustive") o.solver = GameOptions::Solver::Exhaustive;
  if (game == "on-the-fly") o.solver = GameOptions::Solver::OnTheFly;
  if (symmetry == "off") o.symmetry = false;
}

void add_override_options(CLI::App& cmd, SceneOverrides& o, const std::string& note) {
  cmd.add_option("--algorithm", o.algorithm, "Override planner.algorithm: recursive | start-goal" + note)
      ->check(CLI::IsMember({"recursive", "start-goal"}));
  cmd.add_option("--seed", o.seed, "Override planner.seed" + note);
  cmd.add_option("--milestones", o.milestones, "Override planner.milestones" + note)
      ->check(CLI::Range(1, static_cast<int>(limits::kMaxMilestones)));
  cmd.add_option("-k,--human-moves", o.k, "Override task.human_moves" + note)
      ->check(CLI::Range(0, static_cast<int>(limits::kMaxHumanMoves)));
  cmd.add_option("-E,--budget", o.budget, "Override task.budget" + note)->check(CLI::PositiveNumber);
  cmd.add_option("--game", o.game,
                 "Game solver (docs/game.md \"Solvers\"): auto (default: exhaustive when k >= 2, it fits the "
                 "node limit and no objects are interchangeable, else on-the-fly) | on-the-fly (forward search pruned by a "
                 "lower bound, exact) | exhaustive (the whole reachable game)" + note)
      ->check(CLI::IsMember({"auto", "on-the-fly", "exhaustive"}));
  cmd.add_option("--symmetry", o.symmetry,
                 "on (default): solve on canonical states when objects are interchangeable (docs/semantics.md "
                 "\"Symmetry\"); off: the unreduced game" + note)
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("-j,--threads", o.threads, "Worker threads (0 = all cores; results do not depend on it)")
      ->check(CLI::Range(0, 256));
}

std::shared_ptr<const rt::StrategyTable> load_table(const std::string& path, Exit& exit) {
  rt::LoadResult lr = rt::load_table_file(path);
  if (lr.ok()) {
    exit = Exit::Ok;
    return std::make_shared<const rt::StrategyTable>(std::move(lr.table));
  }
  if (lr.error == rt::LoadError::Io) {
    std::fprintf(stderr, "%s: error: cannot read the strategy table: %s\n", path.c_str(), lr.message.c_str());
    exit = Exit::Input;
    return nullptr;
  }
  std::fprintf(stderr, "%s: error: strategy table refused (%s): %s\n", path.c_str(), rt::to_string(lr.error),
               lr.message.c_str());
  std::fprintf(stderr, "  hint: recompile the scene with `rsc compile`; never run a table the loader refused\n");
  exit = Exit::BadTable;
  return nullptr;
}

}  // namespace rsc::tool
