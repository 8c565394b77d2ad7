// The soundness campaign (docs/campaign.md): random but physically sensible scenes
// (bench/scenegen.hpp), each compiled with the library pipeline; every WINNING strategy is
// played in closed loop (compiler/sim/sim.hpp) against random and adversarial humans, and
// every scene reported not winning is checked at k = 0 against an independent direct
// search (bench/direct_search.hpp). Prints a per-family table and, with --doc, writes it
// with the violations found as Markdown. Seeded and deterministic: the figures (not the
// timings) depend only on the options, whatever --jobs is.
//
//   bench_campaign [--per-family N] [--first-seed S] [--families rows,stacks,...]
//                  [--random-runs R] [--adversarial-runs A] [--jobs J] [--out DIR]
//                  [--doc FILE] [--max-violations V] [--max-false-negatives F]
//
// Exit: 0, or 1 when violations or k = 0 false negatives exceed the --max-* given, or a
// generated scene is refused (a generator bug), 2 for bad options.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/direct_search.hpp"
#include "bench/scenegen.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/table.hpp"
#include "compiler/sim/sim.hpp"

namespace {

namespace sg = rsc::scenegen;

struct SceneResult {
  sg::GenScene scene;
  std::string path;
  std::string status;  // "winning", "not winning", "error: ..."
  bool error = false;
  bool winning = false;
  double value = 0;
  int runs = 0;
  int violating_runs = 0;
  std::map<std::string, int> issue_runs;  // violation kind -> runs with it
  std::vector<std::string> violations;   // "random run 3: collision: ..." (first few)
  std::string first_play;                 // the first violating run's play
  // k = 0 check of a scene reported not winning
  bool k0_winning = false;
  bool k0_checked = false;
  bool false_negative = false;
  bool undecided = false;
  std::vector<std::string> direct_plan;
  double adversary_worst = -1;  // greatest cost of a completed adversarial run without run-time motions
  double seconds = 0;
};

std::string fmt(double v, int prec = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

void simulate_one(SceneResult& r, rsc::Compiled& c, rsc::HumanModel::Kind kind, int runs, std::uint64_t seed) {
  rsc::Diagnostics diags;
  auto t = rsc::make_strategy_table(*c.scene, *c.costmap, *c.dfa, *c.solution, {}, diags);
  if (!t) {
    r.error = true;
    r.status = "error: no strategy table";
    return;
  }
  auto table = std::make_shared<const rsc::rt::StrategyTable>(std::move(*t));
  rsc::SimOptions so;
  so.human.kind = kind;
  so.runs = runs;
  so.seed = seed;
  so.threads = 1;
  auto rep = rsc::simulate(*c.scene, *c.world, table, &*c.solution, so, diags);
  if (!rep) {
    r.error = true;
    r.status = "error: simulate refused";
    return;
  }
  const char* who = kind == rsc::HumanModel::Kind::Adversarial ? "adversarial" : "random";
  r.runs += static_cast<int>(rep->runs.size());
  if (kind == rsc::HumanModel::Kind::Adversarial)
    for (const rsc::SimRun& run : rep->runs)
      if (run.completed && run.planned_motions == 0) r.adversary_worst = std::max(r.adversary_worst, run.cost);
  for (std::size_t k = 0; k < rep->runs.size(); ++k) {
    const rsc::SimRun& run = rep->runs[k];
    std::map<std::string, int> kinds;
    for (const rsc::SimIssueRecord& is : run.issues)
      if (rsc::is_violation(is.kind)) {
        kinds[rsc::to_string(is.kind)] = 1;
        if (r.violations.size() < 4)
          r.violations.push_back(std::string(who) + " run " + std::to_string(k + 1) + ": " + rsc::to_string(is.kind) + ": " +
                                 is.detail);
      }
    if (kinds.empty()) continue;
    ++r.violating_runs;
    for (const auto& [name, one] : kinds) r.issue_runs[name] += one;
    if (r.first_play.empty()) {
      std::string play;
      for (const rsc::SimEvent& e : run.play) play += "    " + e.text + "\n";
      r.first_play = std::string(who) + " run " + std::to_string(k + 1) + " (seed " + std::to_string(seed) + "):\n" + play;
    }
  }
}

SceneResult run_scene(const sg::GenScene& g, const std::string& dir, int random_runs, int adversarial_runs) {
  SceneResult r;
  r.scene = g;
  r.path = dir + "/" + g.name + ".rscene";
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::ofstream f(r.path, std::ios::binary);
    f << g.text;
  }
  rsc::CompileOptions co;
  co.threads = 1;
  co.svg = false;
  rsc::Diagnostics diags;
  rsc::SourceMap sources;
  auto c = rsc::compile_in_memory(r.path, co, diags, sources);
  if (c->status == rsc::CompileResult::Status::Ok && c->solution && c->solution->winning) {
    r.winning = true;
    r.value = c->solution->value;
    r.status = "winning";
    simulate_one(r, *c, rsc::HumanModel::Kind::Random, random_runs, g.seed);
    if (!r.error) simulate_one(r, *c, rsc::HumanModel::Kind::Adversarial, adversarial_runs, g.seed);
  } else if (c->status == rsc::CompileResult::Status::NotWinning) {
    r.status = "not winning";
    r.value = c->solution ? c->solution->value : INFINITY;
    // k = 0: winning there? If not, an independent direct search decides whether a plain
    // pick-and-place plan exists (then the game missed it: a false negative).
    std::unique_ptr<rsc::Compiled> c0;
    if (g.k > 0) {
      rsc::CompileOptions co0 = co;
      co0.human_moves = 0;
      rsc::Diagnostics d0;
      rsc::SourceMap s0;
      c0 = rsc::compile_in_memory(r.path, co0, d0, s0);
      r.k0_winning = c0->status == rsc::CompileResult::Status::Ok && c0->solution && c0->solution->winning;
    }
    if (!r.k0_winning) {
      const rsc::Compiled& base = c0 ? *c0 : *c;
      if (base.world && base.scene) {
        r.k0_checked = true;
        rsc::campaign::DirectSearchOptions dso;
        dso.seed = g.seed;
        const auto ds = rsc::campaign::direct_search(*base.scene, *base.world, g.goal, dso);
        r.false_negative = ds.solvable;
        r.undecided = !ds.solvable && ds.exhausted;
        r.direct_plan = ds.plan;
      }
    }
  } else {
    r.error = true;
    diags.sort();
    std::string d = diags.render(sources);
    r.status = "error: " + d.substr(0, d.find('\n'));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

struct FamilyRow {
  int scenes = 0, winning = 0, runs = 0, violating_runs = 0, violating_scenes = 0, collision = 0, not_completed = 0,
      over = 0, other = 0, k0_losing = 0, false_neg = 0, false_neg_sg = 0, undecided = 0, errors = 0, tight = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int per_family = 60, random_runs = 100, adversarial_runs = 20, jobs = 1;
  long max_violations = -1, max_false_negatives = -1;
  std::uint64_t first_seed = 1;
  std::string out = "out/campaign", doc, families_arg;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    auto val = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "bench_campaign: %s needs a value\n", s.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (s == "--per-family") per_family = std::atoi(val().c_str());
    else if (s == "--first-seed") first_seed = std::strtoull(val().c_str(), nullptr, 10);
    else if (s == "--random-runs") random_runs = std::atoi(val().c_str());
    else if (s == "--adversarial-runs") adversarial_runs = std::atoi(val().c_str());
    else if (s == "--jobs") jobs = std::max(1, std::atoi(val().c_str()));
    else if (s == "--out") out = val();
    else if (s == "--doc") doc = val();
    else if (s == "--families") families_arg = val();
    else if (s == "--max-violations") max_violations = std::atol(val().c_str());
    else if (s == "--max-false-negatives") max_false_negatives = std::atol(val().c_str());
    else {
      std::fprintf(stderr, "bench_campaign: unknown option %s (see the header of bench/campaign.cpp)\n", s.c_str());
      return 2;
    }
  }
  std::vector<sg::Family> families;
  for (sg::Family f : sg::kFamilies)
    if (families_arg.empty() || ("," + families_arg + ",").find("," + std::string(sg::to_string(f)) + ",") != std::string::npos)
      families.push_back(f);
  if (families.empty() || per_family <= 0) {
    std::fprintf(stderr, "bench_campaign: no scenes selected\n");
    return 2;
  }
  const std::string scenes_dir = out + "/scenes";
  std::filesystem::create_directories(scenes_dir);
  const std::string examples = std::filesystem::absolute(RSC_SOURCE_DIR "/examples").lexically_normal().string();

  std::vector<sg::GenScene> scenes;
  for (int k = 0; k < per_family; ++k)
    for (sg::Family f : families) scenes.push_back(sg::generate(f, first_seed + static_cast<std::uint64_t>(k), examples));

  std::vector<SceneResult> results(scenes.size());
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::size_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (std::size_t i = next++; i < scenes.size(); i = next++) {
      SceneResult r = run_scene(scenes[i], scenes_dir, random_runs, adversarial_runs);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "[%zu/%zu %6.0f s] %-12s %-11s %s%s%s (%.1f s)\n", done, scenes.size(), el, r.scene.name.c_str(),
                   r.status.c_str(), r.winning ? ("violating runs " + std::to_string(r.violating_runs) + "/" + std::to_string(r.runs)).c_str() : "",
                   r.false_negative ? "k=0 FALSE NEGATIVE" : r.undecided ? "k=0 undecided" : "",
                   r.error ? "" : "", r.seconds);
      results[i] = std::move(r);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::map<sg::Family, FamilyRow> rows;
  FamilyRow total;
  for (const SceneResult& r : results) {
    for (FamilyRow* row : {&rows[r.scene.family], &total}) {
      ++row->scenes;
      row->winning += r.winning ? 1 : 0;
      row->runs += r.runs;
      row->violating_runs += r.violating_runs;
      row->violating_scenes += r.violating_runs > 0 ? 1 : 0;
      for (const auto& [kind, n] : r.issue_runs) {
        if (kind == "collision") row->collision += n;
        else if (kind == "task not completed") row->not_completed += n;
        else if (kind == "cost over bound") row->over += n;
        else row->other += n;
      }
      row->k0_losing += (!r.winning && !r.error && !r.k0_winning) ? 1 : 0;
      row->false_neg += r.false_negative ? 1 : 0;
      row->false_neg_sg += r.false_negative && r.scene.algorithm == "start-goal" ? 1 : 0;
      row->tight += r.winning && r.violating_runs == 0 && std::abs(r.adversary_worst - r.value) <= 1e-6 ? 1 : 0;
      row->undecided += r.undecided ? 1 : 0;
      row->errors += r.error ? 1 : 0;
    }
  }

  std::ostringstream t;
  t << "| family | scenes | winning | runs | violating runs (scenes) | collision | not completed | over E_p | other | adversary reaches E_p | not winning at k = 0 | k = 0 false negatives (of them start-goal) | undecided | errors |\n";
  t << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto line = [&](const std::string& name, const FamilyRow& f) {
    t << "| " << name << " | " << f.scenes << " | " << f.winning << " | " << f.runs << " | " << f.violating_runs << " ("
      << f.violating_scenes << ") | " << f.collision << " | " << f.not_completed << " | " << f.over << " | " << f.other << " | "
      << f.tight << " | " << f.k0_losing << " | " << f.false_neg << " (" << f.false_neg_sg << ") | " << f.undecided << " | "
      << f.errors << " |\n";
  };
  for (sg::Family f : families) line(sg::to_string(f), rows[f]);
  line("**all**", total);

  std::ostringstream detail;
  for (const SceneResult& r : results) {
    if (r.violating_runs == 0 && !r.false_negative && !r.error) continue;
    detail << "### " << r.scene.name << " (" << r.status << (r.winning ? ", E_p = " + fmt(r.value, 3) : "") << ")\n\n";
    detail << r.scene.summary << ". Regenerate: `bench_campaign --families " << sg::to_string(r.scene.family)
           << " --first-seed " << r.scene.seed << " --per-family 1`.\n\n";
    if (r.violating_runs > 0) {
      detail << r.violating_runs << " of " << r.runs << " runs violate:";
      for (const auto& [kind, n] : r.issue_runs) detail << " " << kind << " " << n << ";";
      detail << "\n\n```\n";
      for (const std::string& v : r.violations) detail << v << "\n";
      detail << r.first_play << "```\n\n";
    }
    if (r.false_negative) {
      detail << "Not winning even at k = 0, but the direct search finds a plan:";
      for (const std::string& s : r.direct_plan) detail << " " << s << ";";
      detail << "\n\n";
    }
    if (r.error) detail << "Refused: " << r.status << "\n\n";
  }

  std::printf("%s\n%zu scenes in %.0f s wall (--jobs %d)\n", t.str().c_str(), results.size(), wall, jobs);
  std::string d = detail.str();
  std::printf("%s", d.c_str());
  if (!doc.empty()) {
    std::ostringstream md;
    md << "<!-- Written by bench_campaign; do not edit by hand. -->\n";
    md << "Options: --per-family " << per_family << " --first-seed " << first_seed << " --random-runs " << random_runs
       << " --adversarial-runs " << adversarial_runs << (families_arg.empty() ? "" : " --families " + families_arg)
       << "; " << results.size() << " scenes, " << fmt(wall, 0) << " s wall with --jobs " << jobs << ".\n\n";
    md << t.str() << "\n## Violations, false negatives and refused scenes\n\n" << (d.empty() ? "None.\n" : d);
    std::ofstream f(doc, std::ios::binary);
    f << md.str();
  }
  int rc = 0;
  if (total.errors > 0) {
    std::fprintf(stderr, "bench_campaign: %d generated scene(s) refused or failed to simulate\n", total.errors);
    rc = 1;
  }
  if (max_violations >= 0 && total.violating_runs > max_violations) {
    std::fprintf(stderr, "bench_campaign: %d violating runs, more than --max-violations %ld\n", total.violating_runs, max_violations);
    rc = 1;
  }
  if (max_false_negatives >= 0 && total.false_neg > max_false_negatives) {
    std::fprintf(stderr, "bench_campaign: %d k = 0 false negatives, more than --max-false-negatives %ld\n", total.false_neg,
                 max_false_negatives);
    rc = 1;
  }
  return rc;
}
