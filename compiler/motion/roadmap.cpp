// Roadmaps (PRM over OMPL) and conditional best paths (paper Sec. IV-C, Algorithms 2, 3).
#include "compiler/motion/roadmap.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <queue>
#include <set>
#include <thread>
#include <tuple>
#include <utility>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace rsc::motion {

namespace ob = ompl::base;

namespace {

/// OMPL prints through its own handler; a library must not (RULES), and the global seed
/// is set once before any RNG exists (every RNG used here is seeded locally anyway).
void init_ompl(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::noOutputHandler();
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
  });
}

/// RealVectorStateSampler whose generator is seeded explicitly (not from OMPL's global
/// seed sequence, whose order depends on which thread made which RNG first).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

std::uint_fast32_t seed32(std::uint64_t seed) {
  // splitmix64 finaliser, folded to 32 bits; never 0 (OMPL treats 0 specially nowhere, but
  // keep it non-trivial).
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  const auto s = static_cast<std::uint_fast32_t>((z ^ (z >> 32)) & 0xFFFFFFFFu);
  return s == 0 ? 1 : s;
}

/// Joint space whose distance is the largest joint difference, so that OMPL's discrete
/// motion validator steps at most `resolution` rad in every joint (the planner
/// resolution's meaning, and World::motion_valid's).
class JointSpace : public ob::RealVectorStateSpace {
 public:
  explicit JointSpace(unsigned dim) : ob::RealVectorStateSpace(dim) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    const auto* x = a->as<StateType>()->values;
    const auto* y = b->as<StateType>()->values;
    double d = 0;
    for (unsigned j = 0; j < dimension_; ++j) d = std::max(d, std::abs(x[j] - y[j]));
    return d;
  }
  double getMaximumExtent() const override {
    double e = 0;
    for (unsigned j = 0; j < dimension_; ++j) e = std::max(e, bounds_.high[j] - bounds_.low[j]);
    return e;
  }
};

std::shared_ptr<JointSpace> make_space(const MotionSpace& space, double resolution) {
  auto ss = std::make_shared<JointSpace>(space.dof());
  ob::RealVectorBounds bounds(space.dof());
  for (std::uint32_t j = 0; j < space.dof(); ++j) {
    bounds.setLow(j, space.lower[j]);
    bounds.setHigh(j, space.upper[j]);
  }
  ss->setBounds(bounds);
  ss->setup();
  const double extent = ss->getMaximumExtent();
  // Longest valid segment = fraction * extent = resolution (in the max-norm).
  ss->setLongestValidSegmentFraction(extent > 0 ? std::min(1.0, resolution / extent) : 1.0);
  ss->setup();
  return ss;
}

/// One worker's OMPL context: its own checker behind its own SpaceInformation.
struct Worker {
  std::unique_ptr<SpaceChecker> checker;
  ob::SpaceInformationPtr si;
  ob::State* sa = nullptr;
  ob::State* sb = nullptr;
  Config buf;
  Worker() = default;
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  Worker(Worker&&) = default;
  Worker& operator=(Worker&&) = default;
  ~Worker() {
    if (si && sa) si->freeState(sa);
    if (si && sb) si->freeState(sb);
  }
};

Worker make_worker(const MotionSpace& space, double resolution) {
  Worker w;
  w.checker = space.make_checker();
  auto ss = make_space(space, resolution);
  w.si = std::make_shared<ob::SpaceInformation>(ss);
  SpaceChecker* checker = w.checker.get();
  const std::uint32_t dof = space.dof();
  auto buf = std::make_shared<Config>(dof);
  w.si->setStateValidityChecker([checker, dof, buf](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    std::copy(v, v + dof, buf->begin());
    return checker->valid(*buf);
  });
  w.si->setStateValidityCheckingResolution(ss->getLongestValidSegmentFraction());
  w.si->setup();
  w.sa = w.si->allocState();
  w.sb = w.si->allocState();
  w.buf.assign(dof, 0.0);
  return w;
}

double max_norm(const double* a, const double* b, std::uint32_t dof) {
  double d = 0;
  for (std::uint32_t j = 0; j < dof; ++j) d = std::max(d, std::abs(a[j] - b[j]));
  return d;
}

