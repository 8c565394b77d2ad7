// The motion stage: World ─▶ roadmaps ─▶ Costmap (paper Sec. IV-C, Algorithms 2 and 3).
#include "compiler/motion/motion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <utility>

#include "compiler/motion/roadmap.hpp"
#include "compiler/world/world.hpp"

namespace rsc {

namespace {

/// SpaceChecker over the world's FCL checker, with the roadmap's object attached.
class WorldSpaceChecker : public motion::SpaceChecker {
 public:
  WorldSpaceChecker(const World& world, int shape, int grasp) : checker_(world.make_checker()) {
    if (shape >= 0 && grasp >= 0) checker_->set_attached(shape, grasp);
  }
  bool valid(const Config& q) override { return checker_->valid(q); }
  std::vector<std::uint32_t> colliding_positions(const Config& q,
                                                 const std::vector<std::uint32_t>& candidates) override {
    return checker_->colliding_positions(q.data(), candidates);
  }
  std::uint64_t colliding_objects(const Config& q, std::uint32_t p) override {
    return checker_->colliding_objects(q.data(), p);
  }
  std::uint64_t position_objects(std::uint32_t p) override { return checker_->position_objects(p); }
  [[nodiscard]] std::size_t checks() const override { return static_cast<std::size_t>(checker_->checks()); }

 private:
  std::unique_ptr<CollisionChecker> checker_;
};

std::uint64_t roadmap_seed(std::uint64_t seed, std::size_t index) {
  return seed * 0x100000001B3ULL + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(index) + 1);
}

/// Segments so that consecutive joint configurations differ by at most `step` per joint.
std::size_t motion_steps(const Config& a, const Config& b, double step) {
  double d = 0;
  for (std::size_t j = 0; j < a.size() && j < b.size(); ++j) d = std::max(d, std::abs(b[j] - a[j]));
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(d / step)));
}

std::string roadmap_name(const World& world, int shape, int grasp) {
  if (shape < 0) return "free";
  return "hold:" + std::to_string(shape) + ":" + world.scene().grasps[static_cast<std::size_t>(grasp)].name;
}

}  // namespace

motion::MotionSpace world_motion_space(const World& world, int shape, int grasp, std::uint32_t num_positions) {
  motion::MotionSpace space;
  space.lower = world.lower();
  space.upper = world.upper();
  space.num_positions = num_positions;
  space.make_checker = [&world, shape, grasp]() -> std::unique_ptr<motion::SpaceChecker> {
    return std::make_unique<WorldSpaceChecker>(world, shape, grasp);
  };
  return space;
}

double planner_resolution(const Scene& scene) { return scene.planner.resolution > 0 ? scene.planner.resolution : 0.01; }

motion::RoadmapParams roadmap_params(const Scene& scene, std::size_t milestones, std::uint64_t seed, int threads) {
  motion::RoadmapParams rp;
  rp.milestones = milestones;
  rp.neighbors = scene.planner.neighbors;
  rp.seed = seed;
  rp.resolution = planner_resolution(scene);
  rp.threads = threads;
  rp.metric = motion::CostMetric::from(scene.costs);
  return rp;
}

