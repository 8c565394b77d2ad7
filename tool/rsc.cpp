// rsc: the command-line driver. The only place that prints and chooses exit codes
// (docs/exit-codes.md); everything else returns results and diagnostics.
#include <CLI/CLI.hpp>
#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "compiler/dfa/dfa.hpp"
#include "compiler/dfa/dfa_emit.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/output.hpp"
#include "compiler/emit/render.hpp"
#include "compiler/game/abstraction.hpp"
#include "compiler/world/world.hpp"
#include "lang/scene.hpp"
#include "lang/summary.hpp"
#include "rsc/strategy_table.hpp"
#include "tool/commands.hpp"
#include "tool/common.hpp"
#include "tool/progress.hpp"
#include "tool/view.hpp"

namespace {

using namespace rsc;

using tool::code;
using tool::Exit;
using tool::exit_for;
using tool::print_diags;

int cmd_check(const std::string& path) {
  Diagnostics diags;
  SourceMap sources;
  FormulaManager fm;
  std::optional<Scene> scene = load_scene(path, fm, diags, sources);
  if (!scene) {
    print_diags(diags, sources);
    return code(exit_for(failure_status(diags)));
  }
  WorldOptions wopts;
  wopts.compute_grasps = false;
  std::optional<World> world = World::build(*scene, diags, wopts);
  print_diags(diags, sources);
  if (!world) return code(exit_for(failure_status(diags)));
  std::cout << describe_scene(*scene) << describe_world(*world);
  // Interchangeable objects as far as the scene says (docs/semantics.md "Symmetry"); the
  // compile may split an orbit where the cost map tells two objects apart.
  std::cout << describe_orbits(*scene, scene_orbit_of(*scene));
  std::cout << "ok: " << path << " is a valid scene\n";
  return code(Exit::Ok);
}

struct DfaArgs {
  std::string formula;
  std::string file;
  std::string scene;
  std::string format = "text";
  std::string output;
  std::string accepts;
  bool accepts_given = false;
};

int cmd_dfa(const DfaArgs& a) {
  Diagnostics diags;
  SourceMap sources;
  FormulaManager fm;
  Formula f;
  std::string title = "formula";
  int sources_given = (!a.formula.empty()) + (!a.file.empty()) + (!a.scene.empty());
  if (sources_given != 1) {
    std::fprintf(stderr, "rsc dfa: give exactly one of FORMULA, --file F or --scene S\n");
    return code(Exit::Usage);
  }
  if (!a.scene.empty()) {
    std::optional<Scene> scene = load_scene(a.scene, fm, diags, sources);
    if (!scene) {
      print_diags(diags, sources);
      return code(exit_for(failure_status(diags)));
    }
    f = scene->task.formula;
    title = scene->name + " task";
  } else {
    std::string text = a.formula, name = "<formula>";
    if (!a.file.empty()) {
      if (!read_file(a.file, text)) {
        std::fprintf(stderr, "%s: error: cannot read the file\n", a.file.c_str());
        return code(Exit::Input);
      }
      name = a.file;
      title = std::filesystem::path(a.file).stem().string();
    }
    sources.add(name, text);
    ParseResult pr = parse_ltlf(text, fm, diags, {name, 1, 1});
    if (pr.formula.is_null() || diags.has_errors()) {
      print_diags(diags, sources);
      return code(Exit::Input);
    }
    f = pr.formula;
  }
  const std::optional<Dfa> built = build_dfa(f, fm, diags);
  print_diags(diags, sources);
  if (!built) return code(exit_for(failure_status(diags)));
  const Dfa& dfa = *built;

  if (a.accepts_given) {
    std::string err;
    auto trace = parse_trace(a.accepts, dfa, &err);
    if (!trace) {
      std::fprintf(stderr, "<trace>: error: %s\n", err.c_str());
      return code(Exit::Input);
    }
    bool ok = dfa.accepts(*trace);
    std::cout << (ok ? "accepted" : "rejected") << "\n";
    return ok ? code(Exit::Ok) : code(Exit::Input);
  }

  std::string out;
  if (a.format == "text") {
    out = "formula: " + to_string(f) + "\nstates: " + std::to_string(dfa.num_states) + " (including the rejecting sink" +
          (dfa.sink() < 0 ? ": none" : "") + ")\naccepting: " + std::to_string(dfa.accepting_count()) + "\natoms: ";
    for (std::size_t i = 0; i < dfa.atoms.size(); ++i) out += (i ? ", " : "") + dfa.atoms[i];
    out += (dfa.atoms.empty() ? "(none)\n" : "\n");
  } else if (a.format == "json") {
    out = dfa_to_json(dfa);
  } else if (a.format == "dot" || a.format == "svg") {
    out = dfa_to_dot(dfa, title);
    if (a.format == "svg") {
      std::string err;
      auto svg = render_svg(out, &err);
      if (!svg) {
        std::fprintf(stderr, "rsc dfa: %s\n", err.c_str());
        return code(Exit::Internal);
      }
      out = std::move(*svg);
    }
  } else {
    std::fprintf(stderr, "rsc dfa: unknown format `%s` (use text, json, dot or svg)\n", a.format.c_str());
    return code(Exit::Usage);
  }
  if (a.output.empty()) {
    std::cout << out;
    return code(Exit::Ok);
  }
  std::filesystem::path p(a.output);
  OutputSet set(p.has_parent_path() ? p.parent_path().string() : ".");
  set.add(p.filename().string(), out);
  Diagnostics wd;
  if (!set.commit(wd)) {
    print_diags(wd, sources);
    return code(Exit::Output);
  }
  return code(Exit::Ok);
}

struct CompileArgs {
  std::string scene;
  std::string out;
  std::string stop_after;
  tool::SceneOverrides overrides;
  bool allow_losing = false;
  bool no_svg = false;
  bool no_abstraction_json = false;
  bool force_abstraction_json = false;
  std::uint64_t max_states = CompileOptions{}.max_game_nodes;
  bool density = false;
  bool quiet = false;
  bool view = false;
  int play_deviations = 1;
  int play_depth = 2;
  int play_nodes = 120;
  int scene_step = 0;
};

// `rsc compile --view`: the page of the directory just written (the scene is compiled
// again in memory: same input and seed, same strategy).
int view_after_compile(const CompileArgs& a, const std::string& out_dir) {
  tool::ViewArgs v;
  v.input = out_dir;
  v.scene = a.scene;
  v.overrides = a.overrides;
  v.quiet = a.quiet;
  return tool::cmd_view(v);
}

int cmd_compile(const CompileArgs& a) {
  CompileOptions o;
  o.out_dir = a.out.empty() ? "out/" + safe_stem(std::filesystem::path(a.scene).stem().string()) : a.out;
  if (a.stop_after.empty()) o.stop_after = StopAfter::All;
  else if (a.stop_after == "costmap") o.stop_after = StopAfter::Costmap;
  else {
    std::fprintf(stderr, "rsc compile: --stop-after takes `costmap`\n");
    return code(Exit::Usage);
  }
  a.overrides.apply(o);
  o.allow_losing = a.allow_losing;
  o.svg = !a.no_svg;
  o.abstraction_json = !a.no_abstraction_json;
  o.force_abstraction_json = a.force_abstraction_json;
  o.max_game_nodes = a.max_states;
  o.density_check = a.density;
  o.play_deviations = a.play_deviations;
  o.play_depth = a.play_depth;
  o.max_svg_nodes = static_cast<std::size_t>(a.play_nodes);
  o.scene_svg_step = a.scene_step;
  tool::Progress progress(!a.quiet);
  o.progress = [&](std::string_view stage, std::size_t done, std::size_t total) { progress.update(stage, done, total); };

  Diagnostics diags;
  SourceMap sources;
  CompileResult r = compile_scene(a.scene, o, diags, sources);
  progress.finish();
  print_diags(diags, sources);
  if (!a.quiet && !r.stages.empty()) {
    for (const StageFigure& s : r.stages) std::fprintf(stdout, "  %-10s %8.3f s  %s\n", s.stage.c_str(), s.seconds, s.sizes.c_str());
  }
  if (r.status == CompileResult::Status::Ok || r.status == CompileResult::Status::NotWinning) {
    const bool winning = r.status == CompileResult::Status::Ok;
    std::cout << r.summary;
    if (!winning && !r.why.empty()) std::cout << r.why;
    if (!a.quiet)
      for (const std::string& w : r.written) std::cout << "  wrote " << w << (winning ? "" : " (marked not winning)") << "\n";
    if (!winning && r.written.empty()) {
      const bool solved = std::any_of(r.stages.begin(), r.stages.end(), [](const StageFigure& s) { return s.stage == "game"; });
      if (!solved) std::cout << "no outputs written (the compile stopped before the game: there is no table to write)\n";
      else if (!a.allow_losing) std::cout << "no outputs written (use --allow-losing to write the table anyway)\n";
    }
    if (a.view && (winning || !r.written.empty())) {
      const int rc = view_after_compile(a, o.out_dir);
      if (winning || (rc != code(Exit::Ok) && rc != code(Exit::NotWinning))) return rc;
    }
  }
  return code(exit_for(r.status));
}

int cmd_show(const std::string& path) {
  Exit e = Exit::Ok;
  auto table = tool::load_table(path, e);
  if (!table) return code(e);
  std::cout << rt::describe_table(*table);
  return code(Exit::Ok);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rsc: compiles pick-and-place scenes and LTLf tasks into reactive strategies that finish the task\n"
               "within a budget against at most k human interferences (He et al., RA-L 2019)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rsc 0.2.0");