void interpolate(const double* a, const double* b, std::uint32_t dof, double t, Config& out) {
  out.resize(dof);
  for (std::uint32_t j = 0; j < dof; ++j) out[j] = a[j] + (b[j] - a[j]) * t;
}

std::size_t steps_for(double dist, double step) {
  if (!(step > 0)) return 1;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(dist / step - 1e-12)));
}

/// What an edge collides with: positions (ascending) and, for each, the objects whose shape
/// standing there collides.
struct Hits {
  std::vector<std::uint32_t> positions;
  std::vector<std::uint64_t> masks;
};

/// The positions (ascending) whose obstacles collide at some state a + (b-a) i/n, i = 0..n,
/// with n such that joint steps are at most `step`, each with the objects that collide there.
/// If `require_valid`, returns nullopt as soon as a state is statically invalid.
std::optional<Hits> sweep(SpaceChecker& checker, const double* a, const double* b, std::uint32_t dof,
                          std::uint32_t num_positions, double step, bool require_valid, Config& q) {
  const std::size_t n = steps_for(max_norm(a, b, dof), step);
  std::vector<std::uint64_t> found(num_positions, 0), all(num_positions, 0);
  std::vector<std::uint32_t> rest(num_positions);
  for (std::uint32_t p = 0; p < num_positions; ++p) {
    rest[p] = p;
    all[p] = checker.position_objects(p);
  }
  for (std::size_t i = 0; i <= n; ++i) {
    interpolate(a, b, dof, static_cast<double>(i) / static_cast<double>(n), q);
    if (require_valid && !checker.valid(q)) return std::nullopt;
    if (rest.empty()) continue;
    const auto hit = checker.colliding_positions(q, rest);
    if (hit.empty()) continue;
    bool complete = false;
    for (std::uint32_t p : hit) {
      found[p] |= checker.colliding_objects(q, p);
      if (found[p] == 0) found[p] = all[p];  // a checker that cannot tell objects apart
      complete = complete || (found[p] & all[p]) == all[p];
    }
    if (complete) {
      std::vector<std::uint32_t> left;
      for (std::uint32_t p : rest)
        if ((found[p] & all[p]) != all[p]) left.push_back(p);
      rest = std::move(left);
    }
  }
  Hits out;
  for (std::uint32_t p = 0; p < num_positions; ++p)
    if (found[p] != 0) {
      out.positions.push_back(p);
      out.masks.push_back(found[p]);
    }
  return out;
}

}  // namespace

double CostMetric::operator()(const double* a, const double* b, std::uint32_t dof) const {
  double acc = 0;
  for (std::uint32_t j = 0; j < dof; ++j) {
    const double w = j < weights.size() ? weights[j] : 1.0;
    const double d = w * std::abs(a[j] - b[j]);
    switch (metric) {
      case CostSpec::Metric::L2: acc += d * d; break;
      case CostSpec::Metric::L1: acc += d; break;
      case CostSpec::Metric::Max: acc = std::max(acc, d); break;
    }
  }
  switch (metric) {
    case CostSpec::Metric::L2: return per_radian * std::sqrt(acc);
    case CostSpec::Metric::L1: return per_radian * acc;
    case CostSpec::Metric::Max: return per_radian * acc;
  }
  return per_radian * acc;
}

CostMetric CostMetric::from(const CostSpec& costs) {
  CostMetric m;
  m.per_radian = costs.per_radian;
  m.metric = costs.metric;
  m.weights = costs.joint_weights;
  return m;
}

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

