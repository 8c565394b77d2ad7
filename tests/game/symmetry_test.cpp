// Interchangeable objects (docs/semantics.md "Symmetry"): the orbits the abstraction finds,
// and the canonical form: invariant under orbit permutations, idempotent, label-preserving,
// and robot/human successors of s and of p(s) corresponding through p with identical costs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <tuple>
#include <vector>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"
#include "compiler/game/real_strategy.hpp"
#include "rsc/strategy_table.hpp"
#include "rsc/symmetry.hpp"
#include "tests/game/fixtures.hpp"

namespace rsc {
namespace {

// Objects 0..2 of class box, object 3 of class odd; 4 locations, 2 Else samples, 2 grasps.
// The costmap is random but treats the boxes alike: feasibility and overlaps per orbit.
struct SymInstance {
  Scene scene;
  Costmap cm;
  Dfa dfa;
};

constexpr int kN = 4, kM = 4, kS = 2, kG = 2;

SymInstance sym_instance(std::uint64_t seed,
                         const std::vector<std::string>& atoms = {"at(box,l0)", "holding(box)", "at(odd,l1)"},
                         double p_ok = 0.8, double p_hit = 0.15) {
  SymInstance in;
  in.scene = test::make_scene(kN, kM, kG, {0, -1, 2, -1}, {{"box"}, {"box"}, {"box"}, {"odd"}});
  for (const std::string& a : atoms) {
    const bool holding = a.rfind("holding(", 0) == 0;
    const std::size_t open = a.find('('), comma = a.find(','), close = a.find(')');
    const std::string subject = a.substr(open + 1, (holding ? close : comma) - open - 1);
    const int loc = holding ? -1 : std::stoi(a.substr(comma + 2, close - comma - 2));
    test::add_prop(in.scene, holding, subject, loc);
  }
  std::mt19937_64 rng(seed);
  std::vector<test::SynthPos> pos = test::random_positions(kM, kS, rng);
  in.cm = test::synth_costmap(kN, kM, kG, pos, {0, 0}, seed, 0.5);
  // Orbit-symmetric random feasibility and overlaps: a value per (orbit, entry), a mask
  // setting all of an orbit's bits or none.
  const std::vector<int> orbit{0, 0, 0, 3};
  const std::uint32_t P = in.cm.num_positions;
  std::uniform_real_distribution<double> u(0, 1);
  for (std::uint32_t p = 0; p < P; ++p)
    for (int g = 0; g < kG; ++g) {
      const std::uint8_t box_ok = u(rng) < p_ok ? 1 : 0, odd_ok = u(rng) < p_ok ? 1 : 0;
      const std::uint8_t box_pl = u(rng) < p_ok ? 1 : 0, odd_pl = u(rng) < p_ok ? 1 : 0;
      for (int i = 0; i < kN; ++i) {
        const std::size_t idx = (static_cast<std::size_t>(i) * P + p) * kG + static_cast<std::size_t>(g);
        in.cm.grasp_ok[idx] = orbit[i] == 0 ? box_ok : odd_ok;
        in.cm.place_ok[idx] = orbit[i] == 0 ? box_pl : odd_pl;
      }
    }
  auto sym_mask = [&](double p_hit) {
    std::uint64_t m = 0;
    if (u(rng) < p_hit) m |= 0b0111;
    if (u(rng) < p_hit) m |= 0b1000;
    return m;
  };
  for (auto& m : in.cm.end_hits) m = sym_mask(p_hit);
  // primitive_hits[i][...]: the same for the three boxes.
  const std::size_t per_object = static_cast<std::size_t>(P) * kG * P;
  for (std::size_t x = 0; x < per_object; ++x) {
    const std::uint64_t box = sym_mask(p_hit * 2 / 3), odd = sym_mask(p_hit * 2 / 3);
    for (int i = 0; i < kN; ++i) in.cm.primitive_hits[static_cast<std::size_t>(i) * per_object + x] = orbit[i] == 0 ? box : odd;
  }
  in.dfa = test::eventually_dfa(atoms.front());
  std::vector<std::string> all = atoms;
  in.dfa.atoms = all;
  return in;
}

// A random valid state.
StateId random_state(const Abstraction& abs, std::mt19937_64& rng) {
  const int n = abs.num_objects(), m = abs.num_locations(), G = abs.num_grasps();
  for (;;) {
    AbsState s;
    for (int i = 0; i < n; ++i) s.loc.push_back(static_cast<int>(rng() % static_cast<std::uint64_t>(m + 1 + G)));
    switch (rng() % 5) {
      case 0: s.ee = {EndEffector::Kind::Home}; break;
      case 1: s.ee = {EndEffector::Kind::Else}; break;
      case 2: s.ee = {EndEffector::Kind::Location, -1, -1, static_cast<int>(rng() % static_cast<std::uint64_t>(m))}; break;
      case 3:
        s.ee = {EndEffector::Kind::At, static_cast<int>(rng() % static_cast<std::uint64_t>(n)),
                static_cast<int>(rng() % static_cast<std::uint64_t>(G)), -1};
        break;
      default:
        s.ee = {EndEffector::Kind::Hover, -1, static_cast<int>(rng() % static_cast<std::uint64_t>(G)),
                static_cast<int>(rng() % static_cast<std::uint64_t>(m + 1))};
        break;
    }
    // Bias towards Else ties: half the time, send a random object to ELSE.
    if (rng() % 2 == 0) s.loc[rng() % static_cast<std::uint64_t>(n)] = m;
    if (abs.valid(s)) return abs.encode(s);
  }
}

// p(s): real object i becomes object p[i].
StateId apply_perm(const Abstraction& abs, StateId s, const std::vector<int>& p) {
  AbsState a = abs.decode(s);
  AbsState b = a;
  for (std::size_t i = 0; i < p.size(); ++i) b.loc[static_cast<std::size_t>(p[i])] = a.loc[i];
  if (a.ee.kind == EndEffector::Kind::At) b.ee.object = p[static_cast<std::size_t>(a.ee.object)];
  return abs.encode(b);
}

// A random permutation that maps every orbit onto itself.
std::vector<int> random_orbit_perm(const Abstraction& abs, std::mt19937_64& rng) {
  std::vector<int> p(static_cast<std::size_t>(abs.num_objects()));
  std::iota(p.begin(), p.end(), 0);
  for (const std::vector<int>& orbit : abs.orbits()) {
    std::vector<int> img = orbit;
    std::shuffle(img.begin(), img.end(), rng);
    for (std::size_t t = 0; t < orbit.size(); ++t) p[static_cast<std::size_t>(orbit[t])] = img[t];
  }
  return p;
}

TEST(Symmetry, OrbitsOfTheBoxes) {
  SymInstance in = sym_instance(1);
  std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
  ASSERT_TRUE(abs);
  EXPECT_EQ(abs->orbit_of(), (std::vector<int>{0, 0, 0, 3}));
  EXPECT_EQ(abs->orbits(), (std::vector<std::vector<int>>{{0, 1, 2}}));
  EXPECT_TRUE(abs->symmetric());
  abs->set_symmetry(false);
  EXPECT_FALSE(abs->symmetric());
  EXPECT_EQ(abs->orbit_of(), (std::vector<int>{0, 0, 0, 3}));  // still reported
  std::mt19937_64 rng(3);
  std::vector<int> perm;
  for (int t = 0; t < 200; ++t) {
    const StateId s = random_state(*abs, rng);
    EXPECT_EQ(abs->canonical(s), s);
    EXPECT_EQ(abs->canonical(s, perm), s);
    EXPECT_EQ(perm, (std::vector<int>{0, 1, 2, 3}));
  }
}

// The worked example of docs/semantics.md "Symmetry": boxes (ELSE, l0, ELSE), hand AT(o2, g1).
TEST(Symmetry, CanonicalFormExample) {
  SymInstance in = sym_instance(1);
  std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
  ASSERT_TRUE(abs);
  const int E = abs->else_value();
  const StateId s = abs->encode({{E, 0, E, 3}, {EndEffector::Kind::At, 2, 1, -1}});
  std::vector<int> perm;
  const StateId c = abs->canonical(s, perm);
  // Keys ascending: l0, then the aligned ELSE box, then the other ELSE box.
  EXPECT_EQ(abs->decode(c), (AbsState{{0, E, E, 3}, {EndEffector::Kind::At, 1, 1, -1}})) << abs->state_name(c);
  EXPECT_EQ(perm, (std::vector<int>{2, 0, 1, 3}));
  // HOVER, Location and Else ee values are not renamed.
  const StateId h = abs->encode({{E, 1, 0, 2}, {EndEffector::Kind::Hover, -1, 0, 3}});
  EXPECT_EQ(abs->decode(abs->canonical(h)), (AbsState{{0, 1, E, 2}, {EndEffector::Kind::Hover, -1, 0, 3}}));
  const StateId held = abs->encode({{abs->hand_value(1), 3, E, 2}, {EndEffector::Kind::Location, -1, -1, 0}});
  EXPECT_EQ(abs->decode(abs->canonical(held)),
            (AbsState{{3, E, abs->hand_value(1), 2}, {EndEffector::Kind::Location, -1, -1, 0}}));
}

TEST(Symmetry, CanonicalFormIsInvariantIdempotentAndKeepsLabels) {
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SymInstance in = sym_instance(seed);
    std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs);
    ASSERT_TRUE(abs->symmetric());
    std::mt19937_64 rng(seed * 77);
    std::vector<int> perm, perm2;
    for (int t = 0; t < 300; ++t) {
      const StateId s = random_state(*abs, rng);
      const StateId c = abs->canonical(s, perm);
      ASSERT_TRUE(abs->valid(abs->decode(c)));
      EXPECT_EQ(abs->canonical(s), c);
      EXPECT_EQ(apply_perm(*abs, s, perm), c) << abs->state_name(s);  // perm maps s onto its form
      EXPECT_EQ(abs->canonical(c, perm2), c);                         // idempotent ...
      EXPECT_EQ(perm2, (std::vector<int>{0, 1, 2, 3}));                // ... with the identity
      EXPECT_EQ(abs->label(c), abs->label(s));
      for (int r = 0; r < 4; ++r) {
        const StateId ps = apply_perm(*abs, s, random_orbit_perm(*abs, rng));
        EXPECT_EQ(abs->canonical(ps), c) << abs->state_name(s) << " vs " << abs->state_name(ps);
      }
      // Only orbit members move; object 3 keeps its index.
      EXPECT_EQ(perm[3], 3);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3000u);
}

TEST(Symmetry, ActionsOfPermutedStatesCorrespond) {
  std::size_t edges = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SymInstance in = sym_instance(seed);
    std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs);
    std::mt19937_64 rng(seed * 1231);
    std::vector<RobotEdge> ra, rb;
    std::vector<HumanEdge> ha, hb;
    for (int t = 0; t < 200; ++t) {
      const StateId s = random_state(*abs, rng);
      const std::vector<int> p = random_orbit_perm(*abs, rng);
      const StateId ps = apply_perm(*abs, s, p);
      abs->robot_actions(s, ra, true);
      abs->robot_actions(ps, rb, true);
      ASSERT_EQ(ra.size(), rb.size()) << abs->state_name(s);
      std::map<std::tuple<int, int, int, int>, const RobotEdge*> by_action;
      for (const RobotEdge& e : rb)
        by_action[{static_cast<int>(e.action.kind), e.action.object, e.action.grasp, e.action.location}] = &e;
      for (const RobotEdge& e : ra) {
        const auto it = by_action.find({static_cast<int>(e.action.kind), p[static_cast<std::size_t>(e.action.object)],
                                        e.action.grasp, e.action.location});
        ASSERT_NE(it, by_action.end()) << abs->state_name(s) << " " << abs->action_name(e.action);
        const RobotEdge& f = *it->second;
        EXPECT_EQ(f.cost, e.cost);  // bit for bit
        EXPECT_EQ(f.to, apply_perm(*abs, e.to, p));
        EXPECT_EQ(f.label, e.label);
        EXPECT_EQ(f.roadmap, e.roadmap);
        ASSERT_EQ(f.witnesses.size(), e.witnesses.size());
        for (std::size_t w = 0; w < e.witnesses.size(); ++w) EXPECT_EQ(f.witnesses[w].path, e.witnesses[w].path);
        ++edges;
      }
      abs->human_actions(s, ha);
      abs->human_actions(ps, hb);
      ASSERT_EQ(ha.size(), hb.size()) << abs->state_name(s);
      std::map<std::pair<int, int>, const HumanEdge*> by_move;
      for (const HumanEdge& e : hb) by_move[{e.object, e.target}] = &e;
      for (const HumanEdge& e : ha) {
        const auto it = by_move.find({p[static_cast<std::size_t>(e.object)], e.target});
        ASSERT_NE(it, by_move.end());
        EXPECT_EQ(it->second->to, apply_perm(*abs, e.to, p));
        EXPECT_EQ(it->second->label, e.label);
        ++edges;
      }
      // The canonical successors of s and of p(s) are the same states.
      for (std::size_t k = 0; k < ra.size(); ++k) {
        const RobotEdge& e = ra[k];
        EXPECT_EQ(abs->canonical(e.to), abs->canonical(apply_perm(*abs, e.to, p)));
      }
    }
  }
  EXPECT_GT(edges, 5000u);
}

