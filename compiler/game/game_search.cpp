// The on-the-fly solver of the game of docs/semantics.md "The game" (docs/game.md "Solvers").
//
// The exhaustive solver (game.cpp) builds every (state, q) pair reachable from the start and
// solves all of them. This one explores only what a strategy of value <= B can use:
//
//   * a Dijkstra search from the start node (state, q, h = k) over robot edges (cost F(v, a))
//     and human moves (cost 0, h - 1) computes g, the least robot cost to reach each node;
//   * a node is kept only when g + LB_h <= B, LB_h an admissible lower bound on its value
//     (LowerBound below: what the task still needs, priced from the cost map, and the h human
//     moves that can undo it);
//   * the kept nodes are solved with exactly the exhaustive solver's layered propagation
//     (same operations in the same order, so the same floating-point values), every node
//     left out counting as +inf.
//
// If the true value V of the start is <= B, every node of an optimal strategy (and of every
// optimal alternative at its nodes) satisfies g + V(node) <= V <= B and is kept, so the
// pruned game's value V' equals V to the last bit; in any case V' >= V. The solver raises B
// (B_1 = LB_k(start), then the pruned value V' when finite, else twice B, never above E)
// until V' <= B. A game whose value exceeds E is solved once more without pruning, for the
// exact value and the spoiling play. docs/game.md gives the argument in full.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "compiler/game/game_builder.hpp"

