// Closed-loop simulation (compiler/sim/sim.hpp; docs/simulate.md).
#include "compiler/sim/sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>

#include <assimp/Importer.hpp>
#include <fcl/fcl.h>
#include <assimp/scene.h>

#include "compiler/motion/online_planner.hpp"
#include "compiler/motion/roadmap.hpp"
#include "compiler/sim/record.hpp"
#include "rsc/executive.hpp"

namespace rsc {

namespace {

constexpr double kExact = 1e-6;       // m / rad: "the same pose / configuration"
constexpr double kCostSlack = 1e-6;   // cost over E_p tolerated (rounding)

std::string fmt(double v, int prec = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  std::string s = buf;
  if (s == "-0.000" || s == "-0.00" || s == "-0.0") s = s.substr(1);
  return s;
}

// splitmix64: a small, portable, deterministic generator (std distributions are not
// portable across standard libraries).
struct Rng {
  std::uint64_t s = 0;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double u01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  int below(std::size_t n) { return static_cast<int>(next() % n); }
};

Eigen::Isometry3d iso(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]);
  t.linear() = Eigen::Quaterniond(p.quat[3], p.quat[0], p.quat[1], p.quat[2]).normalized().toRotationMatrix();
  return t;
}

rt::ObjPose obj_pose(const Eigen::Isometry3d& t) {
  rt::ObjPose p;
  for (int k = 0; k < 3; ++k) p.xyz[static_cast<std::size_t>(k)] = t.translation()[k];
  Eigen::Quaterniond q(t.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  p.quat = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  if ((a.translation() - b.translation()).norm() > kExact) return false;
  const Eigen::AngleAxisd d(a.rotation().transpose() * b.rotation());
  return std::fabs(d.angle()) <= kExact;
}

double max_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double d = a.size() == b.size() ? 0 : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

std::string xy_text(const Eigen::Isometry3d& t) {
  return "(" + fmt(t.translation().x()) + ", " + fmt(t.translation().y()) + ")";
}

// ---------------------------------------------------------------------------------------
// Values for the adversarial human: from the solved game, or recomputed from the table.

class ValueOracle {
 public:
  ValueOracle(const Scene& scene, const rt::StrategyTable& t, const rt::Executive& ex, const GameSolution* sol)
      : scene_(scene), t_(t), ex_(ex), sol_(sol) {}

  /// The abstract human moves from v in the abstraction's order: (object, target) with ELSE
  /// (-1) first; an object in the hand never moves; a location target must be free; nothing
  /// may be left resting on an empty location (`supported_by`, docs/architecture.md: such
  /// moves are not in the game).
  struct Move {
    std::uint32_t object = 0;
    int target = -1;
    rt::AbstractState to;
  };
  [[nodiscard]] std::vector<Move> moves(const rt::AbstractState& v) const {
    const auto L = static_cast<std::uint32_t>(t_.locations.size());
    std::vector<Move> out;
    for (std::uint32_t i = 0; i < v.loc.size(); ++i) {
      if (v.loc[i] > L) continue;
      for (int tg = -1; tg < static_cast<int>(L); ++tg) {
        if (tg >= 0 && std::any_of(v.loc.begin(), v.loc.end(), [&](std::uint32_t l) { return l == static_cast<std::uint32_t>(tg); }))
          continue;
        Move m{i, tg, v};
        m.to.loc[i] = tg < 0 ? L : static_cast<std::uint32_t>(tg);
        if (m.to.ee.kind == rt::EeKind::At && m.to.ee.object == i) m.to.ee = rt::Ee::elsewhere();
        if (supports_hold(m.to)) out.push_back(std::move(m));
      }
    }
    return out;
  }

  [[nodiscard]] double robot(const rt::AbstractState& v, std::uint32_t q, int h) {
    if (accepting(q)) return 0;
    if (sol_) return sol_->robot_value(encode(v), q, h);
    const int s = ex_.state_index(v);
    if (s < 0 || h < 0) return kInfinity;
    auto it = std::lower_bound(t_.rows.begin(), t_.rows.end(), std::tuple(std::uint32_t(s), q, std::uint32_t(h)),
                               [](const rt::Row& r, const auto& k) { return std::tuple(r.state, r.q, r.h) < k; });
    if (it == t_.rows.end() || it->state != std::uint32_t(s) || it->q != q || it->h != std::uint32_t(h)) return kInfinity;
    return it->value;
  }

  /// HUMAN(v, q, h) = max(ROBOT(v, q, h), max over moves HUMAN(v', δ(q, ρ(v')), h-1))
  /// (docs/semantics.md "The game").
  [[nodiscard]] double human(const rt::AbstractState& v, std::uint32_t q, int h) {
    if (accepting(q)) return 0;
    if (sol_) return sol_->human_value(encode(v), q, h);
    auto key = std::tuple(v, q, h);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    double best = robot(v, q, h);
    if (h > 0)
      for (const Move& m : moves(v)) best = std::max(best, human(m.to, ex_.step(q, ex_.letter(m.to)), h - 1));
    memo_.emplace(std::move(key), best);
    return best;
  }

  [[nodiscard]] bool accepting(std::uint32_t q) const { return q < t_.dfa.num_states && t_.dfa.accepting[q] != 0; }

 private:
  [[nodiscard]] bool supports_hold(const rt::AbstractState& v) const {
    const auto L = static_cast<std::uint32_t>(t_.locations.size());
    std::vector<char> occupied(L, 0);
    for (std::uint32_t l : v.loc)
      if (l < L) occupied[l] = 1;
    for (std::uint32_t l = 0; l < L && l < scene_.locations.size(); ++l)
      if (occupied[l])
        for (int sup : scene_.locations[l].supported_by)
          if (!occupied[static_cast<std::size_t>(sup)]) return false;
    return true;
  }
  [[nodiscard]] StateId encode(const rt::AbstractState& v) const {
    const Abstraction& abs = sol_->abstraction();
    AbsState a;
    for (std::uint32_t l : v.loc) a.loc.push_back(static_cast<int>(l));
    switch (v.ee.kind) {
      case rt::EeKind::Home: a.ee.kind = EndEffector::Kind::Home; break;
      case rt::EeKind::Else: a.ee.kind = EndEffector::Kind::Else; break;
      case rt::EeKind::Location:
        a.ee.kind = EndEffector::Kind::Location;
        a.ee.location = static_cast<int>(v.ee.location);
        break;
      case rt::EeKind::At:
        a.ee.kind = EndEffector::Kind::At;
        a.ee.object = static_cast<int>(v.ee.object);
        a.ee.grasp = static_cast<int>(v.ee.grasp);
        break;
    }
    return abs.encode(a);
  }

  const Scene& scene_;
  const rt::StrategyTable& t_;
  const rt::Executive& ex_;
  const GameSolution* sol_;
  std::map<std::tuple<rt::AbstractState, std::uint32_t, int>, double> memo_;
};

// ---------------------------------------------------------------------------------------
// One worker: a collision checker, an executive and the oracle, reused across its runs.

class Runner {
 public:
  Runner(const Scene& scene, const World& world, std::shared_ptr<const rt::StrategyTable> table,
         const GameSolution* sol, const SimOptions& opts)
      : scene_(scene), world_(world), t_(*table), ex_(table), oracle_(scene, t_, ex_, sol), opts_(opts),
        checker_(world.make_checker()), metric_(motion::CostMetric::from(scene.costs)), rec_(scene, world) {
    L_ = world.num_locations();
    P_ = world.num_positions();
    n_ = static_cast<int>(scene.objects.size());
    for (const Object& o : scene.objects) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (o.shape.kind) {
        case Shape::Kind::Box: g = std::make_shared<fcl::Boxd>(o.shape.size[0], o.shape.size[1], o.shape.size[2]); break;
        case Shape::Kind::Cylinder: g = std::make_shared<fcl::Cylinderd>(o.shape.radius, o.shape.length); break;
        case Shape::Kind::Sphere: g = std::make_shared<fcl::Sphered>(o.shape.radius); break;
        case Shape::Kind::Capsule: g = std::make_shared<fcl::Capsuled>(o.shape.radius, o.shape.length); break;
        case Shape::Kind::Mesh: break;  // meshes: min_separation only
      }
      object_geoms_.push_back(std::move(g));
    }
  }

  SimRun run(int index, bool keep_trace);

 private:
  // --- the continuous world
  struct WorldState {
    std::vector<Eigen::Isometry3d> frame;  // object frames (the held one follows the TCP)
    Config q;
    int held = -1, grasp = -1;
    /// The joints were reached by a run-time planned motion (no witness starts there).
    bool q_runtime = false;
  };
  /// The hand stands at the run-time pre-grasp of `object` (at `frame`, an off-sample Else
  /// pose) with `grasp`, reached by a run-time planned transit.
  struct RuntimeTarget {
    int object = -1, grasp = -1;
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    Config q;
  };

  [[nodiscard]] Eigen::Isometry3d held_frame(const Config& q, int i, int g) const {
    return world_.fk(q) * iso(scene_.grasps[static_cast<std::size_t>(g)].frame).inverse() *
           iso(scene_.objects[static_cast<std::size_t>(i)].shape_pose).inverse();
  }
  // Exact position of L+ an object frame stands at, or -1.
  [[nodiscard]] int position_of(const Eigen::Isometry3d& f) const {
    for (std::uint32_t p = 0; p < P_; ++p)
      if (same_pose(f, world_.position_pose(p))) return static_cast<int>(p);
    return -1;
  }
  [[nodiscard]] std::string where(int i) const {
    if (i == w_.held) return "the hand";
    const int p = position_of(w_.frame[static_cast<std::size_t>(i)]);
    if (p >= 0 && static_cast<std::uint32_t>(p) < L_) return scene_.locations[static_cast<std::size_t>(p)].name;
    if (p >= 0) return "else sample " + std::to_string(p - static_cast<int>(L_));
    return "else " + xy_text(w_.frame[static_cast<std::size_t>(i)]);
  }
  // An object other than `except` (not held) within the tolerance of location l.
  [[nodiscard]] bool location_occupied(std::uint32_t l, int except) const {
    const Eigen::Vector3d c = world_.position_pose(l).translation();
    for (int j = 0; j < n_; ++j)
      if (j != except && j != w_.held &&
          (w_.frame[static_cast<std::size_t>(j)].translation() - c).norm() <= scene_.locations[l].tolerance)
        return true;
    return false;
  }
  // Object i standing at `f` would intersect another object not in the hand (a human cannot
  // put it there). Meshes are not tested (min_separation only).
  [[nodiscard]] bool overlaps_other(int i, const Eigen::Isometry3d& f) const {
    const auto& gi = object_geoms_[static_cast<std::size_t>(i)];
    if (!gi) return false;
    fcl::CollisionObjectd a(gi, world_.object_shape_pose(i, f));
    a.computeAABB();
    for (int j = 0; j < n_; ++j) {
      const auto& gj = object_geoms_[static_cast<std::size_t>(j)];
      if (j == i || j == w_.held || !gj) continue;
      fcl::CollisionObjectd b(gj, world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
      b.computeAABB();
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      fcl::collide(&a, &b, req, res);
      if (res.isCollision()) return true;
    }
    return false;
  }
  [[nodiscard]] bool near_other(const Eigen::Vector3d& c, int except, double d) const {
    for (int j = 0; j < n_; ++j)
      if (j != except && j != w_.held && (w_.frame[static_cast<std::size_t>(j)].translation() - c).norm() < d) return true;
    return false;
  }
  void set_world_objects(int except) {
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (int j = 0; j < n_; ++j)
      if (j != except && j != w_.held)
        objs.emplace_back(world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
    checker_->set_objects(std::move(objs));
    if (w_.held >= 0) checker_->set_attached(world_.object_shape(w_.held), w_.grasp);
    else checker_->clear_attached();
  }
  // Object i could stand at `f` without touching the robot at its joints or another object.
  bool placement_ok(int i, const Eigen::Isometry3d& f) {
    const Eigen::Isometry3d keep = w_.frame[static_cast<std::size_t>(i)];
    w_.frame[static_cast<std::size_t>(i)] = f;
    set_world_objects(-1);
    const bool ok = checker_->valid(w_.q);
    w_.frame[static_cast<std::size_t>(i)] = keep;
    return ok;
  }

  [[nodiscard]] rt::ContinuousObs observation() const {
    rt::ContinuousObs o;
    for (int i = 0; i < n_; ++i) o.objects.push_back(obj_pose(w_.frame[static_cast<std::size_t>(i)]));
    o.joints = w_.q;
    o.held_object = w_.held;
    o.held_grasp = w_.grasp;
    return o;
  }
  [[nodiscard]] const std::vector<double>* grasp_config(std::uint32_t p, std::uint32_t g, std::uint32_t i) const {
    for (const rt::GraspConfig& c : t_.grasp_configs)
      if (c.position == p && c.grasp == g && (c.object == rt::kAnyObject || c.object == i)) return &c.q;
    return nullptr;
  }

  // --- the run
  void event(SimEvent::Kind k, std::string text) {
    rec_.event(k == SimEvent::Kind::Human   ? RecordedEvent::Kind::Human
               : k == SimEvent::Kind::Robot ? RecordedEvent::Kind::Robot
                                            : RecordedEvent::Kind::Note,
               text);
    run_.play.push_back({k, std::move(text)});
  }
  void issue(SimIssue k, std::string detail) {
    if (run_.guarantee_lost && k != SimIssue::Unguaranteed) detail += " (the guarantee was already lost)";
    run_.issues.push_back({k, std::move(detail)});
  }
  bool observe(const std::string& after);
  bool human_move(int i, int target, const Eigen::Isometry3d& f, const std::string& how);
  void human_turn(int step);
  void random_turn();
  void adversarial_turn();
  void scripted_turn(int step);
  bool free_else_sample(int i, Eigen::Isometry3d& out) const;
  bool random_else_pose(int i, Eigen::Isometry3d& out);
  // Moving object i to location `tg` (-1: Else) leaves nothing resting on an empty location
  // (`supported_by`); otherwise false with `why`.
  bool supports_hold_after(int i, int tg, std::string* why) const;
  // The adversary's Else sample for object i (moving to abstract state `to`): the free
  // sample where the robot's answer costs most; false if none is free.
  bool worst_else_sample(int i, const rt::AbstractState& to, Eigen::Isometry3d& out);
  // The cost of the robot's answer to object i put on Else sample p (abstract state `to`).
  double else_answer_cost(int i, std::uint32_t p, const rt::AbstractState& to);
  // Executes the decision; false ends the run.
  bool execute(const rt::Decision& d);
  bool follow(const std::vector<std::vector<double>>& path, const std::string& what);
  std::string culprit(const double* a, const double* b);
  // --- run-time motion planning (paper Sec. V-B)
  // The observation of the world, through γ extended by the run-time pre-grasp the hand
  // stands at (the executive's table only knows the canonical ones).
  rt::ObserveResult observe_world();
  [[nodiscard]] Eigen::Isometry3d pregrasp_tcp_at(const Eigen::Isometry3d& frame, int g) const;
  [[nodiscard]] Eigen::Isometry3d grasp_tcp_at(int i, const Eigen::Isometry3d& frame, int g) const;
  // The pre-grasp configuration of object i standing at its actual (off-sample) pose with
  // grasp g, and the GRASP primitive's feasibility there; nullopt with `why` otherwise.
  std::optional<Config> runtime_pregrasp(int i, int g, std::string& why);
  bool approach_ok(int i, int g, const Config& pre, std::string& why);
  // Some object not in the hand lies at no position of L+.
  [[nodiscard]] bool any_off_sample() const;
  // The witness collides with objects at off-sample Else poses only (and would be free
  // without them): their names, else empty.
  std::string blocked_off_sample(const std::vector<std::vector<double>>& path);
  const motion::Roadmap& online_roadmap();
  // Plans from the current joints to `target` and follows the path; false (PlanFailed) if
  // there is none.
  bool plan_and_follow(const Config& target, const std::string& what, const std::string& reason, int target_object,
                       int target_grasp);

  const Scene& scene_;
  const World& world_;
  const rt::StrategyTable& t_;
  rt::Executive ex_;
  ValueOracle oracle_;
  const SimOptions& opts_;
  std::unique_ptr<CollisionChecker> checker_;
  motion::CostMetric metric_;
  std::uint32_t L_ = 0, P_ = 0;
  int n_ = 0;
  WorldState w_;
  std::optional<RuntimeTarget> rt_target_;
  std::map<std::pair<int, int>, motion::Roadmap> roadmaps_;  // (held shape, grasp) or (-1, -1)
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> object_geoms_;  // per object, null for meshes
  SimRun run_;
  Rng rng_;
  bool keep_trace_ = false;
  RunRecorder rec_;  // the run record (compiler/sim/record.hpp)
};

bool Runner::observe(const std::string& after) {
  rt::ObserveResult r = observe_world();
  if (!r.ok) {
    issue(SimIssue::ObservationMismatch, "the executive refused the observation after " + after + ": " + r.error);
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------
// Run-time motion planning (paper Sec. V-B: Transit and Transfer motions are planned at run
// time; here only those the compiled witnesses cannot serve; docs/simulate.md).

rt::ObserveResult Runner::observe_world() {
  const rt::ContinuousObs obs = observation();
  if (rt_target_ && w_.held < 0) {
    const RuntimeTarget& rt = *rt_target_;
    std::optional<rt::AbstractState> v = ex_.classify(obs, nullptr);
    if (v && v->ee.kind == rt::EeKind::Else && v->loc[static_cast<std::size_t>(rt.object)] == L_ &&
        same_pose(w_.frame[static_cast<std::size_t>(rt.object)], rt.frame) && max_norm(w_.q, rt.q) <= t_.joint_tolerance) {
      v->ee = rt::Ee::at(static_cast<std::uint32_t>(rt.object), static_cast<std::uint32_t>(rt.grasp));
      return ex_.observe_state(*v);
    }
  }
  return ex_.observe_continuous(obs);
}

// World::pregrasp_tcp(p, g) = raise(p) * pose(p) * X_g with X_g shared by every position
// (world.hpp); the same X_g at another object frame, taken from position 0.
Eigen::Isometry3d Runner::pregrasp_tcp_at(const Eigen::Isometry3d& frame, int g) const {
  const double lift = world_.options().pregrasp_lift;
  auto raised = [&](const Eigen::Isometry3d& f) {
    Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
    r.translation() = f.linear() * Eigen::Vector3d(0, 0, lift);
    return r * f;
  };
  return raised(frame) * raised(world_.position_pose(0)).inverse() * world_.pregrasp_tcp(0, g);
}

Eigen::Isometry3d Runner::grasp_tcp_at(int i, const Eigen::Isometry3d& frame, int g) const {
  return frame * world_.position_pose(0).inverse() * world_.grasp_tcp(i, 0, g);
}

// The GRASP primitive at object i's actual pose, as World checks it at the positions of L+
// (World::grasp_ok: pre-grasp clear of the object, the object held there clear, the straight
// TCP line pre-grasp -> grasp followed by IK at approach_step with joint jumps at most
// max_joint_step, free hand and held object lifted by place_lift collision-free) — here
// against the other objects' actual poses as well.
bool Runner::approach_ok(int i, int g, const Config& pre, std::string& why) {
  const WorldOptions& wo = world_.options();
  const int s = world_.object_shape(i);
  const Eigen::Isometry3d f = w_.frame[static_cast<std::size_t>(i)];
  std::vector<std::pair<int, Eigen::Isometry3d>> others;
  for (int j = 0; j < n_; ++j)
    if (j != i && j != w_.held)
      others.emplace_back(world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
  auto with_target = others;
  with_target.emplace_back(s, world_.object_shape_pose(i, f));
  checker_->clear_attached();
  checker_->set_objects(with_target);
  bool ok = checker_->valid(pre);
  if (!ok) why = "the hand at the pre-grasp collides";
  checker_->set_objects(others);
  if (ok) {
    checker_->set_attached(s, g);
    ok = checker_->valid(pre);
    checker_->clear_attached();
    if (!ok) why = "the object held at the pre-grasp collides";
  }
  const Eigen::Isometry3d a = pregrasp_tcp_at(f, g), b = grasp_tcp_at(i, f, g);
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  const double len = (b.translation() - a.translation()).norm();
  const int n = std::max({1, static_cast<int>(std::ceil(len / wo.approach_step)),
                          static_cast<int>(std::ceil(qa.angularDistance(qb) / 0.05))});
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = f.linear() * Eigen::Vector3d(0, 0, wo.place_lift);
  Config q = pre;
  for (int k = 1; k <= n && ok; ++k) {
    const double u = static_cast<double>(k) / n;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = (1 - u) * a.translation() + u * b.translation();
    target.linear() = qa.slerp(u, qb).toRotationMatrix();
    std::optional<Config> next = world_.ik(target, q);
    if (!next) {
      why = "no IK solution along the approach";
      ok = false;
      break;
    }
    if (max_norm(*next, q) > wo.max_joint_step) {
      why = "the approach needs a joint jump";
      ok = false;
      break;
    }
    // Which part of the world a failed check hits: the other objects or the static world.
    auto with_whom = [&](bool attached) {
      checker_->set_objects({});
      if (attached) checker_->set_attached(s, g), checker_->set_attached_offset(lift);
      const bool static_ok = checker_->valid(*next);
      checker_->set_attached_offset(Eigen::Isometry3d::Identity());
      checker_->clear_attached();
      checker_->set_objects(others);
      return std::string(static_ok ? " (with another object)" : " (with a static obstacle or the robot)");
    };
    checker_->clear_attached();
    if (!checker_->valid(*next)) {
      why = "the approach collides" + with_whom(false);
      ok = false;
      break;
    }
    checker_->set_attached(s, g);
    checker_->set_attached_offset(lift);
    ok = checker_->valid(*next);
    checker_->set_attached_offset(Eigen::Isometry3d::Identity());
    checker_->clear_attached();
    if (!ok) why = "the lift with the object collides" + with_whom(true);
    q = *next;
  }
  set_world_objects(-1);
  return ok;
}

std::optional<Config> Runner::runtime_pregrasp(int i, int g, std::string& why) {
  const Eigen::Isometry3d tcp = pregrasp_tcp_at(w_.frame[static_cast<std::size_t>(i)], g);
  std::optional<Config> pre = world_.canonical_ik(tcp);
  if (!pre) {
    why = "no collision-free IK solution for the pre-grasp";
    return std::nullopt;
  }
  if (!approach_ok(i, g, *pre, why)) return std::nullopt;
  return pre;
}

bool Runner::any_off_sample() const {
  for (int j = 0; j < n_; ++j)
    if (j != w_.held && position_of(w_.frame[static_cast<std::size_t>(j)]) < 0) return true;
  return false;
}

std::string Runner::blocked_off_sample(const std::vector<std::vector<double>>& path) {
  const double res = scene_.planner.resolution;
  auto free_with = [&](bool with_off) {
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (int j = 0; j < n_; ++j) {
      if (j == w_.held) continue;
      const Eigen::Isometry3d& f = w_.frame[static_cast<std::size_t>(j)];
      if (!with_off && position_of(f) < 0) continue;
      objs.emplace_back(world_.object_shape(j), world_.object_shape_pose(j, f));
    }
    checker_->set_objects(std::move(objs));
    bool ok = true;
    for (std::size_t k = 0; k + 1 < path.size() && ok; ++k) ok = checker_->motion_valid(path[k].data(), path[k + 1].data(), res);
    if (path.size() == 1) ok = checker_->valid(path.front());
    return ok;
  };
  set_world_objects(-1);
  std::string who;
  if (!free_with(true) && free_with(false)) {
    for (int j = 0; j < n_; ++j)
      if (j != w_.held && position_of(w_.frame[static_cast<std::size_t>(j)]) < 0)
        who += (who.empty() ? "" : ", ") + scene_.objects[static_cast<std::size_t>(j)].name + " at " + where(j);
  }
  set_world_objects(-1);
  return who;
}

// One roadmap per attachment, valid against the static obstacles (paper Alg. 2 line 2),
// seeded from the simulation seed and the attachment only: every run and every worker
// thread sees the same roadmap, so results do not depend on the run order or -j.
class StaticSpaceChecker : public motion::SpaceChecker {
 public:
  StaticSpaceChecker(const World& world, int shape, int grasp) : checker_(world.make_checker()) {
    if (shape >= 0 && grasp >= 0) checker_->set_attached(shape, grasp);
  }
  bool valid(const Config& q) override { return checker_->valid(q); }
  std::vector<std::uint32_t> colliding_positions(const Config&, const std::vector<std::uint32_t>&) override { return {}; }
  [[nodiscard]] std::size_t checks() const override { return static_cast<std::size_t>(checker_->checks()); }

 private:
  std::unique_ptr<CollisionChecker> checker_;
};

const motion::Roadmap& Runner::online_roadmap() {
  const int shape = w_.held >= 0 ? world_.object_shape(w_.held) : -1;
  const int grasp = w_.held >= 0 ? w_.grasp : -1;
  const auto key = std::pair(shape, grasp);
  if (auto it = roadmaps_.find(key); it != roadmaps_.end()) return it->second;
  motion::MotionSpace space;
  space.lower = world_.lower();
  space.upper = world_.upper();
  space.num_positions = 0;
  const World& world = world_;
  space.make_checker = [&world, shape, grasp]() -> std::unique_ptr<motion::SpaceChecker> {
    return std::make_unique<StaticSpaceChecker>(world, shape, grasp);
  };
  motion::RoadmapParams rp;
  rp.milestones = static_cast<std::size_t>(opts_.online_milestones > 0 ? opts_.online_milestones
                                                                       : std::min(scene_.planner.milestones, 1000));
  rp.neighbors = scene_.planner.neighbors;
  Rng seeder;
  seeder.s = opts_.seed ^ (0xA24BAED4963EE407ull * static_cast<std::uint64_t>(scene_.planner.seed + 1)) ^
             (0x9FB21C651E98DF25ull * static_cast<std::uint64_t>((shape + 2) * 1024 + grasp + 2));
  rp.seed = seeder.next();
  rp.resolution = scene_.planner.resolution > 0 ? scene_.planner.resolution : 0.01;
  rp.threads = 1;
  rp.metric = metric_;
  return roadmaps_.emplace(key, motion::build_roadmap(space, {}, rp)).first->second;
}

bool Runner::plan_and_follow(const Config& target, const std::string& what, const std::string& reason,
                             int target_object, int target_grasp) {
  const motion::Roadmap& rm = online_roadmap();
  set_world_objects(-1);
  if (!checker_->valid(target)) {
    const std::string who = culprit(target.data(), target.data());
    issue(SimIssue::PlanFailed, what + ": " + reason + "; the target configuration itself collides with " + who);
    return false;
  }
  motion::OnlineParams op;
  op.neighbors = scene_.planner.neighbors;
  op.resolution = scene_.planner.resolution > 0 ? scene_.planner.resolution : 0.01;
  op.recheck_resolution = op.resolution / 4;
  CollisionChecker& c = *checker_;
  auto path = motion::plan_online(
      rm, metric_, w_.q, target, [&c](const double* q) { return c.valid(q); },
      [&c](const double* a, const double* b, double step) { return c.motion_valid(a, b, step); }, op);
  if (!path) {
    issue(SimIssue::PlanFailed, what + ": " + reason + "; run-time planning found no collision-free path (" +
                                    std::to_string(rm.num_vertices()) + " milestones)");
    return false;
  }
  PlannedMotion pm;
  pm.action = what;
  pm.reason = reason;
  pm.path = *path;
  for (std::size_t k = 0; k + 1 < path->size(); ++k)
    pm.cost += metric_((*path)[k].data(), (*path)[k + 1].data(), static_cast<std::uint32_t>(world_.dof()));
  for (int j = 0; j < n_; ++j)
    if (j != w_.held)
      pm.objects.emplace_back(j, world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)]));
  if (w_.held >= 0) pm.held_shape = world_.object_shape(w_.held), pm.held_grasp = w_.grasp;
  pm.target_object = target_object;
  pm.target_grasp = target_grasp;
  if (target_object >= 0) pm.target_frame = w_.frame[static_cast<std::size_t>(target_object)];
  ++run_.planned_motions;
  run_.planned.push_back(std::move(pm));
  rec_.planned(reason);
  return follow(*path, what + " [run-time planned: " + reason + "]");
}

bool Runner::human_move(int i, int target, const Eigen::Isometry3d& f, const std::string& how) {
  const std::string from = where(i);
  const Eigen::Isometry3d from_frame = w_.frame[static_cast<std::size_t>(i)];
  w_.frame[static_cast<std::size_t>(i)] = f;
  ++run_.human_moves;
  std::string to = target >= 0 ? scene_.locations[static_cast<std::size_t>(target)].name : where(i);
  event(SimEvent::Kind::Human, "human moves " + scene_.objects[static_cast<std::size_t>(i)].name + " from " + from +
                                   " to " + to + (how.empty() ? "" : " (" + how + ")"));
  rec_.human(i, from_frame, f, from, to);
  return observe("a human move");
}

bool Runner::free_else_sample(int i, Eigen::Isometry3d& out) const {
  const double sep = scene_.else_region ? scene_.else_region->min_separation / 2 : 0.05;
  for (std::uint32_t p = L_; p < P_; ++p) {
    const Eigen::Isometry3d& f = world_.position_pose(p);
    if (same_pose(f, w_.frame[static_cast<std::size_t>(i)])) continue;  // moving within Else: another sample
    if (near_other(f.translation(), i, sep)) continue;
    out = f;
    return true;
  }
  return false;
}

bool Runner::supports_hold_after(int i, int tg, std::string* why) const {
  auto occupied_after = [&](std::uint32_t l) { return static_cast<int>(l) == tg || location_occupied(l, i); };
  for (std::uint32_t l = 0; l < L_; ++l) {
    if (!occupied_after(l)) continue;
    for (int sup : scene_.locations[l].supported_by) {
      if (occupied_after(static_cast<std::uint32_t>(sup))) continue;
      if (why) {
        const std::string& ln = scene_.locations[l].name;
        const std::string& sn = scene_.locations[static_cast<std::size_t>(sup)].name;
        *why = static_cast<int>(l) == tg
                   ? ln + " is supported by " + sn + ", which would be empty"
                   : "moving " + scene_.objects[static_cast<std::size_t>(i)].name + " away from " + sn +
                         " would leave the object at " + ln + " unsupported";
      }
      return false;
    }
  }
  return true;
}

// The robot's answer is played forward on a copy of the executive from `to` (no further
// human moves) until i is dropped at a location, the task is done or 4(n+1) actions have
// passed; each motion costs its witness from the hand's concrete configuration to the
// concrete target (i standing at sample p). The game charges a motion from or to ELSE the
// maximum over the samples (docs/game.md, GetCost): this is the sample that attains it
// along the robot's own plan.
double Runner::else_answer_cost(int i, std::uint32_t p, const rt::AbstractState& to) {
  rt::Executive probe = ex_;
  if (!probe.observe_state(to).ok) return 0;
  Config q = w_.q;
  double cost = 0;
  const auto dof = static_cast<std::uint32_t>(world_.dof());
  for (int step = 0; step < 4 * (n_ + 1); ++step) {
    const rt::Decision d = probe.next();
    if (d.status != rt::DecisionStatus::Ok || d.row < 0) break;
    const rt::Action& a = d.action;
    if (a.kind == rt::ActionKind::Transit || a.kind == rt::ActionKind::Transfer) {
      int pos = static_cast<int>(a.location);
      if (a.kind == rt::ActionKind::Transit)
        pos = static_cast<int>(a.object) == i ? static_cast<int>(p) : position_of(w_.frame[a.object]);
      const std::vector<double>* cfg = pos < 0 ? nullptr : grasp_config(static_cast<std::uint32_t>(pos), a.grasp, a.object);
      if (!cfg) break;
      double best = max_norm(q, *cfg) <= kExact ? 0 : kInfinity;
      for (std::uint32_t pi : t_.rows[static_cast<std::size_t>(d.row)].paths) {
        const auto& wp = t_.paths[pi].waypoints;
        if (wp.empty() || max_norm(wp.front(), q) > kExact || max_norm(wp.back(), *cfg) > kExact) continue;
        double c = 0;
        for (std::size_t k = 0; k + 1 < wp.size(); ++k) c += metric_(wp[k].data(), wp[k + 1].data(), dof);
        best = std::min(best, c);
      }
      if (!std::isfinite(best)) break;
      cost += best;
      q = *cfg;
    }
    probe.action_done();
    if (a.kind == rt::ActionKind::Drop && static_cast<int>(a.object) == i) break;
  }
  return cost;
}

bool Runner::worst_else_sample(int i, const rt::AbstractState& to, Eigen::Isometry3d& out) {
  const double sep = scene_.else_region ? scene_.else_region->min_separation / 2 : 0.05;
  double worst = -1;
  for (std::uint32_t p = L_; p < P_; ++p) {
    const Eigen::Isometry3d& f = world_.position_pose(p);
    if (same_pose(f, w_.frame[static_cast<std::size_t>(i)])) continue;  // moving within Else: another sample
    if (near_other(f.translation(), i, sep) || !placement_ok(i, f)) continue;
    const double c = else_answer_cost(i, p, to);
    if (c > worst + kExact) worst = c, out = f;  // ties: the first sample
  }
  return worst >= 0;
}

// A uniformly random pose in the Else region (region orientation), at least min_separation
// from every location and every other object (frame origins), not intersecting another
// object, not touching the robot; up to 50 draws.
bool Runner::random_else_pose(int i, Eigen::Isometry3d& out) {
  if (!scene_.else_region) return false;
  const ElseRegion& er = *scene_.else_region;
  const Eigen::Isometry3d c = iso(er.pose);
  for (int draw = 0; draw < 50; ++draw) {
    const double x = (rng_.u01() - 0.5) * er.size[0];
    const double y = (rng_.u01() - 0.5) * er.size[1];
    Eigen::Isometry3d f = c * Eigen::Translation3d(x, y, 0);
    bool ok = !near_other(f.translation(), i, er.min_separation);
    for (std::uint32_t l = 0; l < L_ && ok; ++l)
      ok = (world_.position_pose(l).translation() - f.translation()).norm() >= er.min_separation;
    if (ok && !overlaps_other(i, f) && placement_ok(i, f)) {
      out = f;
      return true;
    }
  }
  return false;
}

void Runner::random_turn() {
  if (run_.human_moves >= static_cast<int>(t_.human_moves)) return;
  if (rng_.u01() >= opts_.human.move_probability) return;
  std::vector<int> movable;
  for (int i = 0; i < n_; ++i)
    if (i != w_.held) movable.push_back(i);
  if (movable.empty()) return;
  const int i = movable[static_cast<std::size_t>(rng_.below(movable.size()))];
  // Targets: every free location other than its own, and Else (one target).
  std::vector<int> targets;
  const int here = position_of(w_.frame[static_cast<std::size_t>(i)]);
  for (std::uint32_t l = 0; l < L_; ++l)
    if (static_cast<int>(l) != here && !location_occupied(l, i)) targets.push_back(static_cast<int>(l));
  if (scene_.else_region) targets.push_back(-1);
  // Physically possible moves only: nothing may be left resting on an empty location
  // (`supported_by`, docs/architecture.md) — the same rule the game's human obeys.
  targets.erase(std::remove_if(targets.begin(), targets.end(), [&](int tg) { return !supports_hold_after(i, tg, nullptr); }), targets.end());
  if (targets.empty()) return;
  const int tg = targets[static_cast<std::size_t>(rng_.below(targets.size()))];
  Eigen::Isometry3d f;
  if (tg >= 0) {
    f = world_.position_pose(static_cast<std::uint32_t>(tg));
    if (!placement_ok(i, f)) {
      event(SimEvent::Kind::Note, "human passes (" + scene_.objects[static_cast<std::size_t>(i)].name + " at " +
                                      scene_.locations[static_cast<std::size_t>(tg)].name + " would touch the robot)");
      return;
    }
  } else if (!random_else_pose(i, f)) {
    event(SimEvent::Kind::Note, "human passes (no free random Else pose found)");
    return;
  }
  human_move(i, tg, f, tg < 0 ? "random Else pose" : "");
}

void Runner::adversarial_turn() {
  // The spoiling strategy (docs/semantics.md "The game"): at each HUMAN node, pass or move, whichever
  // gives the node of greatest value; ties go to the first (pass, then the moves in order).
  while (run_.human_moves < static_cast<int>(t_.human_moves)) {
    const rt::AbstractState v = ex_.state();
    const std::uint32_t q = ex_.dfa_state();
    const int h = static_cast<int>(t_.human_moves) - static_cast<int>(ex_.human_moves());
    if (h <= 0 || oracle_.accepting(q)) return;
    double best = oracle_.robot(v, q, h);
    int best_obj = -1, best_tg = -2;
    Eigen::Isometry3d best_f;
    for (const ValueOracle::Move& m : oracle_.moves(v)) {
      const double val = oracle_.human(m.to, ex_.step(q, ex_.letter(m.to)), h - 1);
      if (!(val > best)) continue;
      const int i = static_cast<int>(m.object);
      Eigen::Isometry3d f;
      if (m.target < 0) {
        if (!worst_else_sample(i, m.to, f)) continue;
      } else {
        f = world_.position_pose(static_cast<std::uint32_t>(m.target));
      }
      if (!placement_ok(i, f)) continue;
      best = val, best_obj = i, best_tg = m.target, best_f = f;
    }
    if (best_obj < 0) return;
    if (!human_move(best_obj, best_tg, best_f, "value " + fmt(best))) return;
  }
}

void Runner::scripted_turn(int step) {
  for (const ScriptedMove& m : opts_.human.script) {
    if (m.before != step) continue;
    const std::string name = scene_.objects[static_cast<std::size_t>(m.object)].name;
    if (m.object == w_.held) {
      event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: " + name + " is in the hand");
      continue;
    }
    Eigen::Isometry3d f;
    if (m.target >= 0) {
      if (location_occupied(static_cast<std::uint32_t>(m.target), m.object) ||
          position_of(w_.frame[static_cast<std::size_t>(m.object)]) == m.target) {
        event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: " +
                                        scene_.locations[static_cast<std::size_t>(m.target)].name + " is occupied");
        continue;
      }
      f = world_.position_pose(static_cast<std::uint32_t>(m.target));
    }
    if (std::string why; !supports_hold_after(m.object, m.target, &why)) {
      event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: " + why);
      continue;
    }
    if (m.target < 0 && m.else_xy) {
      const Eigen::Isometry3d c = scene_.else_region ? iso(scene_.else_region->pose) : Eigen::Isometry3d::Identity();
      f = c;
      f.translation().x() = (*m.else_xy)[0];
      f.translation().y() = (*m.else_xy)[1];
    } else if (m.target < 0 && !free_else_sample(m.object, f)) {
      event(SimEvent::Kind::Note, "script line " + std::to_string(m.line) + " skipped: no free Else sample");
      continue;
    }
    if (!human_move(m.object, m.target, f, "script line " + std::to_string(m.line))) return;
  }
}

void Runner::human_turn(int step) {
  switch (opts_.human.kind) {
    case HumanModel::Kind::Random: random_turn(); break;
    case HumanModel::Kind::Adversarial: adversarial_turn(); break;
    case HumanModel::Kind::Scripted: scripted_turn(step); break;
  }
}

std::string Runner::culprit(const double* a, const double* b) {
  const double res = scene_.planner.resolution;
  std::string who;
  checker_->set_objects({});
  if (!checker_->motion_valid(a, b, res)) {
    who = "a static obstacle or the robot itself";
  } else {
    for (int j = 0; j < n_; ++j) {
      if (j == w_.held) continue;
      checker_->set_objects({{world_.object_shape(j), world_.object_shape_pose(j, w_.frame[static_cast<std::size_t>(j)])}});
      if (!checker_->motion_valid(a, b, res))
        who += (who.empty() ? "" : ", ") + scene_.objects[static_cast<std::size_t>(j)].name + " at " + where(j);
    }
    if (who.empty()) who = "the objects together";
  }
  set_world_objects(-1);
  return who;
}

bool Runner::follow(const std::vector<std::vector<double>>& path, const std::string& what) {
  set_world_objects(-1);
  const double res = scene_.planner.resolution;
  std::vector<std::array<double, 3>> trace;
  auto tcp = [&](const double* q) {
    const Eigen::Vector3d p = world_.fk(q).translation();
    trace.push_back({p.x(), p.y(), p.z()});
  };
  double cost = 0;
  bool collided = false;
  std::optional<RecordedCollision> where_hit;
  if (keep_trace_ && !path.empty()) tcp(path.front().data());
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double* a = path[k].data();
    const double* b = path[k + 1].data();
    cost += metric_(a, b, static_cast<std::uint32_t>(world_.dof()));
    if (!collided && !checker_->motion_valid(a, b, res)) {
      collided = true;
      where_hit = rec_.find_collision(*checker_, a, b, res, static_cast<int>(k), w_.held);
      issue(SimIssue::Collision, what + ": segment " + std::to_string(k + 1) + " of " + std::to_string(path.size() - 1) +
                                     " collides with " + culprit(a, b));
    }
    if (keep_trace_) {
      double span = 0;
      for (std::size_t j = 0; j < path[k].size(); ++j) span = std::max(span, std::fabs(b[j] - a[j]));
      const int pieces = std::max(1, static_cast<int>(std::ceil(span / 0.05)));
      Config qi(path[k].size());
      for (int s = 1; s <= pieces; ++s) {
        const double u = static_cast<double>(s) / pieces;
        for (std::size_t j = 0; j < qi.size(); ++j) qi[j] = a[j] + u * (b[j] - a[j]);
        tcp(qi.data());
      }
    }
  }
  if (path.size() == 1 && !checker_->valid(path.front())) {
    where_hit = rec_.find_collision(*checker_, path.front().data(), path.front().data(), res, 0, w_.held);
    collided = true;
    issue(SimIssue::Collision, what + ": the configuration collides");
  }
  if (!path.empty()) w_.q = path.back();
  if (w_.held >= 0) w_.frame[static_cast<std::size_t>(w_.held)] = held_frame(w_.q, w_.held, w_.grasp);
  run_.cost += cost;
  if (keep_trace_ && trace.size() > 1) run_.tcp_trace.push_back(std::move(trace));
  event(SimEvent::Kind::Robot, what + " cost " + fmt(cost) + " (total " + fmt(run_.cost) + ")");
  rec_.motion(what, path, w_.held, w_.grasp, cost, run_.cost, std::move(where_hit));
  return true;
}

