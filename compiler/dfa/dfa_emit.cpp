// rsc-dfa/1 JSON, DOT, and `--accepts` traces (docs/semantics.md "Interchange formats").
#include "compiler/dfa/dfa_emit.hpp"

#include <algorithm>
#include <cctype>
#include <bit>
#include <cstdio>
#include <functional>
#include <optional>
#include <set>

#include "lang/text.hpp"

namespace rsc {
namespace {

std::string trim(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c)) == 0) out += c;
  }
  return out;
}


// --- guard minimisation --------------------------------------------------------------------

// An implicant over the guard's own variables (bit i = vars[i]): `dc` bits free, `value` on
// the others.
struct Implicant {
  std::uint32_t dc = 0;
  std::uint32_t value = 0;
  friend bool operator<(const Implicant& a, const Implicant& b) {
    return a.dc != b.dc ? a.dc < b.dc : a.value < b.value;
  }
};

// Least cover of the minterms `on` (local codes over s variables) by prime implicants, or
// nullopt when the search would be too large.
std::optional<std::vector<Implicant>> minimal_cover(const std::vector<char>& on, int s) {
  std::set<Implicant> cur;
  for (std::uint32_t m = 0; m < on.size(); ++m) {
    if (on[m] != 0) cur.insert({0, m});
  }
  std::vector<Implicant> primes;
  while (!cur.empty()) {
    std::set<Implicant> next, used;
    for (const Implicant& a : cur) {
      for (int b = 0; b < s; ++b) {
        const std::uint32_t bit = 1u << b;
        if ((a.dc & bit) != 0 || (a.value & bit) != 0) continue;
        const Implicant partner{a.dc, a.value | bit};
        if (cur.count(partner) == 0) continue;
        next.insert({a.dc | bit, a.value});
        used.insert(a);
        used.insert(partner);
      }
    }
    for (const Implicant& a : cur) {
      if (used.count(a) == 0) primes.push_back(a);
    }
    cur = std::move(next);
    if (primes.size() > 200) return std::nullopt;
  }
  std::vector<std::uint32_t> minterms;
  for (std::uint32_t m = 0; m < on.size(); ++m) {
    if (on[m] != 0) minterms.push_back(m);
  }
  auto covers = [](const Implicant& p, std::uint32_t m) { return (m & ~p.dc) == p.value; };
  auto literals = [s](const Implicant& p) { return s - std::popcount(p.dc); };
  // Branch and bound on (cubes, literals): take the uncovered minterm with fewest primes.
  std::vector<Implicant> best, chosen;
  int best_cubes = static_cast<int>(primes.size()) + 1, best_lits = 0;
  std::size_t budget = 200000;
  std::vector<int> covered(minterms.size(), 0);
  std::function<bool(int)> search = [&](int lits) -> bool {
    if (budget-- == 0) return false;
    const int cubes = static_cast<int>(chosen.size());
    if (cubes > best_cubes || (cubes == best_cubes && lits >= best_lits)) return true;
    std::size_t pick = minterms.size();
    int fewest = 1 << 30;
    for (std::size_t i = 0; i < minterms.size(); ++i) {
      if (covered[i] != 0) continue;
      int n = 0;
      for (const Implicant& p : primes) n += covers(p, minterms[i]) ? 1 : 0;
      if (n < fewest) {
        fewest = n;
        pick = i;
      }
    }
    if (pick == minterms.size()) {
      best = chosen;
      best_cubes = cubes;
      best_lits = lits;
      return true;
    }
    if (cubes + 1 > best_cubes) return true;
    for (const Implicant& p : primes) {
      if (!covers(p, minterms[pick])) continue;
      chosen.push_back(p);
      for (std::size_t i = 0; i < minterms.size(); ++i) covered[i] += covers(p, minterms[i]) ? 1 : 0;
      const bool ok = search(lits + literals(p));
      for (std::size_t i = 0; i < minterms.size(); ++i) covered[i] -= covers(p, minterms[i]) ? 1 : 0;
      chosen.pop_back();
      if (!ok) return false;
    }
    return true;
  };
  if (!search(0) || best.empty()) return std::nullopt;
  std::sort(best.begin(), best.end());
  return best;
}

// The minimal form of the function `on` over `vars` as cubes over the DFA's atoms; nullopt
// when not computed.
std::optional<std::vector<Cube>> minimise_over(const std::vector<int>& vars, const std::vector<char>& on) {
  const int s = static_cast<int>(vars.size());
  bool any = false, all = true;
  for (char c : on) {
    any = any || c != 0;
    all = all && c != 0;
  }
  if (!any) return std::vector<Cube>{};
  if (all) return std::vector<Cube>{Cube{}};
  auto cover = minimal_cover(on, s);
  if (!cover) return std::nullopt;
  std::vector<Cube> out;
  for (const Implicant& p : *cover) {
    Cube c;
    for (int i = 0; i < s; ++i) {
      if ((p.dc >> i) & 1u) continue;
      c.care |= std::uint64_t{1} << vars[static_cast<std::size_t>(i)];
      if ((p.value >> i) & 1u) c.value |= std::uint64_t{1} << vars[static_cast<std::size_t>(i)];
    }
    out.push_back(c);
  }
  // Fewest literals first, then by the atoms they mention.
  std::stable_sort(out.begin(), out.end(), [](const Cube& a, const Cube& b) {
    const int la = std::popcount(a.care), lb = std::popcount(b.care);
    if (la != lb) return la < lb;
    return a.care != b.care ? a.care < b.care : a.value < b.value;
  });
  return out;
}

