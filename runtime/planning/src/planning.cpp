// The run-time planning library (rsc/planning.hpp; docs/runtime.md "The planning library").
#include "rsc/planning.hpp"
#include "rsc/planning_core.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <limits>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>

#include "compiler/motion/online_planner.hpp"
#include "compiler/motion/online_world.hpp"
#include "compiler/motion/roadmap.hpp"
#include "compiler/world/world.hpp"
#include "lang/diag.hpp"
#include "lang/ltlf.hpp"
#include "lang/scene.hpp"

namespace rsc::planning {

namespace {

constexpr double kSame = 1e-6;            // m / rad: scene and table geometry agree
constexpr double kQuatNormTolerance = 1e-3;  // as the executive's default

std::string fmt(double v, int prec = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  std::string s = buf;
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);
  return s;
}

std::string join(const std::vector<std::string>& xs) {
  std::string s;
  for (const std::string& x : xs) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

double max_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) d = std::max(d, std::fabs(a[k] - b[k]));
  return d;
}

bool finite(const std::vector<double>& q) {
  return std::all_of(q.begin(), q.end(), [](double x) { return std::isfinite(x); });
}

Eigen::Isometry3d iso(const std::array<double, 3>& xyz, const std::array<double, 4>& quat) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  t.linear() = Eigen::Quaterniond(quat[3], quat[0], quat[1], quat[2]).normalized().toRotationMatrix();
  return t;
}

Pose pose_of(const Eigen::Isometry3d& t) { return planning_core::pose_of(t); }

bool read_bytes(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::BadRequest: return "bad request";
    case PlanStatus::NoIk: return "no IK";
    case PlanStatus::ApproachCollides: return "approach collides";
    case PlanStatus::StartCollides: return "start collides";
    case PlanStatus::TargetCollides: return "target collides";
    case PlanStatus::NoPath: return "no path";
    case PlanStatus::Internal: return "internal error";
    case PlanStatus::PathCollides: return "path collides";
  }
  return "?";
}

struct Planner::Impl {
  std::shared_ptr<const rt::StrategyTable> table;
  PlannerOptions opt;
  FormulaManager fm;
  std::optional<Scene> own_scene;     // loaded by Planner::load (planning_core::Access::over: none)
  std::optional<World> own_world;
  const Scene* scene = nullptr;       // own_scene's, or the caller's
  const World* world = nullptr;
  std::unique_ptr<CollisionChecker> checker;
  motion::CostMetric metric;
  std::map<std::pair<int, int>, motion::Roadmap> roadmaps;  // (held shape, grasp) or (-1, -1)
  double resolution = 0.01;
  std::size_t milestones = 1000;

  [[nodiscard]] std::uint32_t dof() const { return static_cast<std::uint32_t>(world->dof()); }
  [[nodiscard]] int n() const { return static_cast<int>(scene->objects.size()); }

  const motion::Roadmap& roadmap(int shape, int grasp) {
    const auto key = std::pair(shape, grasp);
    if (auto it = roadmaps.find(key); it != roadmaps.end()) return it->second;
    const std::uint64_t seed = motion::online_roadmap_seed(opt.seed, scene->planner.seed, shape, grasp);
    return roadmaps
        .emplace(key, motion::build_static_roadmap(*world, shape, grasp, milestones, scene->planner.neighbors, seed,
                                                   resolution, metric))
        .first->second;
  }

