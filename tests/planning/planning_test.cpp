// The run-time planning library (rsc/planning.hpp) on the paper's arch, compiled the way a
// controller gets its table (`rsc compile` writes arch.rstrat, the runtime loads it): the
// executive is driven until it asks for planning, the planner answers, and the path is
// checked independently with the compiler's own World built from the scene — starts at the
// joints, ends where the TCP is at the pre-grasp of the object's observed pose (FK), every
// segment collision-free with the objects at their observed poses at a finer resolution than
// the planner's. Also a connecting motion for an arm off home, refusals, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>

#include "compiler/driver/pipeline.hpp"
#include "compiler/world/world.hpp"
#include "lang/scene.hpp"
#include "rsc/executive.hpp"
#include "rsc/planning.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using planning::PlanResult;
using planning::PlanStatus;
using planning::Planner;

const std::string kArch = std::string(RSC_SOURCE_DIR) + "/examples/arch.rscene";
const std::string kLine = std::string(RSC_SOURCE_DIR) + "/examples/line.rscene";

Eigen::Isometry3d iso(const rt::ObjPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]);
  t.linear() = Eigen::Quaterniond(p.quat[3], p.quat[0], p.quat[1], p.quat[2]).normalized().toRotationMatrix();
  return t;
}

rt::ObjPose yawed(double x, double y, double yaw) {
  return {{x, y, 0}, {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)}};
}

double max_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::fabs(a[k] - b[k]));
  return d;
}

class PlanningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Diagnostics diags;
    SourceMap sources;
    const fs::path table = fs::path(RSC_PLANNING_TABLE_DIR) / "arch.rstrat";
    if (!fs::exists(table)) {  // not run by CTest (whose fixture planning.compile_arch made it)
      dir_ = fs::temp_directory_path() / ("rsc_planning_test_" + std::to_string(::getpid()));
      fs::remove_all(dir_);
      CompileOptions o;
      o.out_dir = dir_.string();
      o.threads = 1;
      o.svg = false;
      o.abstraction_json = false;
      const CompileResult r = compile_scene(kArch, o, diags, sources);
      ASSERT_EQ(r.status, CompileResult::Status::Ok) << diags.render(sources);
    }
    rt::LoadResult lr = rt::load_table_file(dir_.empty() ? table.string() : (dir_ / "arch.rstrat").string());
    ASSERT_TRUE(lr.ok()) << lr.message;
    table_ = std::make_shared<const rt::StrategyTable>(std::move(lr.table));
    std::string diag;
    planner_ = Planner::load(kArch, table_, &diag);
    ASSERT_TRUE(planner_) << diag;
    // The independent world: the compiler's, built from the scene with the table's skipped
    // Else draws decoded by the pipeline's own decoder.
    scene_ = load_scene(kArch, fm_, diags, sources);
    ASSERT_TRUE(scene_) << diags.render(sources);
    WorldOptions wo;
    for (const auto& [k, v] : table_->parameters)
      if (k == kElseExcludedParameter) wo.else_excluded = *decode_else_excluded(v);
    world_ = World::build(*scene_, diags, wo);
    ASSERT_TRUE(world_) << diags.render(sources);
  }
  static void TearDownTestSuite() {
    planner_.reset();
    world_.reset();
    scene_.reset();
    table_.reset();
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  static const rt::StrategyTable& t() { return *table_; }
  static int object(const std::string& name) {
    for (std::size_t i = 0; i < t().objects.size(); ++i)
      if (t().objects[i] == name) return static_cast<int>(i);
    return -1;
  }
  // The objects at their initial locations, the hand empty at home.
  static rt::ContinuousObs start() {
    rt::ContinuousObs o;
    for (const Object& ob : scene_->objects) {
      const rt::PlaceGeom& g = t().location_geom[static_cast<std::size_t>(ob.initial)];
      o.objects.push_back({g.xyz, g.quat});
    }
    o.joints = t().home;
    return o;
  }
  // An Else pose of the region far from every sample and every location (not a sample).
  static rt::ObjPose off_sample(double yaw = 0) {
    const ElseRegion& r = *scene_->else_region;
    const double cx = r.pose.xyz[0], cy = r.pose.xyz[1];
    std::optional<rt::ObjPose> best;
    double best_d = 0;
    for (int a = -4; a <= 4; ++a)
      for (int b = -3; b <= 3; ++b) {
        const double x = cx + a * r.size[0] / 10, y = cy + b * r.size[1] / 8;
        double d = 1e9;
        for (const rt::PlaceGeom& s : t().else_samples) d = std::min(d, std::hypot(x - s.xyz[0], y - s.xyz[1]));
        for (const rt::PlaceGeom& l : t().location_geom) d = std::min(d, std::hypot(x - l.xyz[0], y - l.xyz[1]));
        if (d > best_d) best_d = d, best = yawed(x, y, yaw);
      }
    EXPECT_GT(best_d, 0.06);
    return *best;
  }
  // The start with black moved to off_sample(): a transit to it is a Target request.
  static rt::ContinuousObs black_off_sample() {
    rt::ContinuousObs o = start();
    o.objects[static_cast<std::size_t>(object("black"))] = off_sample();
    return o;
  }
  // A planner of the arch with other options (nullptr, with the reason in a failure, if
  // it cannot load).
  static std::unique_ptr<Planner> planner_with(const planning::PlannerOptions& po) {
    std::string diag;
    std::unique_ptr<Planner> p = Planner::load(kArch, table_, &diag, po);
    EXPECT_TRUE(p) << diag;
    return p;
  }

  // Executes Ok decisions as a perfect robot would (motion end, grab, drop) and observes,
  // until the executive asks for planning; the decision is copied out.
  static std::optional<rt::Decision> drive(rt::Executive& ex, rt::ContinuousObs& o, int max_steps = 12) {
    for (int step = 0; step < max_steps; ++step) {
      const rt::ObserveResult& r = ex.observe_continuous(o);
      EXPECT_TRUE(r.ok) << r.error;
      const rt::Decision& d = ex.next();
      if (d.status == rt::DecisionStatus::NeedsPlanning) return d;
      if (d.status != rt::DecisionStatus::Ok) {
        ADD_FAILURE() << "decision " << d.name << ": " << rt::to_string(d.status) << ": " << d.reason;
        return std::nullopt;
      }
      const rt::Action& a = d.action;
      switch (a.kind) {
        case rt::ActionKind::Transit:
        case rt::ActionKind::Transfer: o.joints = d.motion.back(); break;
        case rt::ActionKind::Grab: o.held_object = static_cast<int>(a.object), o.held_grasp = static_cast<int>(a.grasp); break;
        case rt::ActionKind::Drop: {
          const rt::PlaceGeom& g = t().location_geom[a.location];
          o.objects[a.object] = {g.xyz, g.quat};
          o.held_object = o.held_grasp = -1;
          break;
        }
      }
    }
    ADD_FAILURE() << "no NeedsPlanning within " << max_steps << " steps";
    return std::nullopt;
  }

  // The independent checks of a planned path in the observed world `o`.
  static void check_path(const PlanResult& r, const rt::ContinuousObs& o) {
    ASSERT_TRUE(r.ok()) << planning::to_string(r.status) << ": " << r.reason;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), o.joints) << "the path starts at the joints";
    EXPECT_EQ(r.path.back(), r.target);
    std::unique_ptr<CollisionChecker> c = world_->make_checker();
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (int j = 0; j < static_cast<int>(o.objects.size()); ++j)
      if (j != o.held_object)
        objs.emplace_back(world_->object_shape(j), world_->object_shape_pose(j, iso(o.objects[static_cast<std::size_t>(j)])));
    c->set_objects(objs);
    if (o.held_object >= 0) c->set_attached(world_->object_shape(o.held_object), o.held_grasp);
    const double fine = scene_->planner.resolution / 8;  // the planner re-checks at a quarter
    for (std::size_t k = 0; k + 1 < r.path.size(); ++k) {
      EXPECT_TRUE(world_->within_limits(r.path[k + 1].data()));
      EXPECT_TRUE(c->motion_valid(r.path[k].data(), r.path[k + 1].data(), fine))
          << "segment " << k + 1 << " of " << r.path.size() - 1 << " collides: " << c->describe_collision(r.path[k + 1].data());
    }
    double cost = 0;
    for (std::size_t k = 0; k + 1 < r.path.size(); ++k) {
      double s = 0;
      for (std::size_t j = 0; j < r.path[k].size(); ++j) s += (r.path[k + 1][j] - r.path[k][j]) * (r.path[k + 1][j] - r.path[k][j]);
      cost += std::sqrt(s);  // arch: L2 metric, 1 per radian
    }
    EXPECT_NEAR(r.cost, cost, 1e-9);
  }
  // The TCP at the path's end is at the pre-grasp of object i at its observed pose with g:
  // the pre-grasp frame of position 0 moved with the object (an upright object: the lift
  // along its z commutes with a turn about z).
  static void check_pregrasp(const PlanResult& r, const rt::ObjPose& pose, int g) {
    const Eigen::Isometry3d want = iso(pose) * world_->position_pose(0).inverse() * world_->pregrasp_tcp(0, g);
    const Eigen::Isometry3d got = world_->fk(r.path.back());
    EXPECT_LT((got.translation() - want.translation()).norm(), 1e-5);
    EXPECT_LT(Eigen::AngleAxisd(got.rotation().transpose() * want.rotation()).angle(), 1e-4);
    const std::optional<planning::Pose> lib = planner_->pregrasp_tcp(0, static_cast<std::uint32_t>(g), pose);
    ASSERT_TRUE(lib);
    EXPECT_LT((iso(*lib).translation() - want.translation()).norm(), 1e-9);
  }

  static fs::path dir_;
  static std::shared_ptr<const rt::StrategyTable> table_;
  static std::unique_ptr<Planner> planner_;
  static FormulaManager fm_;
  static std::optional<Scene> scene_;
  static std::optional<World> world_;
};
fs::path PlanningTest::dir_;
std::shared_ptr<const rt::StrategyTable> PlanningTest::table_;
std::unique_ptr<Planner> PlanningTest::planner_;
FormulaManager PlanningTest::fm_;
std::optional<Scene> PlanningTest::scene_;
std::optional<World> PlanningTest::world_;

