// A tiny pick-and-place game solved independently of the runtime, used as the oracle of the
// runtime tests: 2 objects (a, b: class block), 3 locations (l0, l1, l2: the robot places only at locations, so a
// buffer is needed to undo a blocking human move), 2 grasps (top, side),
// 1 Else sample, a 2-joint "robot" whose configurations are points in the plane.
// Task: F(at(a,l1) & at(b,l0)) with the extra atom holding(block); k = 2.
// Symmetric variant (Game(true)): F(at(block,l1) & at(block,l0)): a and b are interchangeable
// (docs/semantics.md "Symmetry"), the table has orbits and only canonical rows, explored
// over canonical states.
// The game follows docs/semantics.md ("Abstract states", "Robot actions", "Human actions", "The
// game") with its own code: enumeration, costs (GetCost = max over configuration pairs),
// value iteration, the strategy (first minimal action in a fixed order), and the rows of
// every ROBOT node reachable when the robot follows it.
#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <vector>

#include "rsc/strategy_table.hpp"
#include "rsc/symmetry.hpp"

namespace rsc::rt::sample {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A game event on the way to a node: a human move (object, target code) or a robot action.
struct Event {
  bool human = false;
  std::uint32_t object = 0, target = 0;  // human
  Action action;                         // robot
};

struct Game {
  static constexpr std::uint32_t L = 3, G = 2, n = 2, k = 2, kElse = L;
  bool symmetric = false;
  StrategyTable t;
  Symmetry sym;
  AbstractState canon(const AbstractState& v) const {
    if (!symmetric) return v;
    AbstractState c;
    std::vector<std::uint32_t> perm;
    sym.canonical(v, c, perm);
    return c;
  }
  std::vector<AbstractState> all;  // every valid state, in enumeration order
  std::map<AbstractState, std::uint32_t> id;
  // values: (state id, q, h) -> value
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, double> vr, vh;
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::pair<Action, double>> strat;
  // one shortest event sequence from the start to each reachable ROBOT node, without
  // Else-to-Else moves (those are invisible to a symbolic observer)
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::vector<Event>> route;

  static bool holding(const AbstractState& v, std::uint32_t* i = nullptr) {
    for (std::uint32_t j = 0; j < n; ++j)
      if (v.loc[j] > L) {
        if (i) *i = j;
        return true;
      }
    return false;
  }
  static bool valid(const AbstractState& v) {
    int held = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (v.loc[i] > L) ++held;
      for (std::uint32_t j = i + 1; j < n; ++j)
        if (v.loc[i] < L && v.loc[i] == v.loc[j]) return false;
    }
    return held <= 1;
  }

  // Configurations: position 0..L-1 locations, L the Else sample.
  const GraspConfig* config(std::uint32_t pos, std::uint32_t g) const {
    for (const auto& c : t.grasp_configs)
      if (c.position == pos && c.grasp == g) return &c;
    return nullptr;
  }
  std::vector<std::vector<double>> configs_at(std::uint32_t loc_code, std::uint32_t g) const {
    // loc_code < L: the location; == L: every Else sample
    std::vector<std::vector<double>> out;
    if (loc_code < L) {
      if (auto* c = config(loc_code, g)) out.push_back(c->q);
    } else {
      for (std::uint32_t s = 0; s < t.else_samples.size(); ++s)
        if (auto* c = config(L + s, g)) out.push_back(c->q);
    }
    return out;
  }
  bool else_feasible(std::uint32_t g) const {  // GRASP at every Else sample
    for (std::uint32_t s = 0; s < t.else_samples.size(); ++s)
      if (!config(L + s, g)) return false;
    return !t.else_samples.empty();
  }
  std::vector<std::vector<double>> ee_configs(const AbstractState& v) const {
    std::uint32_t i = 0;
    if (holding(v, &i)) {
      const std::uint32_t g = v.loc[i] - L - 1;
      return v.ee.kind == EeKind::Location ? configs_at(v.ee.location, g) : configs_at(kElse, g);
    }
    switch (v.ee.kind) {
      case EeKind::Home: return {t.home};
      case EeKind::At: return configs_at(v.loc[v.ee.object], v.ee.grasp);
      case EeKind::Hover: return configs_at(v.ee.location, v.ee.grasp);
      case EeKind::Else:
      case EeKind::Location: return {};
    }
    return {};
  }
  static double dist(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (std::size_t j = 0; j < a.size(); ++j) d += (a[j] - b[j]) * (a[j] - b[j]);
    return std::sqrt(d);
  }
  static double get_cost(const std::vector<std::vector<double>>& from, const std::vector<std::vector<double>>& to) {
    if (from.empty() || to.empty()) return kInf;
    double c = 0;
    for (const auto& a : from)
      for (const auto& b : to) c = std::max(c, dist(a, b));
    return c;
  }

