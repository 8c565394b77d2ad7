// rsc-dfa/1 JSON, DOT, and `--accepts` traces (docs/semantics.md "Interchange formats").
#include "compiler/dfa/dfa_emit.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace rsc {
namespace {

void json_string(std::string& out, std::string_view s) {
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

void dot_string(std::string& out, std::string_view s) {
  out += '"';
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (ch == '\n') {
      out += "\\n";
      continue;
    }
    out += ch;
  }
  out += '"';
}

std::string trim(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c)) == 0) out += c;
  }
  return out;
}

}  // namespace

std::string dfa_to_json(const Dfa& dfa) {
  std::string out = "{\"format\":\"rsc-dfa/1\",\"atoms\":[";
  for (std::size_t i = 0; i < dfa.atoms.size(); ++i) {
    if (i > 0) out += ',';
    json_string(out, dfa.atoms[i]);
  }
  out += "],\"initial\":" + std::to_string(dfa.initial) + ",\"accepting\":[";
  bool first = true;
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) {
    if (dfa.accepting[q] == 0) continue;
    if (!first) out += ',';
    first = false;
    out += std::to_string(q);
  }
  out += "],\"states\":" + std::to_string(dfa.num_states) + ",\"edges\":[";
  for (std::size_t i = 0; i < dfa.edges.size(); ++i) {
    const DfaEdge& e = dfa.edges[i];
    out += i > 0 ? ",\n" : "\n";
    out += "{\"src\":" + std::to_string(e.src) + ",\"dst\":" + std::to_string(e.dst) + ",\"guard\":";
    json_string(out, e.guard);
    out += '}';
  }
  out += dfa.edges.empty() ? "]}\n" : "\n]}\n";
  return out;
}

std::string dfa_to_dot(const Dfa& dfa, const std::string& title) {
  std::string out = "digraph ";
  dot_string(out, title.empty() ? std::string("dfa") : title);
  out += " {\n  rankdir=LR;\n  labelloc=t;\n  label=";
  dot_string(out, title);
  out += ";\n  node [shape=circle, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\"];\n";
  out += "  __start [shape=point, width=0.1, label=\"\"];\n";
  const int sink = dfa.sink();
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) {
    out += "  " + std::to_string(q) + " [";
    if (dfa.accepting[q] != 0) out += "shape=doublecircle, ";
    if (static_cast<int>(q) == sink) out += "style=filled, fillcolor=lightgrey, color=grey40, ";
    out += "label=\"" + std::to_string(q) + "\"];\n";
  }
  out += "  __start -> " + std::to_string(dfa.initial) + ";\n";
  for (const DfaEdge& e : dfa.edges) {
    out += "  " + std::to_string(e.src) + " -> " + std::to_string(e.dst) + " [label=";
    dot_string(out, e.guard);
    if (static_cast<int>(e.dst) == sink) out += ", color=grey50, fontcolor=grey40";
    out += "];\n";
  }
  out += "}\n";
  return out;
}

std::optional<std::vector<std::uint64_t>> parse_trace(std::string_view text, const Dfa& dfa, std::string* error) {
  std::vector<std::uint64_t> trace;
  std::size_t step_no = 0;
  std::size_t start = 0;
  while (true) {
    std::size_t end = text.find(';', start);
    std::string_view step = text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    ++step_no;
    std::uint64_t letter = 0;
    // Split on commas outside parentheses.
    int depth = 0;
    std::size_t a0 = 0;
    for (std::size_t i = 0; i <= step.size(); ++i) {
      const bool at_end = i == step.size();
      if (!at_end && step[i] == '(') ++depth;
      if (!at_end && step[i] == ')') --depth;
      if (!at_end && (step[i] != ',' || depth > 0)) continue;
      std::string name = trim(step.substr(a0, i - a0));
      a0 = i + 1;
      if (name.empty()) continue;
      auto it = std::lower_bound(dfa.atoms.begin(), dfa.atoms.end(), name);
      if (it == dfa.atoms.end() || *it != name) {
        if (error != nullptr) {
          std::string known;
          for (const std::string& a : dfa.atoms) known += (known.empty() ? "" : ", ") + a;
          *error = "unknown atom `" + name + "` in step " + std::to_string(step_no) + " of the trace (atoms: " +
                   (known.empty() ? std::string("none") : known) + ")";
        }
        return std::nullopt;
      }
      letter |= std::uint64_t{1} << static_cast<unsigned>(it - dfa.atoms.begin());
    }
    trace.push_back(letter);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return trace;
}

}  // namespace rsc