struct Truth {
  std::vector<int> vars;
  std::vector<char> on;
};

std::optional<Truth> truth_table(const std::vector<Cube>& cubes) {
  std::uint64_t support = 0;
  for (const Cube& c : cubes) support |= c.care;
  Truth t;
  for (int i = 0; i < 64; ++i) {
    if ((support >> i) & 1u) t.vars.push_back(i);
  }
  if (t.vars.size() > 12) return std::nullopt;
  const std::uint32_t n = 1u << t.vars.size();
  t.on.assign(n, 0);
  for (std::uint32_t m = 0; m < n; ++m) {
    std::uint64_t letter = 0;
    for (std::size_t i = 0; i < t.vars.size(); ++i) {
      if ((m >> i) & 1u) letter |= std::uint64_t{1} << t.vars[i];
    }
    for (const Cube& c : cubes) {
      if (c.matches(letter)) {
        t.on[m] = 1;
        break;
      }
    }
  }
  return t;
}

std::string literal(const std::vector<std::string>& atoms, int i, bool positive) {
  return (positive ? "" : "!") + atoms[static_cast<std::size_t>(i)];
}

// "common & (rest | rest)" for a sum of products.
std::string factored(const std::vector<Cube>& cubes, const std::vector<std::string>& atoms) {
  if (cubes.empty()) return "false";
  if (cubes.size() == 1) return guard_to_string(cubes, atoms);
  std::uint64_t common_care = ~std::uint64_t{0};
  for (const Cube& c : cubes) common_care &= c.care;
  std::uint64_t common = 0;  // care bits with one value in every cube
  for (int i = 0; i < 64; ++i) {
    const std::uint64_t bit = std::uint64_t{1} << i;
    if ((common_care & bit) == 0) continue;
    bool same = true;
    for (const Cube& c : cubes) same = same && ((c.value & bit) == (cubes[0].value & bit));
    if (same) common |= bit;
  }
  if (common == 0) return guard_to_string(cubes, atoms);
  std::string out;
  for (int i = 0; i < 64; ++i) {
    if (((common >> i) & 1u) == 0) continue;
    if (!out.empty()) out += " & ";
    out += literal(atoms, i, ((cubes[0].value >> i) & 1u) != 0);
  }
  std::vector<Cube> rest;
  for (const Cube& c : cubes) rest.push_back({c.care & ~common, c.value & ~common});
  return out + " & (" + guard_to_string(rest, atoms) + ")";
}

// Splits a label into lines of about `width` characters at spaces.
std::string wrap(const std::string& text, std::size_t width) {
  std::string out, line;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t sp = text.find(' ', start);
    if (sp == std::string::npos) sp = text.size();
    const std::string word = text.substr(start, sp - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += (out.empty() ? "" : "\n") + line;
      line = word;
    } else {
      line += (line.empty() ? "" : " ") + word;
    }
    start = sp + 1;
  }
  if (!line.empty()) out += (out.empty() ? "" : "\n") + line;
  return out;
}

// The DFA with its explicit edge list: `d` itself, or a copy given one from its diagram
// (a Dfa built with DfaOptions::explicit_edges off).
const Dfa& with_edges(const Dfa& d, std::optional<Dfa>& copy) {
  if (d.trans.empty() || d.edge_begin.size() == std::size_t{d.num_states} + 1) return d;
  copy = d;
  copy->materialise_edges();
  return *copy;
}

}  // namespace

std::vector<Cube> minimise_guard(const std::vector<Cube>& cubes) {
  const std::optional<Truth> t = truth_table(cubes);
  if (!t) return cubes;
  std::optional<std::vector<Cube>> m = minimise_over(t->vars, t->on);
  return m ? *m : cubes;
}

std::string readable_guard(const std::vector<Cube>& cubes, const std::vector<std::string>& atoms) {
  const std::optional<Truth> t = truth_table(cubes);
  if (!t) return guard_to_string(cubes, atoms);
  const std::optional<std::vector<Cube>> m = minimise_over(t->vars, t->on);
  const std::string pos = factored(m ? *m : cubes, atoms);
  std::vector<char> off(t->on.size());
  for (std::size_t i = 0; i < off.size(); ++i) off[i] = t->on[i] != 0 ? 0 : 1;
  const std::optional<std::vector<Cube>> c = minimise_over(t->vars, off);
  // (A complement of one literal gives a one-literal positive form: nothing to gain.)
  if (c && !c->empty() && !(c->size() == 1 && std::popcount(c->front().care) <= 1)) {
    const std::string neg = "!(" + factored(*c, atoms) + ")";
    if (neg.size() * 4 < pos.size() * 3) return neg;
  }
  return pos;
}

