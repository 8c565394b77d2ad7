// The driver decides why a stage failed by the codes of its errors, never by their text;
// overrides are checked at their flag; the Else draws a table was compiled without read
// back exactly as written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <deque>
#include <set>
#include <filesystem>
#include <fstream>
#include <optional>
#include <cmath>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/output.hpp"
#include "compiler/game/game_emit.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {
namespace {

const std::string kTiny = std::string(RSC_E2E_SCENES) + "/tiny.rscene";
// 4 boxes to 4 tray slots: 66,546 reachable abstract states, above the default limit of
// NAME.abstraction.json.
const std::string kPallet4 = std::string(RSC_E2E_SCENES) + "/pallet4.rscene";

using Json = nlohmann::ordered_json;

// Whether `diags` holds a note on `file` whose message contains `what` and hint `hint`.
bool has_note(const Diagnostics& diags, const std::string& file, const std::string& what, const std::string& hint) {
  for (const Diagnostic& d : diags.items())
    if (d.severity == Severity::Note && d.loc.file == file && d.message.find(what) != std::string::npos &&
        d.hint.find(hint) != std::string::npos)
      return true;
  return false;
}

std::filesystem::path temp_out(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("rsc_driver_" + name + "_" + std::to_string(::getpid()));
}

std::string slurp(const std::filesystem::path& p) {
  std::string text;
  EXPECT_TRUE(read_file(p.string(), text)) << p;
  return text;
}

// No temporary file of the atomic writes is left in `dir`.
void expect_no_temporaries(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// rsc-abstraction/1 and rsc-strategy/1 built as in-memory nlohmann documents, as rsc wrote
// them before they were streamed: the streamed files must have exactly these bytes.
std::string abstraction_document(const Abstraction& abs) {
  std::set<StateId> seen{abs.initial()};
  std::deque<StateId> queue{abs.initial()};
  std::vector<RobotEdge> redges;
  std::vector<HumanEdge> hedges;
  while (!queue.empty()) {
    const StateId s = queue.front();
    queue.pop_front();
    abs.robot_actions(s, redges);
    abs.human_actions(s, hedges);
    for (const RobotEdge& e : redges)
      if (seen.insert(e.to).second) queue.push_back(e.to);
    for (const HumanEdge& e : hedges)
      if (seen.insert(e.to).second) queue.push_back(e.to);
  }
  const Scene& sc = abs.scene();
  Json j;
  j["format"] = "rsc-abstraction/1";
  Json objects = Json::array();
  for (const Object& o : sc.objects) objects.push_back(o.name);
  j["objects"] = objects;
  Json classes = Json::object();
  std::set<std::string> names;
  for (const Object& o : sc.objects) names.insert(o.classes.begin(), o.classes.end());
  for (const std::string& c : names) {
    Json members = Json::array();
    for (const Object& o : sc.objects)
      if (std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) members.push_back(o.name);
    classes[c] = members;
  }
  j["classes"] = classes;
  Json locs = Json::array();
  for (const Location& l : sc.locations) locs.push_back(l.name);
  j["locations"] = locs;
  Json grasps = Json::array();
  for (const Grasp& g : sc.grasps) grasps.push_back(g.name);
  j["grasps"] = grasps;
  j["initial"] = abs.initial();
  Json states = Json::array(), ra = Json::array(), ha = Json::array();
  for (StateId s : seen) {
    const AbsState a = abs.decode(s);
    Json st;
    st["id"] = s;
    Json loc = Json::array();
    for (int v : a.loc) loc.push_back(abs.loc_name(v));
    st["loc"] = loc;
    st["ee"] = abs.ee_name(a.ee);
    st["labels"] = abs.label_atoms(s);
    states.push_back(st);
    abs.robot_actions(s, redges);
    for (const RobotEdge& e : redges)
      ra.push_back(Json{{"from", s}, {"to", e.to}, {"action", abs.action_name(e.action)}, {"cost", e.cost}});
    abs.human_actions(s, hedges);
    for (const HumanEdge& e : hedges) ha.push_back(Json{{"from", s}, {"to", e.to}, {"action", abs.action_name(e)}});
  }
  j["states"] = states;
  j["robot_actions"] = ra;
  j["human_actions"] = ha;
  return j.dump(1) + "\n";
}

std::string strategy_document(const GameSolution& sol) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j;
  j["format"] = "rsc-strategy/1";
  j["value"] = num(sol.value);
  j["budget"] = sol.budget;
  j["winning"] = sol.winning;
  j["human_moves"] = sol.human_moves;
  Json rows = Json::array();
  for (const StrategyRow& r : sol.rows) {
    Json row;
    row["state"] = r.state;
    row["q"] = r.q;
    row["h"] = r.h;
    row["action"] = sol.abstraction().action_name(r.action);
    row["cost"] = r.cost;
    row["value"] = num(r.value);
    rows.push_back(row);
  }
  j["rows"] = rows;
  return j.dump(1) + "\n";
}

// Counts, without a document, what a large rsc-abstraction/1 file holds: the state ids in
// file order, the actions, and whether every action's ends are states of the file.
struct AbstractionCounts : nlohmann::json_sax<nlohmann::json> {
  std::vector<std::string> path;  // keys from the top (arrays add "[]")
  std::string key_;
  std::vector<std::uint64_t> ids;
  std::vector<std::uint64_t> ends;  // "from" and "to" of every action
  std::uint64_t robot = 0, human = 0, initial = 0;
  std::string format;

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t v) override { return number_unsigned(static_cast<std::uint64_t>(v)); }
  bool number_unsigned(number_unsigned_t v) override {
    if (path.size() == 1 && key_ == "initial") initial = v;
    if (path.size() == 3 && path[1] == "states" && key_ == "id") ids.push_back(v);
    if (path.size() == 3 && (path[1] == "robot_actions" || path[1] == "human_actions") && (key_ == "from" || key_ == "to"))
      ends.push_back(v);
    return true;
  }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t& v) override {
    if (path.size() == 1 && key_ == "format") format = v;
    return true;
  }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override {
    if (path.size() == 2 && path[1] == "robot_actions") ++robot;
    if (path.size() == 2 && path[1] == "human_actions") ++human;
    path.push_back(key_);
    key_.clear();
    return true;
  }
  bool key(string_t& k) override {
    key_ = k;
    return true;
  }
  bool end_object() override {
    path.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    path.push_back(key_);
    key_.clear();
    return true;
  }
  bool end_array() override {
    path.pop_back();
    return true;
  }
  bool parse_error(std::size_t at, const std::string&, const nlohmann::detail::exception& e) override {
    ADD_FAILURE() << "not JSON at byte " << at << ": " << e.what();
    return false;
  }
};

