// Algorithms 2 and 3 (paper Sec. IV-C) on a toy planar point robot, checked against
// independent geometry: analytic segment/disc and segment/box intersection, and a
// Bellman-Ford shortest path over the same roadmap with edges filtered analytically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "compiler/motion/roadmap.hpp"

namespace rsc::motion {
namespace {

struct Box {
  double x0, y0, x1, y1;
};
struct Disc {
  double x, y, r;
};

/// A point robot in [0,10]^2: static boxes; position p's obstacle is disc p.
struct ToyWorld {
  std::vector<Box> boxes;
  std::vector<Disc> discs;
};

bool in_box(const Box& b, double x, double y) { return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1; }

class ToyChecker : public SpaceChecker {
 public:
  explicit ToyChecker(const ToyWorld& w) : w_(w) {}
  bool valid(const Config& q) override {
    ++checks_;
    if (q[0] < 0 || q[0] > 10 || q[1] < 0 || q[1] > 10) return false;
    return std::none_of(w_.boxes.begin(), w_.boxes.end(), [&](const Box& b) { return in_box(b, q[0], q[1]); });
  }
  std::vector<std::uint32_t> colliding_positions(const Config& q, const std::vector<std::uint32_t>& cand) override {
    ++checks_;
    std::vector<std::uint32_t> out;
    for (std::uint32_t p : cand) {
      const Disc& d = w_.discs[p];
      if (std::hypot(q[0] - d.x, q[1] - d.y) <= d.r) out.push_back(p);
    }
    return out;
  }
  [[nodiscard]] std::size_t checks() const override { return checks_; }

 private:
  const ToyWorld& w_;
  std::size_t checks_ = 0;
};

MotionSpace toy_space(const ToyWorld& w) {
  MotionSpace s;
  s.lower = {0, 0};
  s.upper = {10, 10};
  s.num_positions = static_cast<std::uint32_t>(w.discs.size());
  s.make_checker = [&w]() -> std::unique_ptr<SpaceChecker> { return std::make_unique<ToyChecker>(w); };
  return s;
}

/// Distance from point (px, py) to segment a-b.
double seg_point_dist(const double* a, const double* b, double px, double py) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - a[0]) * dx + (py - a[1]) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(a[0] + t * dx - px, a[1] + t * dy - py);
}

/// Segment a-b meets the (closed) box: Liang-Barsky clipping.
bool seg_hits_box(const double* a, const double* b, const Box& bx) {
  double t0 = 0, t1 = 1;
  const double d[2] = {b[0] - a[0], b[1] - a[1]};
  const double lo[2] = {bx.x0, bx.y0}, hi[2] = {bx.x1, bx.y1};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
    } else {
      double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
  }
  return true;
}

/// Bellman-Ford over the roadmap's statically valid edges (all checked eagerly), keeping
/// only edges that the analytic test says avoid every disc in `blocked` (radius shrunk by
/// `shrink`).
double oracle_cost(const Roadmap& rm, const EdgeKnowledge& k, const ToyWorld& w, std::uint32_t from, std::uint32_t to,
                   const std::vector<char>& blocked, double shrink) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(rm.num_vertices(), inf);
  d[from] = 0;
  std::vector<char> usable(rm.edges.size(), 1);
  for (std::size_t e = 0; e < rm.edges.size(); ++e) usable[e] = k.coarse[e] == EdgeKnowledge::Valid ? 1 : 0;
  for (std::size_t e = 0; e < rm.edges.size(); ++e)
    for (std::size_t p = 0; p < w.discs.size(); ++p)
      if (blocked[p] && seg_point_dist(rm.state(rm.edges[e].u), rm.state(rm.edges[e].v), w.discs[p].x, w.discs[p].y) <=
                            w.discs[p].r - shrink)
        usable[e] = 0;
  for (std::size_t it = 0; it < rm.num_vertices(); ++it) {
    bool changed = false;
    for (std::size_t e = 0; e < rm.edges.size(); ++e) {
      if (!usable[e]) continue;
      const auto& ed = rm.edges[e];
      if (d[ed.u] + ed.cost < d[ed.v]) d[ed.v] = d[ed.u] + ed.cost, changed = true;
      if (d[ed.v] + ed.cost < d[ed.u]) d[ed.u] = d[ed.v] + ed.cost, changed = true;
    }
    if (!changed) break;
  }
  return d[to];
}

