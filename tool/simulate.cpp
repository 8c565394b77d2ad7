// `rsc simulate`: plays a strategy in closed loop against a human model (compiler/sim/sim.hpp,
// docs/simulate.md). Prints the report; writes the figures to -o DIR (default out/NAME/sim).
#include <CLI/CLI.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/output.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/sim/sim.hpp"
#include "compiler/world/world.hpp"
#include "lang/scene.hpp"
#include "rsc/strategy_table.hpp"
#include "tool/commands.hpp"

namespace rsc::tool {

namespace {

enum Exit : int { kOk = 0, kInput = 1, kUsage = 2, kNotWinning = 3, kResource = 4, kOutput = 5, kBadTable = 6, kViolations = 7 };

void print_diags(Diagnostics& diags, const SourceMap& sources) {
  diags.sort();
  std::string text = diags.render(sources);
  if (!text.empty()) std::fputs(text.c_str(), stderr);
  std::size_t errors = diags.error_count();
  if (errors > 0) std::fprintf(stderr, "%zu error%s\n", errors, errors == 1 ? "" : "s");
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void add_simulate_options(CLI::App& cmd, SimulateArgs& args) {
  cmd.add_option("input", args.input, "A .rscene scene (compiled in memory) or a .rstrat table (then give --scene)")
      ->required();
  cmd.add_option("--scene", args.scene, "The scene of a .rstrat table (geometry and collision checking)");
  cmd.add_option("--human", args.human, "Human model: random | adversarial | scripted:FILE")
      ->check([](const std::string& h) -> std::string {
        if (h == "random" || h == "adversarial" || (h.rfind("scripted:", 0) == 0 && h.size() > 9)) return {};
        return "use random, adversarial or scripted:FILE";
      });
  cmd.add_option("--runs", args.runs, "Number of runs")->check(CLI::Range(1, 10000000));
  cmd.add_option("--seed", args.seed, "Seed of the human model (run i uses a seed derived from it and i)");
  cmd.add_option("-o,--output", args.out, "Directory for the figures and the report (default out/NAME/sim)");
  cmd.add_option("-j,--threads", args.threads, "Worker threads (results do not depend on it; default 1)")
      ->check(CLI::Range(-1, 256));
  cmd.add_option("--online-milestones", args.online_milestones,
                 "Milestones of the roadmaps planned at run time for off-sample Else (default min(planner.milestones, 1000))")
      ->check(CLI::Range(0, 100000));
  cmd.add_flag("-q,--quiet", args.quiet, "Print only the summary line and the violations");
}

int cmd_simulate(const SimulateArgs& args) {
  Diagnostics diags;
  SourceMap sources;
  SimOptions so;
  so.runs = args.runs;
  so.seed = args.seed;
  so.threads = args.threads <= 0 ? 1 : args.threads;
  so.online_milestones = args.online_milestones;

  std::unique_ptr<Compiled> compiled;
  std::optional<Scene> scene_holder;
  FormulaManager fm;
  std::unique_ptr<World> world_holder;
  std::shared_ptr<const rt::StrategyTable> table;
  const Scene* scene = nullptr;
  const World* world = nullptr;
  const GameSolution* solution = nullptr;

  if (ends_with(args.input, ".rstrat")) {
    if (args.scene.empty()) {
      std::fprintf(stderr, "rsc simulate: a .rstrat input needs --scene SCENE (its geometry)\n");
      return kUsage;
    }
    rt::LoadResult lr = rt::load_table_file(args.input);
    if (!lr.ok()) {
      std::fprintf(stderr, "%s: error: strategy table refused (%s): %s\n", args.input.c_str(), rt::to_string(lr.error),
                   lr.message.c_str());
      return kBadTable;
    }
    table = std::make_shared<const rt::StrategyTable>(std::move(lr.table));
    scene_holder = load_scene(args.scene, fm, diags, sources);
    if (!scene_holder) {
      print_diags(diags, sources);
      return kInput;
    }
    // Else sample draws the compiler skipped (parameter `else_excluded`, "x,y,z;x,y,z"):
    // skip them too, so that the world is the one the table was compiled for.
    WorldOptions wopts;
    for (const auto& [k, v] : table->parameters) {
      if (k != "else_excluded") continue;
      std::istringstream items(v);
      std::string item;
      while (std::getline(items, item, ';')) {
        std::array<double, 3> x{};
        if (std::sscanf(item.c_str(), "%lf,%lf,%lf", &x[0], &x[1], &x[2]) == 3) wopts.else_excluded.push_back(x);
      }
    }
    world_holder = World::build(*scene_holder, diags, wopts);
    if (!world_holder) {
      print_diags(diags, sources);
      return kInput;
    }
    scene = &*scene_holder;
    world = world_holder.get();
    if (table->scene != scene->name)
      diags.warning({args.scene, 0, 0}, "the table was compiled from scene `" + table->scene + "`, not `" + scene->name + "`");
  } else {
    if (!args.scene.empty()) diags.warning({"--scene", 0, 0}, "ignored: the input is a scene");
    CompileOptions co;
    co.threads = args.threads;
    co.svg = false;
    compiled = compile_in_memory(args.input, co, diags, sources);
    switch (compiled->status) {
      case CompileResult::Status::Ok: break;
      case CompileResult::Status::NotWinning:
        print_diags(diags, sources);
        std::fprintf(stderr, "rsc simulate: %s has no winning strategy (E_p = %g > E); nothing to simulate\n",
                     args.input.c_str(), compiled->solution ? compiled->solution->value : 0.0);
        return kNotWinning;
      case CompileResult::Status::InputError:
      case CompileResult::Status::OutputError: print_diags(diags, sources); return kInput;
      case CompileResult::Status::ResourceLimit: print_diags(diags, sources); return kResource;
    }
    scene = &*compiled->scene;
    world = compiled->world.get();
    solution = &*compiled->solution;
    auto t = make_strategy_table(*scene, *compiled->costmap, compiled->dfa, *solution, {}, diags);
    if (!t) {
      print_diags(diags, sources);
      return kInput;
    }
    table = std::make_shared<const rt::StrategyTable>(std::move(*t));
  }

  if (args.human == "random") {
    so.human.kind = HumanModel::Kind::Random;
  } else if (args.human == "adversarial") {
    so.human.kind = HumanModel::Kind::Adversarial;
  } else if (args.human.rfind("scripted:", 0) == 0) {
    const std::string file = args.human.substr(9);
    std::string text;
    if (!read_file(file, text)) {
      std::fprintf(stderr, "%s: error: cannot read the human script\n", file.c_str());
      return kInput;
    }
    sources.add(file, text);
    auto script = parse_human_script(text, file, *scene, diags);
    if (!script) {
      print_diags(diags, sources);
      return kInput;
    }
    so.human.kind = HumanModel::Kind::Scripted;
    so.human.script = std::move(*script);
  } else {
    std::fprintf(stderr, "rsc simulate: unknown human model `%s` (random, adversarial or scripted:FILE)\n",
                 args.human.c_str());
    return kUsage;
  }

  std::optional<SimReport> rep = simulate(*scene, *world, table, solution, so, diags);
  print_diags(diags, sources);
  if (!rep) return kInput;

  if (args.quiet) {
    std::string s = rep->text;
    std::size_t at = s.find("summary: ");
    if (at != std::string::npos) s = s.substr(at);
    std::size_t play = s.find("play of run 1:");
    std::cout << (play == std::string::npos ? s : s.substr(0, play));
  } else {
    std::cout << rep->text;
  }
  const std::string stem = safe_stem(scene->name);
  OutputSet out(args.out.empty() ? "out/" + stem + "/sim" : args.out);
  out.add(stem + ".sim.report.txt", rep->text);
  out.add(stem + ".sim.scene.svg", rep->scene_svg);
  out.add(stem + ".sim.cost.svg", rep->cost_svg);
  Diagnostics wd;
  if (!out.commit(wd)) {
    print_diags(wd, sources);
    return kOutput;
  }
  if (!args.quiet)
    for (const std::string& p : out.paths()) std::cout << "  wrote " << p << "\n";
  return rep->violations > 0 ? kViolations : kOk;
}

}  // namespace rsc::tool