TEST(FailureStatus, ReadsTheCodeNotTheText) {
  Diagnostics looks_like_a_limit;
  looks_like_a_limit.error({"s", 1, 1}, "resource limit: but reported as a plain input error");
  EXPECT_EQ(failure_status(looks_like_a_limit), CompileResult::Status::InputError);

  Diagnostics limit;
  limit.warning({"s", 1, 1}, "a warning");
  limit.limit_error({"s", 2, 1}, "`milestones` is 5; the limit is 4");
  EXPECT_EQ(failure_status(limit), CompileResult::Status::ResourceLimit);
  ASSERT_EQ(limit.items().size(), 2u);
  EXPECT_EQ(limit.items()[1].code, DiagCode::ResourceLimit);
  EXPECT_EQ(limit.items()[1].message, std::string(kResourceLimitPrefix) + "`milestones` is 5; the limit is 4");

  // A resource-limit warning (e.g. turned into one by the driver) is no failure reason.
  Diagnostics warned;
  warned.limit_error({"s", 1, 1}, "x");
  Diagnostics demoted;
  for (Diagnostic d : warned.items()) {
    d.severity = Severity::Warning;
    demoted.add(d);
  }
  demoted.error({"s", 3, 1}, "bad input");
  EXPECT_EQ(failure_status(demoted), CompileResult::Status::InputError);
}

TEST(FailureStatus, DfaLimitsAreResourceLimitsOtherFailuresAreNot) {
  FormulaManager fm;
  Diagnostics pd;
  ParseResult pr = parse_ltlf("F(a & X(b & X(c & X d)))", fm, pd, {"<f>", 1, 1});
  ASSERT_FALSE(pr.formula.is_null()) << pd.render({});
  Diagnostics d;
  DfaOptions small;
  small.max_states = 2;
  EXPECT_FALSE(build_dfa(pr.formula, fm, d, small));
  EXPECT_EQ(failure_status(d), CompileResult::Status::ResourceLimit) << d.render({});

  Diagnostics none;
  EXPECT_FALSE(build_dfa(Formula{}, fm, none));
  EXPECT_TRUE(none.has_errors());
  EXPECT_EQ(failure_status(none), CompileResult::Status::InputError) << none.render({});
}

