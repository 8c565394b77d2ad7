#include "lang/text.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace rsc {

std::string format_fixed(double v, int decimals) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string format_value(double v) {
  if (std::isinf(v) && v > 0) return "inf";
  std::string s = format_fixed(v, 3);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string format_general(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string json_number(double v, int digits) {
  if (!std::isfinite(v)) return "null";
  return format_general(v, digits);
}

std::string json_quote(std::string_view s) {
  return nlohmann::json(std::string(s)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string dot_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out;
}

std::string dot_quote(std::string_view s) { return "\"" + dot_escape(s) + "\""; }

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out.append(sep);
    out += parts[i];
  }
  return out;
}

const char* algorithm_name(PlannerSpec::Algorithm a) {
  switch (a) {
    case PlannerSpec::Algorithm::StartGoal: return "start-goal";
    case PlannerSpec::Algorithm::Recursive: return "recursive";
  }
  return "recursive";
}

const char* metric_name(CostSpec::Metric m) {
  switch (m) {
    case CostSpec::Metric::L2: return "l2";
    case CostSpec::Metric::L1: return "l1";
    case CostSpec::Metric::Max: return "max";
  }
  return "l2";
}

}  // namespace rsc
