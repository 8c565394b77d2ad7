// Grasp geometry of World::build (paper Sec. IV-B; docs/semantics.md "Costmap conditions"):
// the positions L+ start with the locations; at each position the canonical pre-grasp of
// every grasp and the GRASP/PLACE sweep of every (object, grasp), and the warnings that say
// why a location cannot be used.
#include <algorithm>
#include <cmath>

#include "compiler/world/build_steps.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

/// GRASP/PLACE sweep of (i, p, g) from the canonical pre-grasp (see World::grasp_ok).
bool sweep(const World& world, const World::Impl& w, CollisionChecker& checker, int i, std::uint32_t p, int g,
           std::vector<Config>& path, std::string* why = nullptr) {
  path.clear();
  const std::optional<Config>& pre = world.pregrasp(p, g);
  if (!pre) return false;
  const int s = w.object_shape[static_cast<std::size_t>(i)];
  const Eigen::Isometry3d obj = world.object_shape_pose(i, w.positions[p]);
  // At the pre-grasp the hand must clear the object standing there, and with the object
  // held the pre-place configuration must be free.
  checker.clear_attached();
  checker.set_objects({{s, obj}});
  const bool clear_of_object = checker.valid(*pre);
  if (!clear_of_object && why != nullptr)
    *why = "at the pre-grasp " + checker.describe_collision(pre->data()) + " (a longer approach `distance` clears it)";
  checker.set_objects({});
  if (!clear_of_object) return false;
  checker.set_attached(s, g);
  const bool held_ok = checker.valid(*pre);
  if (!held_ok && why != nullptr) *why = "holding it at the pre-place, " + checker.describe_collision(pre->data());
  checker.clear_attached();
  if (!held_ok) return false;

  const Eigen::Isometry3d a = world.pregrasp_tcp(p, g), b = world.grasp_tcp(i, p, g);
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  const double len = (b.translation() - a.translation()).norm();
  const double ang = qa.angularDistance(qb);
  const int n = std::max({1, static_cast<int>(std::ceil(len / w.opts.approach_step)),
                          static_cast<int>(std::ceil(ang / 0.05))});
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = w.positions[p].linear() * Eigen::Vector3d(0, 0, w.opts.place_lift);
  path.push_back(*pre);
  Config q = *pre;
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = (1 - t) * a.translation() + t * b.translation();
    target.linear() = qa.slerp(t, qb).toRotationMatrix();
    Config next = q;
    const std::string at = "at step " + std::to_string(k) + " of " + std::to_string(n) + " of the approach (" +
                           format_fixed(100 * t * len, 1) + " cm from the pre-grasp)";
    if (!w.solve(target, next, w.opts.sweep_iterations)) {
      if (why != nullptr) *why = std::string("no IK solution ") + at;
      return false;
    }
    for (std::size_t j = 0; j < w.dof; ++j)
      if (std::abs(next[j] - q[j]) > w.opts.max_joint_step) {
        if (why != nullptr) *why = "joint `" + w.scene.robot.joints[j] + "` jumps by more than " +
                                   format_fixed(w.opts.max_joint_step, 2) + " rad " + at + " (a singularity)";
        return false;
      }
    checker.clear_attached();
    if (!checker.valid(next)) {
      if (why != nullptr) *why = "the free hand collides " + at + ": " + checker.describe_collision(next.data());
      return false;
    }
    checker.set_attached(s, g);
    checker.set_attached_offset(lift);
    const bool ok = checker.valid(next);
    if (!ok && why != nullptr) *why = "holding it, " + at + ": " + checker.describe_collision(next.data());
    checker.set_attached_offset(Eigen::Isometry3d::Identity());
    checker.clear_attached();
    if (!ok) return false;
    path.push_back(next);
    q = next;
  }
  return true;
}

}  // namespace

namespace world_build {

/// Canonical pre-grasps of position p and the primitive flags of every (object, grasp) there.
/// Returns false, with `what` naming the query, when the IK work budget of the build
/// (WorldOptions::max_ik_iterations) is spent before a query; it is checked before every
/// query, so it is exceeded by at most one query's iterations, and deterministically.
bool compute_position(const World& world, World::Impl& w, CollisionChecker& checker, std::uint32_t p,
                      std::string& what) {
  const std::size_t G = w.scene.grasps.size();
  auto spent = [&] { return w.ik_iterations_spent.load(std::memory_order_relaxed) > w.opts.max_ik_iterations; };
  for (std::size_t g = 0; g < G; ++g) {
    auto& slot = w.pregrasp[p * G + g];
    slot.reset();
    if (w.grasp_reference[g] < 0) continue;
    if (spent()) {
      what = "the pre-grasp of " + world.position_name(p) + " with grasp `" + w.scene.grasps[g].name + "`";
      return false;
    }
    slot = world.canonical_ik(world.pregrasp_tcp(p, static_cast<int>(g)));
  }
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    for (std::size_t g = 0; g < G; ++g) {
      const std::size_t f = w.flag_index(static_cast<int>(i), p, static_cast<int>(g));
      w.feasible[f] = 0;
      w.approach[f].clear();
      if (!w.grasp_applies[i][g]) continue;
      if (spent()) {
        what = "the GRASP/PLACE approach of object `" + w.scene.objects[i].name + "` at " + world.position_name(p) +
               " with grasp `" + w.scene.grasps[g].name + "`";
        return false;
      }
      std::vector<Config> path;
      if (sweep(world, w, checker, static_cast<int>(i), p, static_cast<int>(g), path)) {
        w.feasible[f] = 1;
        w.approach[f] = std::move(path);
      }
    }
  }
  return true;
}

