// An independent model of docs/semantics.md's abstraction and game, written from the text of the
// spec for tiny instances: its own state type, its own successor and GetCost code, and a
// bounded-horizon min-max (value with at most t robot actions, iterated in t until it no
// longer changes). Shares no code with compiler/game.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/motion/costmap.hpp"
#include "lang/scene.hpp"

namespace rsc::oracle {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// loc: >= 0 location, -1 ELSE, -2-g HAND(g). ee kinds: 0 home, 1 else (holding), 2 location
/// (holding), 3 at(object a, grasp b), 4 hover(position a: >= 0 location, -1 an Else sample;
/// grasp b).
struct OState {
  std::vector<int> loc;
  int ee = 0, a = -1, b = -1;
  bool operator<(const OState& o) const {
    if (loc != o.loc) return loc < o.loc;
    if (ee != o.ee) return ee < o.ee;
    if (a != o.a) return a < o.a;
    return b < o.b;
  }
  bool operator==(const OState& o) const { return loc == o.loc && ee == o.ee && a == o.a && b == o.b; }
};

struct OMove {
  bool robot = true;
  double cost = 0;
  OState to;
  std::string name;
};

class Model {
 public:
  Model(const Scene& s, const Costmap& c, const Dfa& d) : sc(s), cm(c), dfa(d) {
    m = static_cast<int>(s.locations.size());
    n = static_cast<int>(s.objects.size());
    G = static_cast<int>(s.grasps.size());
  }
  const Scene& sc;
  const Costmap& cm;
  const Dfa& dfa;
  int m = 0, n = 0, G = 0;

