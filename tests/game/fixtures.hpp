// Hand-made scenes, costmaps and DFAs for the game tests (no motion planning, no LTLf).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/motion/costmap.hpp"
#include "lang/scene.hpp"

namespace rsc::test {

/// A DFA from explicit edges; fills edge_begin (edges sorted by (src, dst)).
inline Dfa make_dfa(std::vector<std::string> atoms, std::uint32_t states, std::vector<std::uint8_t> accepting,
                    std::vector<DfaEdge> edges) {
  Dfa d;
  d.atoms = std::move(atoms);
  d.num_states = states;
  d.accepting = std::move(accepting);
  std::sort(edges.begin(), edges.end(), [](const DfaEdge& a, const DfaEdge& b) {
    return a.src != b.src ? a.src < b.src : a.dst < b.dst;
  });
  d.edges = std::move(edges);
  d.edge_begin.assign(states + 1, 0);
  for (const DfaEdge& e : d.edges) ++d.edge_begin[e.src + 1];
  for (std::uint32_t q = 0; q < states; ++q) d.edge_begin[q + 1] += d.edge_begin[q];
  return d;
}

/// F(atom 0): q0 -(!a)-> q0, q0 -(a)-> q1, q1 accepting, q1 -(true)-> q1.
inline Dfa eventually_dfa(const std::string& atom) {
  return make_dfa({atom}, 2, {0, 1},
                  {{0, 0, {Cube{1, 0}}, "!a"}, {0, 1, {Cube{1, 1}}, "a"}, {1, 1, {Cube{0, 0}}, "true"}});
}

/// A random complete DFA over `atoms`: each (state, letter) goes to a random state; edges are
/// unions of minterms. State 0 initial; at least one accepting state.
inline Dfa random_dfa(std::vector<std::string> atoms, std::uint32_t states, std::mt19937_64& rng) {
  const std::uint32_t a = static_cast<std::uint32_t>(atoms.size());
  const std::uint64_t letters = std::uint64_t{1} << a;
  const std::uint64_t care = letters - 1;
  std::vector<std::uint8_t> acc(states, 0);
  for (std::uint32_t q = 0; q < states; ++q) acc[q] = (rng() % 3 == 0) ? 1 : 0;
  acc[states - 1] = 1;
  std::vector<DfaEdge> edges;
  for (std::uint32_t q = 0; q < states; ++q) {
    std::vector<DfaEdge> per(states);
    for (std::uint64_t l = 0; l < letters; ++l) {
      // Bias towards progress so that tasks are often achievable.
      std::uint32_t dst = static_cast<std::uint32_t>(rng() % states);
      if (rng() % 2 == 0) dst = std::max(dst, q);
      per[dst].cubes.push_back(Cube{care, l});
    }
    for (std::uint32_t t = 0; t < states; ++t) {
      if (per[t].cubes.empty()) continue;
      per[t].src = q;
      per[t].dst = t;
      per[t].guard = "g";
      edges.push_back(per[t]);
    }
  }
  return make_dfa(std::move(atoms), states, std::move(acc), std::move(edges));
}

/// Scene with objects o0.. (classes as given), locations l0.., grasps g0..; initial
/// locations given (-1 = ELSE). Propositions from `atoms` ("at(o0,l1)", "holding(o1)",
/// a class name may replace the object name).
inline Scene make_scene(int objects, int locations, int grasps, std::vector<int> initial,
                        const std::vector<std::vector<std::string>>& classes = {}) {
  Scene s;
  s.name = "test";
  s.path = "test.rscene";
  for (int i = 0; i < objects; ++i) {
    Object o;
    o.name = "o" + std::to_string(i);
    if (i < static_cast<int>(classes.size())) o.classes = classes[i];
    o.initial = initial[i];
    s.objects.push_back(o);
  }
  for (int l = 0; l < locations; ++l) {
    Location loc;
    loc.name = "l" + std::to_string(l);
    s.locations.push_back(loc);
  }
  for (int g = 0; g < grasps; ++g) {
    Grasp gr;
    gr.name = "g" + std::to_string(g);
    s.grasps.push_back(gr);
  }
  s.costs.grasp = 5;
  s.costs.place = 5;
  return s;
}

/// Adds the proposition `at(subject,l<loc>)` or `holding(subject)`.
inline void add_prop(Scene& s, bool holding, const std::string& subject, int loc) {
  Proposition p;
  p.kind = holding ? Proposition::Kind::Holding : Proposition::Kind::At;
  p.subject = subject;
  for (int i = 0; i < static_cast<int>(s.objects.size()); ++i) {
    const Object& o = s.objects[i];
    if (o.name == subject || std::find(o.classes.begin(), o.classes.end(), subject) != o.classes.end()) p.objects.push_back(i);
  }
  p.location = holding ? -1 : loc;
  p.atom = holding ? "holding(" + subject + ")" : "at(" + subject + "," + s.locations[loc].name + ")";
  s.propositions.push_back(p);
  std::sort(s.propositions.begin(), s.propositions.end(),
            [](const Proposition& a, const Proposition& b) { return a.atom < b.atom; });
}

/// One position of L+ for the synthetic costmap: coordinates, the key that seeds its random
/// rules (positions with equal keys get identical rules), whether conditions may name it.
struct SynthPos {
  double x = 0, y = 0;
  std::uint64_t key = 0;
  bool may_block = true;
};

/// A hand-written costmap's frame: `objects` objects of one shape, one grasp, `locations`
/// locations of `positions` positions, the roadmaps `free` and `hold:0:0`; every pre-grasp
/// exists and every GRASP and PLACE is possible. No motion rule yet: a test adds its own
/// with cm.at(roadmap, a, b).
inline Costmap one_grasp_costmap(int objects, int locations, int positions) {
  Costmap cm;
  cm.num_locations = static_cast<std::uint32_t>(locations);
  cm.num_positions = static_cast<std::uint32_t>(positions);
  cm.num_grasps = 1;
  cm.shapes = {Shape{}};
  cm.object_shape.assign(static_cast<std::size_t>(objects), 0);
  cm.roadmaps = {RoadmapInfo{"free"}, RoadmapInfo{"hold:0:0", 0, 0}};
  cm.holding_roadmap = {1};
  cm.allocate(objects);
  for (auto& p : cm.pregrasp) p = Config{0};
  for (auto& f : cm.grasp_ok) f = 1;
  for (auto& f : cm.place_ok) f = 1;
  return cm;
}

/// A costmap with one shape, the free roadmap and one holding roadmap per grasp; costs are
/// distances (home at `home`), scaled per roadmap; with probability `p_cond` a pair also
/// gets a cheaper conditional rule (blocked by one random other position).
/// With `p_hit` > 0, each (roadmap, endpoint, position, object) of Costmap::end_hits and each
/// (object, position, grasp, position, object) of Costmap::primitive_hits is set with that
/// probability: the robot at that end (or that primitive's sweep) overlaps that object there.
inline Costmap synth_costmap(int objects, int locations, int grasps, const std::vector<SynthPos>& pos,
                             std::array<double, 2> home, std::uint64_t seed, double p_cond,
                             double p_infeasible = 0, double p_hit = 0) {
  Costmap cm;
  cm.num_locations = static_cast<std::uint32_t>(locations);
  cm.num_positions = static_cast<std::uint32_t>(pos.size());
  cm.num_grasps = static_cast<std::uint32_t>(grasps);
  cm.dof = 1;
  cm.home = {0};
  Shape sh;
  cm.shapes = {sh};
  cm.object_shape.assign(objects, 0);
  RoadmapInfo free;
  free.name = "free";
  cm.roadmaps.push_back(free);
  cm.holding_roadmap.assign(grasps, -1);
  for (int g = 0; g < grasps; ++g) {
    RoadmapInfo r;
    r.name = "hold:0:" + std::to_string(g);
    r.shape = 0;
    r.grasp = g;
    cm.holding_roadmap[g] = static_cast<int>(cm.roadmaps.size());
    cm.roadmaps.push_back(r);
  }
  cm.allocate(objects);
  for (auto& p : cm.pregrasp) p = Config{0};
  const std::uint32_t P = cm.num_positions;
  // Feasibility: seeded by the position key.
  for (int i = 0; i < objects; ++i) {
    for (std::uint32_t p = 0; p < P; ++p) {
      for (int g = 0; g < grasps; ++g) {
        std::mt19937_64 r(pos[p].key * 1000003u + static_cast<std::uint64_t>(i) * 7919u + static_cast<std::uint64_t>(g) * 31u + seed);
        const double u = std::uniform_real_distribution<double>(0, 1)(r);
        const std::size_t idx = (static_cast<std::size_t>(i) * P + p) * grasps + g;
        cm.grasp_ok[idx] = u >= p_infeasible ? 1 : 0;
        cm.place_ok[idx] = std::uniform_real_distribution<double>(0, 1)(r) >= p_infeasible ? 1 : 0;
      }
    }
  }
  auto coord = [&](std::uint32_t ep) -> std::array<double, 3> {  // x, y, key
    if (ep == 0) return {home[0], home[1], 999999.0};
    const std::uint32_t p = (ep - 1) / cm.num_grasps;
    return {pos[p].x, pos[p].y, static_cast<double>(pos[p].key)};
  };
  const std::uint32_t E = cm.endpoints();
  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
    const double scale = 1.0 + 0.25 * static_cast<double>(r);
    for (std::uint32_t a = 0; a < E; ++a) {
      for (std::uint32_t b = 0; b < E; ++b) {
        if (a == b) continue;
        const auto ca = coord(a);
        const auto cb = coord(b);
        const std::uint32_t ga = a == 0 ? 0 : (a - 1) % cm.num_grasps;
        const std::uint32_t gb = b == 0 ? 0 : (b - 1) % cm.num_grasps;
        const double d = std::hypot(ca[0] - cb[0], ca[1] - cb[1]) * scale + 0.1 * (ga + gb);
        std::vector<CostRule>& rules = cm.at(r, a, b);
        std::mt19937_64 rng(static_cast<std::uint64_t>(ca[2]) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint64_t>(cb[2]) * 0xBF58476D1CE4E5B9ull ^ (r + 1) * 0x94D049BB133111EBull ^
                            (ga * 3 + gb) ^ seed);
        const double u = std::uniform_real_distribution<double>(0, 1)(rng);
        // Unconditional detour.
        cm.paths.push_back({Config{0}});
        rules.push_back({{}, std::round(d * 1.5 * 100) / 100 + 1, static_cast<std::uint32_t>(cm.paths.size() - 1)});
        if (u < p_cond) {
          // Cheaper direct path, blocked by one random position that may block (possibly an
          // endpoint's own position: the acted-on object never blocks itself).
          std::vector<std::uint32_t> cands;
          for (std::uint32_t p = 0; p < P; ++p) {
            if (!pos[p].may_block) continue;
            cands.push_back(p);
          }
          if (!cands.empty()) {
            const std::uint32_t c = cands[rng() % cands.size()];
            cm.paths.push_back({Config{0}});
            rules.push_back({{c}, std::round(d * 100) / 100, static_cast<std::uint32_t>(cm.paths.size() - 1)});
          }
        } else {
          rules.back().cost = std::round(d * 100) / 100;
        }
      }
    }
  }
  if (p_hit > 0) {
    std::mt19937_64 hr(seed * 0x2545F4914F6CDD1Dull + 17);
    std::uniform_real_distribution<double> u(0, 1);
    for (auto& m : cm.end_hits)
      for (int i = 0; i < objects; ++i)
        if (u(hr) < p_hit) m |= std::uint64_t{1} << i;
    for (auto& m : cm.primitive_hits)
      for (int i = 0; i < objects; ++i)
        if (u(hr) < p_hit / 2) m |= std::uint64_t{1} << i;
  }
  return cm;
}

/// Random positions: `locations` locations then `samples` Else samples, keys 1..P.
inline std::vector<SynthPos> random_positions(int locations, int samples, std::mt19937_64& rng) {
  std::vector<SynthPos> out;
  std::uniform_real_distribution<double> u(0, 10);
  for (int p = 0; p < locations + samples; ++p) out.push_back({u(rng), u(rng), static_cast<std::uint64_t>(p + 1), true});
  return out;
}

}  // namespace rsc::test