namespace {

std::optional<Costmap> build_impl(const Scene& scene, const World& world, Diagnostics& diags,
                                  const CostmapOptions& opts, CostmapStats* stats) {
  // The planner's place, or the robot's when the scene has no `planner` section.
  const SrcLoc& where = scene.planner.loc.line > 0 ? scene.planner.loc : scene.robot.loc;
  // The loader enforces the limit; a --milestones override reaches here unchecked.
  if (scene.planner.milestones > limits::kMaxMilestones) {
    diags.limit_error(where,
                "planner.milestones is " + std::to_string(scene.planner.milestones) +
                    "; the limit is " + std::to_string(limits::kMaxMilestones),
                "2000 (the default) to 20000 milestones suffice for a 6-joint arm");
    return std::nullopt;
  }
  Costmap cm;
  cm.algorithm = scene.planner.algorithm;
  cm.num_locations = world.num_locations();
  cm.num_positions = world.num_positions();
  cm.num_grasps = world.num_grasps();
  cm.dof = static_cast<std::uint32_t>(world.dof());
  const auto num_shapes = static_cast<int>(world.shapes().size());
  const auto G = static_cast<int>(cm.num_grasps);

  cm.roadmaps.push_back({"free", -1, -1, 0, 0, 0, 0});
  cm.holding_roadmap.assign(static_cast<std::size_t>(num_shapes) * cm.num_grasps, -1);
  for (int s = 0; s < num_shapes; ++s)
    for (int g = 0; g < G; ++g)
      if (world.shape_grasp_applies(s, g)) {
        cm.holding_roadmap[static_cast<std::size_t>(s * G + g)] = static_cast<int>(cm.roadmaps.size());
        cm.roadmaps.push_back({roadmap_name(world, s, g), s, g, 0, 0, 0, 0});
      }
  cm.allocate(scene.objects.size());
  compute_grasps(world, cm, diags);
  if (cm.home.size() != cm.dof) cm.home = world.home();
  const std::uint32_t P = cm.num_positions;
  const auto num_objects = static_cast<std::uint32_t>(scene.objects.size());
  {
    // What the GRASP / PLACE sweeps collide with at the other positions (free hand, then
    // holding the object): Costmap::primitive_hits.
    auto free_ck = world.make_checker();
    free_ck->clear_attached();
    const double step = planner_resolution(scene);
    for (std::uint32_t i = 0; i < num_objects; ++i) {
      auto held_ck = world.make_checker();
      for (std::uint32_t p = 0; p < P; ++p)
        for (std::uint32_t g = 0; g < cm.num_grasps; ++g) {
          const auto& path = world.approach_path(static_cast<int>(i), p, static_cast<int>(g));
          if (path.empty()) continue;
          held_ck->set_attached(world.object_shape(static_cast<int>(i)), static_cast<int>(g));
          // Lifted off its support, as World checks the primitive: resting on the objects
          // below it (supported_by) is not a collision.
          Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
          lift.translation() = world.position_pose(p).linear() * Eigen::Vector3d(0, 0, world.options().place_lift);
          held_ck->set_attached_offset(lift);
          const std::size_t base = ((static_cast<std::size_t>(i) * P + p) * cm.num_grasps + g) * P;
          Config q(path.front().size());
          for (std::size_t s = 0; s < path.size(); ++s) {
            const std::size_t sub = s == 0 ? 1 : motion_steps(path[s - 1], path[s], step);
            for (std::size_t k = 1; k <= sub; ++k) {
              const double t = static_cast<double>(k) / static_cast<double>(sub);
              for (std::size_t j = 0; j < q.size(); ++j)
                q[j] = s == 0 ? path[0][j] : path[s - 1][j] + t * (path[s][j] - path[s - 1][j]);
              for (std::uint32_t o = 0; o < P; ++o) {
                if (o == p) continue;
                cm.primitive_hits[base + o] |= free_ck->colliding_objects(q.data(), o);
                cm.primitive_hits[base + o] |= held_ck->colliding_objects(q.data(), o);
              }
            }
          }
        }
    }
  }
  const int threads = motion::resolve_threads(opts.threads > 0 ? opts.threads : scene.planner.threads);
  const motion::CostMetric metric = motion::CostMetric::from(scene.costs);
  const std::uint32_t E = cm.endpoints();
  const double resolution = planner_resolution(scene);

  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    RoadmapInfo& info = cm.roadmaps[r];
    const int shape = info.shape;
    const int grasp = info.grasp;

    const motion::MotionSpace space = world_motion_space(world, shape, grasp, cm.num_positions);

    // Endpoints: home (free hand only) and the pre-grasp configuration of every (p, g) —
    // for a holding roadmap only those of its grasp (Alg. 2 line 2: L+ in the roadmap).
    std::vector<std::optional<Config>> ends(E);
    if (shape < 0) ends[0] = cm.home;
    for (std::uint32_t p = 0; p < cm.num_positions; ++p)
      for (std::uint32_t g = 0; g < cm.num_grasps; ++g)
        if (shape < 0 || static_cast<int>(g) == grasp) ends[cm.endpoint(p, g)] = cm.pregrasp[p * cm.num_grasps + g];

    motion::RoadmapParams rp = roadmap_params(scene,
                                              static_cast<std::size_t>(std::max(1, scene.planner.milestones)) *
                                                  static_cast<std::size_t>(std::max(1, opts.milestone_factor)),
                                              roadmap_seed(scene.planner.seed, r), threads);
    const std::string stage = "roadmap " + info.name;
    if (opts.progress) rp.progress = [&](std::size_t d, std::size_t t) { opts.progress(stage, d, t); };
    motion::Roadmap rm = motion::build_roadmap(space, ends, rp);
    if (rm.short_of_target) {
      // Bounded growth: a roadmap this sparse cannot stand for the free space.
      std::size_t valid_endpoints = 0;
      for (std::uint32_t v : rm.endpoint_vertex) valid_endpoints += v != motion::kNoVertex ? 1 : 0;
      const std::size_t kept = rm.num_vertices() - valid_endpoints;
      std::string why;
      if (rm.attempts >= rm.max_attempts)
        why = " (the limit): the free space is too small";
      else if (kept == 0)
        why = ", none of them collision-free: the free space is too small (growth stopped early; the limit is " +
              std::to_string(rm.max_attempts) + " attempts)";
      else
        why = ", " + std::to_string(kept) + " of them collision-free: the free space is too small (at that rate " +
              std::to_string(rm.target) + " milestones would take more than the limit of " +
              std::to_string(rm.max_attempts) + " attempts)";
      // Holding, and not one configuration free: the grasp itself puts the object into the
      // hand (a frame too deep or turned): say so at the grasp.
      const bool grasp_fault = shape >= 0 && kept == 0 && grasp >= 0 && grasp < static_cast<int>(scene.grasps.size());
      diags.limit_error(grasp_fault ? scene.grasps[static_cast<std::size_t>(grasp)].loc : where,
                  "roadmap `" + info.name + "`: only " +
                      std::to_string(rm.num_vertices()) + " of " + std::to_string(rm.target) + " milestones after " +
                      std::to_string(rm.attempts) + " sampling attempts" + why,
                  grasp_fault
                      ? "no configuration holding the object this way is collision-free: the object as grasp `" +
                            scene.grasps[static_cast<std::size_t>(grasp)].name +
                            "` holds it overlaps the robot itself (see the warnings above): move the grasp `frame` "
                            "back along the approach, or check its rotation"
                      : std::string(shape < 0 ? "almost every configuration of the robot"
                                              : "almost every configuration holding the object") +
                            " collides (with an obstacle, itself or the held object); check the obstacles' poses and "
                            "sizes, the joint limits and `allowed_collisions`, or lower `planner.milestones`");
      return std::nullopt;
    }

    // What the robot at each end collides with (Costmap::end_hits), and so the objects placed
    // as the obstacle of an end's own position: all the others (PairQuery::mask_a).
    {
      auto ck = world.make_checker();
      if (shape >= 0) ck->set_attached(shape, grasp);
      for (std::uint32_t e = 0; e < E; ++e) {
        if (!ends[e]) continue;
        for (std::uint32_t p = 0; p < P; ++p)
          cm.end_hits[(r * E + e) * P + p] = ck->colliding_objects(ends[e]->data(), p);
      }
    }
    // Start-goal pairs: free hand home<->all and (p,g)<->(p',g'); holding (p,g)<->(p',g).
    // Only a < b is planned; b -> a reuses the reversed witness (the metric is symmetric),
    // except for the pairs whose masks differ by direction (goal_mask below).
    std::vector<motion::PairQuery> queries;
    auto pos_of = [&](std::uint32_t e) { return e == 0 ? -1 : static_cast<int>((e - 1) / cm.num_grasps); };
    auto mask_of = [&](std::uint32_t e) {
      const int p = pos_of(e);
      return p < 0 ? ~std::uint64_t{0} : ~cm.end_hits[(r * E + e) * P + static_cast<std::uint32_t>(p)];
    };
    // Algorithm 3 (recursive): the goal's mask also leaves out the objects the robot at the
    // *start* overlaps at the goal's position: they cannot stand there when the motion
    // begins (a human cannot set an object down where the robot is, and no motion arrives at
    // the start while one stands there: its last state meets it). Only where the state
    // always fixes the robot: the start at home or at a location's pre-grasp, the goal's
    // position a location. This direction only (the start's own position keeps its mask: the
    // goal must not meet what stands there), so such a pair is planned both ways instead of
    // reusing the reversed witness. Algorithm 2 (start-goal) keeps the strict masks: it is
    // the paper's conservative baseline (docs/costmap.md, "Obstacles at the ends").
    const bool directional = scene.planner.algorithm == PlannerSpec::Algorithm::Recursive;
    auto goal_mask = [&](std::uint32_t start, std::uint32_t goal) {
      const int pg = pos_of(goal), ps = pos_of(start);
      std::uint64_t m = mask_of(goal);
      if (directional && pg >= 0 && pg < static_cast<int>(cm.num_locations) && ps < static_cast<int>(cm.num_locations) &&
          ps != pg)
        m &= ~cm.end_hits[(r * E + start) * P + static_cast<std::uint32_t>(pg)];
      return m;
    };
    std::vector<char> one_way;  // per query: its reverse is planned by its own query
    for (std::uint32_t a = 0; a < E; ++a)
      for (std::uint32_t b = a + 1; b < E; ++b)
        if (rm.endpoint_vertex[a] != motion::kNoVertex && rm.endpoint_vertex[b] != motion::kNoVertex) {
          const std::uint64_t mb = goal_mask(a, b), ma = goal_mask(b, a);
          if (mb == mask_of(b) && ma == mask_of(a)) {
            queries.push_back({a, b, pos_of(a), pos_of(b), mask_of(a), mask_of(b)});
            one_way.push_back(0);
          } else {
            queries.push_back({a, b, pos_of(a), pos_of(b), mask_of(a), mb});
            queries.push_back({b, a, pos_of(b), pos_of(a), mask_of(b), ma});
            one_way.push_back(1);
            one_way.push_back(1);
          }
        }

    motion::PairParams pp;
    pp.algorithm = scene.planner.algorithm;
    pp.resolution = resolution;
    pp.recheck_resolution = resolution / 4;
    pp.threads = threads;
    const std::string rstage = "rules " + info.name;
    if (opts.progress) pp.progress = [&](std::size_t d, std::size_t t) { opts.progress(rstage, d, t); };
    motion::SolveStats solve;
    std::vector<motion::PairResult> results = motion::solve_pairs(rm, metric, space, queries, pp, &solve);

    // Merge in query order: forward witnesses, then the reversed ones.
    std::size_t dropped = 0, truncated = 0, searches = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const auto& q = queries[i];
      auto& res = results[i];
      dropped += res.dropped;
      truncated += res.truncated ? 1 : 0;
      searches += res.searches;
      auto& fwd = cm.at(r, q.a, q.b);
      auto& bwd = cm.at(r, q.b, q.a);
      for (auto& rule : res.rules) {
        fwd.push_back({rule.cond, rule.cost, static_cast<std::uint32_t>(cm.paths.size())});
        cm.paths.push_back(rule.path);
        if (one_way[i]) continue;
        std::reverse(rule.path.begin(), rule.path.end());
        bwd.push_back({rule.cond, rule.cost, static_cast<std::uint32_t>(cm.paths.size())});
        cm.paths.push_back(std::move(rule.path));
      }
    }
    // The hand already at the goal: cost 0 (used when `ee = ELSE` stands for every endpoint).
    for (std::uint32_t e = 0; e < E; ++e)
      if (rm.endpoint_vertex[e] != motion::kNoVertex) {
        cm.at(r, e, e).push_back({{}, 0.0, static_cast<std::uint32_t>(cm.paths.size())});
        cm.paths.push_back({rm.config(rm.endpoint_vertex[e])});
      }

