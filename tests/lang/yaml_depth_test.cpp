// The depth pre-scan must never report less nesting than yaml-cpp's parser reaches
// (an independent oracle: yaml-cpp's own event stream), on ordinary and on tricky YAML.
#include <gtest/gtest.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lang/yaml_depth.hpp"
#include "tests/lang/yaml_depth_oracle.hpp"

namespace rsc {
namespace {

using test::yaml_cpp_depth;

void expect_bound(const std::string& text) {
  const int real = yaml_cpp_depth(text);
  const YamlDepth est = scan_yaml_depth(text, 1000);
  EXPECT_GE(est.depth, real) << "text:\n" << text;
  EXPECT_LE(est.depth, 2 * real + 4) << "far too pessimistic for:\n" << text;
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(YamlDepth, BoundsOrdinaryYaml) {
  expect_bound("a: 1\n");
  expect_bound("a:\n  b:\n    c: [1, {d: [2]}]\n");
  expect_bound("- - - a\n");
  expect_bound("a:\n- b:\n  - c:\n    - d\n");
  expect_bound("k: |\n  [[[ \"\n  ]]]\nm: [[[1]]]\n");
  expect_bound("k: >-\n   text ' with [ quote\nm: {a: [b, [c]]}\n");
  expect_bound("- |\n text\n- [[x]]\n");
  expect_bound("--- [[a]]\n");
  expect_bound("%YAML 1.2\n---\na: [b]\n");
  expect_bound("a: b # comment [[[[\nc: [[d]]\n");
}

TEST(YamlDepth, QuotesThatHideOrShowBrackets) {
  // Closing brackets inside quoted scalars are text: yaml-cpp still nests.
  expect_bound(repeat("[ \"]\", ", 30) + repeat("]", 30) + "\n");
  expect_bound(repeat("[ ']', ", 30) + repeat("]", 30) + "\n");
  expect_bound(repeat("[ 'it''s ]', ", 30) + repeat("]", 30) + "\n");
  expect_bound(repeat("[ \"\\\" ]\", ", 30) + repeat("]", 30) + "\n");
  // A quote inside a plain scalar is text, and does not hide what follows.
  expect_bound(repeat("[ x ', ']', ", 30) + repeat("]", 30) + "\n");
  expect_bound(repeat("[a:'b', ", 30) + repeat("]", 30) + "\n");
  // JSON-like: a quote right after `:` opens a quoted scalar.
  expect_bound(repeat("{\"a\":\"]\", b: ", 30) + "c" + repeat("}", 30) + "\n");
  // Multi-line quoted scalars and flow collections.
  expect_bound(repeat("[ \"\n]\n\", ", 20) + repeat("]", 20) + "\n");
  expect_bound(repeat("[\n x\n ', ']',\n", 20) + repeat("]", 20) + "\n");
  expect_bound("a: x\n  'y\nb: [[[c]]]\n");
}

// Found by fuzz_scene: yaml-cpp skips a comment before every token, so a `#` right after a
// flow indicator (or right after a token ends) starts a comment even without white space
// before it, and the brackets after it are text.
TEST(YamlDepth, CommentRightAfterAFlowIndicator) {
  expect_bound("a:\n  b: [# x, y]\n  c: [e: {}}\n");
  expect_bound(repeat("[#]\n", 20) + "x\n");
  expect_bound(repeat("[ a,# ]\n", 20) + "x\n");
}

TEST(YamlDepth, YamlCppQuirks) {
  // yaml-cpp turns every entry of a flow sequence left open at the end into a map key,
  // so an unclosed `[` can stand for two levels; explicit `: ` entries nest too.
  expect_bound("[[[[[[[[b\n");
  expect_bound("a: [[b, [c\n");
  expect_bound("[a: [b: [c: d]]]\n");
  expect_bound("# x\n:  urdf: robot2.urdf\n");
  expect_bound("? a\n: - b\n  - c: d\n");
  // A plain scalar at the column of its map is an entry, not text continuing a scalar.
  expect_bound("k:\nv w\n:  u:::: {x\n");
  // Found by fuzz_scene (CI): an unclosed flow sequence whose open entry `t:` continues on
  // the next line with an explicit `: ` value.
  expect_bound("robot:\n  joints: [shoulder, t:\n  : l1\n");
  expect_bound("rscene: 1\nrobot:\n  urdf: robot2.urdf\n  ee_link: tool0\n  joints: [shoulder, t:\n  : l1\n");
  expect_bound("[t: : : : : l1]\n");
  expect_bound("{a: : : : b}\n");
  // A `:` line after a line that ended with an empty value nests, even at the same column.
  expect_bound("  :\n  :\n  :\n");
  expect_bound(":\n:\n:\n:\n:\n:\n");
  expect_bound("x:\n  :\n  :\n  :\ny: 1\n");
  expect_bound("  :\n  :\n  - :\n");
  expect_bound(":\n:\n- - :\n");
  expect_bound("a:\n- b\n- c\n");
  // A carriage return not before a line feed is an ordinary character for yaml-cpp: what
  // follows it is no comment.
  expect_bound("\r# a: {b: [c]}\n");
  expect_bound("x\r# a: {b: [c]}\n");
  expect_bound("a:\r\n  - [b]\r\n");
  // 0x04 is yaml-cpp's end-of-input mark: a `:` before it is an indicator.
  expect_bound(std::string(":\x04:\n"));
  // A tag or an anchor ends at a flow indicator.
  expect_bound("![O\n");
  expect_bound("!a[O\n");
  expect_bound("!t[a, [b]]\n");
}

TEST(YamlDepth, DeepBlockNesting) {
  std::string s;
  for (int i = 0; i < 40; ++i) s += std::string(static_cast<std::size_t>(i) * 2, ' ') + "k:\n";
  s += std::string(80, ' ') + "v\n";
  expect_bound(s);
  const YamlDepth est = scan_yaml_depth(s, 10);
  EXPECT_GT(est.depth, 10);
  EXPECT_EQ(est.line, 11);
}

TEST(YamlDepth, GoldenScenesAreBounded) {
  for (const auto& e : std::filesystem::directory_iterator(RSC_GOLDEN_LANG_DIR)) {
    if (e.path().extension() != ".rscene") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string t = ss.str();
    const YamlDepth est = scan_yaml_depth(t, 64);
    if (est.depth > 64) continue;  // refused before parsing
    EXPECT_GE(est.depth, yaml_cpp_depth(t)) << e.path();
  }
}

}  // namespace
}  // namespace rsc
