// The executive against the independently solved sample game (sample_game.hpp): rows
// answered as written, DFA tracking, human-move counting, k exceeded, γ, witness paths.
#include <gtest/gtest.h>

#include <random>

#include "rsc/executive.hpp"
#include "sample_game.hpp"

namespace rsc::rt {
namespace {

const sample::Game& game() {
  static const sample::Game g;
  return g;
}

std::vector<int> locs(const AbstractState& v) { return {static_cast<int>(v.loc[0]), static_cast<int>(v.loc[1])}; }

const Row* row_of(const StrategyTable& t, const AbstractState& v, std::uint32_t q, std::uint32_t h) {
  for (const Row& r : t.rows)
    if (t.states[r.state] == v && r.q == q && r.h == h) return &r;
  return nullptr;
}

// Replays the recorded route to every reachable ROBOT node and checks the answer there.
TEST(Executive, EveryReachableRowIsAnsweredAsWritten) {
  const auto& g = game();
  const StrategyTable& t = g.t;
  std::size_t checked = 0;
  for (const auto& [key, route] : g.route) {
    const auto [s, q, h] = key;
    const Row* want = row_of(t, g.all[s], q, h);
    if (!want) continue;  // no enabled action there
    Executive ex(t);
    ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
    AbstractState truth = t.states[t.initial_state];
    bool by_observation = checked % 2 == 0;  // alternate action_done() and observing the successor
    for (const auto& e : route) {
      if (e.human) {
        if (truth.ee.kind == EeKind::At && truth.ee.object == e.object) truth.ee = Ee::hover(truth.loc[e.object], truth.ee.grasp);
        truth.loc[e.object] = e.target;
        ASSERT_TRUE(ex.observe_symbolic(locs(truth), truth.ee).ok);
      } else {
        Decision d = ex.next();
        ASSERT_EQ(d.status, DecisionStatus::Ok) << d.reason;
        ASSERT_TRUE(d.action == e.action);
        truth = *ex.apply(truth, e.action);
        if (by_observation) {
          ObserveResult r = ex.observe_symbolic(locs(truth), truth.ee);
          ASSERT_TRUE(r.ok);
          EXPECT_TRUE(r.robot_action_confirmed);
          EXPECT_EQ(r.human_moves, 0u);
        } else {
          ASSERT_TRUE(ex.action_done());
        }
      }
    }
    ASSERT_EQ(ex.state(), g.all[s]);
    ASSERT_EQ(ex.dfa_state(), q);
    ASSERT_EQ(ex.human_moves(), t.human_moves - h);
    Decision d = ex.next();
    EXPECT_EQ(d.status, DecisionStatus::Ok);
    EXPECT_EQ(d.match, RowMatch::Exact);
    EXPECT_TRUE(d.action == want->action) << d.name;
    EXPECT_EQ(d.row, want - t.rows.data());
    EXPECT_EQ(d.value, want->value);
    EXPECT_EQ(d.cost, want->cost);
    EXPECT_EQ(d.name, action_name(t, want->action));
    if (!want->paths.empty()) {
      EXPECT_EQ(d.path, static_cast<int>(want->paths.front()));  // symbolic: the first
      EXPECT_EQ(d.motion.data(), ex.table().paths[want->paths.front()].waypoints.data());
    }
    ++checked;
  }
  // Rows reachable only through Else-to-Else moves (invisible symbolically) are the rest.
  EXPECT_GE(checked * 10, t.rows.size() * 8) << checked << " of " << t.rows.size();
}

// Random plays: the human moves at random (sometimes several objects between two
// observations); the executive's count and DFA state must match the true ones.
TEST(Executive, HumanMovesAndDfaTrackedOnRandomPlays) {
  const auto& g = game();
  const StrategyTable& t = g.t;
  std::mt19937 rng(2024);
  int episodes_done = 0, batched = 0;
  for (int ep = 0; ep < 300; ++ep) {
    Executive ex(t);
    ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
    AbstractState truth = t.states[t.initial_state];
    std::uint32_t q = sample::Game::step(0, g.letter(truth)), moves = 0;
    for (int stepn = 0; stepn < 40; ++stepn) {
      // human: up to 2 visible moves before the observation, within budget + 1
      const int want = static_cast<int>(rng() % 3);
      std::uint32_t made = 0;
      for (int m = 0; m < want && moves + made < t.human_moves + 1; ++m) {
        std::vector<sample::Game::HumanMove> hm;
        for (auto& x : g.human_moves(truth))
          if (x.next != truth) hm.push_back(x);
        if (hm.empty()) break;
        // several moves between observations: only of distinct objects (an object moved twice
        // looks like one move)
        const auto& pick = hm[rng() % hm.size()];
        truth = pick.next;
        q = sample::Game::step(q, g.letter(truth));
        ++made;
        if (want == 2 && m == 0) {
          // batch a second move into the same observation: of the other object (an object
          // moved twice looks like one move) and after it in object order (the order the
          // executive assumes for the letters in between)
          if (pick.object != 0) break;
          std::vector<sample::Game::HumanMove> other;
          for (auto& x : g.human_moves(truth))
            if (x.object != pick.object && x.next != truth) other.push_back(x);
          if (other.empty() || moves + made >= t.human_moves + 1) break;
          const auto& p2 = other[rng() % other.size()];
          truth = p2.next;
          q = sample::Game::step(q, g.letter(truth));
          ++made;
          ++batched;
          break;
        }
      }
      if (made > 0) {
        ObserveResult r = ex.observe_symbolic(locs(truth), truth.ee);
        ASSERT_TRUE(r.ok);
        EXPECT_EQ(r.human_moves, made);
      }
      moves += made;
      ASSERT_EQ(ex.human_moves(), moves);
      ASSERT_EQ(ex.state(), truth);
      if (sample::Game::accepting(q)) {
        EXPECT_EQ(ex.next().status, DecisionStatus::Done);
        ++episodes_done;
        break;
      }
      ASSERT_EQ(ex.dfa_state(), q);
      Decision d = ex.next();
      if (d.status == DecisionStatus::NoAction) break;
      if (moves > t.human_moves) {
        EXPECT_EQ(d.status, DecisionStatus::NotGuaranteed);
        EXPECT_TRUE(ex.guarantee_lost());
      }
      ASSERT_TRUE(ex.apply(truth, d.action).has_value());
      truth = *ex.apply(truth, d.action);
      q = sample::Game::step(q, g.letter(truth));
      if (rng() % 2) ASSERT_TRUE(ex.action_done());
      else ASSERT_TRUE(ex.observe_symbolic(locs(truth), truth.ee).robot_action_confirmed);
    }
  }
  EXPECT_GT(episodes_done, 250);
  EXPECT_GT(batched, 20);
}

TEST(Executive, RobotActionAndHumanMoveInOneObservation) {
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  Decision d = ex.next();  // from v0 = (l0, else | home)
  ASSERT_EQ(d.status, DecisionStatus::Ok);
  AbstractState w = *ex.apply(ex.state(), d.action);
  // the human moves b (in Else) to l1 while the robot acts
  w.loc[1] = 1;
  ObserveResult r = ex.observe_symbolic(locs(w), w.ee);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.robot_action_confirmed);
  EXPECT_EQ(r.human_moves, 1u);
  EXPECT_EQ(ex.human_moves(), 1u);
  EXPECT_FALSE(r.unexplained);
}

TEST(Executive, ExceedingKIsReported) {
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  AbstractState v = ex.state();  // a at l0, b in Else
  // k + 1 = 3 moves: b -> l1, b -> l2, b -> l1
  for (std::uint32_t tgt : {1u, 2u, 1u}) {
    v.loc[1] = tgt;
    ASSERT_TRUE(ex.observe_symbolic(locs(v), v.ee).ok);
  }
  EXPECT_EQ(ex.human_moves(), 3u);
  Decision d = ex.next();
  EXPECT_EQ(d.status, DecisionStatus::NotGuaranteed);
  EXPECT_NE(d.reason.find("more than k"), std::string::npos) << d.reason;
  EXPECT_EQ(d.human_moves, 3u);
  EXPECT_TRUE(ex.guarantee_lost());
  EXPECT_GE(d.row, 0);  // it still answers the best available row, enabled here
  EXPECT_TRUE(ex.apply(ex.state(), d.action).has_value());
  // k moves exactly: still guaranteed
  Executive ex2(t);
  ASSERT_TRUE(ex2.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  v = ex2.state();
  for (std::uint32_t tgt : {1u, 2u}) {
    v.loc[1] = tgt;
    ASSERT_TRUE(ex2.observe_symbolic(locs(v), v.ee).ok);
  }
  EXPECT_EQ(ex2.next().status, DecisionStatus::Ok);
}

TEST(Executive, StateNotInTableGivesNearestEnabledRow) {
  const StrategyTable& t = game().t;
  const auto& g = game();
  // find a valid state that no row uses
  for (const AbstractState& v : g.all) {
    if (std::find(t.states.begin(), t.states.end(), v) != t.states.end()) continue;
    Executive ex(t);
    ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
    ASSERT_TRUE(ex.observe_state(v).ok);
    if (sample::Game::accepting(ex.dfa_state())) continue;
    Decision d = ex.next();
    if (d.status == DecisionStatus::NoAction) continue;
    EXPECT_EQ(d.status, DecisionStatus::NotGuaranteed);
    EXPECT_EQ(d.match, RowMatch::Nearest);
    EXPECT_FALSE(d.reason.empty());
    EXPECT_TRUE(ex.apply(v, d.action).has_value()) << state_name(t, v) << " " << d.name;
    return;
  }
  FAIL() << "no state outside the table";
}

TEST(Executive, DoneWhenAccepting) {
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  AbstractState v = ex.state();
  // the human solves the task: a -> l1 and b -> l0 (two moves, in one observation)
  v.loc = {1, 0};
  ASSERT_TRUE(ex.observe_symbolic(locs(v), v.ee).ok);
  EXPECT_EQ(ex.human_moves(), 2u);
  Decision d = ex.next();
  EXPECT_EQ(d.status, DecisionStatus::Done);
  EXPECT_EQ(d.row, -1);
}

TEST(Executive, BadObservationsAreRefused) {
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  EXPECT_FALSE(ex.observe_symbolic({0}, Ee::home()).ok);
  EXPECT_FALSE(ex.observe_symbolic({0, 99}, Ee::home()).ok);
  EXPECT_FALSE(ex.observe_symbolic({0, -1}, Ee::home()).ok);
  EXPECT_FALSE(ex.observe_symbolic({0, 0}, Ee::home()).ok);          // two at l0
  EXPECT_FALSE(ex.observe_symbolic({4, 5}, Ee::elsewhere()).ok);     // two in hand
  EXPECT_FALSE(ex.observe_symbolic({4, 3}, Ee::home()).ok);          // home while holding
  EXPECT_FALSE(ex.observe_symbolic({0, 2}, Ee::at(7, 0)).ok);
  EXPECT_EQ(ex.state(), t.states[t.initial_state]);  // unchanged
  ContinuousObs o;
  EXPECT_FALSE(ex.observe_continuous(o).ok);
}

// ---- γ on continuous observations

ContinuousObs obs_at(std::array<double, 3> a, std::array<double, 3> b, std::vector<double> q) {
  ContinuousObs o;
  o.objects = {{a, {0, 0, 0, 1}}, {b, {0, 0, 0, 1}}};
  o.joints = std::move(q);
  return o;
}

TEST(Gamma, ObjectsByLocationTolerance) {
  const StrategyTable& t = game().t;
  ExecutiveOptions bare;  // the tolerances themselves, without hysteresis
  bare.position_hysteresis = 0;
  bare.angle_hysteresis = 0;
  Executive ex(t, bare);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  std::string err;
  // l0 = (0.5, 0, 0) tol 0.02; l1 = (0.5, 0.3, 0) tol 0.02
  auto v = ex.classify(obs_at({0.51, 0.0, 0.0}, {0.5, 0.319, 0.0}, {0, 0}), &err);
  ASSERT_TRUE(v) << err;
  EXPECT_EQ(v->loc, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(v->ee, Ee::home());
  v = ex.classify(obs_at({0.5, 0.021, 0.0}, {0.5, 0.3, 0.0205}, {0, 0}), &err);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->loc, (std::vector<std::uint32_t>{3, 3}));  // both just outside: ELSE
  // angle tolerance of l0 is 0.2 rad about z: 0.15 rad is in, 0.3 rad is out
  ContinuousObs o = obs_at({0.5, 0, 0}, {0, 0, 0}, {0, 0});
  o.objects[0].quat = {0, 0, std::sin(0.075), std::cos(0.075)};
  EXPECT_EQ(ex.classify(o, &err)->loc[0], 0u);
  o.objects[0].quat = {0, 0, std::sin(0.15), std::cos(0.15)};
  EXPECT_EQ(ex.classify(o, &err)->loc[0], 3u);
  // two objects within one location's tolerance: the nearer one is there
  v = ex.classify(obs_at({0.512, 0, 0}, {0.5, 0.001, 0}, {0, 0}), &err);  // 1.2 cm apart
  ASSERT_TRUE(v) << err;
  EXPECT_EQ(v->loc, (std::vector<std::uint32_t>{3, 0}));
}

TEST(Gamma, EndEffectorByNearestConfiguration) {
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  std::string err;
  const std::array<double, 3> l0{0.5, 0, 0}, l1{0.5, 0.3, 0}, els{0.2, -0.4, 0};
  // joint tolerance 0.05 (max norm); (1,0) = l0 top, (1,1) = l0 side, (0,1) = l1 top, (-1,0) = else top
  EXPECT_EQ(ex.classify(obs_at(l0, els, {0.04, -0.04}), &err)->ee, Ee::home());
  EXPECT_EQ(ex.classify(obs_at(l0, els, {0.07, 0}), &err)->ee, Ee::elsewhere());  // beyond tolerance + hysteresis
  EXPECT_EQ(ex.classify(obs_at(l0, els, {0.97, 0.02}), &err)->ee, Ee::at(0, 0));
  EXPECT_EQ(ex.classify(obs_at(l0, els, {1.0, 0.96}), &err)->ee, Ee::at(0, 1));
  EXPECT_EQ(ex.classify(obs_at(els, l0, {1.0, 0.96}), &err)->ee, Ee::at(1, 1));
  // pre-grasp at l1 but nothing there: the hand hovers there; with b there: AT(b, top)
  EXPECT_EQ(ex.classify(obs_at(l0, els, {0.0, 1.0}), &err)->ee, Ee::hover(1, 0));
  EXPECT_EQ(ex.classify(obs_at(l0, l1, {0.0, 1.0}), &err)->ee, Ee::at(1, 0));
  // the Else sample's pre-grasp with b near the sample (tolerance 0.03)
  EXPECT_EQ(ex.classify(obs_at(l0, {0.22, -0.41, 0}, {-1.0, 0.0}), &err)->ee, Ee::at(1, 0));
  // ... and with b too far from it: the hand hovers at an Else sample (location code L = 3)
  EXPECT_EQ(ex.classify(obs_at(l0, {0.25, -0.4, 0}, {-1.0, 0.0}), &err)->ee, Ee::hover(3, 0));
}

TEST(Gamma, HeldObject) {
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  std::string err;
  ContinuousObs o = obs_at({0.3, 0.1, 0.2}, {0.2, -0.4, 0}, {0.0, 1.01});
  o.held_object = 0;
  EXPECT_FALSE(ex.classify(o, &err));  // grasp unknown: not held before, no grab pending
  EXPECT_NE(err.find("grasp"), std::string::npos);
  o.held_grasp = 0;
  auto v = ex.classify(o, &err);
  ASSERT_TRUE(v) << err;
  EXPECT_EQ(v->loc, (std::vector<std::uint32_t>{4, 3}));  // HAND(top), ELSE
  EXPECT_EQ(v->ee, Ee::at_location(1));                     // pre-place of l1 with top
  o.held_grasp = 1;                                         // side: (0,1) is not its pre-place
  EXPECT_EQ(ex.classify(o, &err)->ee, Ee::elsewhere());
}

TEST(Gamma, ContinuousEpisodeFollowsTheStrategy) {
  // Play the strategy with continuous observations built from the table's own geometry.
  const StrategyTable& t = game().t;
  Executive ex(t);
  ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
  AbstractState truth = t.states[t.initial_state];
  auto pose_of = [&](std::uint32_t code) -> std::array<double, 3> {
    if (code < 3) return t.location_geom[code].xyz;
    return t.else_samples[0].xyz;
  };
  auto joints_of = [&](const AbstractState& v) -> std::vector<double> {
    int held = v.loc[0] > 3 ? 0 : v.loc[1] > 3 ? 1 : -1;
    switch (v.ee.kind) {
      case EeKind::Home: return t.home;
      case EeKind::At:
        for (const auto& c : t.grasp_configs)
          if (c.position == std::min(v.loc[v.ee.object], 3u) && c.grasp == v.ee.grasp) return c.q;
        break;
      case EeKind::Location:
        for (const auto& c : t.grasp_configs)
          if (c.position == v.ee.location && c.grasp == v.loc[static_cast<std::size_t>(held)] - 4) return c.q;
        break;
      case EeKind::Hover:
        for (const auto& c : t.grasp_configs)
          if (c.position == std::min(v.ee.location, 3u) && c.grasp == v.ee.grasp) return c.q;
        break;
      case EeKind::Else:
        if (held >= 0)  // picked from Else: at the sample's pre-grasp
          for (const auto& c : t.grasp_configs)
            if (c.position == 3 && c.grasp == v.loc[static_cast<std::size_t>(held)] - 4) return c.q;
        return {5.0, 5.0};  // far from every configuration
    }
    return {5, 5};
  };
  for (int stepn = 0; stepn < 20; ++stepn) {
    ContinuousObs o;
    for (std::uint32_t i = 0; i < 2; ++i) o.objects.push_back({pose_of(truth.loc[i] > 3 ? 3 : truth.loc[i]), {0, 0, 0, 1}});
    o.joints = joints_of(truth);
    o.held_object = truth.loc[0] > 3 ? 0 : truth.loc[1] > 3 ? 1 : -1;
    ObserveResult r = ex.observe_continuous(o);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(ex.state(), truth) << state_name(t, ex.state()) << " vs " << state_name(t, truth);
    Decision d = ex.next();
    if (d.status == DecisionStatus::Done) return;
    ASSERT_EQ(d.status, DecisionStatus::Ok) << d.reason;
    truth = *ex.apply(truth, d.action);
    if (!d.motion.empty()) {  // the witness starts at the joints and ends where the action leads
      EXPECT_LE(sample::Game::dist(d.motion.front(), o.joints), t.joint_tolerance);
      EXPECT_LE(sample::Game::dist(d.motion.back(), joints_of(truth)), t.joint_tolerance);
    }
  }
  FAIL() << "the task was not completed";
}

}  // namespace
}  // namespace rsc::rt