// A wall at x in [4.5, 5.5] with a short gap at y = 5 (covered by the disc of position 2)
// and a far gap at the top. Positions 0 and 1 are the start and goal; 3 lies off the way.
ToyWorld corridor() {
  ToyWorld w;
  w.boxes = {{4.5, 0.0, 5.5, 4.2}, {4.5, 5.8, 5.5, 9.0}};
  w.discs = {{1, 5, 0.5}, {9, 5, 0.5}, {5, 5, 1.0}, {2, 8.5, 0.5}};
  return w;
}

/// Every edge of the roadmap checked (eagerly, unlike the solver).
EdgeKnowledge check_all(const Roadmap& rm, const MotionSpace& space, double res) {
  EdgeKnowledge k(rm.edges.size());
  EdgeEvaluator eval(space, rm, res, res / 4, 2);
  std::vector<std::uint32_t> all(rm.edges.size());
  for (std::uint32_t e = 0; e < all.size(); ++e) all[e] = e;
  eval.coarse(all, k);
  eval.fine(all, k);
  return k;
}

PairParams pair_params(PlannerSpec::Algorithm alg, double res, int threads = 1) {
  PairParams pp;
  pp.algorithm = alg;
  pp.resolution = res;
  pp.recheck_resolution = res / 4;
  pp.threads = threads;
  return pp;
}

RoadmapParams params(std::size_t milestones, int threads = 1) {
  RoadmapParams p;
  p.milestones = milestones;
  p.neighbors = 10;
  p.seed = 7;
  p.resolution = 0.05;
  p.threads = threads;
  return p;
}

const std::vector<std::optional<Config>> kEnds = {Config{1, 5}, Config{9, 5}, Config{2, 2}, Config{8, 1}};

TEST(ToyRoadmap, EdgesAreValidAndBlockersMatchGeometry) {
  const ToyWorld w = corridor();
  const MotionSpace space = toy_space(w);
  const Roadmap rm = build_roadmap(space, kEnds, params(400));
  ASSERT_EQ(rm.num_vertices(), 400u);
  for (std::size_t e = 0; e < kEnds.size(); ++e) {
    ASSERT_NE(rm.endpoint_vertex[e], kNoVertex);
    EXPECT_EQ(rm.config(rm.endpoint_vertex[e]), *kEnds[e]);
  }
  EXPECT_GT(rm.edges.size(), 400u);
  const double res = 0.05;
  const EdgeKnowledge k = check_all(rm, space, res);
  std::size_t valid = 0, invalid = 0;
  for (std::size_t e = 0; e < rm.edges.size(); ++e) {
    const auto& ed = rm.edges[e];
    const double* a = rm.state(ed.u);
    const double* b = rm.state(ed.v);
    EXPECT_NEAR(ed.cost, std::hypot(a[0] - b[0], a[1] - b[1]), 1e-12);
    ASSERT_NE(k.coarse[e], EdgeKnowledge::Unknown);
    if (k.coarse[e] == EdgeKnowledge::Invalid) {
      ++invalid;
      // Invalid only if the segment really meets a wall.
      EXPECT_TRUE(std::any_of(w.boxes.begin(), w.boxes.end(), [&](const Box& bx) { return seg_hits_box(a, b, bx); }));
      continue;
    }
    ++valid;
    for (const Box& bx : w.boxes) {
      // The discrete check may only miss a corner clipped by less than one step.
      EXPECT_FALSE(seg_hits_box(a, b, {bx.x0 + res, bx.y0 + res, bx.x1 - res, bx.y1 - res}));
    }
    for (std::uint32_t p = 0; p < w.discs.size(); ++p) {
      const auto& bl = k.coarse_blockers[e];
      const bool listed = std::find(bl.begin(), bl.end(), p) != bl.end();
      const double dist = seg_point_dist(a, b, w.discs[p].x, w.discs[p].y);
      if (dist <= w.discs[p].r - res / 2) {
        EXPECT_TRUE(listed) << "edge passes through disc " << p;
      }
      if (dist > w.discs[p].r) {
        EXPECT_FALSE(listed) << "edge misses disc " << p;
      }
      // The fine check sees at least what the coarse one saw.
      if (listed && k.fine[e] == EdgeKnowledge::Valid) {
        EXPECT_TRUE(std::binary_search(k.fine_blockers[e].begin(), k.fine_blockers[e].end(), p));
      }
    }
  }
  EXPECT_GT(valid, 0u);
  EXPECT_GT(invalid, 0u);  // the walls cut some k-nearest edges
}

