// Roadmaps and conditional best paths over an abstract joint space (paper Sec. IV-C,
// Algorithms 2 and 3). Independent of the robot model: the world stage (or a test's toy
// robot) supplies a MotionSpace whose checkers answer "is q free of static obstacles" and
// "which positions' obstacles collide at q". compiler/motion/motion.cpp binds it to World.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "compiler/motion/costmap.hpp"
#include "lang/scene.hpp"

namespace rsc::motion {

inline constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

/// Collision queries for one roadmap (free hand, or one object attached with one grasp).
/// Not thread-safe: every worker thread owns one.
class SpaceChecker {
 public:
  virtual ~SpaceChecker() = default;
  /// True iff `q` is free of static obstacles and self-collision (with the attached object).
  virtual bool valid(const Config& q) = 0;
  /// The positions among `candidates` whose object-shaped obstacle collides with the robot
  /// (or its attached object) at `q`, ascending.
  virtual std::vector<std::uint32_t> colliding_positions(const Config& q,
                                                         const std::vector<std::uint32_t>& candidates) = 0;
  /// The objects (bit i = object i) whose shape standing at position p collides at `q`.
  /// A checker whose obstacles are not told apart by object (the default) answers
  /// "every object" when p's obstacle collides.
  virtual std::uint64_t colliding_objects(const Config& q, std::uint32_t p) {
    return colliding_positions(q, {p}).empty() ? 0 : ~std::uint64_t{0};
  }
  /// Every object that can stand at p: the bits colliding_objects can set.
  virtual std::uint64_t position_objects(std::uint32_t /*p*/) { return ~std::uint64_t{0}; }
  /// Collision checks (narrow-phase queries) done so far.
  [[nodiscard]] virtual std::size_t checks() const = 0;
};

/// A joint space with its limits and a factory of per-thread checkers.
struct MotionSpace {
  std::vector<double> lower, upper;     ///< joint limits, one per dof
  std::uint32_t num_positions = 0;      ///< |L+|
  /// Called from the calling thread only, once per worker.
  std::function<std::unique_ptr<SpaceChecker>()> make_checker;
  [[nodiscard]] std::uint32_t dof() const { return static_cast<std::uint32_t>(lower.size()); }
};

/// Edge cost: costs.per_radian times the scene's metric of the (weighted) joint difference.
struct CostMetric {
  double per_radian = 1;
  CostSpec::Metric metric = CostSpec::Metric::L2;
  std::vector<double> weights;  ///< empty = all 1
  [[nodiscard]] double operator()(const double* a, const double* b, std::uint32_t dof) const;
  [[nodiscard]] static CostMetric from(const CostSpec& costs);
};

/// Progress callback: (done, total); called from the calling thread only.
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

struct RoadmapParams {
  std::size_t milestones = 2000;  ///< total vertices, endpoints included
  int neighbors = 12;             ///< k of the k-nearest connection (2k for endpoints)
  std::uint64_t seed = 1;         ///< sampler seed of this roadmap
  double resolution = 0.01;       ///< rad (L2 in joint space): edge checking step
  int threads = 1;
  CostMetric metric;
  ProgressFn progress;
  /// Sampling attempts at most (a deterministic bound on growth); 0 means
  /// limits::kSampleAttemptsPerMilestone * milestones + limits::kSampleAttemptsBase.
  std::size_t max_attempts = 0;
};

/// An undirected roadmap: milestones and their k-nearest candidate edges. Edges are
/// checked lazily (LazyPRM, Bohlin & Kavraki 2000): only those on candidate best paths are
/// ever validated, and what is learnt is kept in EdgeKnowledge.
struct Roadmap {
  struct Edge {
    std::uint32_t u = 0, v = 0;  ///< u < v
    double cost = 0;
  };
  std::uint32_t dof = 0;
  std::vector<double> states;                 ///< vertex v at [v*dof, (v+1)*dof)
  std::vector<std::uint32_t> endpoint_vertex; ///< per endpoint, or kNoVertex if absent/invalid
  std::vector<Edge> edges;                    ///< sorted by (u, v)
  std::vector<std::uint32_t> adj_begin;       ///< CSR: edges of v at adj[adj_begin[v]..adj_begin[v+1])
  std::vector<std::uint32_t> adj;
  std::size_t collision_checks = 0;           ///< spent on milestone sampling
  double seconds = 0;
  std::size_t target = 0;                     ///< milestones wanted (RoadmapParams::milestones)
  std::size_t attempts = 0;                   ///< uniform samples drawn (validity-checked)
  std::size_t max_attempts = 0;               ///< the bound that applied
  /// Growth stopped before `target`: the attempts ran out, or after
  /// limits::kSampleAttemptsBase attempts the acceptance rate showed that the rest would
  /// need more than twice max_attempts. num_vertices() < target then.
  bool short_of_target = false;