  // The observation as frames, checked; `fallback_grasp` is the grasp of a held object whose
  // grasp the observation leaves open (-1: none). False with `why` if it is refused.
  bool observed(const WorldState& w, int fallback_grasp, motion::ObservedObjects& out, std::string& why) const {
    const rt::StrategyTable& t = *table;
    if (w.joints.size() != dof()) {
      why = "the observation has " + std::to_string(w.joints.size()) + " joint values, the robot " + std::to_string(dof());
      return false;
    }
    if (!finite(w.joints)) {
      why = "a joint value is not finite";
      return false;
    }
    if (!world->within_limits(w.joints.data())) {
      for (std::uint32_t j = 0; j < dof(); ++j)
        if (w.joints[j] < world->lower()[j] || w.joints[j] > world->upper()[j]) {
          why = "joint " + (j < t.joints.size() ? t.joints[j].name : std::to_string(j)) + " = " + fmt(w.joints[j]) +
                " is outside its limits [" + fmt(world->lower()[j]) + ", " + fmt(world->upper()[j]) + "]";
          return false;
        }
    }
    if (w.objects.size() != static_cast<std::size_t>(n())) {
      why = "the observation has " + std::to_string(w.objects.size()) + " object poses, the scene " + std::to_string(n()) +
            " objects";
      return false;
    }
    if (w.held_object < -1 || w.held_object >= n()) {
      why = "held_object " + std::to_string(w.held_object) + " is no object (-1 or 0.." + std::to_string(n() - 1) + ")";
      return false;
    }
    const int G = static_cast<int>(scene->grasps.size());
    if (w.held_grasp < -1 || w.held_grasp >= G) {
      why = "held_grasp " + std::to_string(w.held_grasp) + " is no grasp (-1 or 0.." + std::to_string(G - 1) + ")";
      return false;
    }
    out = motion::ObservedObjects{};
    out.held = w.held_object;
    out.grasp = w.held_object >= 0 ? (w.held_grasp >= 0 ? w.held_grasp : fallback_grasp) : -1;
    if (out.held >= 0 && out.grasp < 0) {
      why = "the observation holds " + scene->objects[static_cast<std::size_t>(out.held)].name +
            " without saying its grasp (held_grasp -1) and the decision does not either";
      return false;
    }
    for (int i = 0; i < n(); ++i) {
      const rt::ObjPose& p = w.objects[static_cast<std::size_t>(i)];
      if (i == w.held_object) {
        out.frame.push_back(Eigen::Isometry3d::Identity());
        continue;
      }
      const double nq = std::sqrt(p.quat[0] * p.quat[0] + p.quat[1] * p.quat[1] + p.quat[2] * p.quat[2] + p.quat[3] * p.quat[3]);
      if (!std::isfinite(p.xyz[0]) || !std::isfinite(p.xyz[1]) || !std::isfinite(p.xyz[2]) || !std::isfinite(nq)) {
        why = "the pose of " + scene->objects[static_cast<std::size_t>(i)].name + " is not finite";
        return false;
      }
      if (std::fabs(nq - 1) > kQuatNormTolerance) {
        why = "the quaternion of " + scene->objects[static_cast<std::size_t>(i)].name + " has norm " + fmt(nq, 4) +
              ", not 1 (a perception system that is not ready?)";
        return false;
      }
      out.frame.push_back(iso(p.xyz, p.quat));
      Eigen::Isometry3d& f = out.frame.back();
      // At a location as γ sees it (PlannerOptions::location_snap): planned at its position.
      if (opt.location_snap) {
        const rt::StrategyTable& t = *table;
        int at = -1;
        double bd = std::numeric_limits<double>::infinity();
        for (std::size_t l = 0; l < t.location_geom.size() && l < world->num_positions(); ++l) {
          const Eigen::Vector3d c = world->position_pose(static_cast<std::uint32_t>(l)).translation();
          const double d = (c - f.translation()).norm();
          if (d <= t.location_geom[l].tolerance && d < bd) bd = d, at = static_cast<int>(l);
        }
        if (at >= 0) {
          f.translation() = world->position_pose(static_cast<std::uint32_t>(at)).translation();
          continue;
        }
      }
      // Resting on its support (PlannerOptions::support_snap).
      double best = std::numeric_limits<double>::infinity(), z0 = 0;
      for (std::uint32_t q = 0; q < world->num_positions(); ++q) {
        const Eigen::Vector3d c = world->position_pose(q).translation();
        const double d = std::hypot(c.x() - f.translation().x(), c.y() - f.translation().y());
        if (d < best) {
          best = d;
          z0 = c.z();
        }
      }
      if (std::isfinite(best) && f.translation().z() < z0 && z0 - f.translation().z() <= opt.support_snap)
        f.translation().z() = z0;
    }
    return true;
  }

  PlanResult bad(std::string why) const {
    PlanResult r;
    r.status = PlanStatus::BadRequest;
    r.reason = std::move(why);
    return r;
  }