bool Runner::execute(const rt::Decision& d) {
  const rt::Action& a = d.action;
  const int i = static_cast<int>(a.object);
  const std::string name = scene_.objects[a.object].name;
  switch (a.kind) {
    case rt::ActionKind::Transit:
    case rt::ActionKind::Transfer: {
      // The target configuration: the canonical pre-grasp of the object's actual position
      // (transit) or the pre-place of the location (transfer); for an object at an Else pose
      // that is no sample, its pre-grasp there, computed now (paper Sec. V-B).
      int p = -1;
      Config target;
      bool runtime_target = false;
      if (a.kind == rt::ActionKind::Transit) {
        p = position_of(w_.frame[a.object]);
        if (p < 0) {
          std::string why;
          std::optional<Config> pre = runtime_pregrasp(i, static_cast<int>(a.grasp), why);
          if (!pre) {
            issue(SimIssue::UnreachableElse, d.name + ": " + name + " is at " + where(i) + ", an Else pose that is not a sample, where " +
                                                 scene_.grasps[a.grasp].name + " is infeasible: " + why);
            return false;
          }
          target = std::move(*pre);
          runtime_target = true;
        }
      } else {
        p = static_cast<int>(a.location);
      }
      if (!runtime_target) {
        const std::vector<double>* cfg = grasp_config(static_cast<std::uint32_t>(p), a.grasp, a.object);
        if (!cfg) {
          issue(SimIssue::NoWitness, d.name + ": no canonical pre-grasp configuration for " + world_.position_name(static_cast<std::uint32_t>(p)));
          return false;
        }
        target = *cfg;
      }
      auto arrived = [&](bool ok) {
        w_.q_runtime = runtime_target;
        if (runtime_target) rt_target_ = RuntimeTarget{i, static_cast<int>(a.grasp), w_.frame[a.object], target};
        else rt_target_.reset();
        return ok;
      };
      if (max_norm(w_.q, target) <= kExact) return arrived(follow({w_.q}, d.name));  // already there
      std::string reason;
      if (runtime_target) {
        reason = name + " is at an off-sample Else pose " + xy_text(w_.frame[a.object]);
      } else {
        // The decision's motion if it fits, else another witness of the row from here to there.
        std::vector<const std::vector<std::vector<double>>*> cands;
        if (d.path >= 0) cands.push_back(&t_.paths[static_cast<std::size_t>(d.path)].waypoints);
        if (d.row >= 0)
          for (std::uint32_t pi : t_.rows[static_cast<std::size_t>(d.row)].paths) cands.push_back(&t_.paths[pi].waypoints);
        const std::vector<std::vector<double>>* fit = nullptr;
        for (const auto* c : cands)
          if (!c->empty() && max_norm(c->front(), w_.q) <= kExact && max_norm(c->back(), target) <= kExact) {
            fit = c;
            break;
          }
        if (fit) {
          // A witness assumes the objects in Else stand at the samples; one that only objects
          // at other Else poses block is replaced by a run-time plan (a collision with anything
          // else is executed and reported).
          const std::string blockers = any_off_sample() ? blocked_off_sample(*fit) : std::string();
          if (blockers.empty()) return arrived(follow(*fit, d.name));
          reason = "the witness is blocked by " + blockers;
        } else if (w_.q_runtime) {
          reason = "no witness starts at the joints a run-time motion ended at";
        } else {
          issue(SimIssue::NoWitness, d.name + ": no witness motion of the row goes from the current joints to " +
                                         world_.position_name(static_cast<std::uint32_t>(p)) +
                                         (d.motion.empty() ? " (the decision has no motion)" : ""));
          return false;
        }
      }
      if (!plan_and_follow(target, d.name, reason, runtime_target ? i : -1, runtime_target ? static_cast<int>(a.grasp) : -1))
        return false;
      return arrived(true);
    }
    case rt::ActionKind::Grab: {
      const int p = position_of(w_.frame[a.object]);
      if (p < 0) {
        // At an off-sample Else pose: the hand must be at the run-time pre-grasp of it, and
        // the primitive still feasible (another object may have been put next to it).
        if (!rt_target_ || rt_target_->object != i || rt_target_->grasp != static_cast<int>(a.grasp) ||
            !same_pose(rt_target_->frame, w_.frame[a.object]) || max_norm(rt_target_->q, w_.q) > kExact) {
          issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-grasp of " + name + " at " + where(i));
          return false;
        }
        std::string why;
        if (!approach_ok(i, static_cast<int>(a.grasp), w_.q, why)) {
          issue(SimIssue::UnreachableElse, d.name + ": " + name + " at " + where(i) + ": " + why);
          return false;
        }
      } else {
        const std::vector<double>* cfg = grasp_config(static_cast<std::uint32_t>(p), a.grasp, a.object);
        if (!cfg || max_norm(*cfg, w_.q) > kExact) {
          issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-grasp of " + name + " at " + where(i));
          return false;
        }
      }
      rt_target_.reset();
      w_.held = i;
      w_.grasp = static_cast<int>(a.grasp);
      w_.frame[a.object] = held_frame(w_.q, i, w_.grasp);
      run_.cost += scene_.costs.grasp;
      event(SimEvent::Kind::Robot, d.name + " cost " + fmt(scene_.costs.grasp) + " (total " + fmt(run_.cost) + ")");
      rec_.primitive(d.name, i, w_.grasp, w_.frame[a.object], scene_.costs.grasp, run_.cost);
      return true;
    }
    case rt::ActionKind::Drop: {
      const std::vector<double>* cfg = grasp_config(a.location, a.grasp, a.object);
      if (w_.held != i || !cfg || max_norm(*cfg, w_.q) > kExact) {
        issue(SimIssue::NoWitness, d.name + ": the hand is not at the pre-place of " + scene_.locations[a.location].name +
                                       " holding " + name);
        return false;
      }
      w_.frame[a.object] = world_.position_pose(a.location);
      w_.held = -1;
      w_.grasp = -1;
      run_.cost += scene_.costs.place;
      event(SimEvent::Kind::Robot, d.name + " cost " + fmt(scene_.costs.place) + " (total " + fmt(run_.cost) + ")");
      rec_.primitive(d.name, i, static_cast<int>(a.grasp), w_.frame[a.object], scene_.costs.place, run_.cost);
      return true;
    }
  }
  return false;
}

