// End-to-end: run `rsc` like a user and check what its outputs mean — exit codes, file
// sets, formats, the table loaded by the runtime agreeing with the JSON, determinism
// across runs and thread counts, refusal of damaged tables, no half-written files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "rsc/executive.hpp"
#include "rsc/strategy_table.hpp"

namespace fs = std::filesystem;

namespace {

struct CmdResult {
  int code = -1;
  std::string out;  // stdout and stderr together
};

CmdResult run_rsc(const std::string& args) {
  std::string cmd = std::string(RSC_BIN) + " " + args + " 2>&1";
  CmdResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rsc_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::map<std::string, std::string> dir_files(const fs::path& d) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(d)) m[e.path().filename().string()] = slurp(e.path());
  return m;
}

const std::string kTiny = std::string(RSC_E2E_SCENES) + "/tiny.rscene";

// One compile shared by the tests that only read its outputs.
const fs::path& tiny_out() {
  static fs::path d = [] {
    fs::path dir = temp_dir("tiny");
    CmdResult r = run_rsc("compile " + kTiny + " -q -o " + dir.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return dir;
  }();
  return d;
}

}  // namespace

TEST(Cli, HelpAndUsage) {
  EXPECT_EQ(run_rsc("--help").code, 0);
  EXPECT_EQ(run_rsc("compile --help").code, 0);
  CmdResult r = run_rsc("frobnicate");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(run_rsc("compile").code, 2);
}

TEST(Cli, CheckExamples) {
  for (const char* name : {"arch", "line"}) {
    CmdResult r = run_rsc(std::string("check ") + RSC_SOURCE_DIR + "/examples/" + name + ".rscene");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("is a valid scene"), std::string::npos) << r.out;
  }
}

TEST(Cli, CheckReportsPlaceOfError) {
  fs::path d = temp_dir("bad");
  fs::create_directories(d);
  std::string text = slurp(kTiny);
  // Misspell a location in the task: the error must name file, line and column.
  auto pos = text.find("at(w2, support_2)");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 17, "at(w2, suport_2)");
  fs::path bad = d / "bad.rscene";
  std::ofstream(bad) << text;
  // The scene refers to files relative to its own directory: copy next to the original.
  fs::path bad_here = fs::path(RSC_E2E_SCENES) / ("bad_" + std::to_string(::getpid()) + ".rscene");
  fs::copy_file(bad, bad_here, fs::copy_options::overwrite_existing);
  CmdResult r = run_rsc("check " + bad_here.string());
  fs::remove(bad_here);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(bad_here.string() + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("suport_2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("support_2"), std::string::npos) << "expected a did-you-mean hint:\n" << r.out;
  EXPECT_NE(r.out.find('^'), std::string::npos) << r.out;
}

TEST(Cli, DfaCommand) {
  CmdResult r = run_rsc("dfa 'F a & G(b -> X c)'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("states:"), std::string::npos);
  EXPECT_EQ(run_rsc("dfa 'F a' --accepts ';;a'").code, 0);
  EXPECT_EQ(run_rsc("dfa 'F a' --accepts ';;'").code, 1);
  CmdResult j = run_rsc("dfa 'a U b' --format json");
  ASSERT_EQ(j.code, 0) << j.out;
  auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["format"], "rsc-dfa/1");
  CmdResult bad = run_rsc("dfa 'F (a & '");
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find('^'), std::string::npos) << bad.out;
  CmdResult svg = run_rsc("dfa 'G a' --format svg");
  EXPECT_EQ(svg.code, 0);
  EXPECT_NE(svg.out.find("<svg"), std::string::npos);
}