  [[nodiscard]] std::size_t num_vertices() const { return dof == 0 ? 0 : states.size() / dof; }
  [[nodiscard]] const double* state(std::uint32_t v) const { return states.data() + static_cast<std::size_t>(v) * dof; }
  [[nodiscard]] Config config(std::uint32_t v) const { return {state(v), state(v) + dof}; }
};

/// Rebuilds rm.adj / rm.adj_begin (CSR, each vertex's edges in edge-id order) from rm.edges.
void rebuild_adjacency(Roadmap& rm);

/// Builds a PRM (Kavraki et al. 1996) with OMPL's sampler and nearest neighbours: the valid
/// `endpoints` first (paper Alg. 2 line 2: L+ and home are milestones), then seeded
/// uniform valid samples up to `milestones` vertices; each vertex is joined to its k
/// nearest (by the cost metric; 2k for endpoints), and every endpoint to every other
/// endpoint. Edges are not checked here. Growth is bounded by params.max_attempts sampling
/// attempts (deterministic; see Roadmap::short_of_target): when the free space is tiny the
/// roadmap ends short of its target, quickly, and the caller reports it.
/// Deterministic for a given seed, whatever the thread count.
Roadmap build_roadmap(const MotionSpace& space, const std::vector<std::optional<Config>>& endpoints,
                      const RoadmapParams& params);

/// What has been learnt about the roadmap's edges.
struct EdgeKnowledge {
  enum Status : std::uint8_t { Unknown = 0, Valid = 1, Invalid = 2 };
  /// At the planner resolution: OMPL's discrete motion validator (static obstacles), then
  /// for valid edges the positions whose obstacles collide anywhere along the edge.
  /// coarse_masks[e][j] is the set of objects (bit i = object i) whose shape standing at
  /// position coarse_blockers[e][j] collides along the edge (an end obstacle is placed per
  /// object: PairQuery::mask_a).
  std::vector<std::uint8_t> coarse;
  std::vector<std::vector<std::uint32_t>> coarse_blockers;
  std::vector<std::vector<std::uint64_t>> coarse_masks;
  /// At the re-check resolution: every state statically valid, and the colliding positions.
  std::vector<std::uint8_t> fine;
  std::vector<std::vector<std::uint32_t>> fine_blockers;
  std::vector<std::vector<std::uint64_t>> fine_masks;
  std::size_t coarse_checked = 0, coarse_valid = 0, fine_checked = 0;
  explicit EdgeKnowledge(std::size_t edges = 0)
      : coarse(edges, Unknown), coarse_blockers(edges), coarse_masks(edges), fine(edges, Unknown),
        fine_blockers(edges), fine_masks(edges) {}
};

/// Checks edges in parallel, one SpaceChecker (and one OMPL SpaceInformation) per thread.
/// Steps between checked states are at most the given resolution in every joint.
class EdgeEvaluator {
 public:
  EdgeEvaluator(const MotionSpace& space, const Roadmap& rm, double resolution, double fine_resolution, int threads);
  ~EdgeEvaluator();
  EdgeEvaluator(const EdgeEvaluator&) = delete;
  EdgeEvaluator& operator=(const EdgeEvaluator&) = delete;
  /// Fills the coarse entries of `edges` (ids; already known ones are skipped).
  void coarse(const std::vector<std::uint32_t>& edges, EdgeKnowledge& k);
  /// Fills the fine entries of `edges`.
  void fine(const std::vector<std::uint32_t>& edges, EdgeKnowledge& k);
  [[nodiscard]] std::size_t checks() const;
  [[nodiscard]] int threads() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Path {
  std::vector<std::uint32_t> vertices;
  std::vector<std::uint32_t> edges;  ///< edges[i] joins vertices[i] and vertices[i+1]
  double cost = 0;
};

/// Cheapest path (A*, consistent heuristic = metric distance to the goal) over edges not
/// known invalid and, where their blockers are known, colliding with no position marked in
/// `blocked` (size num_positions). Ties are broken by vertex id: deterministic.
std::optional<Path> best_path(const Roadmap& rm, const EdgeKnowledge& k, const CostMetric& metric,
                              std::uint32_t from, std::uint32_t to, const std::vector<char>& blocked);
/// Same, with the obstacle of each position given per object: an edge is usable unless it
/// collides, at some position p, with an object in blocked[p] (bit i = object i).
std::optional<Path> best_path_masked(const Roadmap& rm, const EdgeKnowledge& k, const CostMetric& metric,
                                     std::uint32_t from, std::uint32_t to, const std::vector<std::uint64_t>& blocked);

/// One start-goal pair of a roadmap: endpoint indices and the positions they stand for
/// (-1 for home). The obstacle at an end's own position is placed for the objects in
/// `mask_a` / `mask_b` (bit i = object i standing there) and never becomes part of a rule's
/// condition: the motion leaving (or reaching) a pre-grasp avoids every object that can stand
/// at that position while the robot is at the end configuration. The objects left out are
/// those the end configuration itself collides with; the abstraction never uses the pair
/// while one of them stands there (Costmap::end_hits; docs/semantics.md, "Obstacles at the
/// ends"). A mask of 0 is the paper's Alg. 2 line 5.
struct PairQuery {
  std::uint32_t a = 0, b = 0;
  int pos_a = -1, pos_b = -1;
  std::uint64_t mask_a = 0, mask_b = 0;
};

struct FoundRule {
  std::vector<std::uint32_t> cond;  ///< sorted positions that must be free
  double cost = 0;
  std::vector<Config> path;         ///< witness, from a's configuration to b's
};

struct PairResult {
  std::vector<FoundRule> rules;     ///< sorted by (cost, cond); none dominated by another
  std::size_t searches = 0;         ///< best-path calls
  std::size_t dropped = 0;          ///< rules whose witness failed the dense re-check
  bool truncated = false;           ///< Alg. 3 hit max_explored condition sets
};

struct PairParams {
  PlannerSpec::Algorithm algorithm = PlannerSpec::Algorithm::Recursive;
  double resolution = 0.01;            ///< rad, edge checking step
  double recheck_resolution = 0.0025;  ///< rad, witness re-check step
  std::size_t max_explored = 4096;     ///< Alg. 3: obstacle sets explored per pair
  int threads = 1;
  ProgressFn progress;                 ///< (pairs finished, pairs)
};

struct SolveStats {
  std::size_t collision_checks = 0;
  std::size_t rounds = 0;
  std::size_t edges_checked = 0;       ///< coarse
  std::size_t edges_valid = 0;
  std::size_t edges_rechecked = 0;     ///< fine
};

/// Algorithm 2 (one unconditional rule: obstacles at every position but the pair's) or
/// Algorithm 3 (ConditionalBestPath, memoised on the obstacle set, dominated rules pruned)
/// for every query. Lazy: each search treats unchecked edges as free; the unchecked edges
/// of its best path are then checked and the search repeated until its path is fully
/// known. All pairs advance in rounds against the same snapshot of EdgeKnowledge, so the
/// result does not depend on the thread count. Every rule's witness is re-checked at
/// params.recheck_resolution against static obstacles and all obstacles outside its
/// condition and the pair's positions; rules that fail are dropped.
std::vector<PairResult> solve_pairs(const Roadmap& rm, const CostMetric& metric, const MotionSpace& space,
                                    const std::vector<PairQuery>& queries, const PairParams& params,
                                    SolveStats* stats = nullptr);

/// True iff every state along `path` (straight segments, joint steps at most `step`, ends
/// included) is statically valid and collides with none of `obstacles`.
bool path_valid(SpaceChecker& checker, const std::vector<Config>& path,
                const std::vector<std::uint32_t>& obstacles, double step);

/// Runs fn(worker, i) for i in [0, n) on `threads` threads (a fixed worker per call).
/// `progress(done, n)` is called from the calling thread while it waits. Exceptions of fn
/// are rethrown (the first one) after all workers stop.
void parallel_for(std::size_t n, int threads, const std::function<void(int, std::size_t)>& fn,
                  const ProgressFn& progress = {});

/// Threads to use for `requested` (<= 0: hardware concurrency, at least 1).
[[nodiscard]] int resolve_threads(int requested);

}  // namespace rsc::motion