SimRun Runner::run(int index, bool keep_trace) {
  run_ = SimRun{};
  keep_trace_ = keep_trace;
  rng_.s = opts_.seed ^ (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(index) + 1));
  rng_.next();
  // The initial world: objects at their locations (or their Else pose, else the first free
  // Else sample), the hand empty at home.
  w_ = WorldState{};
  rt_target_.reset();
  w_.q = world_.home();
  w_.frame.assign(static_cast<std::size_t>(n_), Eigen::Isometry3d::Identity());
  for (int i = 0; i < n_; ++i) {
    const Object& o = scene_.objects[static_cast<std::size_t>(i)];
    if (o.initial >= 0) w_.frame[static_cast<std::size_t>(i)] = world_.position_pose(static_cast<std::uint32_t>(o.initial));
    else if (o.else_pose) w_.frame[static_cast<std::size_t>(i)] = iso(*o.else_pose);
    else {
      w_.frame[static_cast<std::size_t>(i)] = Eigen::Translation3d(1e3 * (i + 1), 0, 0) * Eigen::Isometry3d::Identity();
      Eigen::Isometry3d f;
      if (free_else_sample(i, f)) w_.frame[static_cast<std::size_t>(i)] = f;
    }
  }
  ex_.reset();
  if (opts_.record_runs > 0) rec_.start(w_.q, w_.frame);  // else the recorder stays off
  if (!observe("the start")) {
    run_.record = rec_.finish();
    return std::move(run_);
  }

  bool stopped = false;  // ended by an issue
  for (int step = 1;; ++step) {
    if (oracle_.accepting(ex_.dfa_state())) {
      run_.completed = true;
      break;
    }
    human_turn(step);
    if (!run_.issues.empty() && run_.issues.back().kind == SimIssue::ObservationMismatch) {
      stopped = true;
      break;
    }
    const rt::Decision d = ex_.next();
    if (d.status == rt::DecisionStatus::Done) {
      run_.completed = true;
      break;
    }
    if (d.status == rt::DecisionStatus::NoAction || d.status == rt::DecisionStatus::NoProgress) {
      event(SimEvent::Kind::Note, std::string("executive: ") + rt::to_string(d.status) + " (" + d.reason + ")");
      break;
    }
    if (step > opts_.max_steps) {
      event(SimEvent::Kind::Note, "step limit " + std::to_string(opts_.max_steps) + " reached");
      break;
    }
    if (!d.guaranteed) {
      if (!run_.guarantee_lost) event(SimEvent::Kind::Note, "executive: not guaranteed (" + d.reason + ")");
      run_.guarantee_lost = true;
    }
    ++run_.robot_actions;
    if (!execute(d)) {
      stopped = true;
      break;
    }
    const rt::AbstractState before = ex_.state();
    rt::ObserveResult r = observe_world();
    if (!r.ok || !r.robot_action_confirmed) {
      issue(SimIssue::ObservationMismatch,
            d.name + ": the observation after it " +
                (r.ok ? "maps to " + rt::state_name(t_, r.state) + ", not the action's successor of " + rt::state_name(t_, before)
                      : "was refused: " + r.error));
      stopped = true;
      break;
    }
  }
  const bool within_k = run_.human_moves <= static_cast<int>(t_.human_moves);
  if (run_.guarantee_lost && within_k)
    issue(SimIssue::Unguaranteed, "the executive lost its guarantee although the human moved " +
                                      std::to_string(run_.human_moves) + " <= k times");
  if (!run_.guarantee_lost && within_k) {
    if (!run_.completed && !stopped) issue(SimIssue::NotCompleted, "the executive never said done");
    if (run_.cost > t_.value + kCostSlack) {
      if (run_.planned_motions > 0)
        issue(SimIssue::PlannedOverBound, "executed cost " + fmt(run_.cost, 6) + " > E_p = " + fmt(t_.value, 6) + " with " +
                                              std::to_string(run_.planned_motions) + " run-time planned motion(s)");
      else
        issue(SimIssue::CostOverBound, "executed cost " + fmt(run_.cost, 6) + " > E_p = " + fmt(t_.value, 6));
    }
  }
  run_.record = rec_.finish();
  return std::move(run_);
}

