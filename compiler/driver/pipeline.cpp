#include "compiler/driver/pipeline.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>

#include "compiler/dfa/dfa.hpp"
#include "compiler/dfa/dfa_emit.hpp"
#include "compiler/emit/output.hpp"
#include "compiler/emit/render.hpp"
#include "compiler/emit/scene_svg.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "compiler/game/missing.hpp"
#include "compiler/motion/lint.hpp"
#include "compiler/game/game_emit.hpp"
#include "compiler/game/real_strategy.hpp"
#include "compiler/motion/motion.hpp"
#include "compiler/world/world.hpp"
#include "lang/scene.hpp"
#include "lang/text.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {

namespace {

// ", on-the-fly: bounds 40.1, 80.2, 95.5 (the last proves E_p), 1234 nodes expanded, 12 MB"
std::string search_figures(const GameStats& gs) {
  if (gs.solver != "on-the-fly") return gs.solver.empty() ? "" : ", " + gs.solver;
  std::string out = ", on-the-fly: bound" + std::string(gs.bounds.size() > 1 ? "s " : " ");
  for (std::size_t i = 0; i < gs.bounds.size(); ++i) out += (i > 0 ? ", " : "") + format_value(gs.bounds[i]);
  out += ", " + std::to_string(gs.expanded) + " nodes expanded, " + std::to_string((gs.bytes + (1u << 19)) >> 20) + " MB";
  return out;
}

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A free-hand endpoint at an Else sample that no path leaves unconditionally.
struct TrapSample {
  std::uint32_t position = 0;
  std::uint32_t grasp = 0;
};

/// Else samples (one entry each, first trapping grasp) whose free-hand pre-grasp has no rule
/// to home with an empty condition: with the hand left there, leaving needs some other
/// position empty, which the human can prevent for good (docs/architecture.md "Else
/// samples"). Empty when home itself has no free-hand rule (nothing to compare with).
std::vector<TrapSample> trap_else_samples(const Costmap& cm, const Scene& scene) {
  std::vector<TrapSample> out;
  if (!scene.else_region || cm.roadmaps.empty() || cm.at(0, Costmap::home_endpoint(), Costmap::home_endpoint()).empty())
    return out;
  for (std::uint32_t p = cm.num_locations; p < cm.num_positions; ++p) {
    for (std::uint32_t g = 0; g < cm.num_grasps; ++g) {
      if (!cm.pregrasp[p * cm.num_grasps + g]) continue;
      bool free_exit = false;
      for (const CostRule& r : cm.at(0, cm.endpoint(p, g), Costmap::home_endpoint())) free_exit = free_exit || r.cond.empty();
      if (!free_exit) {
        out.push_back({p, g});
        break;
      }
    }
  }
  return out;
}

/// The spoiling play ends with the robot blocked while its empty hand hovers at an Else sample
/// or is aligned with an object in Else: only then can an Else sample that traps the hand be
/// the reason.
bool spoil_traps_free_hand_in_else(const GameSolution& sol) {
  if (sol.spoil.empty() || sol.spoil.back().kind != PlayStep::Kind::Blocked) return false;
  const Abstraction& abs = sol.abstraction();
  const AbsState st = abs.decode(sol.spoil.back().state);
  for (int v : st.loc)
    if (abs.is_hand(v)) return false;  // holding: the free hand is not involved
  if (st.ee.kind == EndEffector::Kind::Hover) return st.ee.location == abs.else_value();
  return st.ee.kind == EndEffector::Kind::At && st.loc[static_cast<std::size_t>(st.ee.object)] == abs.else_value();
}

/// "(0.312, -0.447)": the x, y of a pose, for messages.
std::string xy_text(const Eigen::Isometry3d& pose) {
  return "(" + format_fixed(pose.translation().x(), 3) + ", " + format_fixed(pose.translation().y(), 3) + ")";
}


// Every parameter that influenced the result (STYLE.md 7), echoed into the report and the
// strategy table's header.
std::vector<std::pair<std::string, std::string>> parameters_of(const Scene& s, int threads,
                                                               const std::vector<std::array<double, 3>>& else_excluded) {
  std::vector<std::pair<std::string, std::string>> p;
  p.emplace_back("algorithm", algorithm_name(s.planner.algorithm));
  p.emplace_back("seed", std::to_string(s.planner.seed));
  p.emplace_back("milestones", std::to_string(s.planner.milestones));
  p.emplace_back("neighbors", std::to_string(s.planner.neighbors));
  p.emplace_back("resolution", format_fixed(s.planner.resolution, 6));
  p.emplace_back("else_samples", std::to_string(s.else_region ? s.else_region->samples : 0));
  p.emplace_back("cost.grasp", format_fixed(s.costs.grasp, 6));
  p.emplace_back("cost.place", format_fixed(s.costs.place, 6));
  p.emplace_back("cost.per_radian", format_fixed(s.costs.per_radian, 6));
  p.emplace_back("cost.metric", metric_name(s.costs.metric));
  p.emplace_back("budget", format_fixed(s.task.budget, 6));
  p.emplace_back("human_moves", std::to_string(s.task.human_moves));
  // Joint weights change every motion cost; echoed when they are not the default (all 1).
  bool weighted = false;
  for (double w : s.costs.joint_weights) weighted = weighted || w != 1.0;
  if (weighted) {
    std::string ws;
    for (double w : s.costs.joint_weights) ws += (ws.empty() ? "" : ",") + format_fixed(w, 6);
    p.emplace_back("cost.joint_weights", ws);
  }
  if (!else_excluded.empty()) p.emplace_back(std::string(kElseExcludedParameter), encode_else_excluded(else_excluded));
  (void)threads;  // results are identical for any thread count, so it is not echoed
  return p;
}

bool add_svg(OutputSet& out, const std::string& name, const std::string& dot, Diagnostics& diags) {
  std::string err;
  auto svg = render_svg(dot, &err);
  if (!svg) {
    diags.warning({name, 0, 0}, "could not render SVG: " + err);
    return false;
  }
  out.add(name, std::move(*svg));
  return true;
}

}  // namespace