TEST_F(PlanningTest, TargetAtAnElsePoseThatIsNoSample) {
  const int black = object("black");
  ASSERT_GE(black, 0);
  rt::Executive ex(table_);
  rt::ContinuousObs o = black_off_sample();
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->plan.kind, rt::PlanKind::Target) << d->reason;
  ASSERT_EQ(d->action.kind, rt::ActionKind::Transit);
  const int i = static_cast<int>(d->plan.object);
  EXPECT_TRUE(d->plan.target.empty()) << "off-sample: the target depends on the pose";
  const PlanResult r = planner_->plan(*d, o);
  check_path(r, o);
  check_pregrasp(r, o.objects[static_cast<std::size_t>(i)], static_cast<int>(d->plan.grasp));
  EXPECT_EQ(r.connect_waypoints, r.path.size());
  EXPECT_NE(r.reason.find("pre-grasp of " + t().objects[static_cast<std::size_t>(i)] + " at"), std::string::npos) << r.reason;
  // Executed: the hand is at the run-time pre-grasp, which γ cannot know; the controller
  // says so with observe_state, and the executive goes on with the grab.
  o.joints = r.path.back();
  std::optional<rt::AbstractState> v = ex.classify(o, nullptr);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->ee, rt::Ee::elsewhere());
  v->ee = rt::Ee::at(d->plan.object, d->plan.grasp);
  ASSERT_TRUE(ex.observe_state(*v).ok);
  const rt::Decision& next = ex.next();
  EXPECT_EQ(next.action.kind, rt::ActionKind::Grab) << next.name << ": " << next.reason;
  EXPECT_EQ(next.action.object, d->plan.object);
}