// ---------------------------------------------------------------------------------------
// Figures (hand-written SVG; deterministic number formatting).

struct Xy {
  double x = 0, y = 0;
};

std::vector<Xy> hull(std::vector<Xy> pts) {
  std::sort(pts.begin(), pts.end(), [](const Xy& a, const Xy& b) { return std::pair(a.x, a.y) < std::pair(b.x, b.y); });
  if (pts.size() < 3) return pts;
  auto cross = [](const Xy& o, const Xy& a, const Xy& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::vector<Xy> h(2 * pts.size());
  std::size_t k = 0;
  for (const Xy& p : pts) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

// Points on the surface of a shape (enough for its footprint from above), in its frame.
std::vector<Eigen::Vector3d> shape_points(const Shape& s) {
  std::vector<Eigen::Vector3d> pts;
  auto ring = [&](double r, double z) {
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / 24;
      pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  };
  switch (s.kind) {
    case Shape::Kind::Box:
      for (int k = 0; k < 8; ++k)
        pts.emplace_back((k & 1 ? 0.5 : -0.5) * s.size[0], (k & 2 ? 0.5 : -0.5) * s.size[1], (k & 4 ? 0.5 : -0.5) * s.size[2]);
      break;
    case Shape::Kind::Cylinder:
      ring(s.radius, -s.length / 2);
      ring(s.radius, s.length / 2);
      break;
    case Shape::Kind::Capsule:
      for (double z : {-s.length / 2, s.length / 2})
        for (double dz : {-s.radius, 0.0, s.radius}) ring(s.radius, z + dz);
      break;
    case Shape::Kind::Sphere:
      ring(s.radius, 0);
      break;
    case Shape::Kind::Mesh: {  // every vertex (the footprint is their hull); a marker if unreadable
      Assimp::Importer importer;
      const aiScene* sc = importer.ReadFile(s.mesh, 0);
      if (!sc) break;
      for (unsigned m = 0; m < sc->mNumMeshes; ++m)
        for (unsigned v = 0; v < sc->mMeshes[m]->mNumVertices; ++v) {
          const aiVector3D& a = sc->mMeshes[m]->mVertices[v];
          pts.emplace_back(a.x * s.scale[0], a.y * s.scale[1], a.z * s.scale[2]);
        }
      break;
    }
  }
  return pts;
}

class Svg {
 public:
  Svg(double w, double h) : w_(w), h_(h) {
    o_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(w, 0)
       << "\" height=\"" << fmt(h, 0) << "\" viewBox=\"0 0 " << fmt(w, 0) << " " << fmt(h, 0)
       << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  }
  void raw(const std::string& s) { o_ << s << "\n"; }
  void polygon(const std::vector<Xy>& p, const std::string& style) {
    o_ << "<polygon points=\"" << points(p) << "\" " << style << "/>\n";
  }
  void polyline(const std::vector<Xy>& p, const std::string& style) {
    o_ << "<polyline points=\"" << points(p) << "\" fill=\"none\" " << style << "/>\n";
  }
  void circle(Xy c, double r, const std::string& style) {
    o_ << "<circle cx=\"" << fmt(c.x, 1) << "\" cy=\"" << fmt(c.y, 1) << "\" r=\"" << fmt(r, 1) << "\" " << style << "/>\n";
  }
  void line(Xy a, Xy b, const std::string& style) {
    o_ << "<line x1=\"" << fmt(a.x, 1) << "\" y1=\"" << fmt(a.y, 1) << "\" x2=\"" << fmt(b.x, 1) << "\" y2=\"" << fmt(b.y, 1)
       << "\" " << style << "/>\n";
  }
  void text(Xy at, const std::string& s, const std::string& style = "") {
    o_ << "<text x=\"" << fmt(at.x, 1) << "\" y=\"" << fmt(at.y, 1) << "\" " << style << ">" << escape(s) << "</text>\n";
  }
  std::string finish() {
    o_ << "</svg>\n";
    return o_.str();
  }
  static std::string escape(const std::string& s) {
    std::string r;
    for (char c : s) {
      switch (c) {
        case '<': r += "&lt;"; break;
        case '>': r += "&gt;"; break;
        case '&': r += "&amp;"; break;
        case '"': r += "&quot;"; break;
        default: r += c;
      }
    }
    return r;
  }

 private:
  static std::string points(const std::vector<Xy>& p) {
    std::string s;
    for (const Xy& q : p) s += (s.empty() ? "" : " ") + fmt(q.x, 1) + "," + fmt(q.y, 1);
    return s;
  }
  double w_, h_;
  std::ostringstream o_;
};

std::string scene_svg(const Scene& scene, const World& world, const SimRun* first) {
  // World geometry projected on the xy plane.
  std::vector<std::pair<std::string, std::vector<Xy>>> obstacles;
  std::vector<std::pair<std::string, Xy>> markers;
  std::vector<Xy> all;
  for (const Obstacle& ob : scene.world) {
    const Eigen::Isometry3d t = iso(ob.pose);
    std::vector<Xy> pts;
    for (const Eigen::Vector3d& p : shape_points(ob.shape)) {
      const Eigen::Vector3d w = t * p;
      pts.push_back({w.x(), w.y()});
    }
    if (pts.empty()) markers.emplace_back(ob.name, Xy{t.translation().x(), t.translation().y()});
    else obstacles.emplace_back(ob.name, hull(pts));
  }
  std::vector<Xy> region;
  if (scene.else_region) {
    const Eigen::Isometry3d c = iso(scene.else_region->pose);
    const double sx = scene.else_region->size[0] / 2, sy = scene.else_region->size[1] / 2;
    for (auto [x, y] : {std::pair(-sx, -sy), std::pair(sx, -sy), std::pair(sx, sy), std::pair(-sx, sy)}) {
      const Eigen::Vector3d w = c * Eigen::Vector3d(x, y, 0);
      region.push_back({w.x(), w.y()});
    }
  }
  std::vector<std::vector<Xy>> traces;
  if (first)
    for (const auto& tr : first->tcp_trace) {
      std::vector<Xy> pl;
      for (const auto& p : tr) pl.push_back({p[0], p[1]});
      traces.push_back(std::move(pl));
    }
  const Eigen::Vector3d base = iso(scene.robot.base).translation();
  all.push_back({base.x(), base.y()});
  for (std::uint32_t p = 0; p < world.num_positions(); ++p)
    all.push_back({world.position_pose(p).translation().x(), world.position_pose(p).translation().y()});
  for (const Xy& p : region) all.push_back(p);
  for (const auto& tr : traces) all.insert(all.end(), tr.begin(), tr.end());
  // Obstacles only widen the view moderately (a large table should not shrink everything).
  double x0 = all.front().x, x1 = x0, y0 = all.front().y, y1 = y0;
  for (const Xy& p : all) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  for (const auto& [n, h] : obstacles)
    for (const Xy& p : h) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double margin = 0.05 + 0.05 * std::max(x1 - x0, y1 - y0);
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const double span = std::max({x1 - x0, y1 - y0, 1e-3});
  const double scale = 640 / span;
  const double W = (x1 - x0) * scale, H = (y1 - y0) * scale + 40;
  auto px = [&](Xy p) { return Xy{(p.x - x0) * scale, 30 + (y1 - p.y) * scale}; };
  auto pxs = [&](const std::vector<Xy>& v) {
    std::vector<Xy> r;
    for (const Xy& p : v) r.push_back(px(p));
    return r;
  };

  Svg s(std::max(W, 320.0), H);
  s.text({8, 18}, scene.name + " from above (x right, y up; 1 m = " + fmt(scale, 0) + " px)" +
                      (first ? "; objects at their start, TCP trace of run 1" : ""), "font-size=\"13\"");
  for (const auto& [n, h] : obstacles) {
    s.polygon(pxs(h), "fill=\"#d9d9d9\" fill-opacity=\"0.6\" stroke=\"#888\"");
    Xy c{0, 0};
    for (const Xy& p : h) c.x += p.x / static_cast<double>(h.size()), c.y += p.y / static_cast<double>(h.size());
    s.text(px(c), n, "fill=\"#555\" text-anchor=\"middle\"");
  }
  for (const auto& [n, m] : markers) {
    s.circle(px(m), 4, "fill=\"#888\"");
    s.text(px(m), n + " (mesh)", "fill=\"#555\" dx=\"6\"");
  }
  if (!region.empty()) {
    s.polygon(pxs(region), "fill=\"#fff3cd\" stroke=\"#c9a227\" stroke-dasharray=\"6,3\"");
    s.text(px(region[3]), "Else", "fill=\"#8a6d00\" dy=\"-4\"");
  }
  for (std::uint32_t p = 0; p < world.num_positions(); ++p) {
    const Eigen::Vector3d c = world.position_pose(p).translation();
    if (p < world.num_locations()) {
      s.circle(px({c.x(), c.y()}), 7, "fill=\"#cfe2ff\" stroke=\"#0d6efd\"");
      s.text(px({c.x(), c.y()}), scene.locations[p].name, "fill=\"#0d3c91\" dx=\"9\" dy=\"4\"");
    } else {
      const Xy q = px({c.x(), c.y()});
      s.line({q.x - 4, q.y - 4}, {q.x + 4, q.y + 4}, "stroke=\"#c9a227\" stroke-width=\"2\"");
      s.line({q.x - 4, q.y + 4}, {q.x + 4, q.y - 4}, "stroke=\"#c9a227\" stroke-width=\"2\"");
      s.text(q, "s" + std::to_string(p - world.num_locations()), "fill=\"#8a6d00\" dx=\"6\" dy=\"-4\" font-size=\"9\"");
    }
  }
  // Objects at their initial poses.
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    Eigen::Isometry3d f;
    if (o.initial >= 0) f = world.position_pose(static_cast<std::uint32_t>(o.initial));
    else if (o.else_pose) f = iso(*o.else_pose);
    else continue;
    const Eigen::Isometry3d c = world.object_shape_pose(static_cast<int>(i), f);
    std::vector<Xy> pts;
    for (const Eigen::Vector3d& p : shape_points(o.shape)) {
      const Eigen::Vector3d w = c * p;
      pts.push_back({w.x(), w.y()});
    }
    if (pts.size() < 3) continue;
    s.polygon(pxs(hull(pts)), "fill=\"#6c757d\" fill-opacity=\"0.35\" stroke=\"#343a40\"");
    s.text(px({c.translation().x(), c.translation().y()}), o.name, "fill=\"#343a40\" dx=\"-9\" dy=\"-9\" font-size=\"9\"");
  }
  s.circle(px({base.x(), base.y()}), 6, "fill=\"#333\"");
  s.text(px({base.x(), base.y()}), "robot base", "fill=\"#333\" dx=\"8\" dy=\"12\"");
  for (std::size_t k = 0; k < traces.size(); ++k) {
    s.polyline(pxs(traces[k]), "stroke=\"#d63384\" stroke-width=\"1.5\" stroke-opacity=\"0.8\"");
    if (!traces[k].empty()) s.circle(px(traces[k].back()), 2.5, "fill=\"#d63384\"");
  }
  return s.finish();
}

std::string cost_svg(const SimReport& rep, const std::string& title) {
  const double W = 720, H = 360, l = 60, r = 20, t = 36, b = 44;
  double ymax = rep.bound;
  for (const SimRun& run : rep.runs) ymax = std::max(ymax, run.cost);
  if (!std::isfinite(ymax) || ymax <= 0) ymax = 1;
  ymax *= 1.1;
  const std::size_t n = rep.runs.size();
  auto X = [&](std::size_t i) { return l + (W - l - r) * (n <= 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(n - 1)); };
  auto Y = [&](double c) { return t + (H - t - b) * (1 - c / ymax); };
  Svg s(W, H);
  s.text({8, 18}, title, "font-size=\"13\"");
  s.line({l, t}, {l, H - b}, "stroke=\"#333\"");
  s.line({l, H - b}, {W - r, H - b}, "stroke=\"#333\"");
  for (int k = 0; k <= 4; ++k) {
    const double c = ymax * k / 4;
    s.line({l - 4, Y(c)}, {l, Y(c)}, "stroke=\"#333\"");
    s.text({l - 6, Y(c) + 4}, fmt(c, 1), "text-anchor=\"end\"");
  }
  s.text({l, H - b + 16}, "1", "text-anchor=\"middle\"");
  s.text({W - r, H - b + 16}, std::to_string(n), "text-anchor=\"middle\"");
  s.text({(l + W - r) / 2, H - 8}, "run", "text-anchor=\"middle\"");
  s.text({14, (t + H - b) / 2}, "cost", "text-anchor=\"middle\" transform=\"rotate(-90 14 " + fmt((t + H - b) / 2, 1) + ")\"");
  if (std::isfinite(rep.bound)) {
    s.line({l, Y(rep.bound)}, {W - r, Y(rep.bound)}, "stroke=\"#dc3545\" stroke-dasharray=\"6,4\"");
    s.text({W - r, Y(rep.bound) - 4}, "E_p = " + fmt(rep.bound), "fill=\"#dc3545\" text-anchor=\"end\"");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const SimRun& run = rep.runs[i];
    bool viol = false, off = false;
    for (const SimIssueRecord& is : run.issues)
      viol = viol || is_violation(is.kind), off = off || is.kind == SimIssue::UnreachableElse || is.kind == SimIssue::PlanFailed;
    const char* style = viol                ? "fill=\"#dc3545\""
                        : off               ? "fill=\"#c9a227\""
                        : !run.completed    ? "fill=\"#888\""
                        : run.planned_motions ? "fill=\"#198754\""
                                            : "fill=\"#0d6efd\"";
    s.circle({X(i), Y(run.cost)}, n > 300 ? 1.5 : 2.5, style);
  }
  s.text({l + 8, t + 12}, "blue: completed, green: with run-time motions, amber: unreachable / no plan, red: violation, grey: other", "fill=\"#555\"");
  return s.finish();
}

// ---------------------------------------------------------------------------------------

std::string human_text(const SimOptions& o, std::uint32_t k) {
  switch (o.human.kind) {
    case HumanModel::Kind::Random:
      return "random (before each robot action, with probability " + fmt(o.human.move_probability, 2) +
             ", one uniformly random move; at most k = " + std::to_string(k) + " per run)";
    case HumanModel::Kind::Adversarial:
      return "adversarial (the game's spoiling strategy; at most k = " + std::to_string(k) + " per run)";
    case HumanModel::Kind::Scripted:
      return "scripted (" + std::to_string(o.human.script.size()) + " lines, k = " + std::to_string(k) + " not enforced)";
  }
  return "?";
}

std::string play_text(const SimRun& run) {
  std::string s;
  for (const SimEvent& e : run.play) {
    const char* tag = e.kind == SimEvent::Kind::Human ? "" : e.kind == SimEvent::Kind::Robot ? "robot " : "note: ";
    s += std::string("      ") + tag + e.text + "\n";
  }
  return s;
}

std::string report_text(const Scene& scene, const rt::StrategyTable& t, const SimOptions& o, const SimReport& rep) {
  std::ostringstream r;
  const std::size_t n = rep.runs.size();
  std::size_t completed = 0, lost = 0, actions_max = 0, planned_completed = 0, motions = 0;
  double cmean = 0, cworst = 0, hmean = 0, amean = 0, pworst = 0, pmean = 0;
  int hmax = 0;
  std::map<SimIssue, int> by_kind;
  for (const SimRun& run : rep.runs) {
    completed += run.completed ? 1 : 0;
    lost += run.guarantee_lost ? 1 : 0;
    motions += static_cast<std::size_t>(run.planned_motions);
    if (run.completed && run.planned_motions > 0) ++planned_completed, pmean += run.cost, pworst = std::max(pworst, run.cost);
    else if (run.completed) cmean += run.cost, cworst = std::max(cworst, run.cost);
    hmean += run.human_moves;
    hmax = std::max(hmax, run.human_moves);
    amean += run.robot_actions;
    actions_max = std::max(actions_max, static_cast<std::size_t>(run.robot_actions));
    for (const SimIssueRecord& is : run.issues) ++by_kind[is.kind];
  }
  const std::size_t plain = completed - planned_completed;
  if (plain) cmean /= static_cast<double>(plain);
  if (planned_completed) pmean /= static_cast<double>(planned_completed);
  if (n) hmean /= static_cast<double>(n), amean /= static_cast<double>(n);
  r << "rsc simulate report\n";
  r << "scene: " << scene.name << "\n";
  r << "strategy: E_p = " << fmt(t.value) << ", E = " << fmt(t.budget) << ", k = " << t.human_moves << ", algorithm "
    << t.algorithm << ", " << t.rows.size() << " rows\n";
  r << "human: " << human_text(o, t.human_moves) << "\n";
  r << "runs: " << n << " (seed " << o.seed << ", at most " << o.max_steps << " robot actions each)\n";
  r << "completed: " << completed << " / " << n << "\n";
  if (plain) {
    r << "cost per completed run without run-time planned motions: mean " << fmt(cmean) << ", worst " << fmt(cworst)
      << " vs E_p " << fmt(t.value);
    if (t.value > 0 && std::isfinite(t.value)) r << " (worst = " << fmt(100 * cworst / t.value, 1) << "% of E_p)";
    r << "\n";
  } else {
    r << "cost per completed run without run-time planned motions: no such run (E_p " << fmt(t.value) << ")\n";
  }
  r << "runs with run-time planned motions (paper Sec. V-B; E_p holds for the Else samples only, docs/simulate.md): "
    << rep.planned_runs << " (" << motions << " motions), of which over E_p: " << rep.planned_over_bound;
  if (planned_completed)
    r << "; completed " << planned_completed << ", cost mean " << fmt(pmean) << ", worst " << fmt(pworst) << " vs E_p "
      << fmt(t.value);
  r << "\n";
  r << "human moves per run: mean " << fmt(hmean, 2) << ", max " << hmax << "\n";
  r << "robot actions per run: mean " << fmt(amean, 2) << ", max " << actions_max << "\n";
  if (lost) r << "runs where the executive said not guaranteed: " << lost << "\n";
  r << "unreachable Else poses (the strategy's grasp infeasible at an object's actual Else pose; not a violation): "
    << rep.unreachable << " runs\n";
  r << "run-time planning failed (no collision-free path found; not a violation): " << rep.plan_failed << " runs\n";
  r << "issues by kind:";
  for (SimIssue k : {SimIssue::Collision, SimIssue::CostOverBound, SimIssue::NotCompleted, SimIssue::NoWitness,
                     SimIssue::ObservationMismatch, SimIssue::Unguaranteed, SimIssue::UnreachableElse, SimIssue::PlanFailed,
                     SimIssue::PlannedOverBound})
    r << (k == SimIssue::Collision ? " " : ", ") << to_string(k) << " " << by_kind[k];
  r << "\n";
  r << "summary: " << n << " runs, " << completed << " completed, worst cost " << (plain ? fmt(cworst) : "-") << " vs E_p "
    << fmt(t.value) << ", runs with run-time planned motions: " << rep.planned_runs << " (worst cost "
    << (planned_completed ? fmt(pworst) : "-") << ", over E_p: " << rep.planned_over_bound << "), unreachable Else: " << rep.unreachable << ", planning failed: " << rep.plan_failed
    << ", violations: " << rep.violations << "\n";
  int shown = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const SimRun& run = rep.runs[i];
    bool viol = false;
    for (const SimIssueRecord& is : run.issues) viol = viol || is_violation(is.kind);
    if (!viol) continue;
    if (shown++ >= o.max_violations_shown) continue;
    r << "violation in run " << (i + 1) << ":\n";
    for (const SimIssueRecord& is : run.issues)
      if (is_violation(is.kind)) r << "    " << to_string(is.kind) << ": " << is.detail << "\n";
    r << "    play:\n" << play_text(run);
  }
  if (shown > o.max_violations_shown)
    r << "(" << (shown - o.max_violations_shown) << " more runs with violations not shown)\n";
  if (!rep.runs.empty()) r << "play of run 1:\n" << play_text(rep.runs.front());
  for (SimIssue k : {SimIssue::UnreachableElse, SimIssue::PlanFailed, SimIssue::PlannedOverBound}) {
    int shown_k = 0;
    for (std::size_t i = 0; i < n && shown_k < 3; ++i)
      for (const SimIssueRecord& is : rep.runs[i].issues)
        if (is.kind == k) {
          if (shown_k++ == 0) r << to_string(k) << " (examples):\n";
          r << "  run " << (i + 1) << ": " << is.detail << "\n";
          break;
        }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!rep.runs[i].planned.empty()) {
      r << "first run with run-time planned motions: run " << (i + 1) << "\n";
      for (const PlannedMotion& pm : rep.runs[i].planned)
        r << "  " << pm.action << ": " << pm.reason << ", " << pm.path.size() << " waypoints, cost " << fmt(pm.cost) << "\n";
      r << "    play:\n" << play_text(rep.runs[i]);
      break;
    }
  return r.str();
}

}  // namespace

