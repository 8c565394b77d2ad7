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
#include "tool/common.hpp"

namespace rsc::tool {

namespace {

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
  cmd.add_option("--first-run", args.first_run,
                 "Number of the first run (default 1): with the same seed, --first-run 73 --runs 1 replays run 73 of a "
                 "campaign alone")
      ->check(CLI::Range(1, 10000000));
  cmd.add_option("--seed", args.seed, "Seed of the human model (run i uses a seed derived from it and i)");
  cmd.add_option("-o,--output", args.out, "Directory for the figures and the report (default out/NAME/sim)");
  cmd.add_option("-j,--threads", args.threads, "Worker threads (results do not depend on it; default 1)")
      ->check(CLI::Range(-1, 256));
  cmd.add_option("--online-milestones", args.online_milestones,
                 "Milestones of the roadmaps planned at run time for off-sample Else (default min(planner.milestones, 1000))")
      ->check(CLI::Range(0, 100000));
  cmd.add_option("--record", args.record,
                 "Runs kept in NAME.runs.json for `rsc view --runs`: run 1 and the violating runs, at most N (default 20; "
                 "0: no file)")
      ->check(CLI::Range(0, 100000));
  cmd.add_flag("-q,--quiet", args.quiet, "Print only the summary line and the violations");
  cmd.add_option("--tick-rate", args.tick_rate,
                 "Tick mode: tick the executive every cycle at HZ, the arm moving at the control rate (default: step mode)")
      ->check(CLI::Range(1.0, 100000.0));
  cmd.add_option("--joint-speed", args.joint_speed, "Tick mode: joint speed in rad/s (max-norm; default 2)")
      ->check(CLI::Range(1e-3, 100.0));
  cmd.add_option("--grab-duration", args.grab_duration, "Tick mode: seconds of a grab / drop (default 0.5)")
      ->check(CLI::Range(0.0, 60.0));
  cmd.add_option("--noise-mm", args.noise_mm,
                 "Tick mode: uniform noise +-MM on each coordinate of every observed object position (default 0)")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--joint-noise-mrad", args.joint_noise_mrad,
                 "Tick mode: uniform noise +-MRAD on every observed joint (default 0)")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--time-limit", args.time_limit,
                 "Tick mode: simulated seconds per run; no Done by then is a violation (default 600)")
      ->check(CLI::Range(0.1, 1e6));
  cmd.add_flag("--human-at-rest", args.human_at_rest,
               "Tick mode: the human moves at the first cycle of an action, before the arm moves (default: at a random "
               "cycle of its motion)");
}