  struct RobotMove {
    Action a;
    double cost;
    AbstractState next;
  };
  std::vector<RobotMove> robot_moves(const AbstractState& v) const {
    std::vector<RobotMove> out;
    std::uint32_t i = 0;
    if (!holding(v, &i)) {
      for (std::uint32_t o = 0; o < n; ++o)
        for (std::uint32_t g = 0; g < G; ++g) {
          if (v.ee == Ee::at(o, g)) {  // grab
            if (v.loc[o] == kElse && !else_feasible(g)) continue;
            AbstractState w = v;
            w.loc[o] = L + 1 + g;
            w.ee = v.loc[o] < L ? Ee::at_location(v.loc[o]) : Ee::elsewhere();
            out.push_back({Action::grab(o, g), 5.0, w});
          } else {  // transit
            if (v.loc[o] == kElse && !else_feasible(g)) continue;
            const double c = get_cost(ee_configs(v), configs_at(v.loc[o], g));
            if (!std::isfinite(c)) continue;
            AbstractState w = v;
            w.ee = Ee::at(o, g);
            out.push_back({Action::transit(o, g), c, w});
          }
        }
    } else {
      const std::uint32_t g = v.loc[i] - L - 1;
      for (std::uint32_t l = 0; l < L; ++l) {
        if (v.ee == Ee::at_location(l)) {  // drop
          bool occupied = false;
          for (std::uint32_t o = 0; o < n; ++o) occupied = occupied || v.loc[o] == l;
          if (occupied || !config(l, g)) continue;
          AbstractState w = v;
          w.loc[i] = l;
          w.ee = Ee::at(i, g);
          out.push_back({Action::drop(i, g, l), 5.0, w});
        } else {  // transfer
          const double c = get_cost(ee_configs(v), configs_at(l, g));
          if (!std::isfinite(c)) continue;
          AbstractState w = v;
          w.ee = Ee::at_location(l);
          out.push_back({Action::transfer(i, g, l), c, w});
        }
      }
    }
    return out;
  }
  struct HumanMove {
    std::uint32_t object, target;
    AbstractState next;
  };
  std::vector<HumanMove> human_moves(const AbstractState& v) const {
    std::vector<HumanMove> out;
    for (std::uint32_t o = 0; o < n; ++o) {
      if (v.loc[o] > L) continue;
      for (std::uint32_t tgt = 0; tgt <= L; ++tgt) {
        if (tgt == v.loc[o] && tgt != kElse) continue;
        bool occupied = false;
        for (std::uint32_t j = 0; j < n; ++j) occupied = occupied || (j != o && tgt < L && v.loc[j] == tgt);
        if (occupied) continue;
        AbstractState w = v;
        w.loc[o] = tgt;
        if (w.ee.kind == EeKind::At && w.ee.object == o) w.ee = Ee::hover(v.loc[o], w.ee.grasp);
        out.push_back({o, tgt, w});
      }
    }
    return out;
  }
  std::uint64_t letter(const AbstractState& v) const {
    std::uint64_t b = 0;
    if (symmetric) {
      if (v.loc[0] == 1 || v.loc[1] == 1) b |= 1;  // at(block,l1)
      if (v.loc[0] == 0 || v.loc[1] == 0) b |= 2;  // at(block,l0)
    } else {
      if (v.loc[0] == 1) b |= 1;  // at(a,l1)
      if (v.loc[1] == 0) b |= 2;  // at(b,l0)
    }
    if (v.loc[0] > L || v.loc[1] > L) b |= 4;  // holding(block)
    return b;
  }
  static std::uint32_t step(std::uint32_t q, std::uint64_t letter) {
    return q == 1 ? 1 : ((letter & 3) == 3 ? 1 : 0);
  }
  static bool accepting(std::uint32_t q) { return q == 1; }