/// The error of an exhausted IK work budget (compute_position returned false).
void ik_budget_error(const World::Impl& w, const SrcLoc& where, const std::string& what, Diagnostics& diags) {
  diags.limit_error(where,
              "inverse kinematics used more than " +
                  std::to_string(w.opts.max_ik_iterations) + " solver iterations; stopped before " + what,
              "the IK work grows with (locations + Else draws) x grasps x objects; use fewer locations, grasps or "
              "Else samples");
}

/// Every object could be grasped and placed at p with some grasp.
bool every_object_graspable(const World::Impl& w, std::uint32_t p) {
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    bool any = false;
    for (std::size_t g = 0; g < w.scene.grasps.size() && !any; ++g)
      any = w.feasible[w.flag_index(static_cast<int>(i), p, static_cast<int>(g))] != 0;
    if (!any) return false;
  }
  return true;
}

void resize_grasp_tables(World::Impl& w) {
  const std::size_t P = w.positions.size(), G = w.scene.grasps.size(), n = w.scene.objects.size();
  w.pregrasp.resize(P * G);
  // feasible/approach are indexed with P: rebuild them keeping the values of earlier positions.
  std::vector<std::uint8_t> f(n * P * G, 0);
  std::vector<std::vector<Config>> a(n * P * G);
  const std::size_t oldP = G == 0 || n == 0 ? 0 : w.feasible.size() / (n * G);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t p = 0; p < std::min(oldP, P); ++p)
      for (std::size_t g = 0; g < G; ++g) {
        f[(i * P + p) * G + g] = w.feasible[(i * oldP + p) * G + g];
        a[(i * P + p) * G + g] = std::move(w.approach[(i * oldP + p) * G + g]);
      }
  w.feasible = std::move(f);
  w.approach = std::move(a);
}

void update_position_shapes(World::Impl& w) {
  w.position_shapes.assign(w.positions.size(), {});
  for (std::size_t p = 0; p < w.positions.size(); ++p) {
    auto& list = w.position_shapes[p];
    for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
      PlacedShape ps{w.object_shape[i], w.positions[p] * w.object_shape_pose[i], std::uint64_t{1} << (i % 64)};
      bool dup = false;
      for (PlacedShape& o : list)
        if (!dup && o.shape == ps.shape && o.pose.isApprox(ps.pose, 1e-12)) {
          dup = true;
          o.objects |= ps.objects;
        }
      if (!dup) list.push_back(ps);
    }
  }
}

void place_locations(World::Impl& w) {
  for (const Location& l : w.scene.locations) w.positions.push_back(to_iso(l.pose));
  w.num_locations = static_cast<std::uint32_t>(w.positions.size());
  update_position_shapes(w);
  resize_grasp_tables(w);
}

bool location_grasps(const World& world, World::Impl& w, Diagnostics& diags) {
  auto checker = world.make_checker();
  for (std::uint32_t p = 0; p < w.num_locations; ++p) {
    std::string what;
    if (!compute_position(world, w, *checker, p, what)) {
      ik_budget_error(w, w.scene.locations[p].loc, what, diags);
      return false;
    }
  }
  return true;
}

void explain_unreachable(const World& world, World::Impl& w) {
  const Scene& scene = w.scene;
  const std::size_t G = scene.grasps.size();
  for (std::uint32_t p = 0; p < w.num_locations; ++p) {
    const Location& loc = scene.locations[p];
    bool any = false;
    for (std::size_t g = 0; g < G; ++g) {
      if (w.grasp_reference[g] < 0) continue;
      if (!w.pregrasp[p * G + g]) {
        // Out of reach, or reachable only in collision: say which.
        const std::optional<Config> sol = any_ik(w, world.pregrasp_tcp(p, static_cast<int>(g)));
        std::string why = "the IK solver finds no solution for its pre-grasp within the joint limits (out of reach)";
        std::string hint = "move the location closer to the robot, or shorten the grasp's approach `distance`";
        if (sol) {
          auto ck = world.make_checker();
          why = "every IK solution of its pre-grasp is in collision, e.g. " + ck->describe_collision(sol->data());
          hint = "move the obstacle or the location, change the grasp's approach direction, or list the pair in "
                 "robot.allowed_collisions if it is two robot links that may touch";
        }
        w.grasp_diags.warning(loc.loc, "location `" + loc.name + "` is unreachable with grasp `" + scene.grasps[g].name +
                                           "`: " + why, hint);
        continue;
      }
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (!w.grasp_applies[i][g]) continue;
        if (w.feasible[w.flag_index(static_cast<int>(i), p, static_cast<int>(g))]) {
          any = true;
        } else {
          auto ck = world.make_checker();
          std::vector<Config> unused;
          std::string why;
          sweep(world, w, *ck, static_cast<int>(i), p, static_cast<int>(g), unused, &why);
          w.grasp_diags.warning(loc.loc, "location `" + loc.name + "` is unreachable with grasp `" + scene.grasps[g].name +
                                             "` for object `" + scene.objects[i].name + "`" +
                                             (why.empty() ? std::string() : ": " + why),
                                         "the straight approach from the pre-grasp must be collision-free: change the grasp's "
                                         "approach direction or `distance`, or move what it touches");
        }
      }
    }
    if (!any)
      w.grasp_diags.warning(loc.loc, "location `" + loc.name + "` is unreachable: no object can be grasped or placed there",
                            "see the warnings above for each grasp; a task that needs this location cannot be won");
  }
}

}  // namespace world_build

}  // namespace rsc