TEST(Overrides, BeyondTheLimitAreRefusedAtTheFlag) {
  struct Case {
    CompileOptions opts;
    std::string flag;
    CompileResult::Status status;
  };
  std::vector<Case> cases(4);
  cases[0].opts.milestones = 100'001;
  cases[0].flag = "--milestones";
  cases[0].status = CompileResult::Status::ResourceLimit;
  cases[1].opts.milestones = 0;
  cases[1].flag = "--milestones";
  cases[1].status = CompileResult::Status::InputError;
  cases[2].opts.human_moves = 1001;
  cases[2].flag = "--human-moves";
  cases[2].status = CompileResult::Status::ResourceLimit;
  cases[3].opts.budget = -1;
  cases[3].flag = "--budget";
  cases[3].status = CompileResult::Status::InputError;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.flag);
    Diagnostics diags;
    SourceMap sources;
    auto r = compile_in_memory(kTiny, c.opts, diags, sources);
    EXPECT_EQ(r->status, c.status) << diags.render(sources);
    EXPECT_FALSE(r->world) << "the override is checked before any work";
    ASSERT_EQ(diags.error_count(), 1u) << diags.render(sources);
    for (const Diagnostic& d : diags.items()) {
      if (d.severity == Severity::Error) {
        EXPECT_EQ(d.loc.file, c.flag);
      }
    }
  }
}

TEST(Overrides, GameSizeLimitIsAResourceLimit) {
  CompileOptions opts;
  opts.max_game_nodes = 10;
  opts.threads = 2;
  Diagnostics diags;
  SourceMap sources;
  auto r = compile_in_memory(kTiny, opts, diags, sources);
  EXPECT_EQ(r->status, CompileResult::Status::ResourceLimit) << diags.render(sources);
  EXPECT_TRUE(r->costmap.has_value());
  EXPECT_FALSE(r->solution.has_value());
  EXPECT_TRUE(diags.has_error(DiagCode::ResourceLimit)) << diags.render(sources);
  bool named = false;
  for (const Diagnostic& d : diags.items()) named = named || d.hint.find("--max-states") != std::string::npos;
  EXPECT_TRUE(named) << "the hint names the flag that raises the limit\n" << diags.render(sources);
}

// An abstraction.json over its cap is left out with a note that names the forcing flag;
// everything else is written.
TEST(Outputs, OversizedAbstractionJsonNamesTheFlag) {
  CompileOptions opts;
  opts.out_dir = (std::filesystem::temp_directory_path() / ("rsc_driver_aj_" + std::to_string(::getpid()))).string();
  opts.max_abstraction_json_states = 1;
  opts.svg = false;
  opts.threads = 2;
  Diagnostics diags;
  SourceMap sources;
  CompileResult r = compile_scene(kTiny, opts, diags, sources);
  EXPECT_EQ(r.status, CompileResult::Status::Ok) << diags.render(sources);
  EXPECT_EQ(diags.error_count(), 0u) << diags.render(sources);
  EXPECT_TRUE(has_note(diags, "tiny.abstraction.json", "not written", "--force-abstraction-json")) << diags.render(sources);
  bool table = false;
  for (const std::string& w : r.written) {
    EXPECT_EQ(w.find(".abstraction.json"), std::string::npos) << w;
    table = table || w.find("tiny.rstrat") != std::string::npos;
  }
  EXPECT_TRUE(table);
  std::filesystem::remove_all(opts.out_dir);
}