    info.milestones = rm.num_vertices();
    info.edges = rm.edges.size();
    info.collision_checks = rm.collision_checks + solve.collision_checks;
    info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Endpoints with a configuration that this roadmap cannot use or connect.
    std::vector<std::string> lost;
    for (std::uint32_t e = 0; e < E; ++e) {
      if (!ends[e]) continue;
      bool linked = false;
      for (std::uint32_t b = 0; b < E && !linked; ++b) linked = b != e && !cm.at(r, e, b).empty();
      if (linked) continue;
      if (e == 0) {
        lost.emplace_back("home");
      } else {
        const std::uint32_t p = (e - 1) / cm.num_grasps, g = (e - 1) % cm.num_grasps;
        lost.push_back(world.position_name(p) + " with grasp `" + scene.grasps[g].name + "`" +
                       (rm.endpoint_vertex[e] == motion::kNoVertex ? " (in collision)" : ""));
      }
    }
    if (!lost.empty()) {
      std::string msg = "roadmap `" + info.name + "`: no path to or from ";
      for (std::size_t i = 0; i < lost.size(); ++i) { msg += (i ? ", " : ""); msg += lost[i]; }
      diags.warning(scene.planner.loc, msg, "raise planner.milestones or check the configurations");
    }
    if (dropped > 0)
      diags.note(scene.planner.loc, "roadmap `" + info.name + "`: " + std::to_string(dropped) +
                                        " rule(s) dropped: witness failed the dense re-check");
    if (truncated > 0)
      diags.warning(scene.planner.loc, "roadmap `" + info.name + "`: Algorithm 3 stopped early for " +
                                           std::to_string(truncated) + " pair(s) (too many condition sets)");
    if (stats) {
      CostmapStats::Roadmap s;
      s.name = info.name;
      s.edges_checked = solve.edges_checked;
      s.edges_valid = solve.edges_valid;
      s.edges_rechecked = solve.edges_rechecked;
      s.rounds = solve.rounds;
      s.pairs = queries.size();
      s.searches = searches;
      s.dropped = dropped;
      s.truncated = truncated;
      s.unreachable = lost;
      stats->roadmaps.push_back(std::move(s));
    }
  }
  return cm;
}

}  // namespace