  [[nodiscard]] double cost(const std::vector<std::vector<double>>& path) const {
    double c = 0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) c += metric(path[k].data(), path[k + 1].data(), dof());
    return c;
  }

  [[nodiscard]] std::string describe_target(const std::vector<double>& target) const {
    const rt::StrategyTable& t = *table;
    if (max_norm(target, t.home) <= kSame) return "home";
    for (const rt::GraspConfig& c : t.grasp_configs)
      if (max_norm(target, c.q) <= kSame) {
        const std::uint32_t L = static_cast<std::uint32_t>(t.locations.size());
        return "the " + t.grasps[c.grasp] + (c.position < L ? " pre-grasp (pre-place) of " : " pre-grasp of ") +
               (c.position < L ? "location " + t.locations[c.position] : "Else sample " + std::to_string(c.position - L));
      }
    return "the target configuration";
  }

  PlanResult plan_to(const std::vector<double>& target, const std::vector<double>& joints, const motion::ObservedObjects& obs,
                     const std::string& what) {
    PlanResult r;
    r.target = target;
    if (target.size() != dof() || !finite(target)) return bad("the target has " + std::to_string(target.size()) + " values (dof " +
                                                              std::to_string(dof()) + ") or a non-finite one");
    const int shape = obs.held >= 0 ? world->object_shape(obs.held) : -1;
    const int grasp = obs.held >= 0 ? obs.grasp : -1;
    const motion::Roadmap& rm = roadmap(shape, grasp);
    r.roadmap_milestones = rm.num_vertices();
    CollisionChecker& c = *checker;
    motion::set_observed_objects(*world, c, obs);
    if (!c.valid(joints)) {
      r.status = PlanStatus::StartCollides;
      r.blocked_by = motion::culprit(*world, c, obs, joints.data(), joints.data(), resolution);
      r.reason = what + ": the arm's joints collide in the observed world (with " + r.blocked_by + ")";
      return r;
    }
    if (!c.valid(target)) {
      r.status = PlanStatus::TargetCollides;
      r.blocked_by = motion::culprit(*world, c, obs, target.data(), target.data(), resolution);
      r.reason = what + ": " + describe_target(target) + " collides in the observed world (with " + r.blocked_by + ")";
      return r;
    }
    motion::OnlineParams op;
    op.neighbors = scene->planner.neighbors;
    op.resolution = resolution;
    op.recheck_resolution = resolution / 4;
    op.max_searches = opt.max_searches;
    motion::OnlineStats st;
    auto path = motion::plan_online(
        rm, metric, joints, target, [&c](const double* q) { return c.valid(q); },
        [&c](const double* a, const double* b, double step) { return c.motion_valid(a, b, step); }, op, &st);
    r.searches = st.searches;
    if (!path) {
      r.status = PlanStatus::NoPath;
      r.reason = what + ": no collision-free path from the joints to " + describe_target(target) + " (" +
                 std::to_string(rm.num_vertices()) + " milestones, " + std::to_string(st.searches) + " searches)";
      return r;
    }
    r.status = PlanStatus::Ok;
    r.path = std::move(*path);
    r.connect_waypoints = r.path.size();
    r.cost = cost(r.path);
    r.reason = what + ": " + std::to_string(r.path.size()) + " waypoints to " + describe_target(target) + ", cost " + fmt(r.cost);
    return r;
  }
};

Planner::Planner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Planner::~Planner() = default;

const rt::StrategyTable& Planner::table() const { return *impl_->table; }
const PlannerOptions& Planner::options() const { return impl_->opt; }
std::size_t Planner::roadmaps_built() const { return impl_->roadmaps.size(); }