CompileResult::Status failure_status(const Diagnostics& diags) {
  return has_resource_limit_error(diags) ? CompileResult::Status::ResourceLimit : CompileResult::Status::InputError;
}

namespace {

/// One run of the stages, with the Else sample draws `else_excluded` skipped.
std::unique_ptr<Compiled> compile_attempt(const std::string& path, const CompileOptions& opts,
                                          const std::vector<std::array<double, 3>>& else_excluded, Diagnostics& diags,
                                          SourceMap& sources) {
  auto c = std::make_unique<Compiled>();
  c->else_excluded = else_excluded;
  auto stage = [&](const std::string& name, Clock::time_point t0, std::string sizes) {
    c->stages.push_back({name, since(t0), std::move(sizes)});
  };
  // Every stage fails the same way: errors in `diags`, whose codes say why.
  auto fail = [&]() {
    c->status = failure_status(diags);
    return std::move(c);
  };

  // --- scene
  auto t0 = Clock::now();
  c->scene = load_scene(path, c->fm, diags, sources);
  if (!c->scene) return fail();
  Scene& scene = *c->scene;
  if (opts.algorithm) {
    if (*opts.algorithm == "recursive") scene.planner.algorithm = PlannerSpec::Algorithm::Recursive;
    else if (*opts.algorithm == "start-goal") scene.planner.algorithm = PlannerSpec::Algorithm::StartGoal;
    else {
      diags.error({"--algorithm", 0, 0}, "unknown algorithm `" + *opts.algorithm + "`", "use recursive or start-goal");
      return fail();
    }
  }
  // Overrides are checked against the same limits as the scene keys, at the flag.
  if (opts.milestones && *opts.milestones < 1) {
    diags.error({"--milestones", 0, 0}, "`--milestones` must be at least 1, not " + std::to_string(*opts.milestones));
    return fail();
  }
  if (opts.milestones && *opts.milestones > limits::kMaxMilestones) {
    diags.limit_error({"--milestones", 0, 0},
                      "`--milestones` is " + std::to_string(*opts.milestones) + "; the limit is " +
                          std::to_string(limits::kMaxMilestones),
                      "2000 (the default) to 20000 milestones suffice for a 6-joint arm");
    return fail();
  }
  if (opts.human_moves && *opts.human_moves < 0) {
    diags.error({"--human-moves", 0, 0}, "the number of human moves k must not be negative, not " +
                                             std::to_string(*opts.human_moves));
    return fail();
  }
  if (opts.human_moves && *opts.human_moves > limits::kMaxHumanMoves) {
    diags.limit_error({"--human-moves", 0, 0}, "`--human-moves` is " + std::to_string(*opts.human_moves) +
                                                   "; the limit is " + std::to_string(limits::kMaxHumanMoves));
    return fail();
  }
  if (opts.budget && !(*opts.budget > 0 && std::isfinite(*opts.budget))) {
    diags.error({"--budget", 0, 0}, "the budget E must be a finite number greater than 0");
    return fail();
  }
  if (opts.seed) scene.planner.seed = *opts.seed;
  if (opts.milestones) scene.planner.milestones = *opts.milestones;
  if (opts.human_moves) scene.task.human_moves = *opts.human_moves;
  if (opts.budget) scene.task.budget = *opts.budget;
  const int threads = opts.threads >= 0 ? opts.threads : scene.planner.threads;
  stage("scene", t0, std::to_string(scene.objects.size()) + " objects, " + std::to_string(scene.locations.size()) +
                         " locations, " + std::to_string(scene.grasps.size()) + " grasps");

  // --- DFA (cheap; first, so a bad task fails before motion planning)
  t0 = Clock::now();
  c->dfa = build_dfa(scene.task.formula, c->fm, diags);
  if (!c->dfa) return fail();
  stage("dfa", t0, std::to_string(c->dfa->num_states) + " states, " + std::to_string(c->dfa->accepting_count()) +
                       " accepting, " + std::to_string(c->dfa->atoms.size()) + " atoms");
  if (c->dfa->accepting_count() == 0) {
    // No trace satisfies the task: say so before any motion planning.
    diags.error(scene.task.formula_loc, "the task formula is unsatisfiable: its automaton has no accepting state, so no "
                                        "strategy can complete it",
                "look at the automaton with `rsc dfa --scene " + path + "`; a G(...) over the whole trace often "
                "forbids the very state the F(...) asks for");
    c->status = CompileResult::Status::NotWinning;  // a located error, and no strategy
    return c;
  }
  {
    // The initial state's letter fixes the first DFA step; if no accepting state can be
    // reached from there by any letters, the task is lost before any motion: say so now.
    const Dfa& dfa = *c->dfa;
    std::uint64_t letter = 0;
    for (std::size_t b = 0; b < dfa.atoms.size(); ++b)
      for (const Proposition& p : scene.propositions) {
        if (p.atom != dfa.atoms[b] || p.kind != Proposition::Kind::At) continue;
        for (int o : p.objects)
          if (o >= 0 && static_cast<std::size_t>(o) < scene.objects.size() && scene.objects[static_cast<std::size_t>(o)].initial == p.location)
            letter |= std::uint64_t{1} << b;
      }
    const std::uint32_t q1 = dfa.step(dfa.initial, letter);
    std::vector<char> seen(dfa.num_states, 0);
    std::vector<std::uint32_t> todo{q1};
    seen[q1] = 1;
    bool reachable = false;
    while (!todo.empty() && !reachable) {
      const std::uint32_t q = todo.back();
      todo.pop_back();
      reachable = dfa.accepting[q] != 0;
      for (std::uint32_t e = dfa.edge_begin[q]; e < dfa.edge_begin[q + 1]; ++e)
        if (!seen[dfa.edges[e].dst]) seen[dfa.edges[e].dst] = 1, todo.push_back(dfa.edges[e].dst);
    }
    if (!reachable) {
      diags.error(scene.task.formula_loc,
                  "the task cannot be completed from the initial state: after its first letter (the objects where "
                  "the scene puts them) no accepting state of the automaton can be reached, whatever happens",
                  "a G(...) or an initial !at(...) of the formula is already false at the start; look at the automaton "
                  "with `rsc dfa --scene " + path + "`");
      c->status = CompileResult::Status::NotWinning;
      return c;
    }
  }

  // --- world
  t0 = Clock::now();
  if (opts.progress) opts.progress("world", 0, 1);
  WorldOptions wopts;
  wopts.else_excluded = else_excluded;
  c->world = World::build(scene, diags, wopts);
  if (!c->world) return fail();
  if (opts.progress) opts.progress("world", 1, 1);
  const World& world = *c->world;
  stage("world", t0, std::to_string(world.dof()) + " joints, " + std::to_string(world.num_positions()) +
                         " positions (" + std::to_string(world.num_positions() - world.num_locations()) +
                         " Else samples), " + std::to_string(world.shapes().size()) + " object shapes");
  t0 = Clock::now();
  const std::size_t world_diags_before = diags.items().size();
  lint_world(scene, world, diags);
  const double world_lint_seconds = since(t0);
  const std::size_t world_lint_warnings = diags.items().size() - world_diags_before;

  // --- costmap
  t0 = Clock::now();
  CostmapOptions copts;
  copts.threads = threads;
  copts.progress = opts.progress;
  copts.stats = &c->costmap_stats;
  c->costmap = build_costmap(scene, world, diags, copts);
  if (!c->costmap) return fail();
  std::size_t milestones = 0, edges = 0, checks = 0, rules = 0;
  for (const RoadmapInfo& r : c->costmap->roadmaps) {
    milestones += r.milestones;
    edges += r.edges;
    checks += r.collision_checks;
  }
  for (const auto& rs : c->costmap->rules) rules += rs.size();
  stage("costmap", t0, std::to_string(c->costmap->roadmaps.size()) + " roadmaps, " + std::to_string(milestones) +
                           " milestones, " + std::to_string(edges) + " edges, " + std::to_string(checks) +
                           " collision checks, " + std::to_string(rules) + " rules, " +
                           std::to_string(c->costmap->paths.size()) + " witness paths");
  t0 = Clock::now();
  const std::size_t diags_before = diags.items().size();
  lint_geometry(scene, world, *c->costmap, diags);
  c->stages.push_back({"lint", since(t0) + world_lint_seconds,
                       std::to_string(diags.items().size() - diags_before + world_lint_warnings) + " geometry warning(s)"});
  if (opts.stop_after != StopAfter::All) {
    c->status = CompileResult::Status::Ok;
    return c;
  }

  // --- abstraction and game
  t0 = Clock::now();
  c->abstraction = Abstraction::build(scene, *c->costmap, *c->dfa, diags);
  if (!c->abstraction) return fail();
  c->abstraction->set_symmetry(opts.symmetry);
  if (std::string orbits = describe_orbits(scene, c->abstraction->orbit_of()); !orbits.empty()) {
    // Interchangeable objects (docs/semantics.md "Symmetry"), one orbit per line.
    while (!orbits.empty() && orbits.back() == '\n') orbits.pop_back();
    for (std::size_t at; (at = orbits.find('\n')) != std::string::npos;) orbits.replace(at, 1, "; ");
    if (!c->abstraction->symmetric()) orbits += " (reduction off: --symmetry off)";
    c->stages.push_back({"symmetry", since(t0), orbits});
  }
  GameOptions gopts = GameOptions::from_scene(scene);
  gopts.max_game_nodes = opts.max_game_nodes;
  gopts.solver = opts.solver;
  if (opts.progress) opts.progress("game", 0, 1);
  c->solution = solve_game(*c->abstraction, gopts, diags);
  if (!c->solution) return fail();
  if (opts.progress) opts.progress("game", 1, 1);
  const GameStats& gs = c->solution->stats;
  stage("game", t0, std::to_string(gs.states) + " abstract states, " + std::to_string(gs.product) +
                        " (state, q) pairs, " + std::to_string(gs.game_nodes) + " game nodes, " +
                        std::to_string(gs.robot_edges) + " robot + " + std::to_string(gs.human_edges) +
                        " human edges, " + std::to_string(c->solution->rows.size()) + " strategy rows" +
                        search_figures(gs));
  c->status = c->solution->winning ? CompileResult::Status::Ok : CompileResult::Status::NotWinning;
  return c;
}

// A motion of the nominal play (the human never moves) for NAME.scene.svg: that of robot
// step `chosen` (1-based), or the costliest when `chosen` is 0.
std::optional<SceneSvgMotion> nominal_motion(const GameSolution& sol, const Costmap& cm, int chosen) {
  const Abstraction& abs = sol.abstraction();
  std::optional<SceneSvgMotion> best;
  double best_cost = -1;
  const RealStrategy real(sol);  // real objects (docs/semantics.md "Symmetry")
  StateId s = real.reduced() ? abs.initial() : sol.start_state;
  std::uint32_t q = sol.start_q;
  for (int step = 1; step <= 1000 && !sol.accepting(q); ++step) {
    const std::optional<StrategyRow> row = real.choice(s, q, sol.human_moves);
    if (!row) break;
    const bool take = chosen > 0 ? step == chosen : row->cost > best_cost;
    if (row->roadmap >= 0 && row->argmax >= 0 && take) {
      const WitnessPair& wp = row->witnesses[static_cast<std::size_t>(row->argmax)];
      if (wp.path < cm.paths.size() && !cm.paths[wp.path].empty()) {
        best_cost = row->cost;
        best = SceneSvgMotion{cm.paths[wp.path], cm.roadmaps[static_cast<std::size_t>(row->roadmap)].shape,
                              cm.roadmaps[static_cast<std::size_t>(row->roadmap)].grasp,
                              "step " + std::to_string(step) + " of the nominal play: " + abs.action_name(row->action) +
                                  ", cost " + format_value(row->cost) + (chosen > 0 ? "" : " (the costliest motion)")};
      }
    }
    s = row->next;
    q = row->next_q;
  }
  return best;
}

}  // namespace

