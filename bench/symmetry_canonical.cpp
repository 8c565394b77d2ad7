// Cost of Abstraction::canonical (docs/semantics.md "Symmetry"), which the on-the-fly game
// calls on every successor: N boxes of one orbit (class atom only), M locations, one grasp,
// 3 Else samples, random valid states. Prints ns per call for the one-argument form, the
// form with the permutation, and the code decode alone for comparison; then, for small N,
// the states reachable from v0 by robot and human actions and how many are canonical (the
// states a reduced game keeps).
//
//   symmetry_canonical            N = 2, 4, 6, 8, 12 with M = 2N + 1; reachable counts for N <= 4
//   symmetry_canonical R          reachable counts up to N = R
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <optional>
#include <random>
#include <unordered_set>
#include <vector>

#include "compiler/game/abstraction.hpp"
#include "tests/game/fixtures.hpp"

namespace {

using namespace rsc;

void run(int n, bool reach) {
  const int m = 2 * n + 1, samples = 3;
  Scene sc = test::make_scene(n, m, 1, std::vector<int>(static_cast<std::size_t>(n), -1),
                              std::vector<std::vector<std::string>>(static_cast<std::size_t>(n), {"box"}));
  test::add_prop(sc, false, "box", 0);
  std::mt19937_64 rng(7);
  const std::vector<test::SynthPos> pos = test::random_positions(m, samples, rng);
  const Costmap cm = test::synth_costmap(n, m, 1, pos, {0, 0}, 1, 0.2);
  const Dfa dfa = test::eventually_dfa("at(box,l0)");
  const std::optional<Abstraction> abs = Abstraction::build(sc, cm, dfa);
  if (!abs || !abs->symmetric()) {
    std::printf("N = %d: no orbit?\n", n);
    return;
  }
  // Random valid states: distinct locations or ELSE, at most one in the hand, ee HOME or AT.
  std::vector<StateId> states;
  while (states.size() < 4096) {
    AbsState s;
    std::vector<int> free_locs;
    for (int l = 0; l < m; ++l) free_locs.push_back(l);
    std::shuffle(free_locs.begin(), free_locs.end(), rng);
    for (int i = 0; i < n; ++i) s.loc.push_back(rng() % 3 == 0 ? abs->else_value() : free_locs[static_cast<std::size_t>(i)]);
    s.ee = rng() % 2 == 0 ? EndEffector{EndEffector::Kind::Home}
                          : EndEffector{EndEffector::Kind::At, static_cast<int>(rng() % static_cast<std::uint64_t>(n)), 0, -1};
    if (abs->valid(s)) states.push_back(abs->encode(s));
  }
  const int reps = 2000;
  auto time = [&](auto&& f) {
    StateId sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
      for (StateId s : states) sink ^= f(s);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    return std::pair(ns / (static_cast<double>(reps) * static_cast<double>(states.size())), sink);
  };
  std::vector<int> perm;
  const auto [c1, s1] = time([&](StateId s) { return abs->canonical(s); });
  const auto [c2, s2] = time([&](StateId s) { return abs->canonical(s, perm); });
  const auto [c3, s3] = time([&](StateId s) {
    StateId x = 0;
    for (int i = 0; i < n; ++i) x += static_cast<StateId>(abs->loc_of(s, i));
    return x;
  });
  std::printf("N = %2d boxes, M = %2d: canonical %6.1f ns, with perm %6.1f ns, reading the %d loc digits %6.1f ns  (%llx)\n",
              n, m, c1, c2, n, c3, static_cast<unsigned long long>(s1 ^ s2 ^ s3));
  if (!reach) return;
  // Reachable states from v0 (objects 0.. at locations 0..) and their canonical forms.
  AbsState v0;
  for (int i = 0; i < n; ++i) v0.loc.push_back(i);
  v0.ee = {EndEffector::Kind::Home};
  std::unordered_set<StateId> seen{abs->encode(v0)}, canon;
  std::vector<StateId> todo{abs->encode(v0)};
  std::vector<RobotEdge> re;
  std::vector<HumanEdge> he;
  const auto t0 = std::chrono::steady_clock::now();
  while (!todo.empty()) {
    const StateId s = todo.back();
    todo.pop_back();
    canon.insert(abs->canonical(s));
    abs->robot_actions(s, re);
    for (const RobotEdge& e : re)
      if (seen.insert(e.to).second) todo.push_back(e.to);
    abs->human_actions(s, he);
    for (const HumanEdge& e : he)
      if (seen.insert(e.to).second) todo.push_back(e.to);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("          reachable states %zu, canonical %zu (%.1fx fewer; N! = %.0f), %.2f s\n", seen.size(), canon.size(),
              static_cast<double>(seen.size()) / static_cast<double>(canon.size()), std::tgamma(n + 1.0), secs);
}

}  // namespace

int main(int argc, char** argv) {
  const int reach_up_to = argc > 1 ? std::atoi(argv[1]) : 4;
  for (int n : {2, 3, 4, 5, 6, 8, 12}) run(n, n <= reach_up_to);
  return 0;
}