void compute_grasps(const World& world, Costmap& cm, Diagnostics& diags) {
  const std::uint32_t P = world.num_positions(), G = world.num_grasps();
  cm.num_locations = world.num_locations();
  cm.num_positions = P;
  cm.num_grasps = G;
  cm.dof = static_cast<std::uint32_t>(world.dof());
  cm.home = world.home();
  cm.else_poses.clear();
  for (std::uint32_t p = world.num_locations(); p < P; ++p) {
    Pose pose;
    const Eigen::Isometry3d& t = world.position_pose(p);
    pose.xyz = {t.translation().x(), t.translation().y(), t.translation().z()};
    const Eigen::Quaterniond q(t.linear());
    pose.quat = {q.x(), q.y(), q.z(), q.w()};
    cm.else_poses.push_back(pose);
  }
  cm.shapes = world.shapes();
  const auto n = static_cast<int>(world.scene().objects.size());
  cm.object_shape.clear();
  for (int i = 0; i < n; ++i) cm.object_shape.push_back(world.object_shape(i));
  cm.pregrasp.clear();
  cm.grasp_ok.clear();
  cm.place_ok.clear();
  if (world.options().compute_grasps) {
    for (std::uint32_t p = 0; p < P; ++p)
      for (std::uint32_t g = 0; g < G; ++g) cm.pregrasp.push_back(world.pregrasp(p, static_cast<int>(g)));
    // [(i*P + p)*G + g], as Costmap::grasp_feasible reads them.
    for (int i = 0; i < n; ++i)
      for (std::uint32_t p = 0; p < P; ++p)
        for (std::uint32_t g = 0; g < G; ++g) {
          cm.grasp_ok.push_back(world.grasp_ok(i, p, static_cast<int>(g)) ? 1 : 0);
          cm.place_ok.push_back(world.place_ok(i, p, static_cast<int>(g)) ? 1 : 0);
        }
  }
  diags.append(world.grasp_diagnostics());
}