TEST(ToyCostmap, BlockedCorridorGivesConditionalRule) {
  const ToyWorld w = corridor();
  const MotionSpace space = toy_space(w);
  const Roadmap rm = build_roadmap(space, kEnds, params(600));
  CostMetric metric;
  const PairQuery q{0, 1, 0, 1};
  const PairResult r2 = solve_pairs(rm, metric, space, {q}, pair_params(PlannerSpec::Algorithm::StartGoal, 0.05))[0];
  const PairResult r3 = solve_pairs(rm, metric, space, {q}, pair_params(PlannerSpec::Algorithm::Recursive, 0.05))[0];
  ASSERT_EQ(r2.rules.size(), 1u);
  EXPECT_TRUE(r2.rules[0].cond.empty());
  // Algorithm 2 must take the far gap: longer than going over the wall's top end.
  EXPECT_GT(r2.rules[0].cost, 2 * std::hypot(4.0, 4.0));
  // Algorithm 3: the cheap rule through the short gap needs position 2 free.
  const auto cheap = std::find_if(r3.rules.begin(), r3.rules.end(),
                                  [](const FoundRule& r) { return r.cond == std::vector<std::uint32_t>{2}; });
  ASSERT_NE(cheap, r3.rules.end());
  EXPECT_LT(cheap->cost, r2.rules[0].cost - 2.0);
  EXPECT_GE(cheap->cost, 8.0 - 1e-9);  // straight line from (1,5) to (9,5)
  EXPECT_LT(cheap->cost, 8.0 * 1.25);
  // ... and its unconditional rule is Algorithm 2's (position 3 is off every good path).
  const auto uncond = std::find_if(r3.rules.begin(), r3.rules.end(), [](const FoundRule& r) { return r.cond.empty(); });
  ASSERT_NE(uncond, r3.rules.end());
  EXPECT_NEAR(uncond->cost, r2.rules[0].cost, 1e-9);
  EXPECT_EQ(r3.dropped, 0u);
}