// The runtime implements the same canonical form (docs/semantics.md "Symmetry"): on random
// states, rt::Symmetry over the abstraction's orbits gives the same state and permutation.
TEST(Symmetry, RuntimeCanonicalFormIsTheCompilers) {
  SymInstance in = sym_instance(4);
  std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
  ASSERT_TRUE(abs);
  rt::StrategyTable t;
  for (int o : abs->orbit_of()) t.orbit_of.push_back(static_cast<std::uint32_t>(o));
  const rt::Symmetry sym(t);
  ASSERT_TRUE(sym.symmetric());
  auto to_rt = [&](StateId s) {
    const AbsState a = abs->decode(s);
    rt::AbstractState v;
    for (int l : a.loc) v.loc.push_back(static_cast<std::uint32_t>(l));
    switch (a.ee.kind) {
      case EndEffector::Kind::Home: v.ee = rt::Ee::home(); break;
      case EndEffector::Kind::Else: v.ee = rt::Ee::elsewhere(); break;
      case EndEffector::Kind::Location: v.ee = rt::Ee::at_location(static_cast<std::uint32_t>(a.ee.location)); break;
      case EndEffector::Kind::At:
        v.ee = rt::Ee::at(static_cast<std::uint32_t>(a.ee.object), static_cast<std::uint32_t>(a.ee.grasp));
        break;
      case EndEffector::Kind::Hover:
        v.ee = rt::Ee::hover(static_cast<std::uint32_t>(a.ee.location), static_cast<std::uint32_t>(a.ee.grasp));
        break;
    }
    return v;
  };
  std::mt19937_64 rng(99);
  std::vector<int> perm;
  rt::AbstractState c;
  std::vector<std::uint32_t> rperm;
  for (int t2 = 0; t2 < 2000; ++t2) {
    const StateId s = random_state(*abs, rng);
    const StateId cs = abs->canonical(s, perm);
    sym.canonical(to_rt(s), c, rperm);
    EXPECT_EQ(c, to_rt(cs)) << abs->state_name(s);
    EXPECT_EQ(std::vector<int>(rperm.begin(), rperm.end()), perm);
  }
}