namespace rsc {

using namespace game_detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Bytes a game node costs the exhaustive solver (GameOptions::max_game_nodes).
constexpr std::uint64_t kBytesPerNode = 33;

// An admissible lower bound on the robot's cost from (state, q) to an accepting DFA state,
// with no human move (docs/game.md "Solvers"). Every accepting run ends on a letter that
// matches a cube of an edge into an accepting state from some DFA state reachable from q.
// Such a cube's positive at(X, l) literals each need an object of X standing at l; each one
// not met now needs its own drop at l (the place cost), preceded by a transfer into l's
// pre-place (at least the cheapest rule of the cost map into it, for any object of X and
// grasp that can place there) unless the hand already holds such an object there, and all
// but one of them (the held object's) need a grab (the grasp cost). The bound is the least
// such cost over the cubes; cubes that another one's needs imply are dropped.
class LowerBound {
 public:
  explicit LowerBound(const Abstraction& abs) : abs_(abs) {
    const Dfa& dfa = abs.dfa();
    n_ = abs.num_objects();
    m_ = abs.num_locations();
    g_ = abs.num_grasps();
    const Costmap& cm = abs.costmap();
    const Scene& sc = abs.scene();
    grasp_cost_ = sc.costs.grasp;
    place_cost_ = sc.costs.place;
    // Transfer distances: the cheapest rule of the cost map between the pre-places of two
    // positions (any grasp that applies), closed under composition (an object may be set
    // down and picked up again on the way; those primitives are not counted), per shape.
    P_ = static_cast<int>(cm.num_positions);
    const std::uint32_t E = cm.endpoints();
    const std::size_t shapes = cm.shapes.size();
    dist_.assign(shapes * P_ * P_, kInf);
    for (std::size_t sh = 0; sh < shapes; ++sh) {
      double* d = &dist_[sh * P_ * P_];
      for (int p = 0; p < P_; ++p) d[p * P_ + p] = 0;
      int any_object = -1;
      for (int o = 0; o < n_ && any_object < 0; ++o)
        if (cm.object_shape[o] == static_cast<int>(sh)) any_object = o;
      if (any_object < 0) continue;
      for (int g = 0; g < g_; ++g) {
        bool applies = false;
        for (int o = 0; o < n_; ++o) applies = applies || (cm.object_shape[o] == static_cast<int>(sh) && abs.grasp_applies(o, g));
        if (!applies) continue;
        const std::size_t hr = sh * g_ + g;
        const int r = hr < cm.holding_roadmap.size() ? cm.holding_roadmap[hr] : -1;
        if (r < 0) continue;
        for (int a = 0; a < P_; ++a) {
          for (int b2 = 0; b2 < P_; ++b2) {
            if (a == b2) continue;
            const std::uint32_t ea = cm.endpoint(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(g));
            const std::uint32_t eb = cm.endpoint(static_cast<std::uint32_t>(b2), static_cast<std::uint32_t>(g));
            if (ea >= E || eb >= E) continue;
            for (const CostRule& rule : cm.at(static_cast<std::size_t>(r), ea, eb))
              d[a * P_ + b2] = std::min(d[a * P_ + b2], rule.cost);
          }
        }
      }
      for (int via = 0; via < P_; ++via)
        for (int a = 0; a < P_; ++a)
          for (int b2 = 0; b2 < P_; ++b2)
            d[a * P_ + b2] = std::min(d[a * P_ + b2], d[a * P_ + via] + d[via * P_ + b2]);
    }
    shape_.assign(cm.object_shape.begin(), cm.object_shape.end());
    // Free-hand approaches. Before its first grab an object must be reached by a transit
    // that ends at its pre-grasp where it stands (docs/semantics.md "Robot actions": grab
    // needs ee = AT(i, g), which only a transit makes, the hand being elsewhere). Into a
    // location's pre-grasp it costs at least the cheapest free-hand rule into that endpoint
    // from any other; into Else (GetCost: the most over the samples), from a position outside
    // Else, at least the least over such starts of the most over the samples of the cheapest
    // rule. Per object, the least over its grasps.
    approach_loc_.assign(static_cast<std::size_t>(n_) * m_, kInf);
    approach_else_.assign(static_cast<std::size_t>(n_), kInf);
    if (!cm.roadmaps.empty()) {
      std::vector<double> into(static_cast<std::size_t>(m_) * g_, kInf);
      std::vector<double> into_else(static_cast<std::size_t>(g_), kInf);
      const auto cheapest = [&](std::uint32_t a, std::uint32_t b) {
        double c = kInf;
        for (const CostRule& rule : cm.at(0, a, b)) c = std::min(c, rule.cost);
        return c;
      };
      for (int g = 0; g < g_; ++g) {
        for (int l = 0; l < m_; ++l) {
          const std::uint32_t b = cm.endpoint(static_cast<std::uint32_t>(l), static_cast<std::uint32_t>(g));
          if (b >= E) continue;
          double c = kInf;
          for (std::uint32_t a = 0; a < E; ++a)
            if (a != b) c = std::min(c, cheapest(a, b));
          into[static_cast<std::size_t>(l) * g_ + g] = c;
        }
        // Starts outside Else: home (endpoint 0) and every location's endpoints.
        std::vector<std::uint32_t> starts{0};
        for (int l = 0; l < m_; ++l)
          for (int g2 = 0; g2 < g_; ++g2) starts.push_back(cm.endpoint(static_cast<std::uint32_t>(l), static_cast<std::uint32_t>(g2)));
        for (const std::uint32_t a : starts) {
          if (a >= E) continue;
          double worst = P_ > m_ ? 0.0 : kInf;
          for (int p = m_; p < P_; ++p) {
            const std::uint32_t b = cm.endpoint(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(g));
            worst = std::max(worst, b < E ? cheapest(a, b) : kInf);
          }
          into_else[static_cast<std::size_t>(g)] = std::min(into_else[static_cast<std::size_t>(g)], worst);
        }
      }
      for (int i = 0; i < n_; ++i) {
        for (int g = 0; g < g_; ++g) {
          if (!abs.grasp_applies(i, g)) continue;
          for (int l = 0; l < m_; ++l) {
            double& d = approach_loc_[static_cast<std::size_t>(i) * m_ + l];
            d = std::min(d, into[static_cast<std::size_t>(l) * g_ + g]);
          }
          approach_else_[static_cast<std::size_t>(i)] = std::min(approach_else_[static_cast<std::size_t>(i)], into_else[static_cast<std::size_t>(g)]);
        }
      }
    }
    // From Else to each location. An object picked up in Else is held at ELSE, which stands
    // for every sample's pre-place, and leaves it by a transfer to a location p (the robot
    // never sets an object down in Else): GetCost charges the most over the samples of the
    // cheapest rule into p, with one grasp; then the closed distances from p.
    else_dist_.assign(shapes * m_, kInf);
    for (std::size_t sh = 0; sh < shapes; ++sh) {
      for (int g = 0; g < g_ && P_ > m_; ++g) {
        bool applies = false;
        for (int o = 0; o < n_; ++o) applies = applies || (cm.object_shape[o] == static_cast<int>(sh) && abs.grasp_applies(o, g));
        const std::size_t hr = sh * g_ + g;
        const int r = hr < cm.holding_roadmap.size() ? cm.holding_roadmap[hr] : -1;
        if (!applies || r < 0) continue;
        for (int p = 0; p < m_; ++p) {
          const std::uint32_t ep = cm.endpoint(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(g));
          if (ep >= E) continue;
          double worst = 0;
          for (int smp = m_; smp < P_; ++smp) {
            const std::uint32_t es = cm.endpoint(static_cast<std::uint32_t>(smp), static_cast<std::uint32_t>(g));
            double c = kInf;
            if (es < E)
              for (const CostRule& rule : cm.at(static_cast<std::size_t>(r), es, ep)) c = std::min(c, rule.cost);
            worst = std::max(worst, c);
          }
          if (worst == kInf) continue;
          for (int l = 0; l < m_; ++l) {
            double& d = else_dist_[sh * m_ + l];
            d = std::min(d, worst + dist_[(sh * P_ + p) * P_ + l]);
          }
        }
      }
    }
    // Requirement sets per DFA state, as a least fixed point over the DFA's edges.
    const std::uint32_t Q = dfa.num_states;
    accepting_.assign(Q, 0);
    for (std::uint32_t q = 0; q < Q; ++q) accepting_[q] = dfa.accepting[q];
    reqs_.assign(Q, {});
    if (Q > kMaxDfaStates) {
      // Too large to analyse: the trivial bound 0 everywhere (still admissible).
      for (auto& r : reqs_) r.assign(1, Req{});
      return;
    }
    for (std::uint32_t q = 0; q < Q; ++q) {
      if (accepting_[q] != 0) continue;
      std::vector<Req> direct;
      for (std::uint32_t e = dfa.edge_begin[q]; e < dfa.edge_begin[q + 1]; ++e) {
        const DfaEdge& edge = dfa.edges[e];
        if (dfa.accepting[edge.dst] == 0) continue;
        for (const Cube& c : edge.cubes) {
          if (auto r = requirement(c)) direct.push_back(std::move(*r));
        }
      }
      reqs_[q] = minimal(std::move(direct));
    }
    fixed_point(dfa);
    per_move_ = compute_per_move(dfa);
  }

  // V_h >= LB_0 + h * per_move() (docs/game.md "Solvers"): when the task is to reach one
  // conjunction (every non-accepting live DFA state has the same single requirement set),
  // the human can wait until the robot is one action from done and then take away a met
  // need's object; 0 when that does not apply.
  [[nodiscard]] double per_move() const { return per_move_; }