  OState initial() const {
    OState s;
    for (const Object& o : sc.objects) s.loc.push_back(o.initial);
    return s;
  }
  int held(const OState& s) const {
    for (int i = 0; i < n; ++i) {
      if (s.loc[i] <= -2) return i;
    }
    return -1;
  }
  std::vector<std::uint32_t> eps_at(int loc, int g) const {
    std::vector<std::uint32_t> out;
    if (loc >= 0) {
      out.push_back(1 + static_cast<std::uint32_t>(loc * G + g));
    } else {
      for (int p = m; p < static_cast<int>(cm.num_positions); ++p) out.push_back(1 + static_cast<std::uint32_t>(p * G + g));
    }
    return out;
  }
  bool satisfied(const CostRule& r, int actor, const OState& s) const {
    for (std::uint32_t c : r.cond) {
      for (int j = 0; j < n; ++j) {
        if (j == actor) continue;
        if (static_cast<int>(c) < m && s.loc[j] == static_cast<int>(c)) return false;
        if (static_cast<int>(c) >= m && s.loc[j] == -1) return false;
      }
    }
    return true;
  }
  // The robot of `roadmap` at endpoint e overlaps what stands at e's position: at a location
  // whatever object the state puts there, at an Else sample the object `aligned` with the
  // hand (docs/semantics.md, "Obstacles at the ends").
  bool overlaps_end(int roadmap, std::uint32_t e, int aligned, const OState& s) const {
    if (e == 0) return false;
    const int p = static_cast<int>((e - 1) / static_cast<std::uint32_t>(G));
    int there = -1;
    if (p < m) {
      for (int j = 0; j < n; ++j)
        if (s.loc[j] == p) there = j;
    } else {
      there = aligned;
    }
    return there >= 0 && ((cm.end_hit(static_cast<std::size_t>(roadmap), e, static_cast<std::uint32_t>(p)) >> there) & 1u) != 0;
  }
  // The GRASP/PLACE sweep of object i at position p with grasp g meets another object: one at
  // a location it collides with, or one in Else when it collides with anything at a sample.
  bool primitive_blocked(int i, int p, int g, const OState& s) const {
    for (int q = 0; q < static_cast<int>(cm.num_positions); ++q) {
      if (q == p) continue;
      const std::uint64_t hit = cm.primitive_hit(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(p),
                                                 static_cast<std::uint32_t>(g), static_cast<std::uint32_t>(q));
      for (int j = 0; j < n; ++j) {
        if (j == i || ((hit >> j) & 1u) == 0) continue;
        if (q < m && s.loc[j] == q) return true;
        if (q >= m && s.loc[j] == -1) return true;
      }
    }
    return false;
  }
  double get_cost(int roadmap, const std::vector<std::uint32_t>& from, const std::vector<std::uint32_t>& to, int actor,
                  const OState& s, int from_aligned = -1, int to_aligned = -1) const {
    if (from.empty() || to.empty()) return kInf;
    double worst = 0;
    for (std::uint32_t a : from) {
      if (overlaps_end(roadmap, a, from_aligned, s)) return kInf;
      for (std::uint32_t b : to) {
        if (overlaps_end(roadmap, b, to_aligned, s)) return kInf;
        double best = a == b ? 0 : kInf;
        if (a != b) {
          for (const CostRule& r : cm.at(static_cast<std::size_t>(roadmap), a, b)) {
            if (satisfied(r, actor, s)) best = std::min(best, r.cost);
          }
        }
        worst = std::max(worst, best);
      }
    }
    return worst;
  }
  std::vector<OMove> robot(const OState& s) const {
    std::vector<OMove> out;
    const int h = held(s);
    if (h < 0) {
      std::vector<std::uint32_t> from;
      if (s.ee == 0) from = {0};
      if (s.ee == 4) from = eps_at(s.a, s.b);  // where the hand was when its object was moved
      if (s.ee == 3) from = eps_at(s.loc[s.a], s.b);
      for (int i = 0; i < n; ++i) {
        for (int g = 0; g < G; ++g) {
          if (s.ee == 3 && s.a == i && s.b == g) continue;
          const double c = get_cost(0, from, eps_at(s.loc[i], g), i, s, s.ee == 3 ? s.a : -1, i);
          if (c == kInf) continue;
          OState t = s;
          t.ee = 3;
          t.a = i;
          t.b = g;
          out.push_back({true, c, t, "transit"});
        }
      }
      if (s.ee == 3) {
        const int i = s.a, g = s.b;
        bool ok = true;
        if (s.loc[i] >= 0) {
          ok = cm.grasp_feasible(i, s.loc[i], g) && !primitive_blocked(i, s.loc[i], g, s);
        } else {
          ok = static_cast<int>(cm.num_positions) > m;
          for (int p = m; p < static_cast<int>(cm.num_positions); ++p)
            ok = ok && cm.grasp_feasible(i, p, g) && !primitive_blocked(i, p, g, s);
        }
        if (ok) {
          OState t = s;
          t.loc[i] = -2 - g;
          if (s.loc[i] >= 0) {
            t.ee = 2;
            t.a = s.loc[i];
          } else {
            t.ee = 1;
            t.a = -1;
          }
          t.b = -1;
          out.push_back({true, sc.costs.grasp, t, "grab"});
        }
      }
    } else {
      const int g = -2 - s.loc[h];
      const int roadmap = cm.holding_roadmap[cm.object_shape[h] * G + g];
      std::vector<std::uint32_t> from = s.ee == 2 ? eps_at(s.a, g) : eps_at(-1, g);
      for (int l = 0; l < m; ++l) {
        if (s.ee == 2 && s.a == l) continue;
        const double c = get_cost(roadmap, from, eps_at(l, g), h, s);
        if (c == kInf) continue;
        OState t = s;
        t.ee = 2;
        t.a = l;
        out.push_back({true, c, t, "transfer"});
      }
      if (s.ee == 2) {
        const int l = s.a;
        bool free = true;
        for (int j = 0; j < n; ++j) free = free && s.loc[j] != l;
        if (free && cm.place_feasible(h, l, g) && !primitive_blocked(h, l, g, s)) {
          OState t = s;
          t.loc[h] = l;
          t.ee = 3;
          t.a = h;
          t.b = g;
          out.push_back({true, sc.costs.place, t, "drop"});
        }
      }
    }
    return out;
  }
  // The roadmap and endpoint of the robot's configuration when the state fixes it (home, the
  // hand at an object standing at a location, holding at a location's pre-place), or -1.
  std::pair<int, std::uint32_t> robot_at(const OState& s) const {
    if (s.ee == 0) return {0, 0};
    if (s.ee == 3 && s.loc[s.a] >= 0) return {0, 1 + static_cast<std::uint32_t>(s.loc[s.a] * G + s.b)};
    if (s.ee == 4 && s.a >= 0) return {0, 1 + static_cast<std::uint32_t>(s.a * G + s.b)};
    const int h = held(s);
    if (s.ee == 2 && h >= 0) {
      const int g = -2 - s.loc[h];
      return {cm.holding_roadmap[static_cast<std::size_t>(cm.object_shape[h] * G + g)],
              1 + static_cast<std::uint32_t>(s.a * G + g)};
    }
    return {-1, 0};
  }
  std::vector<OState> human(const OState& s) const {
    std::vector<OState> out;
    const auto [rmap, rend] = robot_at(s);
    for (int i = 0; i < n; ++i) {
      if (s.loc[i] <= -2) continue;
      for (int t = -1; t < m; ++t) {
        bool free = true;
        for (int j = 0; j < n; ++j) free = free && (t < 0 || s.loc[j] != t);
        if (!free) continue;
        // A human cannot set the object down inside the robot.
        if (t >= 0 && rmap >= 0 && ((cm.end_hit(static_cast<std::size_t>(rmap), rend, static_cast<std::uint32_t>(t)) >> i) & 1u) != 0)
          continue;
        OState u = s;
        u.loc[i] = t;
        if (s.ee == 3 && s.a == i) {  // the hand stays, aligned with nothing
          u.ee = 4;
          u.a = s.loc[i];
          u.b = s.b;
        }
        out.push_back(u);
      }
    }
    return out;
  }
  std::uint32_t next_q(std::uint32_t q, const OState& s) const {
    std::uint64_t letter = 0;
    for (std::size_t b = 0; b < dfa.atoms.size(); ++b) {
      for (const Proposition& p : sc.propositions) {
        if (p.atom != dfa.atoms[b]) continue;
        bool v = false;
        for (int o : p.objects) {
          if (p.kind == Proposition::Kind::At && s.loc[o] == p.location) v = true;
          if (p.kind == Proposition::Kind::Holding && s.loc[o] <= -2) v = true;
        }
        if (v) letter |= std::uint64_t{1} << b;
      }
    }
    for (const DfaEdge& e : dfa.edges) {
      if (e.src != q) continue;
      for (const Cube& c : e.cubes) {
        if ((letter & c.care) == c.value) return e.dst;
      }
    }
    return q;
  }
};

/// Values of every (v, q, h) for human turn (H) and robot turn (R), by bounded-horizon
/// iteration: V_{t+1} = one step of the min-max recursion from V_t, starting from "infinite
/// unless accepting", until nothing changes (the value with at most t robot actions).
struct Solved {
  std::map<std::pair<OState, std::uint32_t>, std::size_t> index;
  std::vector<std::pair<OState, std::uint32_t>> nodes;
  std::vector<std::vector<double>> H, R;  // [h][node]
  double start = kInf;
};

inline Solved brute_force(const Model& md, int k) {
  Solved S;
  const OState v0 = md.initial();
  const std::uint32_t q0 = md.next_q(md.dfa.initial, v0);
  auto add = [&](const OState& v, std::uint32_t q) {
    const auto key = std::make_pair(v, q);
    if (S.index.count(key) == 0) {
      S.index[key] = S.nodes.size();
      S.nodes.push_back(key);
    }
  };
  add(v0, q0);
  struct Succ {
    std::vector<std::pair<double, std::size_t>> robot;
    std::vector<std::size_t> human;
  };
  std::vector<Succ> succ;
  for (std::size_t x = 0; x < S.nodes.size(); ++x) {
    const auto [v, q] = S.nodes[x];
    Succ s;
    if (md.dfa.accepting[q] == 0) {
      for (const OMove& mv : md.robot(v)) {
        const std::uint32_t q2 = md.next_q(q, mv.to);
        add(mv.to, q2);
        s.robot.emplace_back(mv.cost, S.index[{mv.to, q2}]);
      }
      if (k > 0) {
        for (const OState& u : md.human(v)) {
          const std::uint32_t q2 = md.next_q(q, u);
          add(u, q2);
          s.human.push_back(S.index[{u, q2}]);
        }
      }
    }
    succ.push_back(s);
  }
  const std::size_t N = S.nodes.size();
  S.H.assign(k + 1, std::vector<double>(N, kInf));
  S.R.assign(k + 1, std::vector<double>(N, kInf));
  for (std::size_t x = 0; x < N; ++x) {
    if (md.dfa.accepting[S.nodes[x].second] != 0) {
      for (int h = 0; h <= k; ++h) S.H[h][x] = S.R[h][x] = 0;
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::vector<double>> H2 = S.H, R2 = S.R;
    for (int h = 0; h <= k; ++h) {
      for (std::size_t x = 0; x < N; ++x) {
        if (md.dfa.accepting[S.nodes[x].second] != 0) continue;
        double r = kInf;
        for (const auto& [c, y] : succ[x].robot) r = std::min(r, c + S.H[h][y]);
        R2[h][x] = r;
      }
      for (std::size_t x = 0; x < N; ++x) {
        if (md.dfa.accepting[S.nodes[x].second] != 0) continue;
        double v = R2[h][x];
        if (h > 0) {
          for (std::size_t y : succ[x].human) v = std::max(v, S.H[h - 1][y]);
        }
        H2[h][x] = v;
      }
    }
    if (H2 != S.H || R2 != S.R) changed = true;
    S.H = std::move(H2);
    S.R = std::move(R2);
  }
  S.start = S.H[k][0];
  return S;
}

}  // namespace rsc::oracle