namespace {
bool options_ok(const PlannerOptions& o) {
  return o.milestones >= 0 && o.max_searches > 0 && o.stale_distance >= 0 && o.stale_angle >= 0;
}

// What a loaded or given scene and World need before planning: the checker, the metric,
// the resolution and the roadmap size.
void finish_impl(Planner::Impl& m) {
  const Scene& s = *m.scene;
  m.checker = m.world->make_checker();
  m.metric = motion::CostMetric::from(s.costs);
  m.resolution = s.planner.resolution > 0 ? s.planner.resolution : 0.01;
  m.milestones = static_cast<std::size_t>(m.opt.milestones > 0 ? m.opt.milestones : std::min(s.planner.milestones, 1000));
}

std::unique_ptr<Planner> load_impl(const std::string& scene_path, std::shared_ptr<const rt::StrategyTable> table,
                                   std::string* diag_out, const PlannerOptions& options,
                                   const std::function<std::unique_ptr<Planner>(std::unique_ptr<Planner::Impl>)>& make) {
  Diagnostics diags;
  SourceMap sources;
  auto finish = [&](std::unique_ptr<Planner> p) {
    diags.sort();
    if (diag_out) *diag_out = diags.render(sources);
    return p;
  };
  if (!table) {
    diags.error({scene_path, 0, 0}, "no strategy table given (null)", "load the table with rsc::rt::load_table_file first");
    return finish(nullptr);
  }
  if (auto [e, msg] = rt::validate_table(*table); e != rt::LoadError::Ok) {
    diags.error({scene_path, 0, 0}, std::string("the strategy table is invalid: ") + msg);
    return finish(nullptr);
  }
  if (!options_ok(options)) {
    diags.error({scene_path, 0, 0},
                "bad planner options: milestones and the stale tolerances must be >= 0, max_searches > 0");
    return finish(nullptr);
  }
  auto impl = std::make_unique<Planner::Impl>();
  impl->table = table;
  impl->opt = options;
  impl->own_scene = load_scene(scene_path, impl->fm, diags, sources);
  if (!impl->own_scene) return finish(nullptr);
  impl->scene = &*impl->own_scene;
  const Scene& s = *impl->scene;
  const rt::StrategyTable& t = *table;
  const SrcLoc top{scene_path, 1, 1};
  const std::string recompile = "compile the table from this scene (rsc compile " + scene_path +
                                ") or give the scene the table was compiled from";

  // Identity: fingerprints of the files, then names and sizes (every mismatch is reported).
  std::string bytes;
  if (t.scene_fingerprint != 0 && read_bytes(scene_path, bytes) && rt::fingerprint(bytes) != t.scene_fingerprint)
    diags.error(top, "the table was compiled from another scene: `" + t.scene + "` has fingerprint " +
                         std::to_string(t.scene_fingerprint) + ", this file " + std::to_string(rt::fingerprint(bytes)),
                recompile);
  if (t.robot_fingerprint != 0 && read_bytes(s.robot.urdf, bytes) && rt::fingerprint(bytes) != t.robot_fingerprint)
    diags.error(s.robot.loc, "the robot description `" + s.robot.urdf + "` is not the one the table was compiled with",
                recompile);
  auto names_agree = [&](const char* what, const std::vector<std::string>& in_table, const std::vector<std::string>& in_scene,
                         const SrcLoc& loc) {
    if (in_table == in_scene) return;
    diags.error(loc, std::string("the table's ") + what + " (" + join(in_table) + ") are not the scene's (" + join(in_scene) + ")",
                recompile);
  };
  std::vector<std::string> names;
  for (const Object& o : s.objects) names.push_back(o.name);
  names_agree("objects", t.objects, names, s.objects.empty() ? top : s.objects.front().loc);
  names.clear();
  for (const Location& l : s.locations) names.push_back(l.name);
  names_agree("locations", t.locations, names, s.locations.empty() ? top : s.locations.front().loc);
  names.clear();
  for (const Grasp& g : s.grasps) names.push_back(g.name);
  names_agree("grasps", t.grasps, names, s.grasps.empty() ? top : s.grasps.front().loc);
  if (t.dof != s.robot.joints.size())
    diags.error(s.robot.loc, "the table is for " + std::to_string(t.dof) + " joints, the scene's robot has " +
                                 std::to_string(s.robot.joints.size()),
                recompile);
  if (!t.joints.empty()) {
    names.clear();
    for (const rt::JointInfo& j : t.joints) names.push_back(j.name);
    names_agree("joints", names, s.robot.joints, s.robot.loc);
  }
  if (diags.has_errors()) return finish(nullptr);

  // The world, as the compiler built it for this table.
  WorldOptions wopts;
  for (const auto& [k, v] : t.parameters) {
    if (k != kElseExcludedParameter) continue;
    auto xs = decode_else_excluded(v);
    if (!xs) {
      diags.error(top, std::string("the table parameter `") + std::string(kElseExcludedParameter) + "` is malformed: `" + v + "`",
                  "recompile the table with rsc compile");
      return finish(nullptr);
    }
    wopts.else_excluded = std::move(*xs);
  }
  impl->own_world = World::build(s, diags, wopts);
  if (!impl->own_world) return finish(nullptr);
  impl->world = &*impl->own_world;
  const World& w = *impl->world;
  if (w.dof() != t.dof || max_norm(w.home(), t.home) > kSame)
    diags.error(s.robot.loc, "the robot's home configuration is not the table's", recompile);
  const std::uint32_t L = w.num_locations();
  if (t.location_geom.size() == L) {
    for (std::uint32_t l = 0; l < L; ++l) {
      const rt::PlaceGeom& g = t.location_geom[l];
      const Eigen::Isometry3d a = iso(g.xyz, g.quat), &b = w.position_pose(l);
      if ((a.translation() - b.translation()).norm() > kSame ||
          Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() > kSame)
        diags.error(s.locations[l].loc, "location `" + s.locations[l].name + "` is not where the table has it", recompile);
    }
  }
  const std::uint32_t S = w.num_positions() - L;
  if (S != t.else_samples.size()) {
    diags.error(s.else_region ? s.else_region->loc : top,
                "the world has " + std::to_string(S) + " Else samples, the table " + std::to_string(t.else_samples.size()),
                recompile);
  } else {
    for (std::uint32_t k = 0; k < S; ++k) {
      const Eigen::Vector3d b = w.position_pose(L + k).translation();
      const auto& x = t.else_samples[k].xyz;
      if ((Eigen::Vector3d(x[0], x[1], x[2]) - b).norm() > kSame) {
        diags.error(s.else_region ? s.else_region->loc : top,
                    "Else sample " + std::to_string(k) + " is not where the table has it", recompile);
        break;
      }
    }
  }
  if (diags.has_errors()) return finish(nullptr);
  finish_impl(*impl);
  return finish(make(std::move(impl)));
}
}  // namespace