void parallel_for(std::size_t n, int threads, const std::function<void(int, std::size_t)>& fn,
                  const ProgressFn& progress) {
  if (n == 0) return;
  const int nt = std::max(1, std::min<int>(threads, static_cast<int>(std::min<std::size_t>(n, 1u << 20))));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mu;
  std::condition_variable cv;
  int running = nt;
  auto body = [&](int worker) {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || failed.load()) break;
      try {
        fn(worker, i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
      done.fetch_add(1);
    }
    std::lock_guard<std::mutex> lock(mu);
    --running;
    cv.notify_all();
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) pool.emplace_back(body, t);
  {
    std::unique_lock<std::mutex> lock(mu);
    while (running > 0) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      if (progress) {
        const std::size_t d = std::min(done.load(), n);
        lock.unlock();
        progress(d, n);
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

void rebuild_adjacency(Roadmap& rm) {
  const std::size_t n = rm.num_vertices();
  rm.adj_begin.assign(n + 1, 0);
  for (const auto& ed : rm.edges) {
    ++rm.adj_begin[ed.u + 1];
    ++rm.adj_begin[ed.v + 1];
  }
  for (std::size_t v = 0; v < n; ++v) rm.adj_begin[v + 1] += rm.adj_begin[v];
  rm.adj.assign(rm.adj_begin[n], 0);
  std::vector<std::uint32_t> fill(rm.adj_begin.begin(), rm.adj_begin.end() - 1);
  for (std::uint32_t e = 0; e < rm.edges.size(); ++e) {
    rm.adj[fill[rm.edges[e].u]++] = e;
    rm.adj[fill[rm.edges[e].v]++] = e;
  }
}

Roadmap build_roadmap(const MotionSpace& space, const std::vector<std::optional<Config>>& endpoints,
                      const RoadmapParams& params) {
  init_ompl(params.seed);
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint32_t dof = space.dof();
  const int threads = resolve_threads(params.threads);
  Roadmap rm;
  rm.dof = dof;
  rm.endpoint_vertex.assign(endpoints.size(), kNoVertex);

  std::vector<std::unique_ptr<SpaceChecker>> checkers;
  for (int t = 0; t < threads; ++t) checkers.push_back(space.make_checker());
  std::vector<Config> bufs(static_cast<std::size_t>(threads), Config(dof));

  const std::size_t target = std::max<std::size_t>(params.milestones, 1);
  auto report = [&](std::size_t done) {
    if (params.progress) params.progress(std::min(done, target), target);
  };

  // 1. Endpoints (home, pre-grasp configurations) that are valid in this roadmap.
  {
    std::vector<char> ok(endpoints.size(), 0);
    parallel_for(endpoints.size(), threads, [&](int w, std::size_t i) {
      const auto& e = endpoints[i];
      if (!e || e->size() != dof) return;
      bool inside = true;
      for (std::uint32_t j = 0; j < dof; ++j) inside = inside && (*e)[j] >= space.lower[j] && (*e)[j] <= space.upper[j];
      ok[i] = inside && checkers[static_cast<std::size_t>(w)]->valid(*e) ? 1 : 0;
    });
    for (std::size_t i = 0; i < endpoints.size(); ++i) {
      if (!ok[i]) continue;
      rm.endpoint_vertex[i] = static_cast<std::uint32_t>(rm.states.size() / dof);
      rm.states.insert(rm.states.end(), endpoints[i]->begin(), endpoints[i]->end());
    }
  }
  const std::size_t num_endpoint_vertices = rm.states.size() / dof;

  // 2. Seeded uniform samples (OMPL's sampler), validity-checked in parallel batches and
  //    kept in sample order.
  {
    auto ss = make_space(space, params.resolution);
    SeededSampler sampler(ss.get(), seed32(params.seed));
    ob::State* st = ss->allocState();
    std::size_t tries = 0;
    const std::size_t max_tries = params.max_attempts > 0
                                      ? params.max_attempts
                                      : limits::kSampleAttemptsPerMilestone * target + limits::kSampleAttemptsBase;
    bool hopeless = false;
    while (rm.states.size() / dof < target && tries < max_tries && !hopeless) {
      const std::size_t need = target - rm.states.size() / dof;
      const std::size_t batch = std::max<std::size_t>(64, need + need / 2);
      std::vector<double> cand(batch * dof);
      for (std::size_t b = 0; b < batch; ++b) {
        sampler.sampleUniform(st);
        const auto* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
        std::copy(v, v + dof, cand.begin() + static_cast<std::ptrdiff_t>(b * dof));
      }
      tries += batch;
      std::vector<char> ok(batch, 0);
      parallel_for(batch, threads, [&](int w, std::size_t b) {
        Config& q = bufs[static_cast<std::size_t>(w)];
        q.assign(cand.begin() + static_cast<std::ptrdiff_t>(b * dof), cand.begin() + static_cast<std::ptrdiff_t>((b + 1) * dof));
        ok[b] = checkers[static_cast<std::size_t>(w)]->valid(q) ? 1 : 0;
      });
      for (std::size_t b = 0; b < batch && rm.states.size() / dof < target; ++b)
        if (ok[b])
          rm.states.insert(rm.states.end(), cand.begin() + static_cast<std::ptrdiff_t>(b * dof),
                           cand.begin() + static_cast<std::ptrdiff_t>((b + 1) * dof));
      report(rm.states.size() / dof);
      // Early, deterministic give-up: at the acceptance rate seen so far the remaining
      // milestones would need more than twice the attempts left (none accepted: never).
      const std::size_t have = rm.states.size() / dof;
      if (have < target && tries >= limits::kSampleAttemptsBase) {
        const std::size_t kept = have - num_endpoint_vertices;
        const double need_more = kept == 0 ? std::numeric_limits<double>::infinity()
                                           : static_cast<double>(target - have) * static_cast<double>(tries) /
                                                 static_cast<double>(kept);
        hopeless = static_cast<double>(tries) + need_more > 2.0 * static_cast<double>(max_tries);
      }
    }
    ss->freeState(st);
    rm.attempts = tries;
    rm.max_attempts = max_tries;
  }
  rm.target = target;
  rm.short_of_target = rm.states.size() / dof < target;
  const std::size_t n = rm.states.size() / dof;

  // 3. k-nearest candidate edges (OMPL nearest neighbours, by the cost metric), as (u < v).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cand;
  {
    ompl::NearestNeighborsLinear<std::uint32_t> nn;
    nn.setDistanceFunction([&](const std::uint32_t& a, const std::uint32_t& b) {
      return params.metric(rm.state(a), rm.state(b), dof);
    });
    for (std::uint32_t v = 0; v < n; ++v) nn.add(v);
    std::vector<std::vector<std::uint32_t>> nbh(n);
    const std::size_t k = static_cast<std::size_t>(std::max(1, params.neighbors));
    parallel_for(n, threads, [&](int, std::size_t v) {
      const std::size_t kk = (v < num_endpoint_vertices ? 2 * k : k) + 1;
      nn.nearestK(static_cast<std::uint32_t>(v), kk, nbh[v]);
    });
    for (std::uint32_t v = 0; v < n; ++v)
      for (std::uint32_t u : nbh[v])
        if (u != v) cand.emplace_back(std::min(u, v), std::max(u, v));
    // Endpoints are also joined to each other: the straight motion between two endpoints is
    // the cheapest possible one, and checking it lazily costs nothing unless it is used.
    for (std::uint32_t u = 0; u < num_endpoint_vertices; ++u)
      for (std::uint32_t v = u + 1; v < num_endpoint_vertices; ++v) cand.emplace_back(u, v);
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  }
  for (const auto& [u, v] : cand) rm.edges.push_back({u, v, params.metric(rm.state(u), rm.state(v), dof)});

  // 4. Adjacency (CSR, edges of a vertex in edge-id order).
  rebuild_adjacency(rm);
  for (const auto& c : checkers) rm.collision_checks += c->checks();
  rm.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(target);
  return rm;
}

struct EdgeEvaluator::Impl {
  const Roadmap* rm = nullptr;
  std::uint32_t num_positions = 0;
  double resolution = 0.01, fine_resolution = 0.0025;
  int threads = 1;
  std::vector<Worker> workers;
};

EdgeEvaluator::EdgeEvaluator(const MotionSpace& space, const Roadmap& rm, double resolution, double fine_resolution,
                             int threads)
    : impl_(std::make_unique<Impl>()) {
  init_ompl(1);
  impl_->rm = &rm;
  impl_->num_positions = space.num_positions;
  impl_->resolution = resolution;
  impl_->fine_resolution = fine_resolution;
  impl_->threads = resolve_threads(threads);
  for (int t = 0; t < impl_->threads; ++t) impl_->workers.push_back(make_worker(space, resolution));
}

EdgeEvaluator::~EdgeEvaluator() = default;

int EdgeEvaluator::threads() const { return impl_->threads; }

std::size_t EdgeEvaluator::checks() const {
  std::size_t c = 0;
  for (const auto& w : impl_->workers) c += w.checker->checks();
  return c;
}

void EdgeEvaluator::coarse(const std::vector<std::uint32_t>& edges, EdgeKnowledge& k) {
  const Roadmap& rm = *impl_->rm;
  const std::uint32_t dof = rm.dof;
  parallel_for(edges.size(), impl_->threads, [&](int w, std::size_t i) {
    const std::uint32_t e = edges[i];
    if (k.coarse[e] != EdgeKnowledge::Unknown) return;
    Worker& wk = impl_->workers[static_cast<std::size_t>(w)];
    const double* a = rm.state(rm.edges[e].u);
    const double* b = rm.state(rm.edges[e].v);
    std::copy(a, a + dof, wk.sa->as<ob::RealVectorStateSpace::StateType>()->values);
    std::copy(b, b + dof, wk.sb->as<ob::RealVectorStateSpace::StateType>()->values);
    if (!wk.si->checkMotion(wk.sa, wk.sb)) {
      k.coarse[e] = EdgeKnowledge::Invalid;
      return;
    }
    Hits hits = *sweep(*wk.checker, a, b, dof, impl_->num_positions, impl_->resolution, false, wk.buf);
    k.coarse_blockers[e] = std::move(hits.positions);
    k.coarse_masks[e] = std::move(hits.masks);
    k.coarse[e] = EdgeKnowledge::Valid;
  });
  for (std::uint32_t e : edges) {
    ++k.coarse_checked;
    k.coarse_valid += k.coarse[e] == EdgeKnowledge::Valid ? 1 : 0;
  }
}

void EdgeEvaluator::fine(const std::vector<std::uint32_t>& edges, EdgeKnowledge& k) {
  const Roadmap& rm = *impl_->rm;
  parallel_for(edges.size(), impl_->threads, [&](int w, std::size_t i) {
    const std::uint32_t e = edges[i];
    if (k.fine[e] != EdgeKnowledge::Unknown) return;
    Worker& wk = impl_->workers[static_cast<std::size_t>(w)];
    auto hit = sweep(*wk.checker, rm.state(rm.edges[e].u), rm.state(rm.edges[e].v), rm.dof, impl_->num_positions,
                     impl_->fine_resolution, true, wk.buf);
    if (!hit) {
      k.fine[e] = EdgeKnowledge::Invalid;
      return;
    }
    k.fine_blockers[e] = std::move(hit->positions);
    k.fine_masks[e] = std::move(hit->masks);
    k.fine[e] = EdgeKnowledge::Valid;
  });
  k.fine_checked += edges.size();
}

std::optional<Path> best_path(const Roadmap& rm, const EdgeKnowledge& k, const CostMetric& metric,
                              std::uint32_t from, std::uint32_t to, const std::vector<char>& blocked) {
  std::vector<std::uint64_t> masks(blocked.size(), 0);
  for (std::size_t p = 0; p < blocked.size(); ++p) masks[p] = blocked[p] ? ~std::uint64_t{0} : 0;
  return best_path_masked(rm, k, metric, from, to, masks);
}

std::optional<Path> best_path_masked(const Roadmap& rm, const EdgeKnowledge& k, const CostMetric& metric,
                                     std::uint32_t from, std::uint32_t to, const std::vector<std::uint64_t>& blocked) {
  const std::size_t n = rm.num_vertices();
  if (from >= n || to >= n) return std::nullopt;
  if (from == to) return Path{{from}, {}, 0.0};
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n, inf);
  std::vector<std::uint32_t> parent_edge(n, kNoVertex);
  std::vector<char> closed(n, 0);
  using Item = std::tuple<double, double, std::uint32_t>;  // f, g, vertex (smallest first)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const double* goal = rm.state(to);
  g[from] = 0;
  open.emplace(metric(rm.state(from), goal, rm.dof), 0.0, from);
  while (!open.empty()) {
    const Item top = open.top();
    open.pop();
    const double gv = std::get<1>(top);
    const std::uint32_t v = std::get<2>(top);
    if (closed[v] || gv > g[v]) continue;
    closed[v] = 1;
    if (v == to) break;
    for (std::uint32_t a = rm.adj_begin[v]; a < rm.adj_begin[v + 1]; ++a) {
      const std::uint32_t e = rm.adj[a];
      const auto& ed = rm.edges[e];
      const std::uint32_t u = ed.u == v ? ed.v : ed.u;
      if (closed[u] || k.coarse[e] == EdgeKnowledge::Invalid) continue;
      bool free = true;
      if (k.coarse[e] == EdgeKnowledge::Valid) {
        const auto& bp = k.coarse_blockers[e];
        const auto& bm = k.coarse_masks[e];
        for (std::size_t j = 0; j < bp.size(); ++j)
          if ((blocked[bp[j]] & (j < bm.size() ? bm[j] : ~std::uint64_t{0})) != 0) {
            free = false;
            break;
          }
      }
      if (!free) continue;
      const double ng = gv + ed.cost;
      if (ng < g[u]) {
        g[u] = ng;
        parent_edge[u] = e;
        open.emplace(ng + metric(rm.state(u), goal, rm.dof), ng, u);
      }
    }
  }
  if (!closed[to]) return std::nullopt;
  Path p;
  p.cost = g[to];
  for (std::uint32_t v = to; v != from;) {
    const std::uint32_t e = parent_edge[v];
    p.vertices.push_back(v);
    p.edges.push_back(e);
    v = rm.edges[e].u == v ? rm.edges[e].v : rm.edges[e].u;
  }
  p.vertices.push_back(from);
  std::reverse(p.vertices.begin(), p.vertices.end());
  std::reverse(p.edges.begin(), p.edges.end());
  return p;
}

bool path_valid(SpaceChecker& checker, const std::vector<Config>& path,
                const std::vector<std::uint32_t>& obstacles, double step) {
  if (path.empty()) return false;
  Config q;
  auto ok = [&](const Config& c) {
    if (!checker.valid(c)) return false;
    return obstacles.empty() || checker.colliding_positions(c, obstacles).empty();
  };
  if (!ok(path.front())) return false;
  for (std::size_t s = 1; s < path.size(); ++s) {
    const auto dof = static_cast<std::uint32_t>(path[s].size());
    const std::size_t steps = steps_for(max_norm(path[s - 1].data(), path[s].data(), dof), step);
    for (std::size_t i = 1; i <= steps; ++i) {
      interpolate(path[s - 1].data(), path[s].data(), dof, static_cast<double>(i) / static_cast<double>(steps), q);
      if (!ok(q)) return false;
    }
  }
  return true;
}

namespace {

struct Candidate {
  std::vector<std::uint32_t> cond;
  Path path;
};

bool subset(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

/// The search state of one start-goal pair (Alg. 2, or Alg. 3's recursion as a stack).
struct PairTask {
  PairQuery q;
  std::uint32_t va = kNoVertex, vb = kNoVertex;
  std::vector<std::vector<std::uint32_t>> stack;
  std::set<std::vector<std::uint32_t>> explored;
  std::optional<std::vector<std::uint32_t>> current;  ///< obstacle set being searched
  std::vector<Candidate> found;
  std::vector<std::uint32_t> request;  ///< unchecked edges the current search needs
  std::size_t searches = 0;
  bool truncated = false;
  bool done = false;
  /// A position of one of the pair's ends: never part of a rule's condition.
  [[nodiscard]] bool is_end(std::uint32_t p) const {
    return static_cast<int>(p) == q.pos_a || static_cast<int>(p) == q.pos_b;
  }
  /// The objects placed as obstacles at an end position (PairQuery::mask_a / mask_b); an
  /// object must be clear of both ends to stand there when both ends share the position.
  [[nodiscard]] std::uint64_t end_mask(std::uint32_t p) const {
    std::uint64_t m = ~std::uint64_t{0};
    if (static_cast<int>(p) == q.pos_a) m &= q.mask_a;
    if (static_cast<int>(p) == q.pos_b) m &= q.mask_b;
    return m;
  }
};

/// Advances a task against the knowledge snapshot until it needs unchecked edges or ends.
void step(PairTask& t, const Roadmap& rm, const EdgeKnowledge& k, const CostMetric& metric,
          std::uint32_t num_positions, const PairParams& params) {
  t.request.clear();
  std::vector<std::uint64_t> blocked(num_positions, 0);
  constexpr std::uint64_t kAll = ~std::uint64_t{0};
  while (!t.done) {
    if (!t.current) {
      if (t.stack.empty()) {
        t.done = true;
        break;
      }
      std::vector<std::uint32_t> obs = std::move(t.stack.back());
      t.stack.pop_back();
      if (t.explored.count(obs)) continue;
      if (t.explored.size() >= params.max_explored) {
        t.truncated = true;
        t.done = true;
        break;
      }
      t.explored.insert(obs);
      t.current = std::move(obs);
    }
    switch (params.algorithm) {
      case PlannerSpec::Algorithm::StartGoal:
        // Alg. 2 line 5: obstacles at L+ \ {l1, l2}; at l1 and l2 the objects that can stand
        // there while the robot is at that end.
        for (std::uint32_t p = 0; p < num_positions; ++p) blocked[p] = t.is_end(p) ? t.end_mask(p) : kAll;
        break;
      case PlannerSpec::Algorithm::Recursive:
        // Alg. 3 line 8: obstacles at obs, and at the ends as above.
        std::fill(blocked.begin(), blocked.end(), 0);
        for (std::uint32_t p : *t.current) blocked[p] = kAll;
        for (std::uint32_t p = 0; p < num_positions; ++p)
          if (t.is_end(p)) blocked[p] = t.end_mask(p);
        break;
    }
    ++t.searches;
    auto path = best_path_masked(rm, k, metric, t.va, t.vb, blocked);
    if (!path) {
      t.current.reset();
      continue;
    }
    for (std::uint32_t e : path->edges)
      if (k.coarse[e] == EdgeKnowledge::Unknown) t.request.push_back(e);
    if (!t.request.empty()) return;  // check these edges, then search again
    std::vector<std::uint32_t> fresh;
    switch (params.algorithm) {
      case PlannerSpec::Algorithm::StartGoal: break;
      case PlannerSpec::Algorithm::Recursive: {
        // Alg. 3 line 10: new = positions outside obs (and the pair's) colliding with P.
        std::vector<char> hit(num_positions, 0);
        for (std::uint32_t e : path->edges)
          for (std::uint32_t p : k.coarse_blockers[e]) hit[p] = 1;
        for (std::uint32_t p = 0; p < num_positions; ++p)
          if (hit[p] && blocked[p] == 0 && !t.is_end(p)) fresh.push_back(p);
        // Lines 12-13: recurse with obs ∪ {l}; reversed so the smallest l comes first.
        for (auto it = fresh.rbegin(); it != fresh.rend(); ++it) {
          std::vector<std::uint32_t> child = *t.current;
          child.insert(std::upper_bound(child.begin(), child.end(), *it), *it);
          if (!t.explored.count(child)) t.stack.push_back(std::move(child));
        }
        break;
      }
    }
    t.found.push_back({std::move(fresh), std::move(*path)});
    t.current.reset();
  }
}

}  // namespace

std::vector<PairResult> solve_pairs(const Roadmap& rm, const CostMetric& metric, const MotionSpace& space,
                                    const std::vector<PairQuery>& queries, const PairParams& params,
                                    SolveStats* stats) {
  const std::uint32_t P = space.num_positions;
  std::vector<PairTask> tasks(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    PairTask& t = tasks[i];
    t.q = queries[i];
    if (t.q.a < rm.endpoint_vertex.size()) t.va = rm.endpoint_vertex[t.q.a];
    if (t.q.b < rm.endpoint_vertex.size()) t.vb = rm.endpoint_vertex[t.q.b];
    t.done = t.va == kNoVertex || t.vb == kNoVertex;
    t.stack.push_back({});
  }
  EdgeKnowledge k(rm.edges.size());
  EdgeEvaluator eval(space, rm, params.resolution, params.recheck_resolution, params.threads);
  const int threads = eval.threads();
  std::size_t rounds = 0;

  // Search rounds: every unfinished task searches against the same snapshot, then the
  // union of the edges they asked for is checked (in parallel), and so on.
  for (;;) {
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (!tasks[i].done) active.push_back(i);
    if (params.progress) params.progress(tasks.size() - active.size(), tasks.size());
    if (active.empty()) break;
    ++rounds;
    parallel_for(active.size(), threads,
                 [&](int, std::size_t j) { step(tasks[active[j]], rm, k, metric, P, params); });
    std::vector<std::uint32_t> need;
    for (std::size_t i : active) need.insert(need.end(), tasks[i].request.begin(), tasks[i].request.end());
    std::sort(need.begin(), need.end());
    need.erase(std::unique(need.begin(), need.end()), need.end());
    if (need.empty()) continue;
    eval.coarse(need, k);
  }

  // Witness re-check at the fine resolution, once per edge used by any candidate rule.
  {
    std::vector<std::uint32_t> need;
    for (const auto& t : tasks)
      for (const auto& c : t.found) need.insert(need.end(), c.path.edges.begin(), c.path.edges.end());
    std::sort(need.begin(), need.end());
    need.erase(std::unique(need.begin(), need.end()), need.end());
    eval.fine(need, k);
  }

  std::vector<PairResult> out(tasks.size());
  parallel_for(tasks.size(), threads, [&](int, std::size_t i) {
    PairTask& t = tasks[i];
    PairResult& res = out[i];
    res.searches = t.searches;
    res.truncated = t.truncated;
    // Keep undominated rules (cond ⊆ and cost ≤), cheapest first; a witness must be
    // statically valid at the fine resolution and clear of every obstacle outside its
    // condition and the pair's positions.
    std::sort(t.found.begin(), t.found.end(), [](const Candidate& x, const Candidate& y) {
      if (x.path.cost != y.path.cost) return x.path.cost < y.path.cost;
      if (x.cond.size() != y.cond.size()) return x.cond.size() < y.cond.size();
      return x.cond < y.cond;
    });
    for (auto& c : t.found) {
      bool dominated = false;
      for (const auto& r : res.rules)
        if (r.cost <= c.path.cost && subset(r.cond, c.cond)) {
          dominated = true;
          break;
        }
      if (dominated) continue;
      bool ok = true;
      for (std::uint32_t e : c.path.edges) {
        if (k.fine[e] != EdgeKnowledge::Valid) {
          ok = false;
          break;
        }
        const auto& bp = k.fine_blockers[e];
        const auto& bm = k.fine_masks[e];
        for (std::size_t j = 0; j < bp.size(); ++j) {
          const std::uint32_t p = bp[j];
          const std::uint64_t objs = j < bm.size() ? bm[j] : ~std::uint64_t{0};
          if (t.is_end(p) ? (objs & t.end_mask(p)) != 0 : !std::binary_search(c.cond.begin(), c.cond.end(), p))
            ok = false;
        }
        if (!ok) break;
      }
      if (!ok) {
        ++res.dropped;
        continue;
      }
      FoundRule rule;
      rule.cond = std::move(c.cond);
      rule.cost = c.path.cost;
      rule.path.reserve(c.path.vertices.size());
      for (std::uint32_t v : c.path.vertices) rule.path.push_back(rm.config(v));
      res.rules.push_back(std::move(rule));
    }
  });
  if (stats) {
    stats->collision_checks += eval.checks();
    stats->rounds += rounds;
    stats->edges_checked += k.coarse_checked;
    stats->edges_valid += k.coarse_valid;
    stats->edges_rechecked += k.fine_checked;
  }
  return out;
}

}  // namespace rsc::motion