std::unique_ptr<Compiled> compile_in_memory(const std::string& path, const CompileOptions& opts,
                                            Diagnostics& diags, SourceMap& sources) {
  // A scene without a winning strategy is compiled again (at most kTrapRounds - 1 times)
  // when some Else sample is a trap for the free hand (trap_else_samples): those draws are
  // skipped and replaced by the next ones (docs/architecture.md "Else samples").
  constexpr int kTrapRounds = 4;
  std::vector<std::array<double, 3>> excluded;
  Diagnostics notes;
  std::vector<StageFigure> earlier;  // one per attempt whose Else samples were redrawn
  for (int round = 0;; ++round) {
    Diagnostics d;
    const auto t0 = Clock::now();
    std::unique_ptr<Compiled> c = compile_attempt(path, opts, excluded, d, sources);
    std::vector<TrapSample> traps;
    if (round + 1 < kTrapRounds && c->solution && !c->solution->winning && c->costmap && c->scene && c->world &&
        spoil_traps_free_hand_in_else(*c->solution))
      traps = trap_else_samples(*c->costmap, *c->scene);
    if (traps.empty()) {
      c->stages.insert(c->stages.begin(), earlier.begin(), earlier.end());
      diags.append(notes);
      diags.append(d);
      return c;
    }
    std::string skipped;
    for (const TrapSample& t : traps) {
      const Eigen::Isometry3d& pose = c->world->position_pose(t.position);
      skipped += (skipped.empty() ? "" : ", ") + xy_text(pose);
      notes.note(c->scene->else_region->loc,
                 "no winning strategy with the Else sample at " + xy_text(pose) + ": with the free hand at its `" +
                     c->scene->grasps[t.grasp].name +
                     "` pre-grasp no path leaves it unless another position is empty; it is redrawn and the scene "
                     "compiled again",
                 "docs/architecture.md, \"Else samples\"");
      excluded.push_back({pose.translation().x(), pose.translation().y(), pose.translation().z()});
    }
    earlier.push_back(StageFigure{"attempt " + std::to_string(round + 1), since(t0),
                                  "not winning; Else sample(s) " + skipped + " trapped the hand: redrawn"});
  }
}

