// JSON, DOT and text outputs of the abstraction and the solved game (docs/semantics.md formats).
#include "compiler/game/game_emit.hpp"
#include "compiler/game/real_strategy.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <limits>
#include <deque>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace rsc {

namespace {

using Json = nlohmann::ordered_json;

// A JSON writer that streams the layout of nlohmann's dump(1) (one space per level, every
// array element and object member on its own line, "[]" and "{}" when empty), so that a
// streamed file has exactly the bytes the in-memory document would have had, without the
// document: strings and doubles are formatted by nlohmann itself, integers by to_chars.
class JsonStream {
 public:
  explicit JsonStream(std::ostream& out) : out_(out) {}

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }
  /// The next member's key (inside an object).
  void key(std::string_view k) {
    item();
    string_text(k);
    buf_ += ": ";
    after_key_ = true;
  }
  void value(std::string_view v) {
    item();
    string_text(v);
  }
  void value(const char* v) { value(std::string_view(v)); }
  void value(std::uint64_t v) {
    item();
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
  }
  void value(int v) {
    item();
    char tmp[16];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
  }
  void value(bool v) {
    item();
    buf_ += v ? "true" : "false";
  }
  void null() {
    item();
    buf_ += "null";
  }
  /// A double as nlohmann writes it (null when not finite); repeated values are cached.
  void value(double v) {
    item();
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    auto it = numbers_.find(bits);
    if (it == numbers_.end()) it = numbers_.emplace(bits, Json(v).dump()).first;
    buf_ += it->second;
  }
  void string_array(const std::vector<std::string>& xs) {
    begin_array();
    for (const std::string& x : xs) value(x);
    end_array();
  }
  /// Writes what is buffered; call at the end.
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  void open(char c) {
    item();
    buf_ += c;
    ++depth_;
    first_ = true;
  }
  void close(char c) {
    --depth_;
    if (!first_) {  // not empty: the closing bracket on its own line
      buf_ += '\n';
      buf_.append(static_cast<std::size_t>(depth_), ' ');
    }
    buf_ += c;
    first_ = false;
    spill();
  }
  // Before a value or a key: the separator and indentation (none after a key).
  void item() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (depth_ == 0) return;
    if (!first_) buf_ += ',';
    buf_ += '\n';
    buf_.append(static_cast<std::size_t>(depth_), ' ');
    first_ = false;
  }
  void string_text(std::string_view v) {
    // Printable ASCII without '"' and '\\' is written as is; anything else goes through
    // nlohmann (its escapes, its UTF-8 check).
    bool plain = true;
    for (char ch : v) plain = plain && ch >= 0x20 && ch != '"' && ch != '\\' && static_cast<unsigned char>(ch) < 0x80;
    if (plain) {
      buf_ += '"';
      buf_ += v;
      buf_ += '"';
    } else {
      buf_ += Json(std::string(v)).dump();
    }
    first_ = false;
  }
  void spill() {
    if (buf_.size() >= (1u << 20)) flush();
  }

  std::ostream& out_;
  std::string buf_;
  int depth_ = 0;
  bool first_ = true;
  bool after_key_ = false;
  std::unordered_map<std::uint64_t, std::string> numbers_;
};

}  // namespace

std::optional<std::vector<StateId>> reachable_states(const Abstraction& abs, std::uint64_t max_states) {
  // Breadth-first over robot and human actions; sorted by id at the end.
  std::unordered_set<StateId> seen{abs.initial()};
  std::vector<StateId> order{abs.initial()};
  std::vector<RobotEdge> redges;
  std::vector<HumanEdge> hedges;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const StateId s = order[i];
    abs.robot_actions(s, redges);
    abs.human_actions(s, hedges);
    for (const RobotEdge& e : redges)
      if (seen.insert(e.to).second) order.push_back(e.to);
    for (const HumanEdge& e : hedges)
      if (seen.insert(e.to).second) order.push_back(e.to);
    if (order.size() > max_states) return std::nullopt;
  }
  std::sort(order.begin(), order.end());
  return order;
}

