// The driver decides why a stage failed by the codes of its errors, never by their text;
// overrides are checked at their flag; the Else draws a table was compiled without read
// back exactly as written.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <optional>
#include <cmath>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/output.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {
namespace {

const std::string kTiny = std::string(RSC_E2E_SCENES) + "/tiny.rscene";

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

// An abstraction.json over its cap is left out with a warning that names the forcing flag;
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
  bool named = false;
  for (const Diagnostic& d : diags.items())
    named = named || (d.severity == Severity::Warning && d.message.find("abstraction.json") != std::string::npos &&
                      d.hint.find("--force-abstraction-json") != std::string::npos);
  EXPECT_TRUE(named) << diags.render(sources);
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
