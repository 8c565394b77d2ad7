// Why a task is impossible even without human moves (compiler/game/missing.hpp).
#include "compiler/game/missing.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

#include "compiler/game/game.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

constexpr std::size_t kMaxPairs = 2'000'000;

std::string cost_text(double c) { return format_fixed(c, 3); }

}  // namespace

std::string explain_missing_motions(const Abstraction& abs) {
  if (!abs.ok()) return "";
  const Abstraction relaxed = abs.relaxed();
  const Scene& scene = abs.scene();
  const Costmap& cm = abs.costmap();
  const Dfa& dfa = abs.dfa();
  const int m = abs.num_locations();

  // Cheapest relaxed plan: Dijkstra over (state, q), robot actions only.
  using Key = std::pair<StateId, std::uint32_t>;
  struct Node {
    double dist = std::numeric_limits<double>::infinity();
    Key parent{0, 0};
    RobotAction action;
    bool has_parent = false;
  };
  std::map<Key, Node> nodes;
  using Item = std::tuple<double, StateId, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const StateId v0 = abs.initial();
  const std::uint32_t q0 = dfa_step(dfa, dfa.initial, abs.label(v0));
  nodes[{v0, q0}].dist = 0;
  open.emplace(0.0, v0, q0);
  std::vector<RobotEdge> edges;
  std::optional<Key> goal;
  while (!open.empty() && nodes.size() < kMaxPairs) {
    const auto [d, s, q] = open.top();
    open.pop();
    if (d > nodes[{s, q}].dist) continue;
    if (q < dfa.accepting.size() && dfa.accepting[q] != 0) {
      goal = Key{s, q};
      break;
    }
    relaxed.robot_actions(s, edges);
    for (const RobotEdge& e : edges) {
      const std::uint32_t q2 = dfa_step(dfa, q, e.label);
      Node& n = nodes[{e.to, q2}];
      if (d + e.cost < n.dist) {
        n.dist = d + e.cost;
        n.parent = {s, q};
        n.action = e.action;
        n.has_parent = true;
        open.emplace(n.dist, e.to, q2);
      }
    }
  }
  if (!goal) return "";
  std::vector<std::pair<Key, RobotAction>> plan;  // (state before, action)
  for (Key k = *goal; nodes[k].has_parent; k = nodes[k].parent) plan.emplace_back(nodes[k].parent, nodes[k].action);
  std::reverse(plan.begin(), plan.end());

  auto position_name = [&](std::uint32_t p) {
    return p < static_cast<std::uint32_t>(m) ? scene.locations[p].name : "else#" + std::to_string(p - static_cast<std::uint32_t>(m));
  };
  auto endpoint_name = [&](std::uint32_t e) {
    if (e == Costmap::home_endpoint()) return std::string("home");
    return position_name((e - 1) / cm.num_grasps) + ":" + scene.grasps[(e - 1) % cm.num_grasps].name;
  };
  auto object_at = [&](const AbsState& st, std::uint32_t p) -> int {
    for (int i = 0; i < abs.num_objects(); ++i)
      if (st.loc[static_cast<std::size_t>(i)] == static_cast<int>(p)) return i;
    return -1;
  };

  std::ostringstream out;
  for (const auto& [key, action] : plan) {
    const StateId s = key.first;
    abs.robot_actions(s, edges);
    bool present = false;
    for (const RobotEdge& e : edges) present = present || e.action == action;
    if (present) continue;
    const AbsState st = abs.decode(s);
    out << "why: no plan reaches the task even without human moves. The cheapest plan if geometry allowed "
           "everything needs, in state "
        << abs.state_name(s) << ", the step " << abs.action_name(action) << " (" << abs.action_text(action)
        << "), which the geometry does not allow:\n";
    if (action.kind == RobotAction::Kind::Grab || action.kind == RobotAction::Kind::Drop) {
      const int i = action.object, g = action.grasp;
      std::vector<std::uint32_t> at;
      if (action.kind == RobotAction::Kind::Drop) {
        at.push_back(static_cast<std::uint32_t>(action.location));
      } else if (st.loc[static_cast<std::size_t>(i)] < m) {
        at.push_back(static_cast<std::uint32_t>(st.loc[static_cast<std::size_t>(i)]));
      } else {
        for (std::uint32_t p = static_cast<std::uint32_t>(m); p < cm.num_positions; ++p) at.push_back(p);
      }
      for (std::uint32_t p : at) {
        const bool ok = action.kind == RobotAction::Kind::Grab
                            ? cm.grasp_feasible(static_cast<std::uint32_t>(i), p, static_cast<std::uint32_t>(g))
                            : cm.place_feasible(static_cast<std::uint32_t>(i), p, static_cast<std::uint32_t>(g));
        if (!ok) {
          out << "  the " << (action.kind == RobotAction::Kind::Grab ? "GRASP" : "PLACE") << " primitive of "
              << scene.objects[static_cast<std::size_t>(i)].name << " at " << position_name(p) << " with grasp `"
              << scene.grasps[static_cast<std::size_t>(g)].name
              << "` is infeasible (no collision-free straight approach; see the warnings above)\n";
          continue;
        }
        for (std::uint32_t q = 0; q < cm.num_positions; ++q) {
          if (q == p) continue;
          const std::uint64_t hit = cm.primitive_hit(static_cast<std::uint32_t>(i), p, static_cast<std::uint32_t>(g), q);
          const int o = q < static_cast<std::uint32_t>(m) ? object_at(st, q) : -1;
          if (o >= 0 && o != i && ((hit >> o) & 1u) != 0)
            out << "  its approach at " << position_name(p) << " sweeps through "
                << scene.objects[static_cast<std::size_t>(o)].name << " standing at " << position_name(q) << "\n";
        }
      }
      break;
    }
    // A motion: the pairs the relaxed action maxed over, each checked in the real abstraction.
    std::vector<RobotEdge> redges;
    relaxed.robot_actions(s, redges, /*witnesses=*/true);
    for (const RobotEdge& e : redges) {
      if (!(e.action == action)) continue;
      const std::string map = cm.roadmaps[static_cast<std::size_t>(e.roadmap)].name;
      for (const WitnessPair& w : e.witnesses) {
        if (w.start == w.goal) continue;
        const auto& rules = cm.at(static_cast<std::size_t>(e.roadmap), w.start, w.goal);
        const std::string pair = endpoint_name(w.start) + " -> " + endpoint_name(w.goal) + " (roadmap `" + map + "`)";
        // End overlaps: the robot at an end and an object standing at that end's position.
        bool told = false;
        for (std::uint32_t end : {w.start, w.goal}) {
          if (end == Costmap::home_endpoint()) continue;
          const std::uint32_t p = (end - 1) / cm.num_grasps;
          const int o = p < static_cast<std::uint32_t>(m) ? object_at(st, p) : -1;
          if (o >= 0 && ((cm.end_hit(static_cast<std::size_t>(e.roadmap), end, p) >> o) & 1u) != 0) {
            out << "  " << pair << ": the robot at " << endpoint_name(end) << " overlaps "
                << scene.objects[static_cast<std::size_t>(o)].name << " standing at " << position_name(p) << "\n";
            told = true;
          }
        }
        if (told) continue;
        if (rules.empty()) {
          std::string lost;
          for (std::uint32_t end : {w.start, w.goal})
            if (end != Costmap::home_endpoint() && end - 1 < cm.pregrasp.size() && !cm.pregrasp[end - 1])
              lost += (lost.empty() ? "" : " and ") + endpoint_name(end);
          // Ends inside another position's obstacle: Algorithm 2 places every other position's
          // obstacle, so no path leaves (or reaches) such an end.
          std::string inside;
          for (std::uint32_t end : {w.start, w.goal}) {
            if (end == Costmap::home_endpoint()) continue;
            for (std::uint32_t q = 0; q < cm.num_positions; ++q)
              if (q != (end - 1) / cm.num_grasps && cm.end_hit(static_cast<std::size_t>(e.roadmap), end, q) != 0)
                inside += (inside.empty() ? "" : "; ") + std::string("the robot at ") + endpoint_name(end) +
                          " overlaps an object standing at " + position_name(q);
          }
          if (!lost.empty())
            out << "  " << pair << ": " << lost
                << " has no pre-grasp configuration: out of reach or only in collision (the warnings above say which)\n";
          else if (!inside.empty() && cm.algorithm == PlannerSpec::Algorithm::StartGoal)
            out << "  " << pair << ": " << inside
                << ". Algorithm 2 (start-goal) puts an object at every other position, so no path leaves it; "
                   "Algorithm 3 (`planner.algorithm: recursive`) makes such a position a condition instead\n";
          else
            out << "  " << pair << ": no collision-free path in the roadmap at all (raise planner.milestones, or "
                                   "check what blocks it in the costmap picture)\n";
          continue;
        }
        bool usable = false;
        std::ostringstream why;
        for (const CostRule& r : rules) {
          std::string blockers;
          for (std::uint32_t c : r.cond) {
            if (c < static_cast<std::uint32_t>(m)) {
              const int o = object_at(st, c);
              if (o >= 0 && o != action.object)
                blockers += (blockers.empty() ? "" : ", ") + position_name(c) + " (" + scene.objects[static_cast<std::size_t>(o)].name + ")";
            } else {
              for (int j = 0; j < abs.num_objects(); ++j)
                if (j != action.object && st.loc[static_cast<std::size_t>(j)] == m) {
                  blockers += (blockers.empty() ? "" : ", ") + position_name(c) + " (Else holds " +
                              scene.objects[static_cast<std::size_t>(j)].name + ")";
                  break;
                }
            }
          }
          if (blockers.empty()) {
            usable = true;
            break;
          }
          why << "    cost " << cost_text(r.cost) << " needs empty: " << blockers << "\n";
        }
        if (usable) continue;
        out << "  " << pair << ": every path is blocked by an object standing in the way:\n" << why.str();
      }
    }
    break;
  }
  return out.str();
}

}  // namespace rsc