// The reduced game (the on-the-fly solver on canonical states) against the unreduced one
// (the exhaustive solver): the same E_p to the last bit for k = 0, 1, 2; every row is
// canonical; and the reduced strategy played on real objects (RealStrategy) from the real v0,
// against every human move, answers every node it reaches with the unreduced value of that
// node (bit for bit) and an action that attains it.
TEST(Symmetry, ReducedGameHasTheUnreducedValue) {
  auto bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  int compared = 0, winning = 0;
  std::size_t rows_reduced = 0, rows_full = 0, real_nodes = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SymInstance in = sym_instance(seed, {"at(box,l0)", "at(box,l1)", "holding(box)"}, 0.95, 0.03);
    // F(at(box,l0) & at(box,l1)): q0 -> q1 (accepting) on both.
    in.dfa = test::make_dfa(in.dfa.atoms, 2, {0, 1},
                            {{0, 0, {Cube{1, 0}, Cube{3, 1}}, "!(a&b)"}, {0, 1, {Cube{3, 3}}, "a&b"}, {1, 1, {Cube{0, 0}}, "true"}});
    std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs);
    ASSERT_TRUE(abs->symmetric());
    ASSERT_NE(abs->canonical(abs->initial()), abs->initial());
    for (int k = 0; k <= 2; ++k) {
      GameOptions o;
      o.human_moves = k;
      o.budget = 1e6;
      Diagnostics d;
      o.solver = GameOptions::Solver::Exhaustive;
      const std::optional<GameSolution> full = solve_game(*abs, o, d);
      o.solver = GameOptions::Solver::OnTheFly;
      const std::optional<GameSolution> red = solve_game(*abs, o, d);
      ASSERT_TRUE(full && red);
      EXPECT_FALSE(full->reduced());
      EXPECT_TRUE(red->reduced());
      EXPECT_TRUE(bits(red->value, full->value)) << "seed " << seed << " k " << k << ": " << red->value << " vs " << full->value;
      ++compared;
      if (!red->winning) continue;
      ++winning;
      rows_reduced += red->rows.size();
      rows_full += full->rows.size();
      for (const StrategyRow& r : red->rows) EXPECT_EQ(abs->canonical(r.state), r.state);
      const RealStrategy real(*red);
      ASSERT_TRUE(real.reduced());
      std::set<std::tuple<StateId, std::uint32_t, int>> seen;
      std::vector<std::tuple<StateId, std::uint32_t, int>> todo{{abs->initial(), red->start_q, k}};  // HUMAN nodes
      std::vector<HumanEdge> moves;
      while (!todo.empty()) {
        const auto [v, q, h] = todo.back();
        todo.pop_back();
        if (red->accepting(q) || !seen.insert({v, q, h}).second) continue;
        const std::optional<StrategyRow> row = real.choice(v, q, h);
        ASSERT_TRUE(row) << "seed " << seed << " k " << k << ": no choice in " << abs->state_name(v);
        EXPECT_TRUE(bits(row->value, full->robot_value(v, q, h)))
            << "seed " << seed << " k " << k << " " << abs->state_name(v) << ": " << row->value << " vs "
            << full->robot_value(v, q, h);
        EXPECT_TRUE(bits(row->value, row->cost + full->human_value(row->next, row->next_q, h))) << abs->state_name(v);
        ++real_nodes;
        todo.emplace_back(row->next, row->next_q, h);
        if (h == 0) continue;
        abs->human_actions(v, moves);
        for (const HumanEdge& m : moves) todo.emplace_back(m.to, red->step(q, m.to), h - 1);
      }
    }
  }
  EXPECT_EQ(compared, 18);
  EXPECT_GE(winning, 9);  // the checks below are not vacuous
  EXPECT_LT(rows_reduced, rows_full);
  EXPECT_GT(real_nodes, 300u);
}