  std::string check_path;
  auto* check = app.add_subcommand("check", "Validate a scene; print what it declares or every error in it");
  check->add_option("scene", check_path, "The .rscene file")->required();

  DfaArgs dfa;
  auto* dfa_cmd = app.add_subcommand("dfa", "Translate an LTLf formula to its minimal DFA");
  dfa_cmd->add_option("formula", dfa.formula, "The formula, e.g. 'F a & G(b -> X c)'");
  dfa_cmd->add_option("--file", dfa.file, "Read the formula from a file");
  dfa_cmd->add_option("--scene", dfa.scene, "Use the task of a scene");
  dfa_cmd->add_option("--format", dfa.format, "text (summary), json (rsc-dfa/1), dot or svg")
      ->check(CLI::IsMember({"text", "json", "dot", "svg"}));
  dfa_cmd->add_option("-o,--output", dfa.output, "Write to this file instead of standard output");
  auto* acc = dfa_cmd->add_option("--accepts", dfa.accepts,
                                  "Is this trace accepted? Steps separated by ';', true atoms by ',': 'a,b;b;;c'");

  CompileArgs ca;
  auto* comp = app.add_subcommand("compile", "Compile a scene into a strategy table, JSON, DOT/SVG diagrams and a report");
  comp->add_option("scene", ca.scene, "The .rscene file")->required();
  comp->add_option("-o,--output", ca.out, "Output directory (default out/NAME)");
  comp->add_option("--stop-after", ca.stop_after, "Stop after a stage: costmap")->check(CLI::IsMember({"costmap"}));
  tool::add_override_options(*comp, ca.overrides);
  comp->add_flag("--allow-losing", ca.allow_losing, "Write the table even when no winning strategy exists (marked)");
  comp->add_flag("--no-svg", ca.no_svg, "Do not render SVGs");
  comp->add_flag("--no-abstraction-json", ca.no_abstraction_json, "Do not write NAME.abstraction.json");
  comp->add_flag("--force-abstraction-json", ca.force_abstraction_json,
                 "Write NAME.abstraction.json however large (by default it is left out above " +
                     std::to_string(kMaxAbstractionJsonStates) + " reachable states, with a note)");
  comp->add_option("--max-states", ca.max_states,
                   "Refuse games estimated above this many nodes (default " + std::to_string(ca.max_states) +
                       ", about 45 bytes each)")
      ->check(CLI::PositiveNumber);
  comp->add_flag("--density-check", ca.density, "Rebuild the costmap with 2x milestones and report how costs change");
  comp->add_flag("-q,--quiet", ca.quiet, "Print only diagnostics and the outcome: no progress, stage figures or written files");
  comp->add_flag("--view", ca.view, "Also write the viewer page NAME.html (as `rsc view`)");
  comp->add_option("--play-deviations", ca.play_deviations, "Strategy SVG: worst human moves drawn at each step (default 1)")
      ->check(CLI::Range(0, 100));
  comp->add_option("--play-depth", ca.play_depth, "Strategy SVG: robot steps drawn after each human move (default 2)")
      ->check(CLI::Range(0, 50));
  comp->add_option("--play-nodes", ca.play_nodes, "Strategy SVG: node budget (default 120)")->check(CLI::Range(10, 5000));
  comp->add_option("--scene-step", ca.scene_step,
                   "Scene SVG: sweep the motion of this step of the nominal play (default 0: the costliest)")
      ->check(CLI::Range(0, 1000));