TEST_F(PlanningTest, TargetAroundAnObjectTheTableDoesNotKnow) {
  // w2 held up in the middle of the straight motion from the joints to the pre-grasp: the
  // straight motion collides with it (checked independently), the planned path goes around.
  const int black = object("black"), w2 = object("w2");
  rt::Executive ex(table_);
  rt::ContinuousObs o = black_off_sample();
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  const PlanResult direct = planner_->plan(*d, o);
  ASSERT_TRUE(direct.ok()) << direct.reason;
  std::vector<double> mid(direct.target.size());
  for (std::size_t j = 0; j < mid.size(); ++j) mid[j] = (o.joints[j] + direct.target[j]) / 2;
  const Eigen::Vector3d c = world_->fk(mid).translation();
  rt::ContinuousObs o2 = o;
  o2.objects[static_cast<std::size_t>(w2)] = {{c.x(), c.y(), c.z() - 0.05}, {0, 0, 0, 1}};
  std::unique_ptr<CollisionChecker> checker = world_->make_checker();
  checker->set_objects({{world_->object_shape(w2), world_->object_shape_pose(w2, iso(o2.objects[static_cast<std::size_t>(w2)]))}});
  ASSERT_FALSE(checker->motion_valid(o.joints.data(), direct.target.data(), 0.01)) << "the obstacle is not in the way";
  const PlanResult r = planner_->plan(*d, o2);
  check_path(r, o2);
  check_pregrasp(r, o2.objects[static_cast<std::size_t>(black)], static_cast<int>(d->plan.grasp));
  EXPECT_GT(r.path.size(), 2u);
  EXPECT_GT(r.cost, direct.cost);
}

TEST_F(PlanningTest, TargetForAnObjectTurnedAboutZ) {
  // black on Else sample 0, turned by 0.7 rad (beyond grasp_angle_tolerance): the canonical
  // pre-grasp does not fit; the planned one turns with the block.
  const int black = object("black");
  rt::Executive ex(table_);
  rt::ContinuousObs o = start();
  const rt::PlaceGeom& s0 = t().else_samples[0];
  o.objects[static_cast<std::size_t>(black)] = yawed(s0.xyz[0], s0.xyz[1], 0.7);
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->plan.kind, rt::PlanKind::Target) << d->reason;
  const int i = static_cast<int>(d->plan.object);
  ASSERT_EQ(i, black) << d->name;
  const PlanResult r = planner_->plan(*d, o);
  check_path(r, o);
  check_pregrasp(r, o.objects[static_cast<std::size_t>(i)], static_cast<int>(d->plan.grasp));
  // Not the canonical pre-grasp of the sample (that one is for the block unturned).
  for (const rt::GraspConfig& c : t().grasp_configs)
    if (c.position == t().locations.size() && c.grasp == d->plan.grasp) {
      EXPECT_GT(max_norm(c.q, r.target), 0.1);
    }
}

TEST_F(PlanningTest, ConnectFromAnArmJustOffHome) {
  rt::Executive ex(table_);
  rt::ContinuousObs o = start();
  o.joints[0] += t().joint_tolerance + 0.05;
  std::optional<rt::Decision> d = drive(ex, o, 1);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->plan.kind, rt::PlanKind::Connect) << d->reason;
  ASSERT_FALSE(d->motion.empty());
  const PlanResult r = planner_->plan(*d, o);
  check_path(r, o);
  ASSERT_GE(r.connect_waypoints, 2u);
  ASSERT_LE(r.connect_waypoints, r.path.size());
  EXPECT_EQ(r.path[r.connect_waypoints - 1], d->motion.front()) << "the planned part ends at the witness's start";
  EXPECT_EQ(r.path.back(), d->motion.back()) << "then the witness to its end";
  EXPECT_EQ(r.path.size(), r.connect_waypoints + d->motion.size() - 1);
  // Executed: the executive confirms the transit at the canonical pre-grasp.
  o.joints = r.path.back();
  const rt::ObserveResult& ob = ex.observe_continuous(o);
  ASSERT_TRUE(ob.ok) << ob.error;
  EXPECT_TRUE(ob.robot_action_confirmed);
  EXPECT_EQ(ex.next().status, rt::DecisionStatus::Ok);
}

