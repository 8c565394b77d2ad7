// JSON, DOT and text outputs of the abstraction and the solved game (docs/semantics.md formats).
#include "compiler/game/game_emit.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace rsc {

namespace {

using Json = nlohmann::ordered_json;

Json num_or_null(double v) {
  if (v == kInfinity || v != v) return nullptr;
  return v;
}


}  // namespace

std::optional<std::string> abstraction_to_json(const Abstraction& abs, Diagnostics& diags, std::uint64_t max_states,
                                               bool force) {
  // States reachable from v0 by robot and human actions.
  std::set<StateId> seen{abs.initial()};
  std::deque<StateId> queue{abs.initial()};
  std::vector<RobotEdge> redges;
  std::vector<HumanEdge> hedges;
  while (!queue.empty()) {
    const StateId s = queue.front();
    queue.pop_front();
    abs.robot_actions(s, redges);
    abs.human_actions(s, hedges);
    for (const RobotEdge& e : redges) {
      if (seen.insert(e.to).second) queue.push_back(e.to);
    }
    for (const HumanEdge& e : hedges) {
      if (seen.insert(e.to).second) queue.push_back(e.to);
    }
    if (!force && seen.size() > max_states) {
      diags.error({}, "abstraction.json: more than " + std::to_string(max_states) + " reachable states; not written",
                  "pass the flag that forces it, or reduce objects/locations");
      return std::nullopt;
    }
  }
  const Scene& sc = abs.scene();
  Json j;
  j["format"] = "rsc-abstraction/1";
  Json objects = Json::array();
  for (const Object& o : sc.objects) objects.push_back(o.name);
  j["objects"] = objects;
  Json classes = Json::object();
  std::set<std::string> class_names;
  for (const Object& o : sc.objects) class_names.insert(o.classes.begin(), o.classes.end());
  for (const std::string& c : class_names) {
    Json members = Json::array();
    for (const Object& o : sc.objects) {
      if (std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) members.push_back(o.name);
    }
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
  Json states = Json::array();
  Json ra = Json::array();
  Json ha = Json::array();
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
    for (const RobotEdge& e : redges) {
      ra.push_back(Json{{"from", s}, {"to", e.to}, {"action", abs.action_name(e.action)}, {"cost", e.cost}});
    }
    abs.human_actions(s, hedges);
    for (const HumanEdge& e : hedges) {
      ha.push_back(Json{{"from", s}, {"to", e.to}, {"action", abs.action_name(e)}});
    }
  }
  j["states"] = states;
  j["robot_actions"] = ra;
  j["human_actions"] = ha;
  return j.dump(1) + "\n";
}

std::string strategy_to_json(const GameSolution& sol) {
  const Abstraction& abs = sol.abstraction();
  Json j;
  j["format"] = "rsc-strategy/1";
  j["value"] = num_or_null(sol.value);
  j["budget"] = sol.budget;
  j["winning"] = sol.winning;
  j["human_moves"] = sol.human_moves;
  Json rows = Json::array();
  for (const StrategyRow& r : sol.rows) {
    Json row;
    row["state"] = r.state;
    row["q"] = r.q;
    row["h"] = r.h;
    row["action"] = abs.action_name(r.action);
    row["cost"] = r.cost;
    row["value"] = num_or_null(r.value);
    rows.push_back(row);
  }
  j["rows"] = rows;
  return j.dump(1) + "\n";
}

std::string strategy_to_dot(const GameSolution& sol, std::size_t max_nodes) {
  const Abstraction& abs = sol.abstraction();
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
    const double val = n.human ? sol.human_value(n.s, n.q, n.h) : sol.robot_value(n.s, n.q, n.h);
    nodes << "  n" << i << " [shape=" << (n.human ? "ellipse" : "box");
    if (sol.accepting(n.q)) nodes << ", style=filled, fillcolor=\"#c8f0c8\"";
    else if (!n.human) nodes << ", style=filled, fillcolor=\"#dde8ff\"";
    nodes << ", label=\"" << dot_escape(abs.state_name(n.s)) << "\\nq=" << n.q << " h=" << n.h
          << (n.human ? " human" : " robot") << "\\nvalue " << format_value(val) << "\"];\n";
    return static_cast<std::int64_t>(i);
  };
  get({sol.start_state, sol.start_q, sol.human_moves, true});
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
      const std::optional<StrategyRow> row = sol.choice(n.s, n.q, n.h);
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
  out << "}\n";
  return out.str();
}

namespace {

struct Explainer {
  const GameSolution& sol;
  const Abstraction& abs;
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

  // A HUMAN node: what the robot does if the human passes, and after each move.
  void human(StateId s, std::uint32_t q, int h, int depth, int indent) {
    if (truncated) return;
    if (sol.accepting(q)) {
      line(indent, "task complete");
      return;
    }
    if (depth <= 0) {
      line(indent, "... (value " + format_value(sol.human_value(s, q, h)) + ")");
      return;
    }
    if (h == 0) {
      robot(s, q, h, depth, indent);
      return;
    }
    line(indent, "if the human does nothing:");
    robot(s, q, h, depth, indent + 1);
    std::vector<HumanEdge> hedges;
    abs.human_actions(s, hedges);
    for (const HumanEdge& e : hedges) {
      const std::uint32_t q2 = sol.step(q, e.to);
      line(indent, "if the human moves " + abs.action_text(e) + " (then at most " +
                       format_value(sol.human_value(e.to, q2, h - 1)) + " to finish):");
      human(e.to, q2, h - 1, depth, indent + 1);
    }
  }

  void robot(StateId s, std::uint32_t q, int h, int depth, int indent) {
    if (truncated) return;
    const std::optional<StrategyRow> row = sol.choice(s, q, h);
    if (!row) {
      line(indent, "the robot has no action that guarantees the task from " + abs.state_name(s));
      return;
    }
    line(indent, "robot " + abs.action_name(row->action) + " — " + abs.action_text(row->action) + ", cost " + format_value(row->cost) +
                     " (at most " + format_value(row->value) + " from here) -> " + abs.state_name(row->next));
    human(row->next, row->next_q, h, depth - 1, indent + 1);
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
  Explainer ex{sol, sol.abstraction(), {}, 0, false};
  ex.out << "value E_p = " << format_value(sol.value) << ", budget E = " << format_value(sol.budget) << ", human moves k = " << sol.human_moves
         << ": " << (sol.winning ? "winning" : "NOT winning") << "\n";
  if (!sol.winning) {
    ex.out << "why: " << sol.reason << "\n";
    ex.out << "spoiling play (the human's best answer to the robot's optimal strategy):\n";
    for (std::size_t i = 0; i < sol.spoil.size(); ++i) {
      ex.out << "  " << (i + 1) << ". " << sol.spoil[i].text << "\n";
    }
  }
  ex.out << "start: " << ex.abs.state_name(sol.start_state) << " (q = " << sol.start_q << ")\n";
  ex.human(sol.start_state, sol.start_q, sol.human_moves, depth, 1);
  if (ex.truncated) ex.out << "... (truncated after " << Explainer::kMaxLines << " lines; lower the depth)\n";
  return ex.out.str();
}

}  // namespace rsc