 private:
  void fixed_point(const Dfa& dfa) {
    const std::uint32_t Q = dfa.num_states;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::uint32_t q = 0; q < Q; ++q) {
        if (accepting_[q] != 0) continue;
        std::vector<Req> all = reqs_[q];
        for (std::uint32_t e = dfa.edge_begin[q]; e < dfa.edge_begin[q + 1]; ++e) {
          const std::uint32_t d = dfa.edges[e].dst;
          if (d == q || accepting_[d] != 0) continue;
          all.insert(all.end(), reqs_[d].begin(), reqs_[d].end());
        }
        std::vector<Req> next = minimal(std::move(all));
        if (next != reqs_[q]) {
          reqs_[q] = std::move(next);
          changed = true;
        }
      }
    }
  }

  // The per-move increment U (docs/game.md "Solvers"). With the one requirement set R of every
  // live state, the robot's last action before acceptance is a drop meeting need f with the
  // others met (the state y before it has V_0(y) <= place, so the robot spent at least
  // LB_0(x) - place to get there), or, when the accepting cubes have literals other than
  // positive at(), possibly another action costing at most max(grasp, place) with every need
  // met. The human then moves the object of a met need j (one whose location supports no
  // other, so the move is always allowed) to Else: LB_0 is then at least T_j + place for j
  // (T_j: from Else back to l_j, or from any other position when several objects can meet
  // it), plus place for f and a grasp after a drop. The robot picks f to minimise, so
  // U = second largest T_j + place + grasp, or less when other literals exist.
  double compute_per_move(const Dfa& dfa) const {
    const Req* R = nullptr;
    for (std::uint32_t q = 0; q < reqs_.size(); ++q) {
      if (accepting_[q] != 0 || reqs_[q].empty()) continue;
      if (reqs_[q].size() != 1) return 0;
      if (R != nullptr && !(*R == reqs_[q].front())) return 0;
      R = &reqs_[q].front();
    }
    if (R == nullptr || R->needs.empty()) return 0;
    bool other_literals = false;
    for (const DfaEdge& e : dfa.edges) {
      if (dfa.accepting[e.dst] == 0 || dfa.accepting[e.src] != 0) continue;
      for (const Cube& c : e.cubes) {
        if ((c.care & ~c.value) != 0) other_literals = true;
        for (std::uint64_t bits = c.care & c.value; bits != 0; bits &= bits - 1) {
          const Abstraction::AtomInfo a = abs_.atom_info(static_cast<std::size_t>(std::countr_zero(bits)));
          if (a.holding) other_literals = true;
        }
      }
    }
    const Scene& sc = abs_.scene();
    std::vector<double> t;  // T_j of the removable needs
    for (const Need& nd : R->needs) {
      bool supports = false;
      for (const Location& l : sc.locations)
        for (int sup : l.supported_by) supports = supports || sup == nd.location;
      if (supports) continue;
      // The object the human took away comes back from Else; with several candidate objects
      // another one may come from any other position.
      double tj = kInf;
      const bool single = (nd.objects & (nd.objects - 1)) == 0;
      for (std::uint64_t mask = nd.objects; mask != 0; mask &= mask - 1) {
        const int o = std::countr_zero(mask);
        const std::size_t sh = static_cast<std::size_t>(shape_[static_cast<std::size_t>(o)]);
        // From Else, the hand (holding f at l_f) must first come into Else.
        tj = std::min(tj, approach_else_[static_cast<std::size_t>(o)] + else_dist_[sh * m_ + nd.location]);
        for (int p = 0; !single && p < P_; ++p)
          if (p != nd.location) tj = std::min(tj, dist_[(sh * P_ + p) * P_ + nd.location]);
      }
      if (tj == kInf) return 0;  // a need no object can meet: the bound is infinite anyway
      t.push_back(tj);
    }
    std::sort(t.begin(), t.end(), std::greater<>());
    double u = t.size() >= 2 ? t[1] + place_cost_ + grasp_cost_ : 0;
    // Another last action (a grab, or a drop that meets no need) costs at most max(grasp,
    // place) and leaves every need met: the human then takes the costliest one.
    if (other_literals) u = std::min(u, t.empty() ? 0 : t[0] + place_cost_ - std::max(place_cost_, grasp_cost_));
    return std::isfinite(u) && u > 0 ? u : 0;
  }

 public:
  // The bound at (s, q): 0 when q accepts, +inf when no accepting state can be reached.
  [[nodiscard]] double eval(StateId s, std::uint32_t q) const {
    if (accepting_[q] != 0) return 0;
    const std::vector<Req>& reqs = reqs_[q];
    if (reqs.empty()) return kInf;
    if (reqs.front().needs.empty()) return 0;
    std::array<int, 64> occ;
    std::array<int, 64> loc;
    std::fill(occ.begin(), occ.begin() + m_, -1);
    int held = -1;
    for (int i = 0; i < n_; ++i) {
      const int v = abs_.loc_of(s, i);
      loc[static_cast<std::size_t>(i)] = v;
      if (v < m_) {
        occ[static_cast<std::size_t>(v)] = i;
      } else if (v > m_) {
        held = i;
      }
    }
    const int ee = static_cast<int>(s % abs_.ee_radix());
    const int hand_pos = (held >= 0 && ee >= 2 && ee < 2 + m_) ? ee - 2 : -1;  // holding at a pre-place; -1: Else
    // The empty hand: aligned with an object (AT), or at a pre-grasp a human emptied (HOVER).
    const int hover_base = 2 + m_ + n_ * g_;
    const int aligned = (ee >= 2 + m_ && ee < hover_base) ? (ee - 2 - m_) / g_ : -1;
    const int hover = ee >= hover_base ? (ee - hover_base) / g_ : -1;  // m: an Else sample
    const bool free_at_else = hover == m_ || (aligned >= 0 && loc[static_cast<std::size_t>(aligned)] == m_);
    double best = kInf;
    for (const Req& r : reqs) {
      double sum = 0;
      int unmet = 0;
      for (const Need& nd : r.needs) {
        const int o = occ[static_cast<std::size_t>(nd.location)];
        if (o >= 0 && ((nd.objects >> o) & 1u) != 0) continue;
        ++unmet;
        double t = kInf;
        for (std::uint64_t mask = nd.objects; mask != 0; mask &= mask - 1) {
          const int i = std::countr_zero(mask);
          const std::size_t sh = static_cast<std::size_t>(shape_[static_cast<std::size_t>(i)]);
          const int v = loc[static_cast<std::size_t>(i)];
          int from = v;                                  // standing at a location
          if (v > m_) from = hand_pos;                   // in the hand: where the hand is
          // The approach to its first grab: none in the hand, aligned with it, or with the
          // hand over its place (a transit there costs 0), or (Else) the hand in Else.
          double approach = 0;
          if (v < m_) {
            if (aligned != i && hover != v) approach = approach_loc_[static_cast<std::size_t>(i) * m_ + v];
          } else if (v == m_) {
            if (!free_at_else) approach = approach_else_[static_cast<std::size_t>(i)];
          }
          t = std::min(t, approach + (from >= 0 && from < m_ ? dist_[(sh * P_ + from) * P_ + nd.location]
                                                             : else_dist_[sh * m_ + nd.location]));
        }
        sum += t + place_cost_;
      }
      const int grabs = unmet - (held >= 0 ? 1 : 0);
      if (grabs > 0) sum += grabs * grasp_cost_;
      best = std::min(best, sum);
    }
    return best;
  }

  // Whether the bound is 0 for every state (nothing to analyse): the lookahead is then useless.
  [[nodiscard]] bool trivial() const {
    for (std::uint32_t q = 0; q < reqs_.size(); ++q) {
      if (accepting_[q] != 0 || reqs_[q].empty()) continue;
      if (!reqs_[q].front().needs.empty()) return false;
    }
    return true;
  }

 private:
  static constexpr std::uint32_t kMaxDfaStates = 1u << 16;
  static constexpr std::size_t kMaxReqs = 32;
  struct Need {
    int location;
    std::uint64_t objects;
    friend bool operator==(const Need&, const Need&) = default;
  };
  struct Req {
    std::vector<Need> needs;  // sorted by location, one per location
    friend bool operator==(const Req&, const Req&) = default;
  };

  // The needs of a cube; nullopt when no state can match it.
  [[nodiscard]] std::optional<Req> requirement(const Cube& c) const {
    Req r;
    for (std::uint64_t bits = c.care & c.value; bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const Abstraction::AtomInfo a = abs_.atom_info(static_cast<std::size_t>(b));
      if (a.holding) continue;
      if (a.location < 0 || a.location >= m_ || a.objects == 0) return std::nullopt;  // never true
      auto it = std::find_if(r.needs.begin(), r.needs.end(), [&](const Need& n) { return n.location == a.location; });
      if (it == r.needs.end()) {
        r.needs.push_back({a.location, a.objects});
      } else {
        it->objects &= a.objects;
        if (it->objects == 0) return std::nullopt;
      }
    }
    std::sort(r.needs.begin(), r.needs.end(), [](const Need& x, const Need& y) { return x.location < y.location; });
    return r;
  }

  // `weak` implies `strong`'s cost is at least `weak`'s: every need of weak is a need of
  // strong at the same location with a subset of its objects.
  static bool implied(const Req& weak, const Req& strong) {
    for (const Need& w : weak.needs) {
      auto it = std::find_if(strong.needs.begin(), strong.needs.end(), [&](const Need& n) { return n.location == w.location; });
      if (it == strong.needs.end() || (it->objects & ~w.objects) != 0) return false;
    }
    return true;
  }

  // The requirement sets no other one implies, in a canonical order; {} (no need) absorbs all.
  static std::vector<Req> minimal(std::vector<Req> all) {
    std::sort(all.begin(), all.end(), [](const Req& a, const Req& b) {
      if (a.needs.size() != b.needs.size()) return a.needs.size() < b.needs.size();
      return std::lexicographical_compare(a.needs.begin(), a.needs.end(), b.needs.begin(), b.needs.end(),
                                          [](const Need& x, const Need& y) {
                                            return std::tie(x.location, x.objects) < std::tie(y.location, y.objects);
                                          });
    });
    all.erase(std::unique(all.begin(), all.end()), all.end());
    std::vector<Req> out;
    for (Req& r : all) {
      bool dominated = false;
      for (const Req& o : out) dominated = dominated || implied(o, r);
      if (!dominated) out.push_back(std::move(r));
    }
    if (out.size() > kMaxReqs) out.assign(1, Req{});  // too many alternatives: the bound 0
    return out;
  }

  const Abstraction& abs_;
  int n_ = 0, m_ = 0, g_ = 0;
  double grasp_cost_ = 0, place_cost_ = 0;
  double per_move_ = 0;
  int P_ = 0;
  std::vector<double> dist_;       // [(shape * P + from) * P + to]
  std::vector<double> else_dist_;  // [shape * m + to]: from the nearest Else sample
  std::vector<int> shape_;         // per object
  std::vector<double> approach_loc_;   // [object * m + location]: a free-hand transit into its pre-grasp there
  std::vector<double> approach_else_;  // [object]: a free-hand transit into Else from outside it
  std::vector<std::uint8_t> accepting_;
  std::vector<std::vector<Req>> reqs_;
};

}  // namespace