std::string dfa_to_json(const Dfa& given) {
  std::optional<Dfa> copy;
  const Dfa& dfa = with_edges(given, copy);
  std::string out = "{\"format\":\"rsc-dfa/1\",\"atoms\":[";
  for (std::size_t i = 0; i < dfa.atoms.size(); ++i) {
    if (i > 0) out += ',';
    out += json_quote(dfa.atoms[i]);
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
    out += json_quote(e.guard);
    out += '}';
  }
  out += dfa.edges.empty() ? "]}\n" : "\n]}\n";
  return out;
}

std::string dfa_to_dot(const Dfa& given, const std::string& title) {
  std::optional<Dfa> copy;
  const Dfa& dfa = with_edges(given, copy);
  constexpr std::size_t kWidth = 40;     // characters per label line
  constexpr std::size_t kMaxLines = 5;   // longer guards go to the table of edges
  constexpr std::size_t kOtherwise = 40; // a state's longest guard above this is "otherwise"
  std::vector<std::string> text(dfa.edges.size());
  for (std::size_t i = 0; i < dfa.edges.size(); ++i) text[i] = readable_guard(dfa.edges[i].cubes, dfa.atoms);
  std::vector<std::string> label(text);
  for (std::uint32_t q = 0; q < dfa.num_states && q + 1 < dfa.edge_begin.size(); ++q) {
    const std::uint32_t b = dfa.edge_begin[q], e = dfa.edge_begin[q + 1];
    if (e - b < 2) continue;
    // The self-loop ("nothing decisive happened") if it is long, else the longest guard.
    std::uint32_t pick = b;
    for (std::uint32_t i = b; i < e; ++i) {
      if (text[i].size() > text[pick].size()) pick = i;
    }
    for (std::uint32_t i = b; i < e; ++i) {
      if (dfa.edges[i].dst == q && text[i].size() > kOtherwise) pick = i;
    }
    if (text[pick].size() > kOtherwise) label[pick] = "otherwise";
  }
  std::vector<std::size_t> tabled;
  for (std::size_t i = 0; i < label.size(); ++i) {
    label[i] = wrap(label[i], kWidth);
    if (static_cast<std::size_t>(std::count(label[i].begin(), label[i].end(), '\n')) + 1 > kMaxLines) {
      tabled.push_back(i);
      label[i] = "e" + std::to_string(tabled.size());
    }
  }
  std::string out = "digraph ";
  out += dot_quote(title.empty() ? std::string("dfa") : title);
  out += " {\n  rankdir=TB;\n  labelloc=t;\n  label=";
  out += dot_quote(title);
  out += ";\n  node [shape=circle, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=10];\n";
  out += "  __start [shape=point, width=0.1, label=\"\"];\n";
  const int sink = dfa.sink();
  for (std::uint32_t q = 0; q < dfa.num_states; ++q) {
    out += "  " + std::to_string(q) + " [";
    if (dfa.accepting[q] != 0) out += "shape=doublecircle, ";
    if (static_cast<int>(q) == sink) out += "style=filled, fillcolor=lightgrey, color=grey40, ";
    out += "label=\"" + std::to_string(q) + "\"];\n";
  }
  out += "  __start -> " + std::to_string(dfa.initial) + ";\n";
  for (std::size_t i = 0; i < dfa.edges.size(); ++i) {
    const DfaEdge& e = dfa.edges[i];
    out += "  " + std::to_string(e.src) + " -> " + std::to_string(e.dst) + " [label=";
    out += dot_quote(label[i]);
    if (static_cast<int>(e.dst) == sink) out += ", color=grey50, fontcolor=grey40";
    out += "];\n";
  }
  if (!tabled.empty()) {
    out += "  edges [shape=plaintext, fontsize=10, label=<<TABLE BORDER=\"0\" CELLBORDER=\"1\" CELLSPACING=\"0\">"
           "<TR><TD><B>edge</B></TD><TD><B>from → to</B></TD><TD ALIGN=\"LEFT\"><B>guard</B></TD></TR>";
    for (std::size_t k = 0; k < tabled.size(); ++k) {
      const DfaEdge& e = dfa.edges[tabled[k]];
      std::string g = xml_escape(wrap(text[tabled[k]], 70));
      std::string cell;
      for (char c : g) cell += c == '\n' ? std::string("<BR ALIGN=\"LEFT\"/>") : std::string(1, c);
      out += "<TR><TD>e" + std::to_string(k + 1) + "</TD><TD>" + std::to_string(e.src) + " → " + std::to_string(e.dst) +
             "</TD><TD ALIGN=\"LEFT\">" + cell + "<BR ALIGN=\"LEFT\"/></TD></TR>";
    }
    out += "</TABLE>>];\n";
    // Below the graph.
    for (std::uint32_t q = 0; q < dfa.num_states; ++q) out += "  " + std::to_string(q) + " -> edges [style=invis];\n";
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
