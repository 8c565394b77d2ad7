// Text that several stages write the same way: numbers, names of scene enums, JSON strings,
// DOT strings and XML text. One definition each, so that outputs spell a value one way.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lang/scene.hpp"

namespace rsc {

/// `v` with exactly `decimals` decimals ("%.*f"); "inf" / "-inf" when infinite.
[[nodiscard]] std::string format_fixed(double v, int decimals = 3);

/// A value or cost for people: at most 3 decimals, trailing zeros dropped, "inf".
[[nodiscard]] std::string format_value(double v);

/// `v` with `digits` significant digits ("%.*g"): "inf", "-inf", "nan" as printf writes them.
[[nodiscard]] std::string format_general(double v, int digits = 6);

/// `v` with `digits` significant digits ("%.*g"), for JSON: "null" when not finite.
[[nodiscard]] std::string json_number(double v, int digits);

/// `s` as a JSON string literal, quotes included (nlohmann-json's escaping; invalid UTF-8
/// is replaced, never thrown on).
[[nodiscard]] std::string json_quote(std::string_view s);

/// `s` as a DOT quoted string, quotes included: `"` and `\` escaped, a newline as `\n`.
[[nodiscard]] std::string dot_quote(std::string_view s);
/// The same without the surrounding quotes (for labels assembled from several parts).
[[nodiscard]] std::string dot_escape(std::string_view s);

/// `s` for XML/SVG/HTML text and attribute values: `&`, `<`, `>` and `"` as entities.
[[nodiscard]] std::string xml_escape(std::string_view s);

/// The parts with `sep` between them ("a, b, c").
[[nodiscard]] std::string join(const std::vector<std::string>& parts, std::string_view sep = ", ");

/// "recursive" | "start-goal", as in the scene's `planner.algorithm`.
[[nodiscard]] const char* algorithm_name(PlannerSpec::Algorithm a);
/// "l2" | "l1" | "max", as in the scene's `costs.metric`.
[[nodiscard]] const char* metric_name(CostSpec::Metric m);

}  // namespace rsc