/// The on-the-fly solver (friend of GameSolution): one pruned exploration and solve per bound.
class GameSearch {
 public:
  GameSearch(const Abstraction& abs, const GameOptions& opts, const LowerBound& lb)
      : abs_(abs), dfa_(abs.dfa()), opts_(opts), lb_(lb), k_(opts.human_moves) {}

  // Explores and solves with bound B into `sol`; false with an error in diags when the
  // explored game exceeds the node limit.
  /// With `all_layers`, a node kept at budget h is also kept at every lower budget (for the
  /// spoiling play of a lost game, which reads them).
  bool run(double bound, GameSolution& sol, Diagnostics& diags, bool all_layers = false);
  /// LB_k of the start node.
  double start_bound();
  /// LB_0 .. LB_k of (s, q), as the pruning uses them (rounded down to float).
  std::vector<double> bounds_of(StateId s, std::uint32_t q) {
    if (ks_.empty()) reset();
    const std::uint32_t x = pair_of(s, q);
    std::vector<double> out;
    for (int h = 0; h <= k_; ++h) out.push_back(static_cast<double>(lb(x, h)));
    return out;
  }
  [[nodiscard]] std::uint32_t start_pair() const { return start_; }
  /// Gives the solution of the last run its pair store (ends the search).
  void export_pairs(GameSolution& sol) {
    sol.key_state_ = std::move(ks_);
    sol.key_q_ = std::move(kq_);
    sol.pair_table_ = std::move(table_);
  }
  std::uint64_t expanded = 0;
  std::uint64_t bytes = 0;
  /// The least g + LB of a node the last run left out (+inf: none).
  double min_pruned = kInf;
  double explore_seconds = 0;
  double solve_seconds = 0;