// No exception crosses the API: a failure of a library underneath (out of memory, say)
// becomes a diagnostic or the status Internal.
std::unique_ptr<Planner> Planner::load(const std::string& scene_path, std::shared_ptr<const rt::StrategyTable> table,
                                       std::string* diag_out, const PlannerOptions& options) {
  try {
    return load_impl(scene_path, std::move(table), diag_out, options, [](std::unique_ptr<Impl> impl) {
      return std::unique_ptr<Planner>(new Planner(std::move(impl)));
    });
  } catch (const std::exception& e) {
    if (diag_out) *diag_out = scene_path + ": error: internal error while loading the planner: " + e.what() + "\n";
    return nullptr;
  }
}

namespace {
template <class F>
PlanResult guarded(F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    PlanResult r;
    r.status = PlanStatus::Internal;
    r.reason = std::string("internal error: ") + e.what();
    return r;
  }
}
}  // namespace

PlanResult Planner::plan_to(const std::vector<double>& target, const WorldState& observed) {
  return guarded([&] { return plan_to_impl(target, observed); });
}

PlanResult Planner::plan(const rt::Decision& d, const WorldState& observed) {
  return guarded([&] { return plan_impl(d, observed); });
}

MotionCheck Planner::check(std::span<const std::vector<double>> motion, const WorldState& observed) {
  try {
    return check_impl(motion, observed);
  } catch (const std::exception& e) {
    MotionCheck r;
    r.status = PlanStatus::Internal;
    r.reason = std::string("internal error: ") + e.what();
    return r;
  }
}

MotionCheck Planner::check_impl(std::span<const std::vector<double>> motion, const WorldState& observed) {
  Impl& m = *impl_;
  MotionCheck r;
  motion::ObservedObjects obs;
  if (!m.observed(observed, -1, obs, r.reason)) return r;
  if (motion.empty()) {
    r.reason = "the motion has no waypoints";
    return r;
  }
  for (std::size_t k = 0; k < motion.size(); ++k)
    if (motion[k].size() != m.dof() || !finite(motion[k])) {
      r.reason = "waypoint " + std::to_string(k + 1) + " has " + std::to_string(motion[k].size()) + " values (dof " +
                 std::to_string(m.dof()) + ") or a non-finite one";
      return r;
    }
  CollisionChecker& c = *m.checker;
  const World& w = *m.world;
  const std::size_t segments = motion.size() == 1 ? 1 : motion.size() - 1;
  auto seg_valid = [&](std::size_t k) {
    const double* a = motion[k].data();
    const double* b = motion[motion.size() == 1 ? k : k + 1].data();
    return c.motion_valid(a, b, m.resolution);
  };
  motion::set_observed_objects(w, c, obs);
  std::vector<std::size_t> hit;
  for (std::size_t k = 0; k < segments; ++k)
    if (!seg_valid(k)) hit.push_back(k);
  if (hit.empty()) {
    r.status = PlanStatus::Ok;
    r.reason = "the motion (" + std::to_string(motion.size()) + " waypoints) is free in the observed world";
    return r;
  }
  // With what: the static world (objects removed, the held one still attached), then each
  // object alone, over every colliding segment.
  r.status = PlanStatus::PathCollides;
  r.segment = motion.size() == 1 ? 0 : hit.front() + 1;
  std::vector<bool> by(obs.frame.size(), false);
  for (std::size_t k : hit) {
    c.set_objects({});
    if (!seg_valid(k)) r.static_world = true;
    for (std::size_t j = 0; j < obs.frame.size(); ++j) {
      const int jj = static_cast<int>(j);
      if (jj == obs.held || by[j]) continue;
      c.set_objects({{w.object_shape(jj), w.object_shape_pose(jj, obs.frame[j])}});
      if (!seg_valid(k)) by[j] = true;
    }
  }
  motion::set_observed_objects(w, c, obs);
  for (std::size_t j = 0; j < by.size(); ++j)
    if (by[j]) {
      r.objects.push_back(static_cast<std::uint32_t>(j));
      r.blocked_by += (r.blocked_by.empty() ? "" : ", ") + motion::object_at(w, obs, static_cast<int>(j));
    }
  if (r.static_world) r.blocked_by += std::string(r.blocked_by.empty() ? "" : ", ") + "a static obstacle or the robot itself";
  if (r.blocked_by.empty()) r.blocked_by = "the objects together";
  r.reason = (motion.size() == 1 ? std::string("the configuration") : "segment " + std::to_string(r.segment) + " of " +
                                                                          std::to_string(segments)) +
             " collides in the observed world (" + std::to_string(hit.size()) + " colliding segment(s)), with " +
             r.blocked_by;
  return r;
}