std::optional<Costmap> build_costmap(const Scene& scene, const World& world, Diagnostics& diags,
                                     const CostmapOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opts.stats) *opts.stats = {};
  try {
    auto cm = build_impl(scene, world, diags, opts, opts.stats);
    if (opts.stats)
      opts.stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return cm;
  } catch (const std::exception& e) {
    diags.error(scene.planner.loc, std::string("costmap construction failed: ") + e.what());
  } catch (...) {
    diags.error(scene.planner.loc, "costmap construction failed");
  }
  return std::nullopt;
}

DensityCheck compare_costmaps(const Costmap& base, const Costmap& dense) {
  DensityCheck dc;
  if (base.rules.size() != dense.rules.size() || base.endpoints() != dense.endpoints()) return dc;
  const std::uint32_t E = base.endpoints();
  double sum = 0;
  bool first = true;
  for (std::size_t r = 0; r < base.roadmaps.size(); ++r)
    for (std::uint32_t a = 0; a < E; ++a)
      for (std::uint32_t b = 0; b < E; ++b) {
        if (a == b) continue;
        auto cheapest = [&](const Costmap& cm) {
          double c = std::numeric_limits<double>::infinity();
          for (const auto& rule : cm.at(r, a, b)) c = std::min(c, rule.cost);
          return c;
        };
        const double cb = cheapest(base), cd = cheapest(dense);
        const bool fb = std::isfinite(cb), fd = std::isfinite(cd);
        if (fb && fd) {
          const double rel = cb > 0 ? (cb - cd) / cb : 0.0;
          sum += rel;
          dc.max_rel_change = first ? rel : std::max(dc.max_rel_change, rel);
          first = false;
          ++dc.compared;
        } else if (fb) {
          ++dc.only_base;
        } else if (fd) {
          ++dc.only_dense;
        }
      }
  dc.mean_rel_change = dc.compared ? sum / static_cast<double>(dc.compared) : 0.0;
  return dc;
}

std::optional<DensityCheck> costmap_density_check(const Scene& scene, const World& world,
                                                  const Costmap& base, Diagnostics& diags,
                                                  const CostmapOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  CostmapOptions o = opts;
  o.milestone_factor = 2 * std::max(1, opts.milestone_factor);
  o.stats = nullptr;
  Diagnostics local;
  auto dense = build_costmap(scene, world, local, o);
  if (!dense) {
    diags.append(local);
    return std::nullopt;
  }
  DensityCheck dc = compare_costmaps(base, *dense);
  dc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return dc;
}

}  // namespace rsc