CompileResult compile_scene(const std::string& path, const CompileOptions& opts, Diagnostics& diags,
                            SourceMap& sources) {
  CompileResult res;
  auto t_all = Clock::now();
  std::unique_ptr<Compiled> c = compile_in_memory(path, opts, diags, sources);
  res.stages = c->stages;
  if (!c->costmap) {
    res.status = c->status;
    return res;
  }
  const Scene& scene = *c->scene;
  const Costmap& costmap = *c->costmap;
  const int threads = opts.threads >= 0 ? opts.threads : scene.planner.threads;
  const std::string stem = safe_stem(scene.name);
  OutputSet out(opts.out_dir);
  const auto t_emit = Clock::now();  // the outputs, the costmap's included ("emit"; density apart)
  double density_seconds = 0;

  out.add(stem + ".costmap.json", costmap_to_json(costmap, scene));
  std::string cm_dot = costmap_to_dot(costmap, scene);
  if (opts.svg) {
    // The picture draws at most max_costmap_svg_edges pairs; the DOT file keeps them all.
    std::size_t dropped = 0;
    std::string svg_dot = costmap_to_dot(costmap, scene, opts.max_costmap_svg_edges, &dropped);
    if (add_svg(out, stem + ".costmap.svg", dropped > 0 ? svg_dot : cm_dot, diags) && dropped > 0)
      diags.note({stem + ".costmap.svg", 0, 0},
                 "draws " + std::to_string(opts.max_costmap_svg_edges) + " of the " +
                     std::to_string(opts.max_costmap_svg_edges + dropped) +
                     " position pairs (home's and the cheapest), as its note says: a complete graph of that many "
                     "labelled edges is neither readable nor quick to lay out",
                 stem + ".costmap.dot and " + stem + ".costmap.json hold every pair (docs/architecture.md, \"Outputs that scale\")");
  }
  out.add(stem + ".costmap.dot", std::move(cm_dot));
  std::string costmap_text = costmap_report(costmap, scene, &c->costmap_stats);
  std::string density_text;
  if (opts.density_check) {
    auto t1 = Clock::now();
    CostmapOptions dopts;
    dopts.threads = threads;
    dopts.progress = opts.progress;
    auto dc = costmap_density_check(scene, *c->world, costmap, diags, dopts);
    if (dc) {
      density_text = "density check (2x milestones): " + std::to_string(dc->compared) + " costs compared, mean change " +
                     format_fixed(100 * dc->mean_rel_change, 2) + "%, max " + format_fixed(100 * dc->max_rel_change, 2) + "%, " +
                     std::to_string(dc->only_dense) + " found only with 2x, " + std::to_string(dc->only_base) +
                     " lost with 2x\n";
    }
    density_seconds = since(t1);
    res.stages.push_back({"density", density_seconds, "2x milestones"});
  }

  auto write_report = [&](const std::string& outcome) {
    std::ostringstream r;
    r << "rsc compile report\n";
    r << "scene: " << scene.name << "\n";
    r << "parameters:\n";
    for (const auto& [k, v] : parameters_of(scene, threads, c->else_excluded)) r << "  " << k << " = " << v << "\n";
    r << "stages:\n";
    for (const StageFigure& s : res.stages) {
      char line[96];
      std::snprintf(line, sizeof line, "  %-12s %9.3f s  ", s.stage.c_str(), s.seconds);
      r << line << s.sizes << "\n";
    }
    r << "costmap:\n" << costmap_text;
    if (!density_text.empty()) r << density_text;
    r << "result: " << outcome << "\n";
    res.report = r.str();
    out.add(stem + ".report.txt", res.report);
  };

  if (opts.stop_after != StopAfter::All) {
    write_report("stopped after the costmap stage");
    res.status = out.commit(diags) ? CompileResult::Status::Ok : CompileResult::Status::OutputError;
    res.written = out.paths();
    res.summary = costmap_text;
    return res;
  }
  if (!c->solution) {
    res.status = c->status;
    return res;
  }
  const GameSolution& sol = *c->solution;
  res.value = sol.value;
  res.winning = sol.winning;

  // --- outputs
  std::string outcome = std::string(sol.winning ? "WINNING" : "NOT WINNING") + ": E_p = " + format_fixed(sol.value) +
                        (sol.winning ? " <= E = " : (std::isinf(sol.value) ? " (the task cannot be guaranteed), E = " : " > E = ")) +
                        format_fixed(scene.task.budget) + " with k = " + std::to_string(scene.task.human_moves) + " human moves";
  if (!sol.winning) {
    res.why = explain_strategy(sol, 0);
    // Impossible even without human moves: say which motions are missing, in geometry,
    // rather than a spoiling play of filler human moves.
    if (std::isinf(sol.human_value(sol.start_state, sol.start_q, 0))) {
      const std::string missing = explain_missing_motions(*c->abstraction);
      if (!missing.empty()) res.why = missing;
    }
  }
  if (!sol.winning && !opts.allow_losing) {
    res.stages.push_back({"emit", since(t_emit) - density_seconds, "nothing written (not winning)"});
    res.stages.push_back({"total", since(t_all), ""});
    res.status = CompileResult::Status::NotWinning;
    res.summary = outcome + "\n";
    return res;
  }
  auto table = make_strategy_table(scene, costmap, *c->dfa, sol, parameters_of(scene, threads, c->else_excluded), diags,
                                   &*c->world);
  if (!table) {
    res.status = CompileResult::Status::InputError;
    return res;
  }
  out.add(stem + ".rstrat", rt::write_table(*table));
  if (!out.stream(stem + ".strategy.json", [&](std::ostream& o) { write_strategy_json(sol, o); }, diags)) {
    res.status = CompileResult::Status::OutputError;
    return res;
  }
  if (opts.abstraction_json) {
    // Streamed (its size grows with the states, 2 to 3 KB each), and left out by default
    // above max_abstraction_json_states: the search stops there, so the check is cheap.
    const Abstraction& abs = *c->abstraction;
    const std::optional<std::vector<StateId>> states = reachable_states(
        abs, opts.force_abstraction_json ? std::numeric_limits<std::uint64_t>::max() : opts.max_abstraction_json_states);
    if (states) {
      if (!out.stream(stem + ".abstraction.json", [&](std::ostream& o) { write_abstraction_json(abs, *states, o); },
                      diags)) {
        res.status = CompileResult::Status::OutputError;
        return res;
      }
    } else {
      diags.note({stem + ".abstraction.json", 0, 0},
                 "not written: more than " + std::to_string(opts.max_abstraction_json_states) +
                     " abstract states are reachable, the limit for this listing of every state and action (2 to 3 KB "
                     "a state)",
                 "`rsc compile --force-abstraction-json` writes it however large (CompileOptions::force_abstraction_json); "
                 "`--no-abstraction-json` leaves it out without this note");
    }
  }
  out.add(stem + ".dfa.json", dfa_to_json(*c->dfa));
  // The automaton's picture: its readable guards and layout grow much faster than the
  // automaton (256 states: 7 s for the DOT text, minutes for the layout), so above
  // max_dfa_picture_states only NAME.dfa.json is written.
  const bool dfa_picture = c->dfa->num_states <= opts.max_dfa_picture_states;
  std::string dfa_dot = dfa_picture ? dfa_to_dot(*c->dfa, scene.name + " task") : std::string();
  if (!dfa_picture)
    diags.note({stem + ".dfa.dot", 0, 0},
               std::string("not written, nor ") + stem + ".dfa.svg: the task automaton has " +
                   std::to_string(c->dfa->num_states) + " states, more than the " +
                   std::to_string(opts.max_dfa_picture_states) +
                   " a picture is drawn for (its guards and layout would take longer than the compile)",
               stem + ".dfa.json holds the automaton; `rsc dfa --scene " + path +
                   " --format svg -o FILE` draws it however large");
  bool strat_dot_cut = false;
  std::string strat_dot = strategy_to_dot(sol, opts.max_dot_nodes, &strat_dot_cut);
  if (strat_dot_cut)
    diags.note({stem + ".strategy.dot", 0, 0},
               "holds the first " + std::to_string(opts.max_dot_nodes) +
                   " nodes of the reachable strategy graph (breadth-first from the start), as its `truncated` note "
                   "node says",
               stem + ".strategy.json holds every row; " + stem + ".strategy.svg draws the play tree");
  if (opts.svg) {
    if (dfa_picture) add_svg(out, stem + ".dfa.svg", dfa_dot, diags);
    // The picture is the play tree (nominal play, worst deviations, answers), which people
    // can follow; NAME.strategy.dot keeps the raw graph up to its cap, NAME.play.dot is the
    // picture's source.
    PlayTreeOptions popts;
    popts.max_nodes = opts.max_svg_nodes;
    popts.deviations = opts.play_deviations;
    popts.depth = opts.play_depth;
    std::string play_dot = strategy_play_tree_dot(sol, popts);
    add_svg(out, stem + ".strategy.svg", play_dot, diags);
    out.add(stem + ".play.dot", std::move(play_dot));
    // Top and side views with the swept volume of the nominal play's costliest motion.
    const std::optional<SceneSvgMotion> motion = nominal_motion(sol, *c->costmap, opts.scene_svg_step);
    out.add(stem + ".scene.svg", scene_to_svg(*c->world, motion ? &*motion : nullptr));
  }
  if (dfa_picture) out.add(stem + ".dfa.dot", std::move(dfa_dot));
  out.add(stem + ".strategy.dot", std::move(strat_dot));
  res.stages.push_back({"emit", since(t_emit) - density_seconds, std::to_string(table->rows.size()) + " table rows, " +
                                                std::to_string(table->paths.size()) + " witness paths"});
  res.stages.push_back({"total", since(t_all), ""});
  write_report(outcome);
  if (!out.commit(diags)) {
    res.status = CompileResult::Status::OutputError;
    return res;
  }
  res.written = out.paths();
  res.summary = outcome + "\n";
  res.status = sol.winning ? CompileResult::Status::Ok : CompileResult::Status::NotWinning;
  return res;
}

}  // namespace rsc
