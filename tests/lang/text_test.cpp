// lang/text: the one text module. Each writer spells a value one way: fixed and general
// numbers (with infinities), JSON strings through nlohmann-json (so what they write parses
// back to the same string), DOT and XML escaping, joins and the scene's enum names.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "lang/text.hpp"

namespace rsc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Text, FixedAndValueNumbers) {
  EXPECT_EQ(format_fixed(1.23456), "1.235");
  EXPECT_EQ(format_fixed(2.0, 1), "2.0");
  EXPECT_EQ(format_fixed(kInf), "inf");
  EXPECT_EQ(format_fixed(-kInf), "-inf");
  EXPECT_EQ(format_value(140.024), "140.024");
  EXPECT_EQ(format_value(2.5), "2.5");
  EXPECT_EQ(format_value(3.0), "3");
  EXPECT_EQ(format_value(-0.0001), "0");  // rounds to -0.000: no negative zero
  EXPECT_EQ(format_value(kInf), "inf");
}

TEST(Text, GeneralNumbersReadBack) {
  EXPECT_EQ(format_general(0.1), "0.1");
  EXPECT_EQ(format_general(1234567.0), "1.23457e+06");
  EXPECT_EQ(format_general(kInf), "inf");
  // 17 significant digits identify every double (the else_excluded table parameter).
  for (double v : {0.1, 1.0 / 3.0, -2.718281828459045, 6.02214076e23, 5e-324}) {
    EXPECT_EQ(std::strtod(format_general(v, 17).c_str(), nullptr), v) << format_general(v, 17);
  }
  EXPECT_EQ(json_number(0.5, 6), "0.5");
  EXPECT_EQ(json_number(kInf, 6), "null");  // JSON has no infinity
  EXPECT_EQ(json_number(std::nan(""), 6), "null");
}

TEST(Text, JsonStringsParseBackToTheSameString) {
  for (const std::string& s : {std::string("at(w1,l2)"), std::string("say \"hi\"\\ \n\t\r"), std::string("\x01\x1f", 2),
                              std::string("G(a -> X b) ∧ ε")}) {
    const std::string q = json_quote(s);
    EXPECT_EQ(nlohmann::json::parse(q).get<std::string>(), s) << q;
  }
  EXPECT_EQ(json_quote("a\"b"), "\"a\\\"b\"");
  // Invalid UTF-8 is replaced by U+FFFD, never thrown on.
  const nlohmann::json j = nlohmann::json::parse(json_quote(std::string("a\xff") + "b"));
  EXPECT_EQ(j.get<std::string>(), "a\xEF\xBF\xBD" "b");
}

TEST(Text, DotAndXmlEscaping) {
  EXPECT_EQ(dot_quote("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
  EXPECT_EQ(dot_escape("x<y"), "x<y");  // only quotes, backslashes and newlines matter in DOT
  EXPECT_EQ(xml_escape("a < b && c > \"d\""), "a &lt; b &amp;&amp; c &gt; &quot;d&quot;");
  EXPECT_EQ(xml_escape("plain text"), "plain text");
  EXPECT_EQ(xml_escape("&amp;"), "&amp;amp;");  // escaping is not idempotent: apply it once
}

TEST(Text, JoinAndEnumNames) {
  EXPECT_EQ(join({}), "");
  EXPECT_EQ(join({"a"}), "a");
  EXPECT_EQ(join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(join({"a", "b"}, " | "), "a | b");
  EXPECT_STREQ(algorithm_name(PlannerSpec::Algorithm::Recursive), "recursive");
  EXPECT_STREQ(algorithm_name(PlannerSpec::Algorithm::StartGoal), "start-goal");
  EXPECT_STREQ(metric_name(CostSpec::Metric::L2), "l2");
  EXPECT_STREQ(metric_name(CostSpec::Metric::L1), "l1");
  EXPECT_STREQ(metric_name(CostSpec::Metric::Max), "max");
}

}  // namespace
}  // namespace rsc