// Anything that tells two boxes apart splits their orbit.
TEST(Symmetry, OrbitsSplit) {
  auto orbit_of = [](SymInstance& in) {
    std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
    EXPECT_TRUE(abs);
    return abs ? abs->orbit_of() : std::vector<int>{};
  };
  {  // a proposition names one box
    SymInstance in = sym_instance(2, {"at(box,l0)", "at(o1,l2)"});
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 1, 0, 3}));
  }
  {  // a class atom over two of the three boxes
    SymInstance in = sym_instance(2);
    in.scene.objects[2].classes.push_back("zz");
    test::add_prop(in.scene, true, "zz", -1);
    in.dfa.atoms.push_back("holding(zz)");
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 0, 2, 3}));
  }
  {  // shapes differ
    SymInstance in = sym_instance(2);
    Shape other;
    other.kind = Shape::Kind::Sphere;
    in.cm.shapes.push_back(other);
    in.cm.holding_roadmap.push_back(in.cm.holding_roadmap[0]);
    in.cm.holding_roadmap.push_back(in.cm.holding_roadmap[1]);
    in.cm.object_shape[0] = 1;
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 1, 1, 3}));
  }
  {  // the shape sits differently in the object's frame
    SymInstance in = sym_instance(2);
    in.scene.objects[1].shape_pose.xyz[2] = 0.01;
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 1, 0, 3}));
  }
  {  // grasps differ
    SymInstance in = sym_instance(2);
    in.scene.grasps[1].classes = {"o2"};
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 0, 2, 3}));
  }
  {  // a GRASP infeasible for one box only
    SymInstance in = sym_instance(2);
    in.cm.grasp_ok[(static_cast<std::size_t>(1) * in.cm.num_positions + 3) * kG + 1] ^= 1;
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 1, 0, 3}));
  }
  {  // the robot at one end overlaps box 2 but not the others
    SymInstance in = sym_instance(2);
    in.cm.end_hits[5] ^= 0b100;
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 0, 2, 3}));
  }
  {  // a sweep of box 0 hits box 1 but not box 2 (box 0 stays interchangeable with neither)
    SymInstance in = sym_instance(2);
    in.cm.primitive_hits[7] ^= 0b010;
    const std::vector<int> o = orbit_of(in);
    EXPECT_EQ(o[3], 3);
    EXPECT_NE(o[1], o[2]);
  }
  {  // a sweep of box 0 hitting box 1 matched by box 1's hitting box 0: still one orbit
    SymInstance in = sym_instance(2);
    const std::size_t per_object = static_cast<std::size_t>(in.cm.num_positions) * kG * in.cm.num_positions;
    in.cm.primitive_hits[9] ^= 0b010;
    in.cm.primitive_hits[1 * per_object + 9] ^= 0b001;
    // Box 2 is now told apart: swapped with box 0, its sweep would have to hit box 1.
    EXPECT_EQ(orbit_of(in), (std::vector<int>{0, 0, 2, 3}));
  }
  {  // every object distinct: no orbit, no reduction
    SymInstance in = sym_instance(2, {"at(o0,l0)", "at(o1,l1)", "at(o2,l2)"});
    std::optional<Abstraction> abs = Abstraction::build(in.scene, in.cm, in.dfa);
    ASSERT_TRUE(abs);
    EXPECT_EQ(abs->orbit_of(), (std::vector<int>{0, 1, 2, 3}));
    EXPECT_FALSE(abs->symmetric());
    EXPECT_TRUE(abs->orbits().empty());
  }
}

}  // namespace
}  // namespace rsc