 private:
  static constexpr std::uint64_t kNotYet = ~std::uint64_t{0};
  struct RobotArc {
    std::uint32_t succ;
    std::uint16_t action;
    std::uint16_t cost;  // id in costs_
  };
  CostTable costs_;
  std::uint32_t pair_of(StateId s, std::uint32_t q);
  void grow_table();
  /// Bytes of the search's arrays (by capacity) and of what solving its pairs adds: per pair
  /// the values and choices of every h and a layer's working node, per robot edge its
  /// reverse.
  [[nodiscard]] std::uint64_t footprint() const {
    const std::uint64_t n = ks_.capacity();
    const auto k1 = static_cast<std::uint64_t>(k_ + 1);
    return n * (sizeof(StateId) + 4 + 8 + 2 + 8 + 2) + lb_h_.capacity() * 4 + k1 * n * 9 + table_.capacity() * 8 +
           robot_.capacity() * sizeof(RobotArc) + human_.capacity() * 4 + n * (18 * k1 + sizeof(LayerNode) + 8) +
           robot_.size() * sizeof(RevEdge);
  }
  /// The pairs of `keys_` (canonical state, q), in order, into `succ_`: the lookups of one
  /// expansion, their table slots and keys prefetched first (the table and the key arrays are
  /// far larger than the caches, and the lookups were half of the search's time).
  void pairs_of_batch();
  /// Robot edges of x (once), and its human moves (once, only when x is kept at some h > 0:
  /// most kept nodes are at h = 0, where the human has no move left).
  /// false when the cost table is full (more than CostTable::kMax distinct action costs).
  bool expand_robot(std::uint32_t x);
  void expand_human(std::uint32_t x);
  std::uint32_t step(std::uint32_t q, std::uint64_t letter);
  [[nodiscard]] bool accepting(std::uint32_t q) const { return dfa_.accepting[q] != 0; }
  [[nodiscard]] float lb(std::uint32_t x, int h) const { return lb_h_[static_cast<std::size_t>(x) * (k_ + 1) + h]; }
  [[nodiscard]] StateId canonical(StateId s) const { return abs_.canonical(s); }
  void solve(GameSolution& sol);
  void reset();
  void clear_run();

  std::uint32_t start_ = 0;
  const Abstraction& abs_;
  const Dfa& dfa_;
  const GameOptions& opts_;
  const LowerBound& lb_;
  const int k_;
  std::vector<std::unordered_map<std::uint64_t, std::uint32_t>> step_cache_;
  std::vector<StateId> ks_;
  std::vector<std::uint32_t> kq_;
  std::vector<std::uint64_t> table_;
  std::vector<float> lb_h_;  // [x * (k + 1) + h], rounded down
  std::vector<std::uint64_t> robot_begin_;  // kNotYet until expanded
  std::vector<std::uint16_t> robot_count_;
  std::vector<std::uint64_t> human_begin_;
  std::vector<std::uint16_t> human_count_;
  BigVector<RobotArc> robot_;
  BigVector<std::uint32_t> human_;
  std::vector<std::vector<double>> g_;         // [h][x]
  std::vector<std::vector<std::uint8_t>> kept_;  // [h][x]
  std::vector<RobotEdge> redges_;
  std::vector<HumanEdge> hedges_;
  std::vector<HumanEdge> look_;
  std::vector<std::pair<StateId, std::uint32_t>> keys_;  // pairs_of_batch: in
  std::vector<std::uint32_t> succ_;                      // pairs_of_batch: out
};

std::uint32_t GameSearch::step(std::uint32_t q, std::uint64_t letter) {
  auto& cache = step_cache_[q];
  const auto it = cache.find(letter);
  if (it != cache.end()) return it->second;
  const std::uint32_t r = dfa_step(dfa_, q, letter);
  cache.emplace(letter, r);
  return r;
}

void GameSearch::grow_table() {
  const std::size_t size = table_.empty() ? 1024 : table_.size() * 2;
  table_.assign(size, 0);
  const std::size_t mask = size - 1;
  for (std::size_t i = 0; i < ks_.size(); ++i) {
    const std::uint64_t h = mix(ks_[i], kq_[i]);
    std::size_t slot = h & mask;
    while (table_[slot] != 0) slot = (slot + 1) & mask;
    table_[slot] = ((h >> 32) << 32) | static_cast<std::uint64_t>(i + 1);
  }
}