// Joint weights change every motion cost, so a table records them; the default (all 1) is
// left out, so scenes without weights keep their bytes.
TEST(Outputs, JointWeightsAreEchoedIntoTheTable) {
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("rsc_driver_jw_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  std::string text;
  ASSERT_TRUE(read_file(kTiny, text));
  // The copy lives elsewhere: its robot and mesh paths become absolute.
  const std::string rel = "../../../examples/";
  const std::string examples =
      std::filesystem::weakly_canonical(std::string(RSC_E2E_SCENES) + "/" + rel).string() + "/";
  for (std::size_t at = text.find(rel); at != std::string::npos; at = text.find(rel, at + examples.size()))
    text.replace(at, rel.size(), examples);
  const std::string weighted = text + "costs:\n  joint_weights: [1, 2, 1, 1, 1, 0.5]\n";
  auto parameters = [&](const std::string& scene_text, const std::string& name) {
    const std::filesystem::path scene = tmp / (name + ".rscene");
    std::ofstream(scene) << scene_text;
    CompileOptions opts;
    opts.out_dir = (tmp / name).string();
    opts.svg = false;
    opts.abstraction_json = false;
    opts.threads = 2;
    Diagnostics diags;
    SourceMap sources;
    CompileResult r = compile_scene(scene.string(), opts, diags, sources);
    EXPECT_EQ(r.status, CompileResult::Status::Ok) << diags.render(sources);
    rt::LoadResult lr = rt::load_table_file((tmp / name / "tiny.rstrat").string());
    EXPECT_TRUE(lr.ok()) << lr.message;
    return lr.table.parameters;
  };
  auto find = [](const std::vector<std::pair<std::string, std::string>>& ps, const std::string& key) {
    for (const auto& [k, v] : ps)
      if (k == key) return std::optional<std::string>(v);
    return std::optional<std::string>();
  };
  const auto plain = parameters(text, "plain");
  EXPECT_FALSE(find(plain, "cost.joint_weights").has_value());
  EXPECT_EQ(find(plain, "cost.metric"), std::optional<std::string>("l2"));
  const auto with = parameters(weighted, "weighted");
  EXPECT_EQ(find(with, "cost.joint_weights"),
            std::optional<std::string>("1.000000,2.000000,1.000000,1.000000,1.000000,0.500000"));
  std::filesystem::remove_all(tmp);
}

// Small scenes: the streamed JSON files have the bytes of the in-memory documents rsc wrote
// before (tests/driver: abstraction_document, strategy_document), and no picture is cut.
TEST(Outputs, StreamedJsonHasTheDocumentsBytes) {
  CompileOptions opts;
  opts.out_dir = temp_out("stream").string();
  opts.threads = 2;
  Diagnostics diags;
  SourceMap sources;
  CompileResult r = compile_scene(kTiny, opts, diags, sources);
  ASSERT_EQ(r.status, CompileResult::Status::Ok) << diags.render(sources);
  for (const Diagnostic& d : diags.items())
    EXPECT_EQ(d.loc.file.find("tiny."), std::string::npos) << "nothing of tiny is cut:\n" << diags.render(sources);
  Diagnostics d2;
  SourceMap s2;
  auto c = compile_in_memory(kTiny, opts, d2, s2);
  ASSERT_TRUE(c->solution) << d2.render(s2);
  const std::filesystem::path dir(opts.out_dir);
  EXPECT_EQ(slurp(dir / "tiny.abstraction.json"), abstraction_document(*c->abstraction));
  EXPECT_EQ(slurp(dir / "tiny.strategy.json"), strategy_document(*c->solution));
  EXPECT_EQ(*abstraction_to_json(*c->abstraction, d2), abstraction_document(*c->abstraction));
  EXPECT_EQ(strategy_to_json(*c->solution), strategy_document(*c->solution));
  // The costmap picture is the DOT file's rendering: no note node.
  EXPECT_EQ(slurp(dir / "tiny.costmap.svg").find("position pairs drawn"), std::string::npos);
  expect_no_temporaries(dir);
  std::filesystem::remove_all(dir);
}

// Above the default limit NAME.abstraction.json is left out with a note that says why and
// names the option that forces it; forced, it is written, streamed, valid JSON whose states
// are exactly the abstraction's reachable states. Cut pictures say so, in the file and in a
// note.
TEST(Outputs, LargeAbstractionJsonIsSkippedUnlessForced) {
  CompileOptions opts;
  opts.out_dir = temp_out("pallet_default").string();
  opts.threads = 2;
  opts.max_costmap_svg_edges = 20;
  opts.max_dot_nodes = 200;
  Diagnostics diags;
  SourceMap sources;
  CompileResult r = compile_scene(kPallet4, opts, diags, sources);
  ASSERT_EQ(r.status, CompileResult::Status::Ok) << diags.render(sources);
  EXPECT_EQ(diags.error_count(), 0u) << diags.render(sources);
  EXPECT_TRUE(has_note(diags, "pallet4.abstraction.json", "not written: more than 10000 abstract states",
                       "--force-abstraction-json"))
      << diags.render(sources);
  const std::filesystem::path dir(opts.out_dir);
  EXPECT_FALSE(std::filesystem::exists(dir / "pallet4.abstraction.json"));
  for (const std::string& w : r.written) EXPECT_EQ(w.find(".abstraction.json"), std::string::npos) << w;
  expect_no_temporaries(dir);

  // The strategy graph is cut at 200 nodes: its note node, and a note in the compile output.
  const std::string sdot = slurp(dir / "pallet4.strategy.dot");
  EXPECT_NE(sdot.find("truncated [shape=note, label=\"truncated at 200 nodes\"]"), std::string::npos);
  EXPECT_EQ(sdot.find("n200 ["), std::string::npos);
  EXPECT_NE(sdot.find("n199 ["), std::string::npos);
  EXPECT_TRUE(has_note(diags, "pallet4.strategy.dot", "first 200 nodes", "strategy.json")) << diags.render(sources);
  // The costmap picture draws 20 of the 66 pairs with a note node; the DOT file has all 66.
  const std::string csvg = slurp(dir / "pallet4.costmap.svg");
  EXPECT_NE(csvg.find("20 of 66 position pairs drawn"), std::string::npos);
  const std::string cdot = slurp(dir / "pallet4.costmap.dot");
  std::size_t pairs = 0;
  for (std::size_t at = cdot.find(" -- "); at != std::string::npos; at = cdot.find(" -- ", at + 1)) ++pairs;
  EXPECT_EQ(pairs, 66u);
  EXPECT_EQ(cdot.find("position pairs drawn"), std::string::npos);
  EXPECT_TRUE(has_note(diags, "pallet4.costmap.svg", "draws 20 of the 66 position pairs", "costmap.dot"))
      << diags.render(sources);
  std::filesystem::remove_all(dir);

  // Forced.
  opts.out_dir = temp_out("pallet_forced").string();
  opts.force_abstraction_json = true;
  opts.svg = false;
  Diagnostics fdiags;
  r = compile_scene(kPallet4, opts, fdiags, sources);
  ASSERT_EQ(r.status, CompileResult::Status::Ok) << fdiags.render(sources);
  for (const Diagnostic& d : fdiags.items()) EXPECT_NE(d.loc.file, "pallet4.abstraction.json") << fdiags.render(sources);
  const std::filesystem::path fdir(opts.out_dir);
  expect_no_temporaries(fdir);
  std::ifstream in(fdir / "pallet4.abstraction.json", std::ios::binary);
  ASSERT_TRUE(in.good());
  AbstractionCounts counts;
  ASSERT_TRUE(nlohmann::json::sax_parse(in, &counts)) << "pallet4.abstraction.json is not valid JSON";
  EXPECT_EQ(counts.format, "rsc-abstraction/1");

  // The abstraction's reachable states, counted here by robot and human actions from v0.
  Diagnostics cd;
  auto c = compile_in_memory(kPallet4, opts, cd, sources);
  ASSERT_TRUE(c->abstraction) << cd.render(sources);
  const Abstraction& abs = *c->abstraction;
  std::set<StateId> seen{abs.initial()};
  std::vector<StateId> todo{abs.initial()};
  std::vector<RobotEdge> redges;
  std::vector<HumanEdge> hedges;
  std::uint64_t robot = 0, human = 0;
  while (!todo.empty()) {
    const StateId s = todo.back();
    todo.pop_back();
    abs.robot_actions(s, redges);
    abs.human_actions(s, hedges);
    robot += redges.size();
    human += hedges.size();
    for (const RobotEdge& e : redges)
      if (seen.insert(e.to).second) todo.push_back(e.to);
    for (const HumanEdge& e : hedges)
      if (seen.insert(e.to).second) todo.push_back(e.to);
  }
  EXPECT_GT(seen.size(), kMaxAbstractionJsonStates);
  EXPECT_EQ(counts.ids.size(), seen.size());
  EXPECT_TRUE(std::equal(counts.ids.begin(), counts.ids.end(), seen.begin(), seen.end())) << "sorted by id, every one";
  EXPECT_EQ(counts.initial, abs.initial());
  EXPECT_EQ(counts.robot, robot);
  EXPECT_EQ(counts.human, human);
  EXPECT_EQ(counts.ends.size(), 2 * (robot + human));
  std::size_t outside = 0;
  for (std::uint64_t e : counts.ends) outside += seen.count(e) == 0 ? 1 : 0;
  EXPECT_EQ(outside, 0u) << "every action goes between states of the file";
  // The strategy JSON is the document's bytes here too.
  EXPECT_EQ(slurp(fdir / "pallet4.strategy.json"), strategy_document(*c->solution));
  std::filesystem::remove_all(fdir);
}

// Above max_dfa_picture_states the automaton's DOT and SVG are left out with a note naming
// the command that draws it; its JSON is written.
TEST(Outputs, LargeAutomatonIsNotDrawn) {
  CompileOptions opts;
  opts.out_dir = temp_out("dfa_picture").string();
  opts.threads = 2;
  opts.max_dfa_picture_states = 1;
  Diagnostics diags;
  SourceMap sources;
  CompileResult r = compile_scene(kTiny, opts, diags, sources);
  ASSERT_EQ(r.status, CompileResult::Status::Ok) << diags.render(sources);
  EXPECT_TRUE(has_note(diags, "tiny.dfa.dot", "not written, nor tiny.dfa.svg: the task automaton has", "rsc dfa --scene"))
      << diags.render(sources);
  const std::filesystem::path dir(opts.out_dir);
  EXPECT_FALSE(std::filesystem::exists(dir / "tiny.dfa.dot"));
  EXPECT_FALSE(std::filesystem::exists(dir / "tiny.dfa.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "tiny.dfa.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "tiny.strategy.svg"));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(CompileOptions{}.max_dfa_picture_states, kMaxDfaPictureStates);
}

// A streamed output that cannot be written is an error naming the file, and nothing is left.
TEST(Outputs, StreamedFileThatCannotBeWrittenIsAnError) {
  const std::filesystem::path dir = temp_out("stream_fail");
  std::filesystem::create_directories(dir);
  {
    OutputSet out(dir.string());
    Diagnostics d;
    EXPECT_TRUE(out.stream("a.json", [](std::ostream& o) { o << "{}\n"; }, d)) << d.render({});
    EXPECT_FALSE(out.stream("b.json", [](std::ostream& o) { o.setstate(std::ios::badbit); }, d));
    ASSERT_EQ(d.error_count(), 1u) << d.render({});
    EXPECT_EQ(d.items()[0].loc.file, (dir / "b.json").string());
    for (const auto& e : std::filesystem::directory_iterator(dir))  // b's is removed; a's awaits commit
      EXPECT_EQ(e.path().filename().string().rfind(".b.json", 0), std::string::npos) << e.path();
  }
  // Destroyed without commit: a's temporary is gone too, and no a.json appeared.
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  {
    OutputSet out(dir.string());
    Diagnostics d;
    ASSERT_TRUE(out.stream("a.json", [](std::ostream& o) { o << "{}\n"; }, d));
    out.add("b.txt", "b\n");
    ASSERT_TRUE(out.commit(d)) << d.render({});
    EXPECT_EQ(out.paths(), (std::vector<std::string>{(dir / "a.json").string(), (dir / "b.txt").string()}));
  }
  EXPECT_EQ(slurp(dir / "a.json"), "{}\n");
  EXPECT_EQ(slurp(dir / "b.txt"), "b\n");
  expect_no_temporaries(dir);
  std::filesystem::remove_all(dir);
}

TEST(Defaults, OneDefaultPerLimit) {
  EXPECT_EQ(CompileOptions{}.max_game_nodes, GameOptions{}.max_game_nodes);
  EXPECT_EQ(CompileOptions{}.max_abstraction_json_states, kMaxAbstractionJsonStates);
}

TEST(ElseExcluded, RoundTripsExactly) {
  const std::vector<std::array<double, 3>> xs{{0.1, -0.45, 0}, {1.0 / 3, 2e-17, -7.25}};
  const std::string text = encode_else_excluded(xs);
  auto back = decode_else_excluded(text);
  ASSERT_TRUE(back.has_value()) << text;
  EXPECT_EQ(*back, xs) << text;
  EXPECT_EQ(encode_else_excluded({}), "");
  ASSERT_TRUE(decode_else_excluded("").has_value());
  EXPECT_TRUE(decode_else_excluded("")->empty());
  for (const char* bad : {"1,2", "1,2,3x", "1,2,3;", "a,b,c", "1,2,nan", "1,2,3;;4,5,6"})
    EXPECT_FALSE(decode_else_excluded(bad).has_value()) << bad;
}

}  // namespace
}  // namespace rsc