TEST_F(PlanningTest, ClosedLoopEpisodeWithEveryPlannedMotionChecked) {
  // black left turned at an off-sample Else pose, the arm off home: the whole task is played
  // with a perfect robot; every planned motion (free hand and holding) is checked
  // independently, and the task completes.
  const int black = object("black");
  rt::Executive ex(table_);
  rt::ContinuousObs o = start();
  o.objects[static_cast<std::size_t>(black)] = off_sample(0.4);
  o.joints[0] += 0.1;
  int planned = 0, planned_holding = 0;
  bool runtime_at = false, done = false;
  for (int step = 0; step < 30 && !done; ++step) {
    if (runtime_at) {  // the hand at a run-time pre-grasp: γ says ELSE, the executive has AT
      std::optional<rt::AbstractState> v = ex.classify(o, nullptr);
      ASSERT_TRUE(v);
      v->ee = ex.state().ee;
      ASSERT_TRUE(ex.observe_state(*v).ok);
    } else {
      ASSERT_TRUE(ex.observe_continuous(o).ok);
    }
    const rt::Decision& d = ex.next();
    std::vector<std::vector<double>> motion(d.motion.begin(), d.motion.end());
    bool at = false;
    switch (d.status) {
      case rt::DecisionStatus::Done: done = true; continue;
      case rt::DecisionStatus::Ok: break;
      case rt::DecisionStatus::NeedsPlanning: {
        const PlanResult r = planner_->plan(d, o);
        check_path(r, o);
        ++planned;
        if (o.held_object >= 0) ++planned_holding;
        at = d.plan.kind == rt::PlanKind::Target && d.plan.target.empty();
        if (at) check_pregrasp(r, o.objects[d.plan.object], static_cast<int>(d.plan.grasp));
        motion = r.path;
        break;
      }
      case rt::DecisionStatus::NotGuaranteed:
      case rt::DecisionStatus::NoAction:
      case rt::DecisionStatus::NoProgress:
      case rt::DecisionStatus::Executing:  // tick() only
      case rt::DecisionStatus::Stalled:
      case rt::DecisionStatus::Diverged:
      case rt::DecisionStatus::NotObserved:
      case rt::DecisionStatus::ObservationRefused: FAIL() << d.name << ": " << rt::to_string(d.status) << ": " << d.reason;
    }
    const rt::Action& a = d.action;
    switch (a.kind) {
      case rt::ActionKind::Transit:
      case rt::ActionKind::Transfer: o.joints = motion.back(); break;
      case rt::ActionKind::Grab: o.held_object = static_cast<int>(a.object), o.held_grasp = static_cast<int>(a.grasp); break;
      case rt::ActionKind::Drop:
        o.objects[a.object] = {t().location_geom[a.location].xyz, t().location_geom[a.location].quat};
        o.held_object = o.held_grasp = -1;
        break;
    }
    runtime_at = at || (runtime_at && a.kind != rt::ActionKind::Grab);
    if (at) ex.action_done();
  }
  EXPECT_TRUE(done);
  EXPECT_GE(planned, 3) << "connect from off home, target for black, connect holding black";
  EXPECT_GE(planned_holding, 1);
  EXPECT_EQ(planner_->roadmaps_built(), 2u) << "the free hand and black held with top";
}

TEST_F(PlanningTest, Deterministic) {
  rt::Executive ex(table_);
  rt::ContinuousObs o = start();
  o.objects[static_cast<std::size_t>(object("black"))] = off_sample(0.3);
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  std::string diag;
  std::unique_ptr<Planner> other = Planner::load(kArch, table_, &diag);
  ASSERT_TRUE(other) << diag;
  const PlanResult a = planner_->plan(*d, o), b = other->plan(*d, o), c = planner_->plan(*d, o);
  ASSERT_TRUE(a.ok()) << a.reason;
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.path, c.path);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(other->roadmaps_built(), 1u) << "one roadmap (free hand), built on first use";
}

// Perception noise can report an object resting in Else a few millimetres below the table.
// The planner plans it as resting on its support (PlannerOptions::support_snap): the
// pre-grasp is the one at the true resting pose. Without the snap the held object's lift
// sweeps through the table and the grasp is called infeasible.
TEST_F(PlanningTest, AnObjectSeenBelowItsSupportIsPlannedResting) {
  const int black = object("black");
  rt::Executive ex(table_);
  rt::ContinuousObs o = black_off_sample();
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  ASSERT_EQ(static_cast<int>(d->plan.object), black) << d->name;
  const rt::ObjPose resting = o.objects[static_cast<std::size_t>(black)];
  rt::ContinuousObs low = o;
  low.objects[static_cast<std::size_t>(black)].xyz[2] -= 0.005;
  const PlanResult r = planner_->plan(*d, low);
  ASSERT_TRUE(r.ok()) << planning::to_string(r.status) << ": " << r.reason;
  check_pregrasp(r, resting, static_cast<int>(d->plan.grasp));
  planning::PlannerOptions off;
  off.support_snap = 0;
  std::unique_ptr<Planner> literal = planner_with(off);
  ASSERT_TRUE(literal);
  EXPECT_TRUE(literal->plan(*d, o).ok()) << "resting exactly: no snap needed";
  const PlanResult r0 = literal->plan(*d, low);
  EXPECT_EQ(r0.status, PlanStatus::ApproachCollides) << r0.reason;
  // Farther below than the snap (2 cm: not noise) the pose is taken as seen.
  rt::ContinuousObs sunk = o;
  sunk.objects[static_cast<std::size_t>(black)].xyz[2] -= 0.02;
  EXPECT_FALSE(planner_->plan(*d, sunk).ok());
}