const char* to_string(SimIssue i) {
  switch (i) {
    case SimIssue::Collision: return "collision";
    case SimIssue::CostOverBound: return "cost over bound";
    case SimIssue::NotCompleted: return "task not completed";
    case SimIssue::NoWitness: return "no witness motion";
    case SimIssue::ObservationMismatch: return "observation mismatch";
    case SimIssue::Unguaranteed: return "guarantee lost within k";
    case SimIssue::UnreachableElse: return "unreachable Else pose";
    case SimIssue::PlanFailed: return "run-time planning failed";
    case SimIssue::PlannedOverBound: return "over E_p with run-time planned motions";
  }
  return "?";
}

bool is_violation(SimIssue i) {
  switch (i) {
    case SimIssue::Collision:
    case SimIssue::CostOverBound:
    case SimIssue::NotCompleted:
    case SimIssue::NoWitness:
    case SimIssue::ObservationMismatch:
    case SimIssue::Unguaranteed: return true;
    case SimIssue::UnreachableElse:
    case SimIssue::PlanFailed:
    case SimIssue::PlannedOverBound: return false;
  }
  return true;
}

std::optional<std::vector<ScriptedMove>> parse_human_script(const std::string& text, const std::string& name,
                                                            const Scene& scene, Diagnostics& diags) {
  std::vector<ScriptedMove> out;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  bool ok = true;
  while (std::getline(in, line)) {
    ++no;
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ls(line);
    std::string w0;
    if (!(ls >> w0)) continue;  // blank or comment
    auto bad = [&](const std::string& msg) {
      diags.error({name, no, 1}, msg, "lines read `before N: move OBJECT TARGET`, TARGET a location, `else` or `else X Y`");
      ok = false;
    };
    ScriptedMove m;
    m.line = no;
    std::string nstr, verb, obj, tgt;
    if (w0 != "before" || !(ls >> nstr) || nstr.empty() || nstr.back() != ':' || !(ls >> verb) || verb != "move" ||
        !(ls >> obj >> tgt)) {
      bad("cannot read this line");
      continue;
    }
    nstr.pop_back();
    char* end = nullptr;
    const long n = std::strtol(nstr.c_str(), &end, 10);
    if (nstr.empty() || *end != '\0' || n < 1 || n > 1000000) {
      bad("`" + nstr + "` is not a robot action number (1, 2, ...)");
      continue;
    }
    m.before = static_cast<int>(n);
    m.object = -1;
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      if (scene.objects[i].name == obj) m.object = static_cast<int>(i);
    if (m.object < 0) {
      bad("unknown object `" + obj + "`");
      continue;
    }
    if (tgt == "else") {
      m.target = -1;
      double x = 0, y = 0;
      if (ls >> x) {
        if (!(ls >> y)) {
          bad("`else X Y` needs two numbers");
          continue;
        }
        m.else_xy = std::array<double, 2>{x, y};
      }
      if (!scene.else_region) {
        bad("the scene has no Else region");
        continue;
      }
    } else {
      m.target = -2;
      for (std::size_t l = 0; l < scene.locations.size(); ++l)
        if (scene.locations[l].name == tgt) m.target = static_cast<int>(l);
      if (m.target < 0) {
        bad("unknown location `" + tgt + "`");
        continue;
      }
    }
    std::string extra;
    if (ls >> extra) {
      bad("unexpected `" + extra + "` at the end of the line");
      continue;
    }
    out.push_back(std::move(m));
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<SimReport> simulate(const Scene& scene, const World& world,
                                  std::shared_ptr<const rt::StrategyTable> table, const GameSolution* solution,
                                  const SimOptions& opts, Diagnostics& diags) {
  const rt::StrategyTable& t = *table;
  const SrcLoc where{scene.path, 0, 0};
  if (t.objects.size() != scene.objects.size() || t.locations.size() != scene.locations.size() ||
      t.grasps.size() != scene.grasps.size() || t.dof != world.dof() ||
      t.else_samples.size() != world.num_positions() - world.num_locations()) {
    diags.error(where, "the strategy table does not fit the scene (objects, locations, grasps, joints or Else samples differ)",
                "simulate a table with the scene it was compiled from");
    return std::nullopt;
  }
  for (std::size_t i = 0; i < t.objects.size(); ++i)
    if (t.objects[i] != scene.objects[i].name) {
      diags.error(where, "the strategy table's object `" + t.objects[i] + "` is not the scene's `" + scene.objects[i].name + "`");
      return std::nullopt;
    }
  // The Else samples must be the ones the table was compiled for (same seed, same skipped
  // draws): the witnesses end at them.
  for (std::size_t k = 0; k < t.else_samples.size(); ++k) {
    const Eigen::Vector3d w = world.position_pose(world.num_locations() + static_cast<std::uint32_t>(k)).translation();
    const auto& x = t.else_samples[k].xyz;
    if ((w - Eigen::Vector3d(x[0], x[1], x[2])).norm() > 1e-6) {
      diags.error(where, "the strategy table's Else sample " + std::to_string(k) + " is not where the scene puts it",
                  "simulate a table with the scene (and planner seed) it was compiled from");
      return std::nullopt;
    }
  }
  if (opts.runs < 0) {
    diags.error(where, "the number of runs must be >= 0");
    return std::nullopt;
  }
  SimReport rep;
  rep.bound = t.value;
  rep.runs.resize(static_cast<std::size_t>(opts.runs));
  const int threads = std::max(1, std::min(opts.threads, std::max(1, opts.runs)));
  auto work = [&](int w) {
    Runner runner(scene, world, table, solution, opts);
    for (int i = w; i < opts.runs; i += threads) {
      SimRun& run = rep.runs[static_cast<std::size_t>(i)];
      run = runner.run(i, i == 0);
      if (!may_be_recorded(run, i)) run.record.reset();
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < threads; ++w) pool.emplace_back(work, w);
    for (std::thread& th : pool) th.join();
  }
  for (const SimRun& run : rep.runs) {
    bool viol = false, unreachable = false, failed = false, over = false;
    for (const SimIssueRecord& is : run.issues) {
      viol = viol || is_violation(is.kind);
      unreachable = unreachable || is.kind == SimIssue::UnreachableElse;
      failed = failed || is.kind == SimIssue::PlanFailed;
      over = over || is.kind == SimIssue::PlannedOverBound;
    }
    rep.violations += viol ? 1 : 0;
    rep.unreachable += unreachable ? 1 : 0;
    rep.plan_failed += failed ? 1 : 0;
    rep.planned_runs += run.planned_motions > 0 ? 1 : 0;
    rep.planned_over_bound += over ? 1 : 0;
  }
  rep.text = report_text(scene, t, opts, rep);
  if (opts.record_runs > 0) rep.runs_json = runs_json(scene, world, t, opts, rep);
  rep.scene_svg = scene_svg(scene, world, rep.runs.empty() ? nullptr : &rep.runs.front());
  const char* human = opts.human.kind == HumanModel::Kind::Random        ? "random"
                      : opts.human.kind == HumanModel::Kind::Adversarial ? "adversarial"
                                                                         : "scripted";
  rep.cost_svg = cost_svg(rep, scene.name + ": cost per run, " + human + " human, " + std::to_string(opts.runs) +
                                   " runs, seed " + std::to_string(opts.seed));
  return rep;
}

}  // namespace rsc
