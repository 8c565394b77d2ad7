// rsc explain: the strategy in readable terms. From a scene, the full explanation of the
// solved game (what the robot does and how it answers every human move, to a depth). From
// a .rstrat alone, the runtime's view: the nominal play without interference, row by row.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "compiler/driver/pipeline.hpp"
#include "compiler/game/game_emit.hpp"
#include "rsc/executive.hpp"
#include "rsc/strategy_table.hpp"
#include "tool/commands.hpp"

namespace rsc::tool {

namespace {

int explain_table(const std::string& path, int depth) {
  rt::LoadResult lr = rt::load_table_file(path);
  if (!lr.ok()) {
    std::fprintf(stderr, "%s: error: strategy table refused (%s): %s\n", path.c_str(), rt::to_string(lr.error),
                 lr.message.c_str());
    return 6;
  }
  auto table = std::make_shared<const rt::StrategyTable>(std::move(lr.table));
  std::cout << rt::describe_table(*table);
  std::cout << "\nnominal play (no human interference), as the runtime executes it:\n";
  rt::Executive ex(table);
  ex.reset();
  const int limit = std::max(depth, 1) * 50;
  for (int step = 0; step < limit; ++step) {
    rt::Decision d = ex.next();
    if (d.status == rt::DecisionStatus::Done) {
      std::cout << "  task complete\n";
      return 0;
    }
    if (d.status != rt::DecisionStatus::Ok) {
      std::cout << "  " << rt::to_string(d.status) << ": " << d.reason << "\n";
      return 0;
    }
    char line[160];
    std::snprintf(line, sizeof line, "  %2d. %-28s cost %8.3f   bound left %8.3f\n", step + 1, d.name.c_str(), d.cost,
                  d.value);
    std::cout << line;
    ex.action_done();
  }
  std::cout << "  (stopped after " << limit << " actions)\n";
  std::cout << "for the answers to every human move, run `rsc explain` on the scene\n";
  return 0;
}

}  // namespace

int cmd_explain(const ExplainArgs& args) {
  if (std::filesystem::path(args.input).extension() == ".rstrat") return explain_table(args.input, args.depth);
  Diagnostics diags;
  SourceMap sources;
  CompileOptions opts;
  std::unique_ptr<Compiled> c = compile_in_memory(args.input, opts, diags, sources);
  diags.sort();
  std::fputs(diags.render(sources).c_str(), stderr);
  if (!c->solution) return c->status == CompileResult::Status::ResourceLimit ? 4 : 1;
  std::cout << explain_strategy(*c->solution, args.depth);
  return c->solution->winning ? 0 : 3;
}

}  // namespace rsc::tool