TEST(Compile, WritesEveryOutput) {
  const fs::path& d = tiny_out();
  for (const char* f : {"tiny.rstrat", "tiny.strategy.json", "tiny.abstraction.json", "tiny.dfa.json", "tiny.dfa.dot",
                        "tiny.dfa.svg", "tiny.strategy.dot", "tiny.strategy.svg", "tiny.costmap.json", "tiny.costmap.dot",
                        "tiny.costmap.svg", "tiny.report.txt"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left a temporary file: " << e.path();
}

TEST(Compile, TableAgreesWithStrategyJson) {
  const fs::path& d = tiny_out();
  rsc::rt::LoadResult lr = rsc::rt::load_table_file((d / "tiny.rstrat").string());
  ASSERT_TRUE(lr.ok()) << lr.message;
  auto js = nlohmann::json::parse(slurp(d / "tiny.strategy.json"));
  EXPECT_EQ(js["format"], "rsc-strategy/1");
  EXPECT_EQ(js["winning"].get<bool>(), lr.table.winning);
  EXPECT_TRUE(lr.table.winning);
  EXPECT_NEAR(js["value"].get<double>(), lr.table.value, 1e-9);
  EXPECT_LE(lr.table.value, lr.table.budget);
  ASSERT_EQ(js["rows"].size(), lr.table.rows.size());
  for (std::size_t i = 0; i < lr.table.rows.size(); ++i) {
    EXPECT_NEAR(js["rows"][i]["value"].get<double>(), lr.table.rows[i].value, 1e-9);
    EXPECT_NEAR(js["rows"][i]["cost"].get<double>(), lr.table.rows[i].cost, 1e-9);
    // strategy.json names grab/drop bare (docs/semantics.md); the runtime's readable name adds
    // the object/location. Same action either way.
    std::string json_name = js["rows"][i]["action"].get<std::string>();
    std::string rt_name = rsc::rt::action_name(lr.table, lr.table.rows[i].action);
    EXPECT_TRUE(json_name == rt_name || rt_name.rfind(json_name + "(", 0) == 0) << json_name << " vs " << rt_name;
  }
  // The nominal play of the runtime completes the task within the bound.
  rsc::rt::Executive ex(lr.table);
  ex.reset();
  ASSERT_TRUE(ex.observe_state(lr.table.states[lr.table.initial_state]).ok);  // next() needs an observation
  double spent = 0;
  bool done = false;
  for (int step = 0; step < 100 && !done; ++step) {
    rsc::rt::Decision dec = ex.next();
    if (dec.status == rsc::rt::DecisionStatus::Done) {
      done = true;
      break;
    }
    ASSERT_EQ(dec.status, rsc::rt::DecisionStatus::Ok) << dec.reason;
    spent += dec.cost;
    ex.action_done();
  }
  EXPECT_TRUE(done);
  EXPECT_LE(spent, lr.table.value + 1e-9);
  // The abstraction JSON is well formed and its initial state is v0.
  auto abs = nlohmann::json::parse(slurp(d / "tiny.abstraction.json"));
  EXPECT_EQ(abs["format"], "rsc-abstraction/1");
  EXPECT_GT(abs["states"].size(), 0u);
  auto dfa = nlohmann::json::parse(slurp(d / "tiny.dfa.json"));
  EXPECT_EQ(dfa["format"], "rsc-dfa/1");
}

TEST(Compile, DeterministicAcrossRunsAndThreads) {
  const fs::path& d1 = tiny_out();
  fs::path d2 = temp_dir("tiny_j1");
  CmdResult r = run_rsc("compile " + kTiny + " -q -j 1 -o " + d2.string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto a = dir_files(d1), b = dir_files(d2);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, content] : a) {
    if (name == "tiny.report.txt") continue;  // timings
    EXPECT_TRUE(b.count(name) && b[name] == content) << name << " differs between -j 2 and -j 1 runs";
    EXPECT_EQ(content.find(d1.string()), std::string::npos) << name << " embeds the output directory";
  }
}

TEST(Compile, NotWinningExplainsAndWritesNothing) {
  fs::path d = temp_dir("losing");
  CmdResult r = run_rsc("compile " + kTiny + " -q -E 1 -o " + d.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("NOT WINNING"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "tiny.rstrat"));
  CmdResult w = run_rsc("compile " + kTiny + " -q -E 1 --allow-losing -o " + d.string());
  EXPECT_EQ(w.code, 3) << w.out;
  rsc::rt::LoadResult lr = rsc::rt::load_table_file((d / "tiny.rstrat").string());
  ASSERT_TRUE(lr.ok()) << lr.message;
  EXPECT_FALSE(lr.table.winning);
}

// An Else sample that traps the free hand costs line (seed 1) the win: it is redrawn, the
// scene compiled again and won; the skipped draw is recorded in the table, and simulating
// the table against the scene rebuilds the same world (no "does not fit" refusal).
// line with 4 Else samples used to lose on its first draw (the free hand "at ELSE" could be
// at a sample's side pre-grasp that no path leaves) and was only won after redrawing it. With
// the hand's value exact (HOVER at the pre-grasp it was at), and Else samples clear of every
// primitive sweep, the first draw wins: no redraw, nothing recorded, and the table's
// Else samples are the scene's.
// The paper's two findings, from the shipped examples (docs/reproduction.md): on arch,
// Algorithm 2 (start-goal) has no winning strategy, for the paper's reason, and Algorithm 3
// (recursive) wins; on line both win, with E_p(start-goal) >= E_p(recursive). Seed 7 is the
// one where the free-hand ELSE set of table format 3 inverted the order (137.2 against 141.6).
TEST(Compile, ExamplesReproduceThePapersFindings) {
  auto compile = [](const std::string& scene, const std::string& algorithm, int seed) {
    const fs::path dir = temp_dir("paper_" + algorithm + std::to_string(seed));
    CmdResult r = run_rsc("compile " + std::string(RSC_SOURCE_DIR) + "/examples/" + scene + " --algorithm " + algorithm +
                          " --seed " + std::to_string(seed) + " --no-svg --no-abstraction-json -o " + dir.string());
    fs::remove_all(dir);
    return r;
  };
  auto e_p = [](const CmdResult& r) {
    const std::size_t at = r.out.find("WINNING: E_p = ");
    return at == std::string::npos ? -1.0 : std::stod(r.out.substr(at + 15));
  };
  const CmdResult arch_sg = compile("arch.rscene", "start-goal", 1);
  EXPECT_EQ(arch_sg.code, 3) << arch_sg.out;
  EXPECT_NE(arch_sg.out.find("Algorithm 2 (start-goal) puts an object at every other"), std::string::npos) << arch_sg.out;
  const CmdResult arch_rec = compile("arch.rscene", "recursive", 1);
  EXPECT_EQ(arch_rec.code, 0) << arch_rec.out;
  EXPECT_GT(e_p(arch_rec), 0) << arch_rec.out;
  for (int seed : {1, 7}) {
    const CmdResult sg = compile("line.rscene", "start-goal", seed);
    const CmdResult rec = compile("line.rscene", "recursive", seed);
    ASSERT_EQ(sg.code, 0) << sg.out;
    ASSERT_EQ(rec.code, 0) << rec.out;
    EXPECT_GE(e_p(sg), e_p(rec) - 1e-9) << "seed " << seed << "\n" << sg.out << rec.out;
    EXPECT_GT(e_p(rec), 0) << rec.out;
  }
}

// Geometry warnings: each lint scene gets its warning, at the scene line it is about, with a
// hint; the shipped examples get none of the world-geometry kinds.
TEST(Lint, WarningsNameTheGeometryAndTheFix) {
  struct Case {
    const char* scene;
    const char* at;       // "file:line:col: warning: ..." prefix after the file name
    const char* message;  // part of the message
    const char* hint;     // part of the hint
  };
  const Case cases[] = {
      {"lint_fingers", ":23:5: warning: ", "puts the fingertips up to 1.5 cm below the surface the object stands on",
       "move the TCP back along the approach by at least 0.015 m"},
      {"lint_lowpreplace", ":19:5: warning: ", "is lower than a neighbour: holding `a` there its bottom is",
       "raise the grasp's approach `distance` by at least"},
      {"lint_sideaway", ":20:5: warning: ", "grasp `side` approaches `left` from beyond the object, towards the robot",
       "yaw the location to face the robot"},
  };
  for (const Case& c : cases) {
    const fs::path dir = temp_dir(std::string("lint_") + c.scene);
    const std::string scene = std::string(RSC_E2E_SCENES) + "/" + c.scene + ".rscene";
    CmdResult r = run_rsc("compile " + scene + " --stop-after costmap -q -o " + dir.string());
    fs::remove_all(dir);
    const std::size_t at = r.out.find(c.message);
    ASSERT_NE(at, std::string::npos) << c.scene << "\n" << r.out;
    const std::size_t line_start = r.out.rfind('\n', at) + 1;
    EXPECT_NE(r.out.substr(line_start, at - line_start).find(std::string(c.scene) + ".rscene" + c.at), std::string::npos)
        << r.out.substr(line_start, at - line_start);
    EXPECT_NE(r.out.find(std::string("hint: ") + c.hint, at), std::string::npos) << r.out;
  }
  for (const char* example : {"arch", "line"}) {
    const fs::path dir = temp_dir(std::string("lint_") + example);
    CmdResult r = run_rsc("compile " + std::string(RSC_SOURCE_DIR) + "/examples/" + example +
                          ".rscene --stop-after costmap -q -o " + dir.string());
    fs::remove_all(dir);
    ASSERT_EQ(r.code, 0) << r.out;
    for (const char* kind : {"fingertips", "from beyond the object", "lower than a neighbour"})
      EXPECT_EQ(r.out.find(kind), std::string::npos) << example << ": " << kind << "\n" << r.out;
  }
}

// A task already lost by the initial state (its first letter leaves no accepting DFA state
// reachable) is refused at the formula, before the world and the costmap are built.
TEST(Compile, TaskLostAtTheStartIsRefusedBeforeTheCostmap) {
  std::string text = slurp(fs::path(RSC_E2E_SCENES) / "hop.rscene");
  const std::string f = "formula: \"F(at(a, l3))\"";
  const std::size_t pos = text.find(f);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, f.size(), "formula: \"!at(a, l1) & F(at(a, l3))\"");  // a starts at l1
  const fs::path here = fs::path(RSC_E2E_SCENES) / ("lost_" + std::to_string(::getpid()) + ".rscene");
  std::ofstream(here) << text;
  const fs::path dir = temp_dir("lost");
  CmdResult r = run_rsc("compile " + here.string() + " -o " + dir.string());
  fs::remove(here);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(here.string() + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the task cannot be completed from the initial state"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("  world "), std::string::npos) << "the world stage ran:\n" << r.out;
  EXPECT_FALSE(fs::exists(dir / "hop.report.txt"));
  fs::remove_all(dir);
}

TEST(Compile, LineWinsOnItsFirstElseDraw) {
  const std::string scene = std::string(RSC_SOURCE_DIR) + "/examples/line.rscene";
  const fs::path dir = temp_dir("trap");
  CmdResult r = run_rsc("compile " + scene + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("it is redrawn and the scene compiled again"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("redraws"), std::string::npos) << r.out;
  CmdResult show = run_rsc("show " + (dir / "line.rstrat").string());
  ASSERT_EQ(show.code, 0) << show.out;
  EXPECT_EQ(show.out.find("param else_excluded: "), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("else samples: 4"), std::string::npos) << show.out;
  CmdResult sim = run_rsc("simulate " + (dir / "line.rstrat").string() + " --scene " + scene +
                          " --human adversarial --runs 20 -q -o " + (dir / "sim").string());
  EXPECT_EQ(sim.code, 0) << sim.out;
  EXPECT_NE(sim.out.find("violations: 0"), std::string::npos) << sim.out;
  fs::remove_all(dir);
}

// `--first-run M --runs 1` replays run M of a campaign alone: the same play as run M of the
// campaign (its record is kept: --record), numbered M in the report and the run record.
TEST(Simulate, FirstRunReplaysOneRunOfACampaign) {
  const fs::path dir = temp_dir("firstrun");
  const std::string base = "simulate " + kTiny + " --human random --seed 5 --record 10 -q -o ";
  CmdResult all = run_rsc(base + (dir / "all").string() + " --runs 4");
  ASSERT_EQ(all.code, 0) << all.out;
  CmdResult one = run_rsc(base + (dir / "one").string() + " --runs 1 --first-run 3");
  ASSERT_EQ(one.code, 0) << one.out;
  const std::string report = slurp(dir / "one" / "tiny.sim.report.txt");
  EXPECT_NE(report.find("runs: 1 (run 3)"), std::string::npos) << report;
  const std::string play = report.substr(report.find("play of run 3:"));
  ASSERT_NE(report.find("play of run 3:"), std::string::npos) << report;
  // The campaign's run 3, printed by a campaign that starts there, is the same play.
  CmdResult from3 = run_rsc(base + (dir / "from3").string() + " --runs 2 --first-run 3");
  ASSERT_EQ(from3.code, 0) << from3.out;
  const std::string r3 = slurp(dir / "from3" / "tiny.sim.report.txt");
  ASSERT_NE(r3.find("play of run 3:"), std::string::npos) << r3;
  EXPECT_EQ(r3.substr(r3.find("play of run 3:")), play);
  const std::string json = slurp(dir / "one" / "tiny.runs.json");
  EXPECT_NE(json.find("\"run\":3"), std::string::npos) << json.substr(0, 400);
  CmdResult bad = run_rsc(base + (dir / "bad").string() + " --runs 1 --first-run 0");
  EXPECT_EQ(bad.code, 2) << bad.out;
  fs::remove_all(dir);
}

// A variant of a regression scene next to it (its file references stay valid), removed after.
struct SceneVariant {
  fs::path path;
  SceneVariant(const std::string& base, const std::string& from, const std::string& to) {
    std::string text = slurp(fs::path(RSC_E2E_SCENES) / (base + ".rscene"));
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
    path = fs::path(RSC_E2E_SCENES) / (base + "_variant_" + std::to_string(::getpid()) + ".rscene");
    std::ofstream(path) << text;
  }
  ~SceneVariant() { fs::remove(path); }
};

// An unsatisfiable task is refused before any motion planning, with the formula's place.
TEST(Compile, UnsatisfiableTaskStopsBeforeTheCostmap) {
  SceneVariant v("hop", "F(at(a, l3))", "F(at(a, l3)) & G(!at(a, l3))");
  CmdResult r = run_rsc("compile " + v.path.string() + " -o " + temp_dir("unsat").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("unsatisfiable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(v.path.string() + ":"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("costmap "), std::string::npos) << "no motion planning expected:\n" << r.out;
}

// `rsc view` maps a failed compile to the exit code `rsc compile` gives (tool::exit_for):
// an unsatisfiable task is 3 for both, not an input error.
TEST(View, FailedCompileExitsAsCompileDoes) {
  SceneVariant v("hop", "F(at(a, l3))", "F(at(a, l3)) & G(!at(a, l3))");
  CmdResult r = run_rsc("view " + v.path.string() + " -q -o " + temp_dir("unsat_view").string());
  if (r.code == 8) GTEST_SKIP() << "the viewer is not built: " << r.out;
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("unsatisfiable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 error"), std::string::npos) << "the shared print_diags counts errors:\n" << r.out;
}

// E_p = inf even with k = 0 because of geometry: the missing motion is named, with its
// roadmap and ends, instead of a spoiling play.
TEST(Compile, ImpossibleWithoutHumanNamesTheMissingMotion) {
  SceneVariant v("hop", "objects:",
                 "  - {name: roof, shape: {box: [0.12, 0.12, 0.02]}, pose: {xyz: [0.55, 0.08, 0.30]}}\nobjects:");
  CmdResult r = run_rsc("compile " + v.path.string() + " -o " + temp_dir("roof").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("no plan reaches the task even without human moves"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("transfer(l3)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("l3:top has no pre-grasp configuration: out of reach or only in collision"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("spoiling play"), std::string::npos) << r.out;
}

// Regression scenes of the geometry-to-game link (tests/e2e/scenes): each compiles WINNING
// and its strategy, played in closed loop against random and adversarial humans, never
// collides and always finishes within E_p.
class RegressionScene : public ::testing::TestWithParam<const char*> {};

TEST_P(RegressionScene, WinsAndSimulatesWithoutViolation) {
  const std::string name = GetParam();
  const std::string scene = std::string(RSC_E2E_SCENES) + "/" + name + ".rscene";
  const fs::path dir = temp_dir("reg_" + name);
  CmdResult r = run_rsc("compile " + scene + " -o " + dir.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("WINNING: E_p"), std::string::npos) << r.out;
  for (const char* human : {"random", "adversarial"}) {
    CmdResult sim = run_rsc("simulate " + (dir / (name + ".rstrat")).string() + " --scene " + scene + " --human " +
                            human + " --runs 40 --seed 1 -q -j2");
    EXPECT_EQ(sim.code, 0) << human << "\n" << sim.out;
    EXPECT_NE(sim.out.find("violations: 0"), std::string::npos) << human << "\n" << sim.out;
    EXPECT_NE(sim.out.find("40 completed"), std::string::npos) << human << "\n" << sim.out;
  }
  fs::remove_all(dir);
}

// hop: a transfer to the pre-place of an occupied location would put the held block inside
// the one standing there (it used to, in every run). swap: objects of different shapes and
// grasps; the free hand left over an empty spot used to make it "not winning" for k = 1.
INSTANTIATE_TEST_SUITE_P(Geometry, RegressionScene, ::testing::Values("hop", "swap"),
                         [](const auto& info) { return std::string(info.param); });

// An exceeded resource limit is exit 4 (docs/exit-codes.md), at load time and
// while growing a roadmap, with the limit named, and nothing is written.
TEST(Limits, ExitFourWithTheReason) {
  const std::string root = RSC_SOURCE_DIR;
  CmdResult load = run_rsc("check " + root + "/tests/golden/lang/limit_milestones.rscene");
  EXPECT_EQ(load.code, 4) << load.out;
  EXPECT_NE(load.out.find("resource limit: `milestones`"), std::string::npos) << load.out;
  const fs::path dir = temp_dir("limits");
  CmdResult grow = run_rsc("compile " + root + "/tests/motion/scenes/tiny_free_space.rscene -q -o " + dir.string());
  EXPECT_EQ(grow.code, 4) << grow.out;
  EXPECT_NE(grow.out.find("resource limit: roadmap `free`"), std::string::npos) << grow.out;
  EXPECT_TRUE(!fs::exists(dir) || fs::is_empty(dir)) << "outputs written after a failed compile";
  fs::remove_all(dir);
}

TEST(Show, AcceptsGoodRefusesDamaged) {
  const fs::path& d = tiny_out();
  CmdResult ok = run_rsc("show " + (d / "tiny.rstrat").string());
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("tiny"), std::string::npos);
  std::string bytes = slurp(d / "tiny.rstrat");
  fs::path bad = temp_dir("damaged");
  fs::create_directories(bad);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x40);
  std::ofstream(bad / "flipped.rstrat", std::ios::binary) << flipped;
  std::ofstream(bad / "short.rstrat", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  for (const char* f : {"flipped.rstrat", "short.rstrat"}) {
    CmdResult r = run_rsc("show " + (bad / f).string());
    EXPECT_EQ(r.code, 6) << f << "\n" << r.out;
    EXPECT_NE(r.out.find("refused"), std::string::npos) << r.out;
  }
}

// A table that cannot be read is an input error (exit 1) for every command that takes one,
// not a refused table (exit 6): nothing was checked.
TEST(Tables, MissingFileIsAnInputError) {
  const std::string missing = (temp_dir("missing") / "nothing.rstrat").string();
  for (const std::string& cmd : {"show " + missing, "explain " + missing,
                                 "simulate " + missing + " --scene " + kTiny + " --runs 1"}) {
    CmdResult r = run_rsc(cmd);
    EXPECT_EQ(r.code, 1) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("cannot read the strategy table"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("refused"), std::string::npos) << r.out;
  }
}

// -q prints the outcome and diagnostics only; without it every written file is listed.
TEST(Compile, QuietListsNoFiles) {
  const fs::path d = temp_dir("quiet");
  CmdResult q = run_rsc("compile " + kTiny + " -q --no-svg -o " + d.string());
  EXPECT_EQ(q.code, 0) << q.out;
  EXPECT_NE(q.out.find("WINNING"), std::string::npos) << q.out;
  EXPECT_EQ(q.out.find("wrote"), std::string::npos) << q.out;
  CmdResult v = run_rsc("compile " + kTiny + " --no-svg -o " + d.string());
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_NE(v.out.find("wrote " + (d / "tiny.rstrat").string()), std::string::npos) << v.out;
  fs::remove_all(d);
}

// An override beyond a scene key's limit is refused at the flag, with the limit's range.
// `rsc view` takes the same override flags with the same ranges (tool::SceneOverrides).
TEST(Compile, FlagOverTheLimitNamesTheFlag) {
  for (const char* cmd : {"compile", "view"}) {
    CmdResult r = run_rsc(std::string(cmd) + " " + kTiny + " -q --milestones 100001 -o " + temp_dir("flag").string());
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("--milestones"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("100000"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("planner:"), std::string::npos) << r.out;
  }
}

TEST(Explain, FromTable) {
  CmdResult r = run_rsc("explain " + (tiny_out() / "tiny.rstrat").string() + " --depth 12");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("task complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("if the human moves"), std::string::npos) << r.out;
}

// The tree rebuilt from the table through the runtime answers every human move as the
// solved game does: the same branches, costs, bounds and values in the same order.
TEST(Explain, TableTreeAgreesWithTheGame) {
  // The branch lines, bounds, costs and values of a tree, in order (state and action
  // spellings differ between the two: the game's names vs the runtime's).
  auto numbers = [](const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      const std::size_t b = line.find_first_not_of(' ');
      if (b == std::string::npos) continue;
      line = line.substr(b);
      if (line.rfind("if the human", 0) == 0) v.push_back(line.substr(0, line.find(" (")));
      if (line == "task complete") v.push_back(line);
      for (const char* key : {"at most ", "value ", "cost "}) {
        for (std::size_t at = line.find(key); at != std::string::npos; at = line.find(key, at + 1)) {
          const std::size_t from = at + std::strlen(key);
          const std::size_t to = line.find_first_not_of("0123456789.inf", from);
          if (to != from) v.push_back(std::string(key) + line.substr(from, to - from));
        }
      }
    }
    return v;
  };
  for (int depth : {1, 3}) {
    const std::string d = " --depth " + std::to_string(depth);
    CmdResult from_table = run_rsc("explain " + (tiny_out() / "tiny.rstrat").string() + d);
    CmdResult from_scene = run_rsc("explain " + kTiny + d);
    ASSERT_EQ(from_table.code, 0) << from_table.out;
    ASSERT_EQ(from_scene.code, 0) << from_scene.out;
    const std::string tree = from_table.out.substr(from_table.out.find("value E_p ="));
    const std::vector<std::string> a = numbers(from_scene.out.substr(from_scene.out.find("value E_p =")));
    const std::vector<std::string> b = numbers(tree);
    EXPECT_GT(a.size(), 10u);
    EXPECT_EQ(a, b) << from_scene.out << "\n----\n" << tree;
  }
}

// Each example compiled twice, with 1 and 2 threads: every output byte for byte
// the same (only the report's timings may differ), none embeds the output directory.
class ExampleDeterminism : public ::testing::TestWithParam<const char*> {};

TEST_P(ExampleDeterminism, SameBytesAcrossRunsAndThreads) {
  const std::string name = GetParam();
  const std::string scene = std::string(RSC_SOURCE_DIR) + "/examples/" + name + ".rscene";
  fs::path d1 = temp_dir(name + "_a"), d2 = temp_dir(name + "_b");
  CmdResult a = run_rsc("compile " + scene + " -q --allow-losing -j 2 -o " + d1.string());
  CmdResult b = run_rsc("compile " + scene + " -q --allow-losing -j 1 -o " + d2.string());
  ASSERT_TRUE(a.code == 0 || a.code == 3) << a.out;
  ASSERT_EQ(a.code, b.code) << b.out;
  auto fa = dir_files(d1), fb = dir_files(d2);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_TRUE(fa.count(name + ".rstrat")) << "no table written";
  for (const auto& [file, content] : fa) {
    if (file == name + ".report.txt") continue;
    EXPECT_TRUE(fb.count(file) && fb[file] == content) << file << " differs between -j 2 and -j 1";
    EXPECT_EQ(content.find(d1.string()), std::string::npos) << file << " embeds the output directory";
  }
  fs::remove_all(d1);
  fs::remove_all(d2);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleDeterminism, ::testing::Values("arch", "line"));

// rsc explain's options, from the table and from the scene: --worst keeps one branch (the
// worst-case human's, ending with the task done at E_p), --human-depth 0 shows no human
// move, --hide-noop drops moves that change nothing; both explainers agree on every number.
TEST(Explain, OptionsWorstHumanDepthHideNoop) {
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
  };
  const std::string table = (tiny_out() / "tiny.rstrat").string();
  CmdResult all = run_rsc("explain " + kTiny + " --depth 8");  // (truncated: a bushy tree)
  CmdResult worst = run_rsc("explain " + kTiny + " --depth 50 --worst");
  CmdResult worst_t = run_rsc("explain " + table + " --depth 50 --worst");
  ASSERT_EQ(worst.code, 0) << worst.out;
  ASSERT_EQ(worst_t.code, 0) << worst_t.out;
  EXPECT_EQ(count(worst.out, "if the human"), 0u) << worst.out;
  EXPECT_EQ(count(worst.out, "task complete"), 1u) << worst.out;
  EXPECT_LT(count(worst.out, "\n"), count(all.out, "\n"));
  EXPECT_EQ(count(worst.out, "the worst human"), count(worst_t.out, "the worst human"));
  EXPECT_EQ(count(worst_t.out, "task complete"), 1u) << worst_t.out;
  // The worst-case play costs exactly E_p: the sum of its robot steps' costs.
  auto total = [](const std::string& text) {
    double sum = 0;
    for (std::size_t p = text.find(", cost "); p != std::string::npos; p = text.find(", cost ", p + 1)) {
      sum += std::stod(text.substr(p + 7));
    }
    return sum;
  };
  const std::size_t ep = worst.out.find("value E_p = ");
  ASSERT_NE(ep, std::string::npos);
  const double value = std::stod(worst.out.substr(ep + 12));
  EXPECT_NEAR(total(worst.out), value, 0.01) << worst.out;
  EXPECT_NEAR(total(worst_t.out), value, 0.01) << worst_t.out;
  // Table states are named like the spoiling play's: "o:loc ... | ee=...".
  EXPECT_NE(worst_t.out.find(" | ee="), std::string::npos) << worst_t.out;
  CmdResult none = run_rsc("explain " + kTiny + " --depth 8 --human-depth 0");
  ASSERT_EQ(none.code, 0) << none.out;
  EXPECT_EQ(count(none.out, "if the human moves"), 0u) << none.out;
  EXPECT_EQ(count(none.out, "task complete"), 1u) << none.out;
  CmdResult noop = run_rsc("explain " + kTiny + " --depth 3 --hide-noop");
  CmdResult noop_t = run_rsc("explain " + table + " --depth 3 --hide-noop");
  ASSERT_EQ(noop.code, 0) << noop.out;
  CmdResult full = run_rsc("explain " + kTiny + " --depth 3");
  EXPECT_LE(count(noop.out, "if the human moves"), count(full.out, "if the human moves"));
  EXPECT_EQ(count(noop.out, "if the human moves"), count(noop_t.out, "if the human moves"));
}

// The pictures for people: the strategy SVG is the play tree (its spine ends with the task
// done), the scene SVG has both views, every location by name and the swept volume of a
// motion of the nominal play with the TCP's trace.
TEST(Compile, PicturesForPeople) {
  const fs::path& d = tiny_out();
  ASSERT_TRUE(fs::exists(d / "tiny.play.dot"));
  const std::string play = slurp(d / "tiny.play.dot");
  EXPECT_NE(play.find("group=spine"), std::string::npos) << play;
  EXPECT_NE(play.find("task complete, total"), std::string::npos) << play;
  EXPECT_NE(slurp(d / "tiny.strategy.svg").find("task complete, total"), std::string::npos);
  const std::string scene = slurp(d / "tiny.scene.svg");
  EXPECT_EQ(scene.rfind("<svg", 0), 0u);
  for (const char* s : {"top view", "side view", "swept volume of step", "<polyline"}) EXPECT_NE(scene.find(s), std::string::npos) << s;
  auto j = nlohmann::json::parse(slurp(d / "tiny.abstraction.json"));
  for (const auto& l : j["locations"]) EXPECT_NE(scene.find(">" + l.get<std::string>() + "<"), std::string::npos) << l;
}

// The compiled examples: with the hand at home and the objects in Else standing on Else
// samples (every rotation of samples over them), a transit to an object in Else comes with
// the witness that ends at the pre-grasp of the sample the object is observed on — for
// every sample, not only the first (the motion used to be chosen by its start alone).
class ElseSampleMotions : public ::testing::TestWithParam<const char*> {};

TEST_P(ElseSampleMotions, TransitEndsAtTheObservedSamplesPreGrasp) {
  const std::string name = GetParam();
  const std::string scene = std::string(RSC_SOURCE_DIR) + "/examples/" + name + ".rscene";
  fs::path d = temp_dir(name + "_else");
  CmdResult c = run_rsc("compile " + scene + " -q -o " + d.string());
  ASSERT_EQ(c.code, 0) << c.out;
  rsc::rt::LoadResult lr = rsc::rt::load_table_file((d / (name + ".rstrat")).string());
  ASSERT_TRUE(lr.ok()) << lr.message;
  const rsc::rt::StrategyTable& t = lr.table;
  const std::uint32_t L = static_cast<std::uint32_t>(t.locations.size());
  const std::size_t S = t.else_samples.size();
  ASSERT_GT(S, 1u);
  rsc::rt::Executive ex(t);
  std::vector<int> checked(S, 0);
  int planning = 0;
  for (const rsc::rt::AbstractState& v : t.states) {
    if (v.ee.kind != rsc::rt::EeKind::Home) continue;
    std::vector<std::uint32_t> in_else;
    for (std::uint32_t i = 0; i < v.loc.size(); ++i)
      if (v.loc[i] == L) in_else.push_back(i);
    if (in_else.empty() || in_else.size() > S) continue;
    for (std::size_t rot = 0; rot < S; ++rot) {
      rsc::rt::ContinuousObs o;
      std::vector<std::size_t> sample_of(v.loc.size(), 0);
      for (std::uint32_t i = 0; i < v.loc.size(); ++i) {
        const rsc::rt::PlaceGeom* g = v.loc[i] < L ? &t.location_geom[v.loc[i]] : nullptr;
        if (!g) {
          const std::size_t k = std::find(in_else.begin(), in_else.end(), i) - in_else.begin();
          sample_of[i] = (rot + k) % S;
          g = &t.else_samples[sample_of[i]];
        }
        o.objects.push_back({g->xyz, g->quat});
      }
      o.joints = t.home;
      ex.reset();
      ASSERT_TRUE(ex.observe_continuous(o).ok);
      const rsc::rt::Decision& dec = ex.next();
      const rsc::rt::Action& a = dec.action;
      if (dec.row < 0 || a.kind != rsc::rt::ActionKind::Transit || v.loc[a.object] != L) continue;
      const std::size_t s = sample_of[a.object];
      if (dec.status == rsc::rt::DecisionStatus::NeedsPlanning) {  // said so, never a wrong motion
        ++planning;
        continue;
      }
      ASSERT_FALSE(dec.motion.empty()) << dec.name;
      const rsc::rt::GraspConfig* want = nullptr;
      for (const auto& gc : t.grasp_configs)
        if (gc.position == L + s && gc.grasp == a.grasp && (gc.object == rsc::rt::kAnyObject || gc.object == a.object))
          want = &gc;
      ASSERT_NE(want, nullptr);
      double gap = 0;
      for (std::size_t j = 0; j < t.dof; ++j) gap = std::max(gap, std::fabs(dec.motion.back()[j] - want->q[j]));
      EXPECT_LE(gap, t.joint_tolerance) << dec.name << " for Else sample " << s << " in " << rsc::rt::state_name(t, v);
      ++checked[s];
    }
  }
  for (std::size_t s = 0; s < S; ++s) EXPECT_GT(checked[s], 0) << "no transit checked for Else sample " << s;
  EXPECT_EQ(planning, 0) << "transits to an object on an Else sample without a witness to it";
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(Examples, ElseSampleMotions, ::testing::Values("arch", "line"));

// `rsc simulate -o DIR` writes the run record (docs/simulate.md "Run record"); `rsc view`
// embeds it (from --runs, or DIR/sim/NAME.runs.json next to the page) and refuses, with the
// file and place, what is not a record of the scene.
TEST(Simulate, RunRecordReplaysInTheViewer) {
  const std::string hop = std::string(RSC_E2E_SCENES) + "/hop.rscene";
  const fs::path dir = temp_dir("runs");
  fs::create_directories(dir);
  {
    std::ofstream(dir / "collide.script") << "before 3: move b l3\n";
  }
  CmdResult c = run_rsc("compile " + hop + " -q -o " + (dir / "hop").string());
  ASSERT_EQ(c.code, 0) << c.out;
  CmdResult sim = run_rsc("simulate " + hop + " --human scripted:" + (dir / "collide.script").string() +
                          " --runs 2 -o " + (dir / "hop" / "sim").string());
  EXPECT_EQ(sim.code, 7) << sim.out;  // the collision is a violation
  const fs::path rec = dir / "hop" / "sim" / "hop.runs.json";
  EXPECT_NE(sim.out.find("wrote " + rec.string()), std::string::npos) << sim.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(rec));
  ASSERT_EQ(j["runs"].size(), 2u);
  int collisions = 0;
  for (const auto& e : j["runs"][0]["events"])
    if (e.contains("collision")) {
      ++collisions;
      EXPECT_EQ(e["action"], "transfer(l3)");
      EXPECT_EQ(e["collision"]["what"], "b");
    }
  EXPECT_EQ(collisions, 1);
  CmdResult none = run_rsc("simulate " + hop + " --human scripted:" + (dir / "collide.script").string() +
                           " --runs 1 --record 0 -o " + (dir / "norec").string());
  EXPECT_EQ(none.code, 7) << none.out;
  EXPECT_FALSE(fs::exists(dir / "norec" / "hop.runs.json"));

  const std::string view = "view " + (dir / "hop").string() + " --scene " + hop;
  CmdResult v = run_rsc(view);
  if (v.code == 8) GTEST_SKIP() << "the viewer is not built: " << v.out;
  ASSERT_EQ(v.code, 0) << v.out;
  EXPECT_NE(v.out.find("runs from " + rec.string()), std::string::npos) << v.out;  // picked up next to the page
  const std::string page = slurp(dir / "hop" / "hop.html");
  EXPECT_NE(page.find("\"format\":\"rsc-runs/1\""), std::string::npos);
  EXPECT_NE(page.find("the held object `a` touches object `b`"), std::string::npos);

  {
    std::ofstream(dir / "bad.json") << "{\"format\": \"rsc-runs/1\",\n  \"scene\": }\n";
  }
  CmdResult bad = run_rsc(view + " --runs " + (dir / "bad.json").string());
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find((dir / "bad.json").string() + ":2:"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("not valid JSON"), std::string::npos) << bad.out;
  // A record of another scene.
  CmdResult t = run_rsc("simulate " + kTiny + " --runs 1 -q -o " + (dir / "tiny").string());
  ASSERT_EQ(t.code, 0) << t.out;
  CmdResult other = run_rsc(view + " --runs " + (dir / "tiny" / "tiny.runs.json").string());
  EXPECT_EQ(other.code, 1) << other.out;
  EXPECT_NE(other.out.find("is of scene `tiny`, not `hop`"), std::string::npos) << other.out;
  fs::remove_all(dir);
}

// Outputs that scale (docs/architecture.md "Outputs"): a scene with more reachable states
// than the default limit compiles with every output but NAME.abstraction.json, and the
// compile says why and names the option that forces it.
TEST(Compile, LargeAbstractionJsonIsSkippedAndSaysWhy) {
  const fs::path dir = temp_dir("pallet4");
  CmdResult r = run_rsc("compile " + std::string(RSC_E2E_SCENES) + "/pallet4.rscene --no-svg -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("pallet4.abstraction.json: note: not written: more than 10000 abstract states are reachable"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("hint: `rsc compile --force-abstraction-json` writes it however large"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "pallet4.abstraction.json"));
  EXPECT_TRUE(fs::exists(dir / "pallet4.rstrat"));
  EXPECT_TRUE(fs::exists(dir / "pallet4.strategy.json"));
  EXPECT_EQ(r.out.find("wrote " + (dir / "pallet4.abstraction.json").string()), std::string::npos) << r.out;
  fs::remove_all(dir);
}

// A page whose play graph is cut says so: `rsc view` prints a note with the option that
// raises the limit, and the data holds `truncated` and the cut nodes.
TEST(View, CutPlayGraphSaysSo) {
  const fs::path dir = temp_dir("view_cut");
  CmdResult r = run_rsc("view " + kTiny + " -q --max-nodes 5 -o " + dir.string());
  if (r.code == 8) GTEST_SKIP() << "the viewer is not built: " << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tiny.html: note: the play graph is cut at 5 nodes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--max-nodes"), std::string::npos) << r.out;
  const std::string page = slurp(dir / "tiny.html");
  EXPECT_NE(page.find("\"truncated\":{\"max_nodes\":5,"), std::string::npos);
  EXPECT_NE(page.find("\"cut\":true"), std::string::npos);
  // Uncut (the default limit), the page holds neither.
  CmdResult full = run_rsc("view " + kTiny + " -q -o " + dir.string());
  ASSERT_EQ(full.code, 0) << full.out;
  EXPECT_EQ(full.out.find("cut"), std::string::npos) << full.out;
  const std::string whole = slurp(dir / "tiny.html");
  EXPECT_EQ(whole.find("\"truncated\":{"), std::string::npos);
  EXPECT_EQ(whole.find("\"cut\":true"), std::string::npos);
  fs::remove_all(dir);
}

// An automaton of more states than are drawn (kMaxDfaPictureStates = 64; seven
// eventualities give 128): the compile and the page leave its picture out and say so.
TEST(View, LargeAutomatonIsNotDrawn) {
  SceneVariant v("tiny", "\"F(at(w1, support_1) & at(w2, support_2))\"",
                 "\"F at(w1, support_1) & F at(w1, support_2) & F at(w1, table_1) & F at(w2, support_1) & "
                 "F at(w2, support_2) & F at(w2, table_1) & F at(white, support_1)\"");
  const fs::path dir = temp_dir("dfa_picture");
  CmdResult c = run_rsc("compile " + v.path.string() + " -o " + dir.string());
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_NE(c.out.find("tiny.dfa.dot: note: not written, nor tiny.dfa.svg: the task automaton has 128 states"),
            std::string::npos)
      << c.out;
  EXPECT_FALSE(fs::exists(dir / "tiny.dfa.svg"));
  EXPECT_TRUE(fs::exists(dir / "tiny.dfa.json"));
  CmdResult r = run_rsc("view " + dir.string() + " --scene " + v.path.string() + " -q");
  if (r.code == 8) GTEST_SKIP() << "the viewer is not built: " << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tiny.html: note: the task automaton has 128 states, more than the 64 drawn"), std::string::npos)
      << r.out;
  const std::string page = slurp(dir / "tiny.html");
  EXPECT_NE(page.find("not drawn: 128 states (more than 64)"), std::string::npos);
  fs::remove_all(dir);
}