PlanResult Planner::plan_to_impl(const std::vector<double>& target, const WorldState& observed) {
  Impl& m = *impl_;
  motion::ObservedObjects obs;
  std::string why;
  if (!m.observed(observed, -1, obs, why)) return m.bad(why);
  return m.plan_to(target, observed.joints, obs, "plan_to");
}

PlanResult Planner::plan_impl(const rt::Decision& d, const WorldState& observed) {
  Impl& m = *impl_;
  const rt::StrategyTable& t = *m.table;
  const std::string name = d.name.empty() ? std::string("the decision") : d.name;
  if (d.status != rt::DecisionStatus::NeedsPlanning || d.plan.kind == rt::PlanKind::None)
    return m.bad(name + ": the decision does not ask for planning (status " + rt::to_string(d.status) + ")");
  const rt::Action& a = d.action;
  if (a.object >= t.objects.size() || a.grasp >= t.grasps.size() || d.plan.object != a.object || d.plan.grasp != a.grasp)
    return m.bad(name + ": the planning request's object or grasp is not the action's");
  if (a.kind == rt::ActionKind::Grab || a.kind == rt::ActionKind::Drop) {
    // The arm is away from the pre-grasp (pre-place) the grab / drop is executed from (a
    // motion replaced part-way, docs/runtime.md "The tick model"): a path there.
    if (d.plan.kind != rt::PlanKind::Connect || d.plan.target.empty())
      return m.bad(name + ": a grab / drop has no motion to plan but a Connect to its pre-grasp / pre-place (plan.target)");
    if (d.plan.target.size() != m.dof()) return m.bad(name + ": plan.target has the wrong size");
    const bool drop = a.kind == rt::ActionKind::Drop;
    motion::ObservedObjects obs;
    std::string why;
    if (!m.observed(observed, drop ? static_cast<int>(a.grasp) : -1, obs, why)) return m.bad(name + ": " + why);
    if (!drop && obs.held >= 0)
      return m.bad(name + ": a grab needs the hand empty, the observation holds " + t.objects[static_cast<std::size_t>(obs.held)]);
    if (drop && (obs.held != static_cast<int>(a.object) || obs.grasp != static_cast<int>(a.grasp)))
      return m.bad(name + ": a drop needs " + t.objects[a.object] + " held with " + t.grasps[a.grasp]);
    PlanResult r = m.plan_to({d.plan.target.begin(), d.plan.target.end()}, observed.joints, obs, name);
    if (r.ok()) r.reason += drop ? " (back to the pre-place, then the drop)" : " (back to the pre-grasp, then the grab)";
    return r;
  }
  if (a.kind != rt::ActionKind::Transit && a.kind != rt::ActionKind::Transfer)
    return m.bad(name + ": only transit and transfer actions have motions to plan");
  motion::ObservedObjects obs;
  std::string why;
  if (!m.observed(observed, a.kind == rt::ActionKind::Transfer ? static_cast<int>(a.grasp) : -1, obs, why))
    return m.bad(name + ": " + why);
  const int i = static_cast<int>(a.object);
  const int g = static_cast<int>(a.grasp);
  if (a.kind == rt::ActionKind::Transit && obs.held >= 0)
    return m.bad(name + ": a transit needs the hand empty, the observation holds " + t.objects[static_cast<std::size_t>(obs.held)]);
  if (a.kind == rt::ActionKind::Transfer && (obs.held != i || obs.grasp != g))
    return m.bad(name + ": a transfer needs " + t.objects[a.object] + " held with " + t.grasps[a.grasp]);
  const World& w = *m.world;

  switch (d.plan.kind) {
    case rt::PlanKind::None: break;
    case rt::PlanKind::Target: {
      if (a.kind != rt::ActionKind::Transit) {
        if (d.plan.target.empty()) return m.bad(name + ": a Target request for a transfer needs plan.target");
        return m.plan_to({d.plan.target.begin(), d.plan.target.end()}, observed.joints, obs, name);
      }
      if (!w.shape_grasp_applies(w.object_shape(i), g))
        return m.bad(name + ": grasp " + t.grasps[a.grasp] + " does not apply to " + t.objects[a.object]);
      const std::string at = motion::object_at(w, obs, i);
      {
        const rt::ObjPose& q = d.plan.pose;
        const Eigen::Isometry3d asked = iso(q.xyz, q.quat), &seen = obs.frame[static_cast<std::size_t>(i)];
        const double moved = (asked.translation() - seen.translation()).norm();
        const double turned = Eigen::AngleAxisd(asked.rotation().transpose() * seen.rotation()).angle();
        if (!(moved <= m.opt.stale_distance && turned <= m.opt.stale_angle))
          return m.bad(name + ": " + t.objects[a.object] + " has moved " + fmt(moved) + " m / turned " + fmt(turned) +
                       " rad since the decision (stale_distance " + fmt(m.opt.stale_distance) +
                       "): observe and decide again");
      }
      std::vector<double> target;
      if (!d.plan.target.empty()) {  // the table's canonical pre-grasp: check the primitive where the object is
        target.assign(d.plan.target.begin(), d.plan.target.end());
        if (target.size() != m.dof()) return m.bad(name + ": plan.target has the wrong size");
        std::string who;
        if (!motion::approach_ok(w, *m.checker, obs, i, g, target, why, &who)) {
          PlanResult r;
          r.status = PlanStatus::ApproachCollides;
          r.target = target;
          r.blocked_by = who;
          r.reason = name + ": " + t.grasps[a.grasp] + " grasp of " + at + " is infeasible: " + why;
          return r;
        }
      } else {  // the pre-grasp at the observed pose, computed now (paper Sec. V-B)
        bool no_ik = false;
        std::string who;
        std::optional<Config> pre = motion::runtime_pregrasp(w, *m.checker, obs, i, g, why, &no_ik, &who);
        if (!pre) {
          PlanResult r;
          r.status = no_ik ? PlanStatus::NoIk : PlanStatus::ApproachCollides;
          r.blocked_by = who;
          r.reason = name + ": " + t.grasps[a.grasp] + " grasp of " + at + " is infeasible: " + why;
          return r;
        }
        target = std::move(*pre);
      }
      PlanResult r = m.plan_to(target, observed.joints, obs, name);
      if (r.ok() && m.opt.pose_uncertainty > 0 && r.path.size() >= 2) {
        // The object may stand up to pose_uncertainty from where it is seen: the hand at the
        // pre-grasp and on its way into it must clear it wherever it is (eight horizontal
        // displacements: the hand comes close to its sides).
        const std::vector<double>& a0 = r.path[r.path.size() - 2];
        const std::vector<double>& b0 = r.path.back();
        for (int k = 0; k < 8; ++k) {
          const double ang = k * std::numbers::pi / 4;
          motion::ObservedObjects moved = obs;
          moved.frame[static_cast<std::size_t>(i)].translation() +=
              m.opt.pose_uncertainty * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0);
          const std::string hit = motion::culprit(w, *m.checker, moved, a0.data(), b0.data(), m.resolution / 4);
          if (hit.empty()) continue;
          motion::set_observed_objects(w, *m.checker, obs);
          PlanResult bad;
          bad.status = PlanStatus::ApproachCollides;
          bad.target = target;
          bad.blocked_by = hit;
          bad.reason = name + ": " + t.grasps[a.grasp] + " grasp of " + at + " is infeasible: the hand at the pre-grasp " +
                       "(or on its way into it) would touch " + hit + " if it stood " + fmt(m.opt.pose_uncertainty) +
                       " m from where it is seen (pose_uncertainty)";
          return bad;
        }
        motion::set_observed_objects(w, *m.checker, obs);
      }
      if (r.ok()) r.reason += " (the " + t.grasps[a.grasp] + " pre-grasp of " + at + ")";
      return r;
    }
    case rt::PlanKind::Connect: {
      // Plan to the witness's start and follow it when it is free in the observed world;
      // otherwise (or when no path reaches its start) plan straight to the target.
      std::string witness_note;
      if (!d.motion.empty()) {
        const std::vector<std::vector<double>> wp(d.motion.begin(), d.motion.end());
        std::string hit;
        for (std::size_t k = 0; k + 1 < wp.size() && hit.empty(); ++k)
          hit = motion::culprit(w, *m.checker, obs, wp[k].data(), wp[k + 1].data(), m.resolution / 4);
        if (wp.size() == 1) hit = motion::culprit(w, *m.checker, obs, wp[0].data(), wp[0].data(), m.resolution / 4);
        if (hit.empty()) {
          PlanResult r = m.plan_to(wp.front(), observed.joints, obs, name);
          if (r.ok()) {
            r.connect_waypoints = r.path.size();
            r.path.insert(r.path.end(), wp.begin() + 1, wp.end());
            r.target = wp.back();
            r.cost = m.cost(r.path);
            r.reason = name + ": a connecting motion of " + std::to_string(r.connect_waypoints) +
                       " waypoints to the witness's start, then the witness (" + std::to_string(wp.size()) +
                       " waypoints) to " + m.describe_target(r.target) + ", cost " + fmt(r.cost);
            return r;
          }
          if (d.plan.target.empty()) return r;
          witness_note = " (no path to the witness's start: " + r.reason + ")";
        } else {
          witness_note = " (the witness collides with " + hit + ")";
          if (d.plan.target.empty()) {
            PlanResult r;
            r.status = PlanStatus::TargetCollides;
            r.blocked_by = hit;
            r.reason = name + ": the witness motion collides in the observed world with " + hit +
                       " and the request has no target to plan to";
            return r;
          }
        }
      }
      if (d.plan.target.empty()) return m.bad(name + ": a Connect request needs a motion or plan.target");
      PlanResult r = m.plan_to({d.plan.target.begin(), d.plan.target.end()}, observed.joints, obs, name);
      r.reason += witness_note;
      return r;
    }
  }
  return m.bad(name + ": unknown planning request");
}