std::uint32_t GameSearch::pair_of(StateId s, std::uint32_t q) {
  if ((ks_.size() + 1) * 2 > table_.size()) grow_table();
  const std::size_t mask = table_.size() - 1;
  const std::uint64_t h = mix(s, q);
  const std::uint64_t tag = h >> 32;
  std::size_t slot = h & mask;
  for (;; slot = (slot + 1) & mask) {
    const std::uint64_t e = table_[slot];
    if (e == 0) break;
    const std::uint32_t i = static_cast<std::uint32_t>(e) - 1;
    if ((e >> 32) == tag && ks_[i] == s && kq_[i] == q) return i;
  }
  const auto x = static_cast<std::uint32_t>(ks_.size());
  ks_.push_back(s);
  kq_.push_back(q);
  table_[slot] = (tag << 32) | static_cast<std::uint64_t>(x + 1);
  robot_begin_.push_back(kNotYet);
  robot_count_.push_back(0);
  human_begin_.push_back(kNotYet);
  human_count_.push_back(0);
  for (int h = 0; h <= k_; ++h) {
    g_[h].push_back(kInf);
    kept_[h].push_back(0);
  }
  // LB_0 = the lower bound; LB_h = the most of LB_0 + h * per_move() and, where that is 0,
  // LB_{h-1} and the bound after a further human move, the moves chosen greedily (each to
  // Else): the human can make them at once, and the value of a node is at least that of any
  // node its human moves reach one budget lower.
  double cur = lb_.eval(s, q);
  const double lb0 = cur;
  lb_h_.push_back(static_cast<float>(cur) > cur ? std::nextafter(static_cast<float>(cur), 0.0f) : static_cast<float>(cur));
  StateId v = s;
  std::uint32_t vq = q;
  for (int h = 1; h <= k_; ++h) {
    double best = -1;
    StateId best_v = v;
    std::uint32_t best_q = vq;
    // The lookahead costs a human_actions call per new pair: only where per_move() gives nothing.
    if (!accepting(vq) && cur < kInf && lb_.per_move() == 0) {
      abs_.human_actions(v, look_);
      for (const HumanEdge& e : look_) {
        if (e.target >= 0) continue;
        const std::uint32_t q2 = step(vq, e.label);
        const double b = lb_.eval(e.to, q2);
        if (b > best) {
          best = b;
          best_v = e.to;
          best_q = q2;
        }
      }
    }
    if (best > cur) {
      cur = best;
      v = best_v;
      vq = best_q;
    }
    const double level = std::max(cur, lb0 < kInf && !accepting(q) ? lb0 + h * lb_.per_move() : 0.0);
    const auto f = static_cast<float>(level);
    lb_h_.push_back(f > level ? std::nextafter(f, 0.0f) : f);
  }
  return x;
}

void GameSearch::pairs_of_batch() {
  succ_.resize(keys_.size());
  // Room for every key, so that no insertion below rehashes and the prefetched slots stay put.
  while ((ks_.size() + keys_.size() + 1) * 2 > table_.size()) grow_table();
  const std::size_t mask = table_.size() - 1;
  for (const auto& [s, q] : keys_) __builtin_prefetch(&table_[mix(s, q) & mask]);
  for (const auto& [s, q] : keys_) {
    const std::uint64_t h = mix(s, q);
    const std::uint64_t e = table_[h & mask];
    if (e != 0 && (e >> 32) == (h >> 32)) {
      const std::uint32_t i = static_cast<std::uint32_t>(e) - 1;
      __builtin_prefetch(&ks_[i]);
      __builtin_prefetch(&kq_[i]);
    }
  }
  for (std::size_t i = 0; i < keys_.size(); ++i) succ_[i] = pair_of(keys_[i].first, keys_[i].second);
}

bool GameSearch::expand_robot(std::uint32_t x) {
  if (robot_begin_[x] != kNotYet) return true;
  const StateId v = ks_[x];
  const std::uint32_t q = kq_[x];
  abs_.robot_actions(v, redges_);
  keys_.clear();
  for (const RobotEdge& e : redges_) keys_.emplace_back(canonical(e.to), step(q, e.label));
  pairs_of_batch();
  const std::uint64_t rb = robot_.size();
  for (std::size_t a = 0; a < redges_.size(); ++a) {
    const std::uint32_t c = costs_.id(redges_[a].cost);
    if (c == CostTable::kMax) return false;
    robot_.push_back({succ_[a], static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(c)});
  }
  robot_begin_[x] = rb;
  robot_count_[x] = static_cast<std::uint16_t>(redges_.size());
  return true;
}

void GameSearch::expand_human(std::uint32_t x) {
  if (human_begin_[x] != kNotYet) return;
  const StateId v = ks_[x];
  const std::uint32_t q = kq_[x];
  abs_.human_actions(v, hedges_);
  keys_.clear();
  for (const HumanEdge& e : hedges_) keys_.emplace_back(canonical(e.to), step(q, e.label));
  pairs_of_batch();
  const std::uint64_t hb = human_.size();
  human_.insert(human_.end(), succ_.begin(), succ_.end());
  human_begin_[x] = hb;
  human_count_[x] = static_cast<std::uint16_t>(hedges_.size());
}

double GameSearch::start_bound() {
  reset();
  const StateId v0 = abs_.initial();
  const std::uint32_t x0 = pair_of(canonical(v0), dfa_step(dfa_, dfa_.initial, abs_.label(v0)));
  return static_cast<double>(lb(x0, k_));
}

// Forgets the g values and kept flags of the last run; the pairs, their bounds and their
// edges do not depend on the bound and are kept for the next run.
void GameSearch::clear_run() {
  for (int h = 0; h <= k_; ++h) {
    std::fill(g_[h].begin(), g_[h].end(), kInf);
    std::fill(kept_[h].begin(), kept_[h].end(), 0);
  }
}

void GameSearch::reset() {
  step_cache_.assign(dfa_.num_states, {});
  ks_.clear();
  kq_.clear();
  table_.clear();
  lb_h_.clear();
  robot_begin_.clear();
  robot_count_.clear();
  human_begin_.clear();
  human_count_.clear();
  robot_.clear();
  human_.clear();
  g_.assign(k_ + 1, {});
  kept_.assign(k_ + 1, {});
}