int cmd_simulate(const SimulateArgs& args) {
  Diagnostics diags;
  SourceMap sources;
  SimOptions so;
  so.runs = args.runs;
  so.first_run = args.first_run - 1;
  so.seed = args.seed;
  so.threads = args.threads <= 0 ? 1 : args.threads;
  so.online_milestones = args.online_milestones;
  so.record_runs = args.record;
  const bool tick_option = args.joint_speed != 2.0 || args.grab_duration != 0.5 || args.noise_mm != 0 ||
                           args.joint_noise_mrad != 0 || args.time_limit != 600 ||
                           args.human_at_rest;
  if (args.tick_rate == 0 && tick_option) {
    std::fprintf(stderr, "rsc simulate: --joint-speed, --grab-duration, --noise-mm, --joint-noise-mrad, --time-limit and "
                         "--human-at-rest need --tick-rate HZ (tick mode)\n");
    return code(Exit::Usage);
  }
  so.tick.rate = args.tick_rate;
  so.tick.joint_speed = args.joint_speed;
  so.tick.primitive_duration = args.grab_duration;
  so.tick.noise = 1e-3 * args.noise_mm;
  so.tick.joint_noise = 1e-3 * args.joint_noise_mrad;
  so.tick.time_limit = args.time_limit;
  so.tick.human_mid_motion = !args.human_at_rest;

  std::unique_ptr<Compiled> compiled;
  std::optional<Scene> scene_holder;
  FormulaManager fm;
  std::optional<World> world_holder;
  std::shared_ptr<const rt::StrategyTable> table;
  const Scene* scene = nullptr;
  const World* world = nullptr;
  const GameSolution* solution = nullptr;

  if (ends_with(args.input, ".rstrat")) {
    if (args.scene.empty()) {
      std::fprintf(stderr, "rsc simulate: a .rstrat input needs --scene SCENE (its geometry)\n");
      return code(Exit::Usage);
    }
    Exit e = Exit::Ok;
    table = load_table(args.input, e);
    if (!table) return code(e);
    scene_holder = load_scene(args.scene, fm, diags, sources);
    if (!scene_holder) {
      print_diags(diags, sources);
      return code(exit_for(failure_status(diags)));
    }
    // Else sample draws the compiler skipped (table parameter `else_excluded`): skip them
    // too, so that the world is the one the table was compiled for.
    WorldOptions wopts;
    for (const auto& [k, v] : table->parameters) {
      if (k != kElseExcludedParameter) continue;
      auto xs = decode_else_excluded(v);
      if (!xs) {
        std::fprintf(stderr, "%s: error: the table parameter `%s` is malformed: `%s`\n", args.input.c_str(),
                     std::string(kElseExcludedParameter).c_str(), v.c_str());
        return code(Exit::BadTable);
      }
      wopts.else_excluded = std::move(*xs);
    }
    world_holder = World::build(*scene_holder, diags, wopts);
    if (!world_holder) {
      print_diags(diags, sources);
      return code(exit_for(failure_status(diags)));
    }
    scene = &*scene_holder;
    world = &*world_holder;
    if (table->scene != scene->name)
      diags.warning({args.scene, 0, 0}, "the table was compiled from scene `" + table->scene + "`, not `" + scene->name + "`");
  } else {
    if (!args.scene.empty()) diags.warning({"--scene", 0, 0}, "ignored: the input is a scene");
    CompileOptions co;
    co.threads = args.threads;
    co.svg = false;
    compiled = compile_in_memory(args.input, co, diags, sources);
    if (compiled->status != CompileResult::Status::Ok) {
      print_diags(diags, sources);
      if (compiled->status == CompileResult::Status::NotWinning)
        std::fprintf(stderr, "rsc simulate: %s has no winning strategy (E_p = %s > E); nothing to simulate\n",
                     args.input.c_str(), compiled->solution ? format_value(compiled->solution->value).c_str() : "inf");
      return code(exit_for(compiled->status));
    }
    scene = &*compiled->scene;
    world = &*compiled->world;
    solution = &*compiled->solution;
    auto t = make_strategy_table(*scene, *compiled->costmap, *compiled->dfa, *solution, {}, diags);
    if (!t) {
      print_diags(diags, sources);
      return code(Exit::Input);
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
      return code(Exit::Input);
    }
    sources.add(file, text);
    auto script = parse_human_script(text, file, *scene, diags);
    if (!script) {
      print_diags(diags, sources);
      return code(Exit::Input);
    }
    so.human.kind = HumanModel::Kind::Scripted;
    so.human.script = std::move(*script);
  } else {
    std::fprintf(stderr, "rsc simulate: unknown human model `%s` (random, adversarial or scripted:FILE)\n",
                 args.human.c_str());
    return code(Exit::Usage);
  }

  std::optional<SimReport> rep = simulate(*scene, *world, table, solution, so, diags);
  print_diags(diags, sources);
  if (!rep) return code(Exit::Input);

  if (args.quiet) {
    std::string s = rep->text;
    std::size_t at = s.find("summary: ");
    if (at != std::string::npos) s = s.substr(at);
    std::size_t play = s.find("play of run 1:");
    std::cout << (play == std::string::npos ? s : s.substr(0, play));
  } else {
    std::cout << rep->text;
  }
  std::cout << rep->timing_text;  // tick mode: wall-clock tick times (not in the report file)
  const std::string stem = safe_stem(scene->name);
  OutputSet out(args.out.empty() ? "out/" + stem + "/sim" : args.out);
  out.add(stem + ".sim.report.txt", rep->text);
  out.add(stem + ".sim.scene.svg", rep->scene_svg);
  out.add(stem + ".sim.cost.svg", rep->cost_svg);
  if (!rep->runs_json.empty()) out.add(stem + ".runs.json", rep->runs_json);
  if (!rep->timing_text.empty()) out.add(stem + ".sim.timing.txt", rep->timing_text);
  Diagnostics wd;
  if (!out.commit(wd)) {
    print_diags(wd, sources);
    return code(Exit::Output);
  }
  if (!args.quiet)
    for (const std::string& p : out.paths()) std::cout << "  wrote " << p << "\n";
  return rep->violations > 0 ? code(Exit::Violations) : code(Exit::Ok);
}

}  // namespace rsc::tool