  void build_header() {
    t.scene = "sample";
    t.budget = 200;
    t.human_moves = k;
    t.algorithm = "recursive";
    t.seed = 7;
    t.parameters = {{"milestones", "2000"}, {"neighbors", "12"}};
    t.objects = {"a", "b"};
    t.object_classes = {{"block"}, {"block"}};
    t.locations = {"l0", "l1", "l2"};
    t.grasps = {"top", "side"};
    t.atoms = {"at(a,l1)", "at(b,l0)", "holding(block)"};
    t.propositions = {{PropKind::At, {0}, 1}, {PropKind::At, {1}, 0}, {PropKind::Holding, {0, 1}, 0}};
    if (symmetric) {
      t.scene = "sample_symmetric";
      t.atoms = {"at(block,l1)", "at(block,l0)", "holding(block)"};
      t.propositions = {{PropKind::At, {0, 1}, 1}, {PropKind::At, {0, 1}, 0}, {PropKind::Holding, {0, 1}, 0}};
      t.orbit_of = {0, 0};
      sym = Symmetry(t);
    }
    t.dfa.num_states = 2;
    t.dfa.initial = 0;
    t.dfa.accepting = {0, 1};
    // q0 --!(p0&p1)--> q0 (cubes !p0, p0&!p1); q0 --p0&p1--> q1; q1 --true--> q1
    t.dfa.edges = {{0, 0, {{1, 0}, {3, 1}}}, {0, 1, {{3, 3}}}, {1, 1, {{0, 0}}}};
    t.dof = 2;
    t.home = {0, 0};
    t.joint_tolerance = 0.05;
    t.location_geom = {{{0.5, 0.0, 0.0}, {0, 0, 0, 1}, 0.02, 0.2},
                       {{0.5, 0.3, 0.0}, {0, 0, 0, 1}, 0.02, kInf},
                       {{0.5, -0.3, 0.0}, {0, 0, 0, 1}, 0.02, kInf}};
    t.else_samples = {{{0.2, -0.4, 0.0}, {0, 0, 0, 1}, 0.03, kInf}};
    // (position, grasp): l0, l1, l2 with top and side; the Else sample (position 3) with top
    // only (side is infeasible in Else)
    t.grasp_configs = {{0, 0, kAnyObject, {1.0, 0.0}},  {0, 1, kAnyObject, {1.0, 1.0}},
                       {1, 0, kAnyObject, {0.0, 1.0}},  {1, 1, kAnyObject, {-1.0, 1.0}},
                       {2, 0, kAnyObject, {0.0, -1.0}}, {2, 1, kAnyObject, {1.0, -1.0}},
                       {3, 0, kAnyObject, {-1.0, 0.0}}};
  }

  void enumerate() {
    for (std::uint32_t a = 0; a <= L + G; ++a)
      for (std::uint32_t b = 0; b <= L + G; ++b) {
        AbstractState v;
        v.loc = {a, b};
        if (!valid(v)) continue;
        std::vector<Ee> ees;
        std::uint32_t i = 0;
        if (holding(v, &i)) {
          for (std::uint32_t l = 0; l < L; ++l) ees.push_back(Ee::at_location(l));
          ees.push_back(Ee::elsewhere());
        } else {
          ees.push_back(Ee::home());
          for (std::uint32_t o = 0; o < n; ++o)
            for (std::uint32_t g = 0; g < G; ++g) ees.push_back(Ee::at(o, g));
          for (std::uint32_t p = 0; p <= L; ++p)
            for (std::uint32_t g = 0; g < G; ++g) ees.push_back(Ee::hover(p, g));
        }
        for (const Ee& e : ees) {
          v.ee = e;
          id.emplace(v, static_cast<std::uint32_t>(all.size()));
          all.push_back(v);
        }
      }
  }

  void solve() {
    for (std::uint32_t h = 0; h <= k; ++h) {
      for (std::uint32_t s = 0; s < all.size(); ++s)
        for (std::uint32_t q = 0; q < 2; ++q) vr[{s, q, h}] = vh[{s, q, h}] = accepting(q) ? 0 : kInf;
      for (bool changed = true; changed;) {
        changed = false;
        for (std::uint32_t s = 0; s < all.size(); ++s)
          for (std::uint32_t q = 0; q < 2; ++q) {
            if (accepting(q)) continue;
            double best = kInf;
            std::optional<Action> ba;
            for (const auto& m : robot_moves(all[s])) {
              const double val = m.cost + vh[{id.at(m.next), step(q, letter(m.next)), h}];
              if (!ba || val < best) best = val, ba = m.a;
            }
            if (ba) strat[{s, q, h}] = {*ba, 0};
            if (best < vr[{s, q, h}]) vr[{s, q, h}] = best, changed = true;
            double hv = vr[{s, q, h}];
            if (h > 0)
              for (const auto& m : human_moves(all[s])) hv = std::max(hv, vh[{id.at(m.next), step(q, letter(m.next)), h - 1}]);
            if (hv != vh[{s, q, h}]) vh[{s, q, h}] = hv, changed = true;
          }
      }
    }
    for (auto& [key, st] : strat) {
      const auto [s, q, h] = key;
      for (const auto& m : robot_moves(all[s]))
        if (m.a == st.first) st.second = m.cost;
    }
  }