/// Random disc worlds: Alg. 3 never costs more than Alg. 2, costs match the oracle, every
/// witness is collision-free under its condition, and no kept rule dominates another.
TEST(ToyCostmap, RandomWorldsAgainstOracle) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ToyWorld w;
    w.boxes = {{3.0, 2.0, 3.6, 8.0}, {6.4, 2.0, 7.0, 8.0}};
    // Deterministic pseudo-random discs (a fixed LCG, independent of OMPL).
    std::uint64_t s = seed * 2654435761u + 12345;
    auto rnd = [&s] {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    std::vector<std::optional<Config>> ends;
    for (int p = 0; p < 6; ++p) {
      Disc d{0.5 + 9 * rnd(), 0.5 + 9 * rnd(), 0.4 + 0.6 * rnd()};
      w.discs.push_back(d);
      Config c{d.x, d.y};
      ToyChecker probe(w);
      ends.push_back(probe.valid(c) ? std::optional<Config>(c) : std::nullopt);
    }
    const MotionSpace space = toy_space(w);
    RoadmapParams rp = params(500);
    rp.seed = seed;
    const Roadmap rm = build_roadmap(space, ends, rp);
    const EdgeKnowledge known = check_all(rm, space, rp.resolution);
    CostMetric metric;
    std::vector<PairQuery> qs;
    for (std::uint32_t a = 0; a < ends.size(); ++a)
      for (std::uint32_t b = a + 1; b < ends.size(); ++b)
        if (ends[a] && ends[b]) qs.push_back({a, b, static_cast<int>(a), static_cast<int>(b)});
    const auto all2 = solve_pairs(rm, metric, space, qs, pair_params(PlannerSpec::Algorithm::StartGoal, rp.resolution));
    const auto all3 = solve_pairs(rm, metric, space, qs, pair_params(PlannerSpec::Algorithm::Recursive, rp.resolution));
    for (std::size_t qi = 0; qi < qs.size(); ++qi) {
      {
        const std::uint32_t a = qs[qi].a, b = qs[qi].b;
        const PairResult& r2 = all2[qi];
        const PairResult& r3 = all3[qi];
        std::vector<char> all(w.discs.size(), 1);
        all[a] = all[b] = 0;
        const double hi = oracle_cost(rm, known, w, rm.endpoint_vertex[a], rm.endpoint_vertex[b], all, 0.0);
        const double lo = oracle_cost(rm, known, w, rm.endpoint_vertex[a], rm.endpoint_vertex[b], all, rp.resolution / 2);
        if (r2.rules.empty()) {
          EXPECT_TRUE(std::isinf(lo) || r2.dropped > 0) << "Alg. 2 found nothing, the oracle did";
        } else {
          EXPECT_LE(r2.rules[0].cost, hi + 1e-9);
          EXPECT_GE(r2.rules[0].cost, lo - 1e-9);
          EXPECT_GE(r2.rules[0].cost, metric(ends[a]->data(), ends[b]->data(), 2) - 1e-9);
          ASSERT_FALSE(r3.rules.empty());
          EXPECT_LE(r3.rules.front().cost, r2.rules[0].cost + 1e-12);
        }
        // Alg. 3's unconstrained best path is the plain shortest path of the roadmap.
        if (!r3.rules.empty()) {
          std::vector<char> none(w.discs.size(), 0);
          EXPECT_NEAR(r3.rules.front().cost,
                      oracle_cost(rm, known, w, rm.endpoint_vertex[a], rm.endpoint_vertex[b], none, 0.0), 1e-9);
        }
        for (const PairResult* res : {&r2, &r3})
          for (const FoundRule& rule : res->rules) {
            EXPECT_TRUE(std::is_sorted(rule.cond.begin(), rule.cond.end()));
            EXPECT_EQ(std::count(rule.cond.begin(), rule.cond.end(), a), 0);
            EXPECT_EQ(std::count(rule.cond.begin(), rule.cond.end(), b), 0);
            ASSERT_GE(rule.path.size(), 2u);
            EXPECT_EQ(rule.path.front(), *ends[a]);
            EXPECT_EQ(rule.path.back(), *ends[b]);
            double len = 0;
            for (std::size_t k = 1; k < rule.path.size(); ++k) {
              const double* p0 = rule.path[k - 1].data();
              const double* p1 = rule.path[k].data();
              len += std::hypot(p1[0] - p0[0], p1[1] - p0[1]);
              // Analytic re-check: clear of every obstacle outside the condition (discs
              // shrunk by the re-check step's half-width) and of the boxes.
              for (std::uint32_t p = 0; p < w.discs.size(); ++p) {
                if (p == a || p == b || std::count(rule.cond.begin(), rule.cond.end(), p)) continue;
                EXPECT_GT(seg_point_dist(p0, p1, w.discs[p].x, w.discs[p].y), w.discs[p].r - rp.resolution / 8);
              }
              for (const Box& bx : w.boxes) EXPECT_FALSE(seg_hits_box(p0, p1, {bx.x0 + 0.05, bx.y0 + 0.05, bx.x1 - 0.05, bx.y1 - 0.05}));
            }
            EXPECT_NEAR(len, rule.cost, 1e-9);
          }
        for (std::size_t i = 0; i < r3.rules.size(); ++i)
          for (std::size_t j = 0; j < r3.rules.size(); ++j) {
            if (i == j) continue;
            const auto& x = r3.rules[i];
            const auto& y = r3.rules[j];
            const bool sub = std::includes(y.cond.begin(), y.cond.end(), x.cond.begin(), x.cond.end());
            EXPECT_FALSE(sub && x.cost <= y.cost) << "rule " << j << " is dominated by rule " << i;
          }
      }
    }
  }
}