// With a perception error (PlannerOptions::pose_uncertainty) a pre-grasp planned at run time
// must be reached clear of its object displaced that much: a top pre-grasp high above the
// object is, and the plan is the one without it; an uncertainty as large as the object's
// distance from the hand's way in is not, and the refusal says so.
TEST_F(PlanningTest, APoseUncertaintyIsClearedOrRefusedWithItsReason) {
  const int black = object("black");
  rt::Executive ex(table_);
  rt::ContinuousObs o = black_off_sample();
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->plan.kind, rt::PlanKind::Target) << d->reason;
  ASSERT_EQ(static_cast<int>(d->plan.object), black) << d->name;
  const PlanResult plain = planner_->plan(*d, o);
  ASSERT_TRUE(plain.ok()) << plain.reason;
  planning::PlannerOptions po;
  po.pose_uncertainty = 0.007;
  std::unique_ptr<Planner> careful = planner_with(po);
  ASSERT_TRUE(careful);
  const PlanResult r = careful->plan(*d, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.path, plain.path);
  int refused = 0;
  for (double u : {0.05, 0.1, 0.2, 0.4}) {
    po.pose_uncertainty = u;
    std::unique_ptr<Planner> p = planner_with(po);
    ASSERT_TRUE(p);
    const PlanResult q = p->plan(*d, o);
    if (q.ok()) {
      EXPECT_EQ(q.path, plain.path) << u;
      continue;
    }
    ++refused;
    EXPECT_EQ(q.status, PlanStatus::ApproachCollides) << u << ": " << q.reason;
    EXPECT_NE(q.reason.find("pose_uncertainty"), std::string::npos) << q.reason;
    EXPECT_FALSE(q.blocked_by.empty());
  }
  EXPECT_GT(refused, 0) << "an object 40 cm off its seen pose lies in the hand's way";
}

TEST_F(PlanningTest, InfeasibleTargetsSayWhy) {
  const int black = object("black"), w1 = object("w1");
  rt::Executive ex(table_);
  rt::ContinuousObs o = black_off_sample();
  std::optional<rt::Decision> d = drive(ex, o);
  ASSERT_TRUE(d);
  ASSERT_EQ(static_cast<int>(d->plan.object), black) << d->name;
  {  // w1 stands on black: the grasp from above is blocked, by w1
    rt::ContinuousObs o2 = o;
    rt::ObjPose p = o.objects[static_cast<std::size_t>(black)];
    p.xyz[2] += 0.05;
    o2.objects[static_cast<std::size_t>(w1)] = p;
    const PlanResult r = planner_->plan(*d, o2);
    EXPECT_EQ(r.status, PlanStatus::ApproachCollides) << r.reason;
    EXPECT_NE(r.blocked_by.find("w1 at"), std::string::npos) << r.blocked_by;
    EXPECT_TRUE(r.path.empty());
  }
  {  // black out of reach (3 m away): no IK
    rt::ContinuousObs o2 = o;
    o2.objects[static_cast<std::size_t>(black)] = yawed(3.0, -0.45, 0);
    rt::Decision moved = *d;
    moved.plan.pose = o2.objects[static_cast<std::size_t>(black)];
    const PlanResult r = planner_->plan(moved, o2);
    EXPECT_EQ(r.status, PlanStatus::NoIk) << r.reason;
    EXPECT_NE(r.reason.find("no collision-free IK"), std::string::npos) << r.reason;
  }
  {  // the arm's joints collide with an object put where the hand is
    rt::ContinuousObs o2 = o;
    const Eigen::Vector3d tcp = world_->fk(o.joints).translation();
    o2.objects[static_cast<std::size_t>(w1)] = {{tcp.x(), tcp.y(), tcp.z() - 0.05}, {0, 0, 0, 1}};
    const PlanResult r = planner_->plan(*d, o2);
    EXPECT_EQ(r.status, PlanStatus::StartCollides) << r.reason;
    EXPECT_NE(r.blocked_by.find("w1"), std::string::npos) << r.blocked_by;
  }
}