namespace rsc::rt {
namespace {

// Drives an executive along a route of the sample game (events from its start).
void drive(Executive& ex, const std::vector<sample::Event>& route) {
  AbstractState truth = ex.state();
  for (const auto& e : route) {
    if (e.human) {
      if (truth.ee.kind == EeKind::At && truth.ee.object == e.object) truth.ee = Ee::hover(truth.loc[e.object], truth.ee.grasp);
      truth.loc[e.object] = e.target;
    } else {
      (void)ex.next();
      truth = *ex.apply(truth, e.action);
    }
    ASSERT_TRUE(ex.observe_state(truth).ok);
  }
}

TEST(Executive, MissingRowFallsBackToNearestH) {
  const auto& g = game();
  // a node (s, q, h) with a route whose table also has a row at h + 1 for the same (s, q)
  for (const auto& [key, route] : g.route) {
    const auto [s, q, h] = key;
    const Row* lo = row_of(g.t, g.all[s], q, h);
    const Row* hi = row_of(g.t, g.all[s], q, h + 1);
    if (!lo || !hi || !g.route.count({s, q, h + 1})) continue;
    // remove the exact row: the executive must answer the h + 1 row, still guaranteed
    StrategyTable t = g.t;
    t.rows.erase(t.rows.begin() + (lo - g.t.rows.data()));
    Executive ex(t);
    ASSERT_TRUE(ex.observe_state(t.states[t.initial_state]).ok);  // next() needs an observation
    drive(ex, route);
    ASSERT_EQ(ex.human_moves(), t.human_moves - h);
    Decision d = ex.next();
    EXPECT_EQ(d.match, RowMatch::HigherH);
    EXPECT_EQ(d.status, DecisionStatus::Ok);
    EXPECT_TRUE(d.action == hi->action);
    EXPECT_EQ(d.value, hi->value);
    // keep only the lower row: answering it for h + 1 is not guaranteed
    StrategyTable t2 = g.t;
    t2.rows.erase(t2.rows.begin() + (hi - g.t.rows.data()));
    Executive ex2(t2);
    ASSERT_TRUE(ex2.observe_state(t2.states[t2.initial_state]).ok);  // next() needs an observation
    drive(ex2, g.route.at({s, q, h + 1}));
    Decision d2 = ex2.next();
    EXPECT_EQ(d2.match, RowMatch::LowerH);
    EXPECT_EQ(d2.status, DecisionStatus::NotGuaranteed);
    EXPECT_FALSE(d2.reason.empty());
    return;
  }
  FAIL() << "no node with rows at h and h + 1";
}

}  // namespace
}  // namespace rsc::rt