void write_abstraction_json(const Abstraction& abs, const std::vector<StateId>& states, std::ostream& out) {
  const Scene& sc = abs.scene();
  JsonStream j(out);
  j.begin_object();
  j.key("format");
  j.value("rsc-abstraction/1");
  j.key("objects");
  j.begin_array();
  for (const Object& o : sc.objects) j.value(o.name);
  j.end_array();
  j.key("classes");
  j.begin_object();
  std::set<std::string> class_names;
  for (const Object& o : sc.objects) class_names.insert(o.classes.begin(), o.classes.end());
  for (const std::string& c : class_names) {
    j.key(c);
    j.begin_array();
    for (const Object& o : sc.objects)
      if (std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) j.value(o.name);
    j.end_array();
  }
  j.end_object();
  j.key("locations");
  j.begin_array();
  for (const Location& l : sc.locations) j.value(l.name);
  j.end_array();
  j.key("grasps");
  j.begin_array();
  for (const Grasp& g : sc.grasps) j.value(g.name);
  j.end_array();
  j.key("initial");
  j.value(std::uint64_t{abs.initial()});
  // Three passes over the states (states, robot actions, human actions): the actions are
  // recomputed rather than kept, so memory stays that of the state list.
  j.key("states");
  j.begin_array();
  std::vector<std::string> names(abs.num_locations() + 1 + abs.num_grasps());
  for (std::size_t v = 0; v < names.size(); ++v) names[v] = abs.loc_name(static_cast<int>(v));
  for (StateId s : states) {
    const AbsState a = abs.decode(s);
    j.begin_object();
    j.key("id");
    j.value(std::uint64_t{s});
    j.key("loc");
    j.begin_array();
    for (int v : a.loc) j.value(names[static_cast<std::size_t>(v)]);
    j.end_array();
    j.key("ee");
    j.value(abs.ee_name(a.ee));
    j.key("labels");
    j.string_array(abs.label_atoms(s));
    j.end_object();
  }
  j.end_array();
  std::vector<RobotEdge> redges;
  j.key("robot_actions");
  j.begin_array();
  for (StateId s : states) {
    abs.robot_actions(s, redges);
    for (const RobotEdge& e : redges) {
      j.begin_object();
      j.key("from");
      j.value(std::uint64_t{s});
      j.key("to");
      j.value(std::uint64_t{e.to});
      j.key("action");
      j.value(abs.action_name(e.action));
      j.key("cost");
      j.value(e.cost);
      j.end_object();
    }
  }
  j.end_array();
  std::vector<HumanEdge> hedges;
  j.key("human_actions");
  j.begin_array();
  for (StateId s : states) {
    abs.human_actions(s, hedges);
    for (const HumanEdge& e : hedges) {
      j.begin_object();
      j.key("from");
      j.value(std::uint64_t{s});
      j.key("to");
      j.value(std::uint64_t{e.to});
      j.key("action");
      j.value(abs.action_name(e));
      j.end_object();
    }
  }
  j.end_array();
  j.end_object();
  j.flush();
  out << "\n";
}

std::optional<std::string> abstraction_to_json(const Abstraction& abs, Diagnostics& diags, std::uint64_t max_states,
                                               bool force) {
  const auto states = reachable_states(abs, force ? std::numeric_limits<std::uint64_t>::max() : max_states);
  if (!states) {
    diags.error({}, "abstraction.json: more than " + std::to_string(max_states) + " reachable states; not written",
                "pass the flag that forces it, or reduce objects/locations");
    return std::nullopt;
  }
  std::ostringstream out;
  write_abstraction_json(abs, *states, out);
  return out.str();
}