bool GameSearch::run(double bound, GameSolution& sol, Diagnostics& diags, bool all_layers) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (ks_.empty()) {
    reset();
  } else {
    clear_run();
  }
  const StateId v0 = abs_.initial();
  const std::uint32_t q0 = dfa_step(dfa_, dfa_.initial, abs_.label(v0));
  const std::uint32_t x0 = pair_of(canonical(v0), q0);
  // Dijkstra on g over (pair, h), ties by (h, pair) for a deterministic numbering.
  using Item = std::tuple<double, int, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  std::uint64_t kept_nodes = 0;
  // The start at every budget (the value without human moves, h = 0, is part of a losing
  // game's explanation).
  min_pruned = kInf;
  for (int h = 0; h <= k_; ++h) {
    const double f = static_cast<double>(lb(x0, h));
    if (f <= bound) {
      g_[h][x0] = 0;
      pq.emplace(0.0, h, x0);
    } else if (f < min_pruned) {
      min_pruned = f;
    }
  }
  const std::uint64_t per_node = 2;
  while (!pq.empty()) {
    const auto [g, h, x] = pq.top();
    pq.pop();
    if (kept_[h][x] != 0 || g > g_[h][x]) continue;
    kept_[h][x] = 1;
    ++kept_nodes;
    ++expanded;
    // The limit bounds memory. The exhaustive solver needs about kBytesPerNode a node; the
    // search's arrays (every pair generated, kept or only seen as a successor, with its
    // values for every h, its edges, and what solving them takes) may use as much.
    const std::uint64_t budget_bytes = opts_.max_game_nodes * kBytesPerNode;
    if (kept_nodes * per_node > opts_.max_game_nodes || ((expanded & 1023u) == 0 && footprint() > budget_bytes)) {
      diags.limit_error({}, "game: the on-the-fly search exceeds the limit of " + std::to_string(opts_.max_game_nodes) +
                                " game nodes (" + std::to_string(kept_nodes) + " (state, q, h) nodes kept, " +
                                std::to_string(ks_.size()) + " (state, q) pairs generated, " +
                                std::to_string(footprint() >> 20) + " MiB of arrays against the " +
                                std::to_string(budget_bytes >> 20) + " MiB the limit stands for at " +
                                std::to_string(kBytesPerNode) + " B a node) at bound B = " + format_value(bound),
                        "reduce the number of objects or locations, the human budget k or the budget E, or raise the node "
                        "limit (GameOptions::max_game_nodes, `rsc compile --max-states`)");
      return false;
    }
    if (accepting(kq_[x])) continue;
    // A lost game's spoiling play also reads the node at every lower budget.
    for (int j = 0; all_layers && j < h; ++j) {
      if (g < g_[j][x]) {
        const double f = g + static_cast<double>(lb(x, j));
        if (f <= bound) {
          g_[j][x] = g;
          pq.emplace(g, j, x);
        } else if (f < min_pruned) {
          min_pruned = f;
        }
      }
    }
    if (!expand_robot(x)) {
      diags.limit_error({}, "game: more than " + std::to_string(CostTable::kMax) +
                                " distinct action costs, the most the solver's edges can name",
                        "reduce the number of locations, grasps or Else samples (each pair of them has its own costs)");
      return false;
    }
    if (h > 0) expand_human(x);
    const std::uint64_t rb = robot_begin_[x];
    for (std::uint64_t a = rb; a < rb + robot_count_[x]; ++a) {
      __builtin_prefetch(&g_[h][robot_[a].succ]);
      __builtin_prefetch(&lb_h_[static_cast<std::size_t>(robot_[a].succ) * (k_ + 1) + h]);
    }
    for (std::uint64_t a = rb; a < rb + robot_count_[x]; ++a) {
      const RobotArc arc = robot_[a];
      const double ng = g + costs_[arc.cost];
      if (ng < g_[h][arc.succ]) {
        const double f = ng + static_cast<double>(lb(arc.succ, h));
        if (f <= bound) {
          g_[h][arc.succ] = ng;
          pq.emplace(ng, h, arc.succ);
        } else if (f < min_pruned) {
          min_pruned = f;
        }
      }
    }
    if (h > 0) {
      const std::uint64_t hb = human_begin_[x];
      for (std::uint64_t j = hb; j < hb + human_count_[x]; ++j) {
        const std::uint32_t y = human_[j];
        if (g < g_[h - 1][y]) {
          const double f = g + static_cast<double>(lb(y, h - 1));
          if (f <= bound) {
            g_[h - 1][y] = g;
            pq.emplace(g, h - 1, y);
          } else if (f < min_pruned) {
            min_pruned = f;
          }
        }
      }
    }
  }
  const auto t1 = Clock::now();
  sol.abs_ = &abs_;
  sol.reduced_ = abs_.symmetric();
  sol.start_state = canonical(v0);
  sol.start_q = q0;
  sol.ee_radix_ = abs_.ee_radix();
  solve(sol);
  sol.value = sol.human_val_[static_cast<std::size_t>(k_)][x0];
  explore_seconds = std::chrono::duration<double>(t1 - t0).count();
  solve_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  GameStats& st = sol.stats;
  st.product = ks_.size();
  st.game_nodes = kept_nodes * per_node;
  st.robot_edges = robot_.size();
  st.human_edges = human_.size();
  std::vector<StateId> states(ks_);
  std::sort(states.begin(), states.end());
  st.states = static_cast<std::uint64_t>(std::unique(states.begin(), states.end()) - states.begin());
  bytes = std::max(bytes, footprint());
  start_ = x0;
  return true;
}