TEST(ToyCostmap, IdenticalForAnyThreadCount) {
  const ToyWorld w = corridor();
  const MotionSpace space = toy_space(w);
  const Roadmap r1 = build_roadmap(space, kEnds, params(300, 1));
  const Roadmap r2 = build_roadmap(space, kEnds, params(300, 2));
  const Roadmap r3 = build_roadmap(space, kEnds, params(300, 3));
  EXPECT_EQ(r1.states, r2.states);
  EXPECT_EQ(r1.states, r3.states);
  ASSERT_EQ(r1.edges.size(), r2.edges.size());
  ASSERT_EQ(r1.edges.size(), r3.edges.size());
  for (std::size_t e = 0; e < r1.edges.size(); ++e) {
    EXPECT_EQ(r1.edges[e].u, r2.edges[e].u);
    EXPECT_EQ(r1.edges[e].v, r3.edges[e].v);
  }
  std::vector<PairQuery> qs;
  for (std::uint32_t a = 0; a < 4; ++a)
    for (std::uint32_t b = a + 1; b < 4; ++b) qs.push_back({a, b, a < 2 ? static_cast<int>(a) : -1, b < 2 ? static_cast<int>(b) : -1});
  CostMetric metric;
  const auto s1 = solve_pairs(r1, metric, space, qs, pair_params(PlannerSpec::Algorithm::Recursive, 0.05, 1));
  const auto s2 = solve_pairs(r1, metric, space, qs, pair_params(PlannerSpec::Algorithm::Recursive, 0.05, 2));
  ASSERT_EQ(s1.size(), s2.size());
  for (std::size_t i = 0; i < s1.size(); ++i) {
    ASSERT_EQ(s1[i].rules.size(), s2[i].rules.size());
    for (std::size_t k = 0; k < s1[i].rules.size(); ++k) {
      EXPECT_EQ(s1[i].rules[k].cond, s2[i].rules[k].cond);
      EXPECT_EQ(s1[i].rules[k].cost, s2[i].rules[k].cost);
      EXPECT_EQ(s1[i].rules[k].path, s2[i].rules[k].path);
    }
  }
  // A different seed gives a different roadmap (the seed is really used).
  RoadmapParams other = params(300, 1);
  other.seed = 8;
  EXPECT_NE(build_roadmap(space, kEnds, other).states, r1.states);
}

TEST(ToyCostmap, MetricsAndWeights) {
  CostMetric m;
  const double a[3] = {0, 0, 0}, b[3] = {3, -4, 1};
  m.metric = CostSpec::Metric::L2;
  EXPECT_NEAR(m(a, b, 3), std::sqrt(26.0), 1e-12);
  m.metric = CostSpec::Metric::L1;
  EXPECT_NEAR(m(a, b, 3), 8.0, 1e-12);
  m.metric = CostSpec::Metric::Max;
  EXPECT_NEAR(m(a, b, 3), 4.0, 1e-12);
  m.weights = {2, 0.5, 1};
  m.per_radian = 3;
  EXPECT_NEAR(m(a, b, 3), 3 * 6.0, 1e-12);
}

TEST(ToyCostmap, InvalidEndpointIsLeftOut) {
  const ToyWorld w = corridor();
  // (5, 2) is inside the lower wall.
  const std::vector<std::optional<Config>> ends = {Config{1, 5}, Config{5, 2}, std::nullopt};
  const Roadmap rm = build_roadmap(toy_space(w), ends, params(200));
  EXPECT_NE(rm.endpoint_vertex[0], kNoVertex);
  EXPECT_EQ(rm.endpoint_vertex[1], kNoVertex);
  EXPECT_EQ(rm.endpoint_vertex[2], kNoVertex);
  const PairResult r =
      solve_pairs(rm, CostMetric{}, toy_space(w), {{0, 1, 0, 1}}, pair_params(PlannerSpec::Algorithm::Recursive, 0.05))[0];
  EXPECT_TRUE(r.rules.empty());
}

}  // namespace
}  // namespace rsc::motion