TEST_F(PlanningTest, BadRequestsAreRefused) {
  rt::Executive ex(table_);
  rt::ContinuousObs o = start();
  ASSERT_TRUE(ex.observe_continuous(o).ok);
  const rt::Decision ok = ex.next();
  ASSERT_EQ(ok.status, rt::DecisionStatus::Ok);
  PlanResult r = planner_->plan(ok, o);
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.reason.find("does not ask for planning"), std::string::npos) << r.reason;

  rt::ContinuousObs off = start();
  off.objects[static_cast<std::size_t>(object("black"))] = off_sample();
  std::optional<rt::Decision> d = drive(ex, off);
  ASSERT_TRUE(d);
  rt::ContinuousObs bad = off;
  bad.joints.pop_back();
  EXPECT_EQ(planner_->plan(*d, bad).status, PlanStatus::BadRequest);
  bad = off;
  bad.objects[0].quat = {0, 0, 0, 0};  // a perception system that is not ready
  r = planner_->plan(*d, bad);
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.reason.find("norm"), std::string::npos) << r.reason;
  bad = off;
  bad.held_object = object("w2");
  bad.held_grasp = 0;
  r = planner_->plan(*d, bad);
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.reason.find("hand empty"), std::string::npos) << r.reason;
  bad = off;  // black moved 5 cm since the decision: a stale request
  bad.objects[static_cast<std::size_t>(object("black"))].xyz[0] += 0.05;
  r = planner_->plan(*d, bad);
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.reason.find("since the decision"), std::string::npos) << r.reason;
  bad = off;
  bad.joints[1] = 40;
  r = planner_->plan_to(t().home, bad);
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.reason.find("outside its limits"), std::string::npos) << r.reason;
}

TEST_F(PlanningTest, SceneAndTableMustAgree) {
  std::string diag;
  // another scene
  EXPECT_FALSE(Planner::load(kLine, table_, &diag));
  EXPECT_NE(diag.find("line.rscene:1:1: error: the table was compiled from another scene"), std::string::npos) << diag;
  EXPECT_NE(diag.find("the table's locations (support_1, support_2, top, table_1, table_2) are not the scene's (center,"),
            std::string::npos)
      << diag;
  EXPECT_NE(diag.find("hint: compile the table from this scene"), std::string::npos) << diag;
  // the same scene bytes, but a table whose joints are named differently
  auto renamed = std::make_shared<rt::StrategyTable>(*table_);
  renamed->joints[2].name = "elbow";
  EXPECT_FALSE(Planner::load(kArch, renamed, &diag));
  EXPECT_NE(diag.find("arch.rscene:"), std::string::npos) << diag;
  EXPECT_NE(diag.find("the table's joints"), std::string::npos) << diag;
  EXPECT_NE(diag.find("elbow"), std::string::npos) << diag;
  // Else samples moved (a table compiled with other skipped draws)
  auto moved = std::make_shared<rt::StrategyTable>(*table_);
  moved->else_samples[1].xyz[0] += 0.01;
  EXPECT_FALSE(Planner::load(kArch, moved, &diag));
  EXPECT_NE(diag.find("Else sample 1 is not where the table has it"), std::string::npos) << diag;
  // no table, no scene file
  EXPECT_FALSE(Planner::load(kArch, nullptr, &diag));
  EXPECT_NE(diag.find("no strategy table"), std::string::npos) << diag;
  EXPECT_FALSE(Planner::load(kArch + ".missing", table_, &diag));
  EXPECT_NE(diag.find("error"), std::string::npos) << diag;
}

}  // namespace
}  // namespace rsc