  std::string show_path;
  auto* show = app.add_subcommand("show", "Print the header of a strategy table, checked by the runtime's loader");
  show->add_option("table", show_path, "The .rstrat file")->required();

  tool::ExplainArgs ex;
  auto* explain = app.add_subcommand("explain", "What the robot does from the start and how it answers each human move");
  explain->add_option("input", ex.input, "A .rstrat table or a .rscene scene")->required();
  explain->add_option("--depth", ex.depth, "Robot actions along every branch")->check(CLI::Range(0, 50));
  explain->add_flag("--worst", ex.worst, "Only the worst-case human's choice at each human turn (one branch)");
  explain->add_option("--human-depth", ex.human_depth, "Human moves shown along a branch; beyond, the robot alone")
      ->check(CLI::Range(0, 1000));
  explain->add_flag("--hide-noop", ex.hide_noop, "Leave out human moves that change no state (Else to Else)");

  tool::ViewArgs view;
  auto* view_cmd = app.add_subcommand("view", "Write NAME.html: the workcell in 3D and the strategy as a play you steer");
  tool::add_view_options(*view_cmd, view);

  tool::SimulateArgs sim;
  auto* simulate = app.add_subcommand("simulate", "Play a strategy in closed loop against a human model");
  tool::add_simulate_options(*simulate, sim);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? code(Exit::Ok) : code(Exit::Usage);
  }
  try {
    if (*check) return cmd_check(check_path);
    if (*dfa_cmd) {
      dfa.accepts_given = acc->count() > 0;
      return cmd_dfa(dfa);
    }
    if (*comp) return cmd_compile(ca);
    if (*show) return cmd_show(show_path);
    if (*explain) return tool::cmd_explain(ex);
    if (*simulate) return tool::cmd_simulate(sim);
    if (*view_cmd) return tool::cmd_view(view);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rsc: internal error: %s\n", e.what());
    return code(Exit::Internal);
  }
  return code(Exit::Usage);
}