  // BFS over the plays where the robot follows the strategy; collects reachable ROBOT nodes.
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> reachable_all;
  void explore() {
    AbstractState v0;
    v0.loc = {0, kElse};  // a at l0, b in Else
    v0.ee = Ee::home();
    const std::uint32_t s0 = id.at(canon(v0));
    const std::uint32_t q0 = step(0, letter(v0));
    // HUMAN nodes: (s, q, h, visible route?)
    std::deque<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, bool, std::vector<Event>>> todo;
    std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, bool>> seen;
    todo.emplace_back(s0, q0, k, true, std::vector<Event>{});
    while (!todo.empty()) {
      auto [s, q, h, vis, ev] = todo.front();
      todo.pop_front();
      if (!seen.insert({s, q, h, vis}).second) continue;
      if (accepting(q)) continue;
      // pass: the ROBOT node
      reachable_all.insert({s, q, h});
      if (vis && !route.count({s, q, h})) route[{s, q, h}] = ev;
      if (auto it = strat.find({s, q, h}); it != strat.end()) {
        for (const auto& m : robot_moves(all[s]))
          if (m.a == it->second.first) {
            auto e2 = ev;
            e2.push_back({false, 0, 0, m.a});
            todo.emplace_back(id.at(canon(m.next)), step(q, letter(m.next)), h, vis, e2);
          }
      }
      if (h > 0)
        for (const auto& m : human_moves(all[s])) {
          const bool invisible = m.next == all[s];
          auto e2 = ev;
          e2.push_back({true, m.object, m.target, {}});
          todo.emplace_back(id.at(canon(m.next)), step(q, letter(m.next)), h - 1, vis && !invisible, e2);
        }
    }
  }

  void emit_rows() {
    // states used by rows, in first-use order of (s, q, h); paths deduplicated by endpoints
    std::map<std::uint32_t, std::uint32_t> sidx;
    std::map<std::pair<std::vector<double>, std::vector<double>>, std::uint32_t> pidx;
    auto state_index = [&](std::uint32_t s) {
      auto [it, fresh] = sidx.emplace(s, static_cast<std::uint32_t>(t.states.size()));
      if (fresh) t.states.push_back(all[s]);
      return it->second;
    };
    AbstractState v0;
    v0.loc = {0, kElse};
    v0.ee = Ee::home();
    t.initial_state = state_index(id.at(v0));
    for (const auto& key : reachable_all) {
      auto it = strat.find(key);
      if (it == strat.end()) continue;
      const auto [s, q, h] = key;
      Row r;
      r.state = state_index(s);
      r.q = q;
      r.h = h;
      r.action = it->second.first;
      r.cost = it->second.second;
      r.value = vr.at(key);
      if (r.action.kind == ActionKind::Transit || r.action.kind == ActionKind::Transfer) {
        AbstractState w;
        for (const auto& m : robot_moves(all[s]))
          if (m.a == r.action) w = m.next;
        const auto from = ee_configs(all[s]);
        const auto to = ee_configs(w);
        for (const auto& a : from) {
          auto [pit, fresh] = pidx.emplace(std::pair(a, to.front()), static_cast<std::uint32_t>(t.paths.size()));
          if (fresh) {
            std::vector<double> mid = {(a[0] + to.front()[0]) / 2, (a[1] + to.front()[1]) / 2 + 0.1};
            t.paths.push_back({{a, mid, to.front()}});
          }
          r.paths.push_back(pit->second);
        }
      }
      t.rows.push_back(r);
    }
    std::sort(t.rows.begin(), t.rows.end(), [](const Row& x, const Row& y) {
      return std::tuple(x.state, x.q, x.h) < std::tuple(y.state, y.q, y.h);
    });
    t.value = vh.at({id.at(v0), step(0, letter(v0)), k});
    t.winning = t.value <= t.budget;
  }

  explicit Game(bool symmetric_task = false) : symmetric(symmetric_task) {
    build_header();
    enumerate();
    solve();
    explore();
    emit_rows();
  }
};

/// The sample strategy table.
inline StrategyTable make_table() { return Game().t; }
/// The symmetric sample table (a and b interchangeable, canonical rows).
inline StrategyTable make_symmetric_table() { return Game(true).t; }

}  // namespace rsc::rt::sample