void write_strategy_json(const GameSolution& sol, std::ostream& out) {
  const Abstraction& abs = sol.abstraction();
  JsonStream j(out);
  j.begin_object();
  j.key("format");
  j.value("rsc-strategy/1");
  j.key("value");
  j.value(sol.value);  // null when infinite
  j.key("budget");
  j.value(sol.budget);
  j.key("winning");
  j.value(sol.winning);
  j.key("human_moves");
  j.value(sol.human_moves);
  j.key("rows");
  j.begin_array();
  std::map<RobotAction, std::string> action_names;
  for (const StrategyRow& r : sol.rows) {
    auto it = action_names.find(r.action);
    if (it == action_names.end()) it = action_names.emplace(r.action, abs.action_name(r.action)).first;
    j.begin_object();
    j.key("state");
    j.value(std::uint64_t{r.state});
    j.key("q");
    j.value(std::uint64_t{r.q});
    j.key("h");
    j.value(r.h);
    j.key("action");
    j.value(it->second);
    j.key("cost");
    j.value(r.cost);
    j.key("value");
    j.value(r.value);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.flush();
  out << "\n";
}

std::string strategy_to_json(const GameSolution& sol) {
  std::ostringstream out;
  write_strategy_json(sol, out);
  return out.str();
}

std::string strategy_to_dot(const GameSolution& sol, std::size_t max_nodes, bool* truncated_out) {
  const Abstraction& abs = sol.abstraction();
  const RealStrategy real(sol);  // real objects (docs/semantics.md "Symmetry")
  struct Node {
    StateId s;
    std::uint32_t q;
    int h;
    bool human;
    bool operator<(const Node& o) const {
      if (s != o.s) return s < o.s;
      if (q != o.q) return q < o.q;
      if (h != o.h) return h < o.h;
      return human < o.human;
    }
  };
  std::map<Node, std::size_t> id;
  std::deque<Node> queue;
  std::ostringstream nodes;
  std::ostringstream edges;
  bool truncated = false;
  auto get = [&](const Node& n) -> std::int64_t {
    const auto it = id.find(n);
    if (it != id.end()) return static_cast<std::int64_t>(it->second);
    if (id.size() >= max_nodes) {
      truncated = true;
      return -1;
    }
    const std::size_t i = id.size();
    id.emplace(n, i);
    queue.push_back(n);
    const double val = n.human ? real.human_value(n.s, n.q, n.h) : real.robot_value(n.s, n.q, n.h);
    nodes << "  n" << i << " [shape=" << (n.human ? "ellipse" : "box");
    if (sol.accepting(n.q)) nodes << ", style=filled, fillcolor=\"#c8f0c8\"";
    else if (!n.human) nodes << ", style=filled, fillcolor=\"#dde8ff\"";
    nodes << ", label=\"" << dot_escape(abs.state_name(n.s)) << "\\nq=" << n.q << " h=" << n.h
          << (n.human ? " human" : " robot") << "\\nvalue " << format_value(val) << "\"];\n";
    return static_cast<std::int64_t>(i);
  };
  get({real.reduced() ? abs.initial() : sol.start_state, sol.start_q, sol.human_moves, true});
  std::vector<HumanEdge> hedges;
  while (!queue.empty()) {
    const Node n = queue.front();
    queue.pop_front();
    const std::size_t from = id.at(n);
    if (sol.accepting(n.q)) continue;
    if (n.human) {
      const std::int64_t r = get({n.s, n.q, n.h, false});
      if (r >= 0) edges << "  n" << from << " -> n" << r << " [style=dotted, label=\"pass\"];\n";
      if (n.h > 0) {
        abs.human_actions(n.s, hedges);
        for (const HumanEdge& e : hedges) {
          const std::int64_t t = get({e.to, sol.step(n.q, e.to), n.h - 1, true});
          if (t >= 0) {
            edges << "  n" << from << " -> n" << t << " [style=dashed, color=\"#c03030\", fontcolor=\"#c03030\", label=\""
                  << dot_escape(abs.action_name(e)) << "\"];\n";
          }
        }
      }
    } else {
      const std::optional<StrategyRow> row = real.choice(n.s, n.q, n.h);
      if (!row) continue;
      const std::int64_t t = get({row->next, row->next_q, n.h, true});
      if (t >= 0) {
        edges << "  n" << from << " -> n" << t << " [style=bold, color=\"#2040a0\", label=\""
              << dot_escape(abs.action_name(row->action)) << " " << format_value(row->cost) << "\"];\n";
      }
    }
  }
  std::ostringstream out;
  out << "digraph strategy {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=9];\n"
      << "  label=\"strategy: value " << format_value(sol.value) << ", budget " << format_value(sol.budget) << ", k = " << sol.human_moves
      << (sol.winning ? ", winning" : ", NOT winning") << "\";\n";
  out << nodes.str() << edges.str();
  if (truncated) out << "  truncated [shape=note, label=\"truncated at " << max_nodes << " nodes\"];\n";
  if (truncated_out != nullptr) *truncated_out = truncated;
  out << "}\n";
  return out.str();
}

namespace {

// "w2: table_2 → hand(top)", "hand: home → at(w2,top)": the parts of b that differ from a.
std::string state_change(const Abstraction& abs, StateId from, StateId to) {
  const AbsState a = abs.decode(from), b = abs.decode(to);
  auto loc = [&](int v) {
    std::string n = abs.loc_name(v);
    if (n.rfind("hand:", 0) == 0) n = "hand(" + n.substr(5) + ")";
    return n;
  };
  auto ee = [&](const EndEffector& e) {
    if (e.kind == EndEffector::Kind::At) {
      return "at(" + abs.scene().objects[static_cast<std::size_t>(e.object)].name + "," +
             abs.scene().grasps[static_cast<std::size_t>(e.grasp)].name + ")";
    }
    if (e.kind == EndEffector::Kind::Hover)
      return "hover(" + abs.loc_name(e.location) + "," + abs.scene().grasps[static_cast<std::size_t>(e.grasp)].name + ")";
    return abs.ee_name(e);
  };
  std::string out;
  for (std::size_t i = 0; i < a.loc.size(); ++i) {
    if (a.loc[i] == b.loc[i]) continue;
    if (!out.empty()) out += "\n";
    out += abs.scene().objects[i].name + ": " + loc(a.loc[i]) + " → " + loc(b.loc[i]);
  }
  if (!(a.ee == b.ee)) {
    if (!out.empty()) out += "\n";
    out += "hand: " + ee(a.ee) + " → " + ee(b.ee);
  }
  return out.empty() ? std::string("(no change)") : out;
}

// Full state, one object per line (for the root of the tree).
std::string state_lines(const Abstraction& abs, StateId s) {
  std::string name = abs.state_name(s);
  std::string out;
  for (char c : name) out += c == ' ' ? '\n' : c;
  // "...\n|\nee=home" -> "...\nhand home"
  const std::size_t bar = out.find("\n|\nee=");
  if (bar != std::string::npos) out.replace(bar, 6, "\nhand ");
  return out;
}

}  // namespace

std::string strategy_play_tree_dot(const GameSolution& sol, const PlayTreeOptions& opts) {
  const Abstraction& abs = sol.abstraction();
  const RealStrategy real(sol);  // real objects (docs/semantics.md "Symmetry")
  std::ostringstream nodes, edges;
  std::size_t count = 0;
  auto node = [&](const std::string& label, const char* attrs) {
    const std::size_t id = count++;
    nodes << "  n" << id << " [label=\"" << dot_escape(label) << "\"" << attrs << "];\n";
    return id;
  };
  const char* kRobot = ", shape=box, style=\"rounded,filled\", fillcolor=\"#dde8ff\"";
  const char* kDone = ", shape=box, style=\"rounded,filled\", fillcolor=\"#c8f0c8\"";
  const char* kHuman = ", shape=box, style=\"rounded,filled\", fillcolor=\"#ffe2dc\", color=\"#c03030\"";
  const char* kMore = ", shape=plaintext, fontcolor=\"#555555\"";  // "… at most V more"

  // A deviation's subtree: the robot's answers for `depth` steps with the human passing.
  // Keyed by (game node, depth): equal subtrees are drawn once.
  std::map<std::tuple<StateId, std::uint32_t, int, int>, std::size_t> drawn;
  std::function<void(std::size_t, StateId, std::uint32_t, int, int)> answers =
      [&](std::size_t from, StateId s, std::uint32_t q, int h, int depth) {
        if (sol.accepting(q)) return;
        if (depth <= 0) {
          const std::size_t m = node("… at most " + format_value(real.human_value(s, q, h)) + " more", kMore);
          edges << "  n" << from << " -> n" << m << " [style=dotted, arrowhead=none];\n";
          return;
        }
        const std::optional<StrategyRow> row = real.choice(s, q, h);
        if (!row) return;
        const auto key = std::make_tuple(row->next, row->next_q, h, depth - 1);
        const auto it = drawn.find(key);
        if (it != drawn.end()) {
          edges << "  n" << from << " -> n" << it->second << " [color=\"#2040a0\", label=\""
                << dot_escape(abs.action_name(row->action) + " " + format_value(row->cost)) << "\"];\n";
          return;
        }
        const bool done = sol.accepting(row->next_q);
        const std::size_t n = node(state_change(abs, s, row->next) + (done ? "\ntask complete" : ""), done ? kDone : kRobot);
        drawn.emplace(key, n);
        edges << "  n" << from << " -> n" << n << " [color=\"#2040a0\", label=\""
              << dot_escape(abs.action_name(row->action) + " " + format_value(row->cost)) << "\"];\n";
        answers(n, row->next, row->next_q, h, depth - 1);
      };

  StateId s = real.reduced() ? abs.initial() : sol.start_state;
  std::uint32_t q = sol.start_q;
  const int h = sol.human_moves;
  std::size_t prev = node("start\n" + state_lines(abs, s) + "\nguaranteed " + format_value(real.human_value(s, q, h)),
                          ", shape=box, style=filled, fillcolor=\"#eeeeee\", group=spine");
  std::vector<HumanEdge> hedges;
  double total = 0;
  for (int step = 0; step < 1000 && !sol.accepting(q); ++step) {
    // The robot's step of the nominal play.
    const std::optional<StrategyRow> row = real.choice(s, q, h);
    if (!row) {
      const std::size_t n = node("no action guarantees the task", kHuman);
      edges << "  n" << prev << " -> n" << n << ";\n";
      break;
    }
    total += row->cost;
    const bool done = sol.accepting(row->next_q);
    const std::size_t n =
        node(state_change(abs, s, row->next) + "\n" +
                 (done ? "task complete, total " + format_value(total)
                       : "spent " + format_value(total) + ", guaranteed " +
                             format_value(real.human_value(row->next, row->next_q, h))),
             done ? ", shape=box, style=\"rounded,filled,bold\", fillcolor=\"#c8f0c8\", group=spine"
                  : ", shape=box, style=\"rounded,filled,bold\", fillcolor=\"#dde8ff\", group=spine");
    edges << "  n" << prev << " -> n" << n << " [weight=20, penwidth=2, color=\"#2040a0\", label=\""
          << dot_escape(std::to_string(step + 1) + ". " + abs.action_name(row->action) + " " + format_value(row->cost))
          << "\"];\n";
    // The human's worst moves before that step (drawn right of the spine: ordering=out).
    if (h > 0) {
      abs.human_actions(s, hedges);
      struct Dev {
        double value;
        std::size_t index;
      };
      std::vector<Dev> devs;
      for (std::size_t i = 0; i < hedges.size(); ++i) {
        devs.push_back({real.human_value(hedges[i].to, sol.step(q, hedges[i].to), h - 1), i});
      }
      std::stable_sort(devs.begin(), devs.end(), [](const Dev& a, const Dev& b) { return a.value > b.value; });
      std::size_t shown = 0;
      for (const Dev& d : devs) {
        if (static_cast<int>(shown) >= opts.deviations || count >= opts.max_nodes) break;
        const HumanEdge& e = hedges[d.index];
        const std::uint32_t q2 = sol.step(q, e.to);
        const std::string of = devs.size() > 1 ? (shown == 0 ? " (worst of " + std::to_string(devs.size()) + ")" : "") : "";
        const std::size_t hn = node(abs.action_name(e) + of + "\nguaranteed " + format_value(d.value), kHuman);
        edges << "  n" << prev << " -> n" << hn << " [style=dashed, color=\"#c03030\"];\n";
        answers(hn, e.to, q2, h - 1, opts.depth);
        ++shown;
      }
    }
    prev = n;
    s = row->next;
    q = row->next_q;
  }
  std::ostringstream out;
  out << "digraph strategy {\n  rankdir=TB;\n  ordering=out;\n  nodesep=0.25;\n  ranksep=0.3;\n"
      << "  node [fontname=\"Helvetica\", fontsize=10];\n  edge [fontname=\"Helvetica\", fontsize=9];\n"
      << "  labelloc=t;\n  label=\"" << dot_escape(abs.scene().name) << " strategy: E_p = " << format_value(sol.value)
      << ", budget " << format_value(sol.budget) << ", k = " << sol.human_moves
      << (sol.winning ? ", winning" : ", NOT winning")
      << "\\nblue: the nominal play (the human never moves); red dashed: the human's "
      << (opts.deviations == 1 ? "worst move" : "worst moves") << " at each step and the robot's answers\";\n";
  out << nodes.str() << edges.str() << "}\n";
  return out.str();
}

namespace {

struct Explainer {
  const GameSolution& sol;
  const Abstraction& abs;
  RealStrategy real;  // real objects (docs/semantics.md "Symmetry")
  ExplainOptions opts;
  std::ostringstream out;
  std::size_t lines = 0;
  static constexpr std::size_t kMaxLines = 5000;
  bool truncated = false;

  void line(int indent, const std::string& s) {
    if (lines >= kMaxLines) {
      truncated = true;
      return;
    }
    ++lines;
    out << std::string(static_cast<std::size_t>(indent) * 2, ' ') << s << "\n";
  }

  // A HUMAN node: what the robot does if the human passes, and after each move. `moved`:
  // human moves shown so far along this branch.
  void human(StateId s, std::uint32_t q, int h, int depth, int indent, int moved) {
    if (truncated) return;
    if (sol.accepting(q)) {
      line(indent, "task complete");
      return;
    }
    if (depth <= 0) {
      line(indent, "... (value " + format_value(real.human_value(s, q, h)) + ")");
      return;
    }
    if (h == 0) {
      robot(s, q, h, depth, indent, moved);
      return;
    }
    if (opts.human_depth >= 0 && moved >= opts.human_depth) {
      line(indent, "(further human moves not shown; with them at most " + format_value(real.human_value(s, q, h)) +
                       " to finish)");
      robot(s, q, h, depth, indent, moved);
      return;
    }
    std::vector<HumanEdge> hedges;
    abs.human_actions(s, hedges);
    if (opts.hide_noop) {
      hedges.erase(std::remove_if(hedges.begin(), hedges.end(), [&](const HumanEdge& e) { return e.to == s; }), hedges.end());
    }
    if (opts.worst_only) {
      // The worst-case human: the move of highest value, unless passing is as bad.
      const double pass = real.robot_value(s, q, h);
      int worst = -1;
      double worst_value = pass;
      for (std::size_t i = 0; i < hedges.size(); ++i) {
        const double v = real.human_value(hedges[i].to, sol.step(q, hedges[i].to), h - 1);
        if (v > worst_value) {
          worst = static_cast<int>(i);
          worst_value = v;
        }
      }
      if (worst < 0) {
        line(indent, "the worst human does nothing:");
        robot(s, q, h, depth, indent, moved);
        return;
      }
      const HumanEdge& e = hedges[static_cast<std::size_t>(worst)];
      const std::uint32_t q2 = sol.step(q, e.to);
      line(indent, "the worst human moves " + abs.action_text(e) + " (then at most " + format_value(worst_value) +
                       " to finish) -> " + abs.state_name(e.to) + ":");
      human(e.to, q2, h - 1, depth, indent, moved + 1);
      return;
    }
    line(indent, "if the human does nothing:");
    robot(s, q, h, depth, indent + 1, moved);
    for (const HumanEdge& e : hedges) {
      const std::uint32_t q2 = sol.step(q, e.to);
      line(indent, "if the human moves " + abs.action_text(e) + " (then at most " +
                       format_value(real.human_value(e.to, q2, h - 1)) + " to finish):");
      human(e.to, q2, h - 1, depth, indent + 1, moved + 1);
    }
  }

  void robot(StateId s, std::uint32_t q, int h, int depth, int indent, int moved) {
    if (truncated) return;
    const std::optional<StrategyRow> row = real.choice(s, q, h);
    if (!row) {
      line(indent, "the robot has no action that guarantees the task from " + abs.state_name(s));
      return;
    }
    line(indent, "robot " + abs.action_name(row->action) + " — " + abs.action_text(row->action) + ", cost " + format_value(row->cost) +
                     " (at most " + format_value(row->value) + " from here) -> " + abs.state_name(row->next));
    human(row->next, row->next_q, h, depth - 1, opts.worst_only ? indent : indent + 1, moved);  // one branch: flat
  }
};

}  // namespace

std::string spoil_text(const GameSolution& sol) {
  std::string out;
  for (std::size_t i = 0; i < sol.spoil.size(); ++i) {
    out += std::to_string(i + 1) + ". " + sol.spoil[i].text + "\n";
  }
  return out;
}

std::string explain_strategy(const GameSolution& sol, int depth) {
  ExplainOptions o;
  o.depth = depth;
  return explain_strategy(sol, o);
}

std::string explain_strategy(const GameSolution& sol, const ExplainOptions& opts) {
  Explainer ex{sol, sol.abstraction(), RealStrategy(sol), opts, {}, 0, false};
  const int depth = opts.depth;
  ex.out << "value E_p = " << format_value(sol.value) << ", budget E = " << format_value(sol.budget) << ", human moves k = " << sol.human_moves
         << ": " << (sol.winning ? "winning" : "NOT winning") << "\n";
  if (!sol.winning) {
    ex.out << "why: " << sol.reason << "\n";
    ex.out << "spoiling play (the human's best answer to the robot's optimal strategy"
           << (ex.real.reduced() ? "; in canonical states, docs/semantics.md \"Symmetry\"" : "") << "):\n";
    for (std::size_t i = 0; i < sol.spoil.size(); ++i) {
      ex.out << "  " << (i + 1) << ". " << sol.spoil[i].text << "\n";
    }
  }
  const StateId start = ex.real.reduced() ? ex.abs.initial() : sol.start_state;
  if (ex.real.reduced())
    ex.out << "interchangeable objects: solved on canonical states (docs/semantics.md \"Symmetry\"); the choices below are\n"
              "mapped back to the real objects\n";
  ex.out << "start: " << ex.abs.state_name(start) << " (q = " << sol.start_q << ")\n";
  ex.human(start, sol.start_q, sol.human_moves, depth, 1, 0);
  if (ex.truncated) ex.out << "... (truncated after " << Explainer::kMaxLines << " lines; lower the depth)\n";
  return ex.out.str();
}

}  // namespace rsc