void GameSearch::solve(GameSolution& sol) {
  const std::size_t n = ks_.size();
  sol.robot_val_.assign(k_ + 1, {});
  sol.human_val_.assign(k_ + 1, {});
  sol.choice_.assign(k_ + 1, {});
  BigVector<LayerNode> node;
  std::vector<std::uint64_t> rev_begin;
  BigVector<RevEdge> rev;
  MonotoneQueue pq;
  for (int h = 0; h <= k_; ++h) {
    const std::vector<std::uint8_t>& kept = kept_[h];
    node.assign(n, LayerNode{kInf, -kInfinity, kNone, 0});
    // Reverse robot edges between kept nodes of this layer, by counting sort on the successor.
    rev_begin.assign(n + 1, 0);
    for (std::size_t x = 0; x < n; ++x) {
      if (kept[x] == 0 || robot_begin_[x] == kNotYet || accepting(kq_[x])) continue;
      for (std::uint64_t a = robot_begin_[x]; a < robot_begin_[x] + robot_count_[x]; ++a)
        if (kept[robot_[a].succ] != 0) ++rev_begin[robot_[a].succ + 1];
    }
    for (std::size_t i = 0; i < n; ++i) rev_begin[i + 1] += rev_begin[i];
    rev.resize(rev_begin[n]);
    {
      std::vector<std::uint64_t> fill(rev_begin.begin(), rev_begin.end() - 1);
      for (std::size_t x = 0; x < n; ++x) {
        if (kept[x] == 0 || robot_begin_[x] == kNotYet || accepting(kq_[x])) continue;
        for (std::uint64_t a = robot_begin_[x]; a < robot_begin_[x] + robot_count_[x]; ++a) {
          const RobotArc& arc = robot_[a];
          if (kept[arc.succ] != 0) rev[fill[arc.succ]++] = {static_cast<std::uint32_t>(x), arc.action, arc.cost};
        }
      }
    }
    // Best human move into the finished layer h - 1; a move to a node left out counts +inf.
    if (h > 0) {
      const std::vector<double>& Hp = sol.human_val_[static_cast<std::size_t>(h - 1)];
      const std::vector<std::uint8_t>& below = kept_[h - 1];
      for (std::size_t x = 0; x < n; ++x) {
        if (kept[x] == 0 || human_begin_[x] == kNotYet) continue;
        for (std::uint64_t j = human_begin_[x]; j < human_begin_[x] + human_count_[x]; ++j) {
          const std::uint32_t y = human_[j];
          const double hy = below[y] != 0 ? Hp[y] : kInf;
          if (hy > node[x].m) node[x].m = hy;
        }
      }
    }
    pq.reset();
    for (std::size_t x = 0; x < n; ++x) {
      if (kept[x] != 0 && accepting(kq_[x])) {
        node[x] = LayerNode{0, -kInfinity, kNone, 1};
        pq.push(0.0, static_cast<std::uint32_t>(x), 1);
      }
    }
    propagate_layer(node.data(), rev_begin.data(), rev.data(), costs_, pq);
    std::vector<double>& R = sol.robot_val_[static_cast<std::size_t>(h)];
    std::vector<double>& H = sol.human_val_[static_cast<std::size_t>(h)];
    std::vector<std::uint16_t>& C = sol.choice_[static_cast<std::size_t>(h)];
    R.resize(n);
    H.resize(n);
    C.resize(n);
    for (std::size_t x = 0; x < n; ++x) {
      const bool ok = (node[x].settled & 1u) != 0;
      R[x] = ok ? node[x].r : kInf;
      H[x] = (node[x].settled & 2u) != 0 ? std::max(node[x].r, node[x].m) : kInf;
      C[x] = (ok && !accepting(kq_[x])) ? node[x].choice : kNone;
    }
  }
}

constexpr double kGrowth = 1.15;

std::optional<GameSolution> solve_game_on_the_fly(const Abstraction& abs, const GameOptions& opts,
                                                  Diagnostics& diags) {
  const LowerBound lb(abs);
  GameSearch search(abs, opts, lb);
  const double E = opts.budget;
  std::vector<double> bounds;
  const double start_lb = search.start_bound();
  // B_1: the start's bound, or a sixteenth of E when the bound is 0 (nothing to price).
  double bound = start_lb;
  std::optional<GameSolution> sol;
  double explore = 0, solve = 0;
  bool last = false;  // the run after a lost bound E: B = the pruned value, or no pruning
  for (;;) {
    if (!last) bound = std::min(bound, E);
    sol.emplace();
    sol->budget = opts.budget;
    sol->human_moves = opts.human_moves;
    if (!search.run(bound, *sol, diags, last)) return std::nullopt;
    explore += search.explore_seconds;
    solve += search.solve_seconds;
    bounds.push_back(bound);
    const double v = sol->value;
    if (last || v <= bound) break;  // proved: the pruned value is the value
    if (search.min_pruned == kInf) {
      // Nothing was left out: the value is exact. Lost: once more with every budget of every
      // node kept, for the spoiling play.
      if (v <= E) break;
      last = true;
      bound = kInf;
      continue;
    }
    if (bound >= E) {
      // Lost: the value exceeds E. Once more for the exact value and the spoiling play: with
      // the pruned value as the bound when it is finite (the value is at most that), else
      // without pruning.
      last = true;
      bound = v;
      continue;
    }
    // At least one more node and 15 % more (the kept part grows fast with B, so the last
    // bound should overshoot the value by little; but a step that stops just short of the
    // value costs a whole run more: 1.15 measured better than 1.1 and 1.2 on palletising and
    // game_scale, docs/game.md), never more than the pruned value, an upper bound on the
    // value.
    bound = std::min(v, std::max(search.min_pruned, kGrowth * bound));
  }
  sol->winning = sol->value <= E;
  search.export_pairs(*sol);
  GameBuilder b(abs, opts, *sol);
  b.set_start(search.start_pair());
  b.extract_rows();
  if (!sol->winning) b.spoil();
  GameStats& st = sol->stats;
  st.bounds = std::move(bounds);
  st.last_pruned = search.min_pruned < kInf;
  st.expanded = search.expanded;
  st.bytes = search.bytes;
  st.explore_seconds = explore;
  st.solve_seconds = solve;
  st.solver = "on-the-fly";
  return sol;
}

std::vector<std::vector<double>> game_lower_bounds(const Abstraction& abs, int k,
                                                   const std::vector<std::pair<StateId, std::uint32_t>>& nodes) {
  const LowerBound lb(abs);
  GameOptions o;
  o.human_moves = k;
  GameSearch search(abs, o, lb);
  std::vector<std::vector<double>> out;
  out.reserve(nodes.size());
  for (const auto& [s, q] : nodes) out.push_back(search.bounds_of(s, q));
  return out;
}

}  // namespace rsc