std::optional<Pose> Planner::pregrasp_tcp(std::uint32_t object, std::uint32_t grasp, const rt::ObjPose& pose) const {
  const Impl& m = *impl_;
  if (object >= static_cast<std::uint32_t>(m.n()) || grasp >= m.world->num_grasps()) return std::nullopt;
  return pose_of(motion::pregrasp_tcp_at(*m.world, iso(pose.xyz, pose.quat), static_cast<int>(grasp)));
}

std::optional<Pose> Planner::tcp(const std::vector<double>& q) const {
  if (q.size() != impl_->dof() || !finite(q)) return std::nullopt;
  return pose_of(impl_->world->fk(q));
}

}  // namespace rsc::planning

namespace rsc::planning_core {

rt::ObjPose pose_of(const Eigen::Isometry3d& t) {
  rt::ObjPose p;
  for (int k = 0; k < 3; ++k) p.xyz[static_cast<std::size_t>(k)] = t.translation()[k];
  Eigen::Quaterniond q(t.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  p.quat = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

std::unique_ptr<planning::Planner> Access::over(const Scene& scene, const World& world,
                                                     std::shared_ptr<const rt::StrategyTable> table,
                                                     const planning::PlannerOptions& options) {
  if (!table || rt::validate_table(*table).first != rt::LoadError::Ok || !planning::options_ok(options)) return nullptr;
  auto impl = std::make_unique<planning::Planner::Impl>();
  impl->table = std::move(table);
  impl->opt = options;
  impl->scene = &scene;
  impl->world = &world;
  planning::finish_impl(*impl);
  return std::unique_ptr<planning::Planner>(new planning::Planner(std::move(impl)));
}

}  // namespace rsc::planning_core
