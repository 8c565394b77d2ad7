// Small random instances (scene + synthetic costmap + random DFA) for oracle comparisons.
#pragma once

#include <memory>
#include <random>

#include "compiler/game/abstraction.hpp"
#include "tests/game/fixtures.hpp"
#include "tests/game/oracle.hpp"

namespace rsc::test {

struct Instance {
  Scene scene;
  Costmap cm;
  Dfa dfa;
  std::vector<SynthPos> pos;
  std::array<double, 2> home{0, 0};
  std::uint64_t seed = 0;
};

/// n in {1,2} objects (classes "red" on some), m in {2,3} locations, 0..2 Else samples,
/// 1..2 grasps, costs grasp/place in {0, 2, 5} (zero-cost actions included on purpose),
/// conditional rules and some infeasible primitives, a random 2..3-state DFA over 1..2
/// atoms.
inline Instance random_instance(std::uint64_t seed, int max_objects = 2) {
  std::mt19937_64 rng(seed);
  Instance in;
  in.seed = seed;
  const int n = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(max_objects));
  const int m = 2 + static_cast<int>(rng() % 2);
  const int samples = static_cast<int>(rng() % 3);
  const int G = 1 + static_cast<int>(rng() % 2);
  std::vector<int> initial;
  std::vector<int> free_locs;
  for (int l = 0; l < m; ++l) free_locs.push_back(l);
  std::shuffle(free_locs.begin(), free_locs.end(), rng);
  std::vector<std::vector<std::string>> classes;
  for (int i = 0; i < n; ++i) {
    initial.push_back((rng() % 4 == 0 || i >= m) ? -1 : free_locs[static_cast<std::size_t>(i)]);
    classes.push_back(rng() % 2 == 0 ? std::vector<std::string>{"red"} : std::vector<std::string>{});
  }
  in.scene = make_scene(n, m, G, initial, classes);
  const double costs[3] = {0, 2, 5};
  in.scene.costs.grasp = costs[rng() % 3];
  in.scene.costs.place = costs[rng() % 3];
  // Atom pool.
  std::vector<std::string> atoms;
  const int na = 1 + static_cast<int>(rng() % 2);
  for (int a = 0; a < na; ++a) {
    const int kind = static_cast<int>(rng() % 4);
    const int o = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
    const int l = static_cast<int>(rng() % static_cast<std::uint64_t>(m));
    std::string subject = "o" + std::to_string(o);
    if (kind == 3) subject = "red";
    const bool holding = kind == 2;
    const std::string atom = holding ? "holding(" + subject + ")" : "at(" + subject + ",l" + std::to_string(l) + ")";
    if (std::find(atoms.begin(), atoms.end(), atom) != atoms.end()) continue;
    add_prop(in.scene, holding, subject, l);
    atoms.push_back(atom);
  }
  std::sort(atoms.begin(), atoms.end());
  in.dfa = random_dfa(atoms, 2 + static_cast<std::uint32_t>(rng() % 2), rng);
  in.pos = random_positions(m, samples, rng);
  in.home = {5, 5};
  // Every other instance has robot/object overlaps at ends and along primitives.
  in.cm = synth_costmap(n, m, G, in.pos, in.home, seed, 0.4, 0.1, seed % 2 == 0 ? 0.15 : 0.0);
  return in;
}

/// Oracle state -> abstraction state code.
inline StateId to_code(const Abstraction& abs, const oracle::OState& s) {
  AbsState a;
  for (int v : s.loc) a.loc.push_back(v >= 0 ? v : (v == -1 ? abs.else_value() : abs.hand_value(-2 - v)));
  switch (s.ee) {
    case 0: a.ee.kind = EndEffector::Kind::Home; break;
    case 1: a.ee.kind = EndEffector::Kind::Else; break;
    case 2: a.ee.kind = EndEffector::Kind::Location; a.ee.location = s.a; break;
    case 3: a.ee.kind = EndEffector::Kind::At; a.ee.object = s.a; a.ee.grasp = s.b; break;
    default:
      a.ee.kind = EndEffector::Kind::Hover;
      a.ee.location = s.a >= 0 ? s.a : abs.else_value();
      a.ee.grasp = s.b;
      break;
  }
  return abs.encode(a);
}

}  // namespace rsc::test
