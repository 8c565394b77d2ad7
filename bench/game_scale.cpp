// Scaling benchmark of the abstraction + game solver on synthetic costmaps (no motion
// planning): costs are distances between random points in the plane, about a fifth of the
// pairs get a cheaper conditional rule blocked by one random position (else 1.6x the cost),
// grasp = place = 5 (scene default), 5% of the primitives at locations infeasible.
// Task: F(at(o0,g0) & ... & at(o{j},g{j})) for the first min(n, 4) objects, each goal two
// locations further along than its start. Prints states, game nodes, edges, time and peak
// memory (getrusage) per configuration; each configuration runs in its own process.
//
//   game_scale                    the default matrix
//   game_scale N M G K [SAMPLES [SOLVER]]  one configuration; SOLVER auto (default),
//                                          on-the-fly or exhaustive
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"

namespace {

using namespace rsc;

struct BenchConfig {
  int n, m, G, k, samples;
  GameOptions::Solver solver = GameOptions::Solver::Auto;
};

int run(const BenchConfig& c) {
  const auto t0 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(12345 + static_cast<std::uint64_t>(c.n * 1000 + c.m * 10 + c.G));
  Scene sc;
  sc.name = "bench";
  for (int l = 0; l < c.m; ++l) {
    Location loc;
    loc.name = "l" + std::to_string(l);
    sc.locations.push_back(loc);
  }
  for (int i = 0; i < c.n; ++i) {
    Object o;
    o.name = "o" + std::to_string(i);
    o.initial = i < c.m ? i : -1;
    sc.objects.push_back(o);
  }
  for (int g = 0; g < c.G; ++g) {
    Grasp gr;
    gr.name = "g" + std::to_string(g);
    sc.grasps.push_back(gr);
  }
  const int goals = std::min(c.n, 4);
  std::vector<std::string> atoms;
  for (int i = 0; i < goals; ++i) {
    Proposition p;
    p.kind = Proposition::Kind::At;
    p.subject = sc.objects[i].name;
    p.objects = {i};
    p.location = (i + 2) % c.m;
    p.atom = "at(" + p.subject + "," + sc.locations[p.location].name + ")";
    sc.propositions.push_back(p);
    atoms.push_back(p.atom);
  }
  std::sort(atoms.begin(), atoms.end());
  // F(all goals): q0 -(all)-> q1 (accepting, absorbing).
  Dfa dfa;
  dfa.atoms = atoms;
  dfa.num_states = 2;
  dfa.accepting = {0, 1};
  const std::uint64_t all = (std::uint64_t{1} << goals) - 1;
  DfaEdge stay{0, 0, {}, "!all"};
  for (int b = 0; b < goals; ++b) stay.cubes.push_back(Cube{std::uint64_t{1} << b, 0});
  dfa.edges = {stay, DfaEdge{0, 1, {Cube{all, all}}, "all"}, DfaEdge{1, 1, {Cube{0, 0}}, "true"}};
  dfa.edge_begin = {0, 2, 3};

  // Costmap.
  Costmap cm;
  cm.num_locations = static_cast<std::uint32_t>(c.m);
  cm.num_positions = static_cast<std::uint32_t>(c.m + c.samples);
  cm.num_grasps = static_cast<std::uint32_t>(c.G);
  cm.dof = 2;
  cm.shapes = {Shape{}};
  cm.object_shape.assign(c.n, 0);
  cm.roadmaps.push_back(RoadmapInfo{"free"});
  for (int g = 0; g < c.G; ++g) {
    cm.holding_roadmap.push_back(static_cast<int>(cm.roadmaps.size()));
    cm.roadmaps.push_back(RoadmapInfo{"hold:0:" + std::to_string(g), 0, g});
  }
  cm.allocate(c.n);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 2>> pt{{0.5, -0.2}};  // home
  for (std::uint32_t p = 0; p < cm.num_positions; ++p) pt.push_back({u(rng), u(rng)});
  for (auto& q : cm.pregrasp) q = Config{0, 0};
  // Primitives: feasible everywhere except a few (object, location, grasp) triples; always
  // feasible at the Else samples (else the human could make an object ungraspable).
  for (int i = 0; i < c.n; ++i) {
    for (std::uint32_t p = 0; p < cm.num_positions; ++p) {
      for (int g = 0; g < c.G; ++g) {
        const std::size_t idx = (static_cast<std::size_t>(i) * cm.num_positions + p) * c.G + g;
        const bool else_p = cm.is_else(p);
        cm.grasp_ok[idx] = (else_p || u(rng) < 0.95) ? 1 : 0;
        cm.place_ok[idx] = (else_p || u(rng) < 0.95) ? 1 : 0;
      }
    }
  }
  const std::uint32_t E = cm.endpoints();
  auto where = [&](std::uint32_t e) { return e == 0 ? pt[0] : pt[1 + (e - 1) / cm.num_grasps]; };
  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
    for (std::uint32_t a = 0; a < E; ++a) {
      for (std::uint32_t b = 0; b < E; ++b) {
        if (a == b) continue;
        const auto pa = where(a), pb = where(b);
        const double d = 10 * std::hypot(pa[0] - pb[0], pa[1] - pb[1]) + 0.5;
        auto& rules = cm.at(r, a, b);
        cm.paths.push_back({Config{pa[0], pa[1]}, Config{pb[0], pb[1]}});
        if (u(rng) < 0.2) {
          rules.push_back({{static_cast<std::uint32_t>(rng() % cm.num_positions)}, d, static_cast<std::uint32_t>(cm.paths.size() - 1)});
          rules.push_back({{}, 1.6 * d, static_cast<std::uint32_t>(cm.paths.size() - 1)});
        } else {
          rules.push_back({{}, d, static_cast<std::uint32_t>(cm.paths.size() - 1)});
        }
      }
    }
  }
  Diagnostics diags;
  const std::optional<Abstraction> built = Abstraction::build(sc, cm, dfa, diags);
  if (!built) {
    std::printf("n=%d m=%d G=%d k=%d samples=%d: refused: %s\n", c.n, c.m, c.G, c.k, c.samples,
                diags.items().empty() ? "?" : diags.items()[0].message.c_str());
    return 1;
  }
  const Abstraction& abs = *built;
  GameOptions opts;
  opts.human_moves = c.k;
  opts.budget = 1e9;
  opts.max_game_nodes = 2'000'000'000ull;
  opts.solver = c.solver;
  const auto t1 = std::chrono::steady_clock::now();
  auto sol = solve_game(abs, opts, diags);
  const auto t2 = std::chrono::steady_clock::now();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  if (!sol) {
    std::printf("n=%d m=%d G=%d k=%d samples=%d: refused: %s\n", c.n, c.m, c.G, c.k, c.samples,
                diags.items().empty() ? "?" : diags.items()[0].message.c_str());
    return 1;
  }
  const GameStats& s = sol->stats;
  std::printf(
      "n=%d m=%d G=%d k=%d samples=%d | valid states %llu, explored states %llu, (v,q) pairs %llu, game nodes %llu, "
      "robot edges %llu, human edges %llu/layer | setup %.3fs explore %.3fs solve %.3fs total %.3fs | E_p %.3f, rows %zu | "
      "cpu %.3fs | peak RSS %.1f MiB | %s\n",
      c.n, c.m, c.G, c.k, c.samples, static_cast<unsigned long long>(s.valid_states),
      static_cast<unsigned long long>(s.states), static_cast<unsigned long long>(s.product),
      static_cast<unsigned long long>(s.game_nodes), static_cast<unsigned long long>(s.robot_edges),
      static_cast<unsigned long long>(s.human_edges), std::chrono::duration<double>(t1 - t0).count(), s.explore_seconds,
      s.solve_seconds, std::chrono::duration<double>(t2 - t1).count(), sol->value, sol->rows.size(),
      static_cast<double>(ru.ru_utime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec) +
          static_cast<double>(ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_stime.tv_usec),
      static_cast<double>(ru.ru_maxrss) / 1024.0, s.solver.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 5) {
    BenchConfig c{std::atoi(argv[1]), std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]),
                   argc >= 6 ? std::atoi(argv[5]) : 4};
    if (argc >= 7) {
      const std::string s = argv[6];
      if (s == "on-the-fly") {
        c.solver = GameOptions::Solver::OnTheFly;
      } else if (s == "exhaustive") {
        c.solver = GameOptions::Solver::Exhaustive;
      } else if (s != "auto") {
        std::fprintf(stderr, "game_scale: SOLVER is auto, on-the-fly or exhaustive, not `%s`\n", s.c_str());
        return 2;
      }
    }
    return run(c);
  }
  const std::vector<BenchConfig> matrix{{3, 5, 2, 1, 4}, {4, 6, 2, 2, 4}, {5, 7, 2, 2, 4}, {5, 7, 2, 3, 4}, {6, 8, 2, 3, 4}};
  int rc = 0;
  for (const BenchConfig& c : matrix) {
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) _exit(run(c));
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) rc = 1;
  }
  return rc;
}
