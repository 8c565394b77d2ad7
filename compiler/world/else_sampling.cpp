// The Else samples of World::build (paper Alg. 1 line 4): positions drawn uniformly on the
// scene's `else` region, seeded; a draw is kept when it is far enough from every location and
// earlier sample, clear of static obstacles for every object, every object can be grasped and
// placed there with some grasp, and it is in the way of no other position.
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <random>

#include "compiler/world/build_steps.hpp"
#include "lang/text.hpp"

namespace rsc::world_build {

namespace {

/// An object of shape s standing at `frame` (lifted) is clear of every static obstacle.
bool clear_of_statics(const World::Impl& w, std::size_t object, const Eigen::Isometry3d& frame) {
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = frame.linear() * Eigen::Vector3d(0, 0, w.opts.place_lift);
  const Eigen::Isometry3d pose = lift * frame * w.object_shape_pose[object];
  fcl::CollisionObjectd o(w.shape_geoms[static_cast<std::size_t>(w.object_shape[object])], pose);
  o.computeAABB();
  for (const Part& ob : w.obstacles) {
    fcl::CollisionObjectd s(ob.geom, ob.offset);
    s.computeAABB();
    if (collide(o, s)) return false;
  }
  return true;
}

/// A sample is kept only if no pre-grasp (= pre-place) configuration at it, with the hand
/// free or holding any object its grasp applies to, collides with an object standing at
/// another position, and no other position's such configuration collides with an object
/// standing at it. Otherwise the hand "somewhere else" (docs/semantics.md: every pre-grasp
/// configuration) could only leave under the condition that another Else sample is
/// empty, which never holds once two objects are in Else.
bool blocks_other_positions(const World& world, World::Impl& w, std::uint32_t p) {
  const Scene& scene = w.scene;
  const std::size_t G = scene.grasps.size();
  update_position_shapes(w);
  auto ck = world.make_checker();
  std::vector<std::uint32_t> others;
  for (std::uint32_t q = 0; q < w.positions.size(); ++q)
    if (q != p) others.push_back(q);
  const std::vector<std::uint32_t> only_p{p};
  auto collides = [&](std::uint32_t at, int g, const std::vector<std::uint32_t>& candidates) {
    const auto& cfg = w.pregrasp[at * G + static_cast<std::size_t>(g)];
    if (!cfg) return false;
    ck->clear_attached();
    if (!ck->colliding_positions(cfg->data(), candidates).empty()) return true;
    for (int sh = 0; sh < static_cast<int>(w.shapes.size()); ++sh) {
      if (!world.shape_grasp_applies(sh, g)) continue;
      ck->set_attached(sh, g);
      if (!ck->colliding_positions(cfg->data(), candidates).empty()) return true;
    }
    return false;
  };
  for (int g = 0; g < static_cast<int>(G); ++g) {
    if (collides(p, g, others)) return true;
    for (std::uint32_t q : others)
      if (collides(q, g, only_p)) return true;
  }
  // The same for the GRASP/PLACE sweeps (free hand, and holding the object lifted off its
  // support): an object in Else never stands in the way of a primitive elsewhere, and no
  // primitive at the sample meets an object elsewhere (Costmap::primitive_hits; every
  // third waypoint, about 1.5 cm apart: the motion stage checks them all).
  auto sweep_collides = [&](std::uint32_t at, const std::vector<std::uint32_t>& candidates) {
    Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
    lift.translation() = w.positions[at].linear() * Eigen::Vector3d(0, 0, w.opts.place_lift);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      for (int g = 0; g < static_cast<int>(G); ++g) {
        const auto& path = w.approach[w.flag_index(static_cast<int>(i), at, g)];
        for (std::size_t k = 0; k < path.size(); k += (k + 3 < path.size() ? 3 : 1)) {
          ck->clear_attached();
          if (!ck->colliding_positions(path[k].data(), candidates).empty()) return true;
          ck->set_attached(w.object_shape[i], g);
          ck->set_attached_offset(lift);
          const bool hit = !ck->colliding_positions(path[k].data(), candidates).empty();
          ck->set_attached_offset(Eigen::Isometry3d::Identity());
          if (hit) return true;
        }
      }
    return false;
  };
  if (sweep_collides(p, others)) return true;
  for (std::uint32_t q : others)
    if (sweep_collides(q, only_p)) return true;
  return false;
}

}  // namespace

bool sample_else(const World& world, World::Impl& w, Diagnostics& diags) {
  const Scene& scene = w.scene;
  const WorldOptions& opts = w.opts;
  if (!scene.else_region) return true;
  const ElseRegion& er = *scene.else_region;
  const Eigen::Isometry3d centre = to_iso(er.pose);
  std::mt19937_64 rng(scene.planner.seed ^ 0x9e3779b97f4a7c15ull);
  int kept = 0, draws = 0;
  auto checker = world.make_checker();
  while (kept < er.samples && draws < opts.else_max_draws) {
    ++draws;
    const double u = (unit(rng) - 0.5) * er.size[0], v = (unit(rng) - 0.5) * er.size[1];
    Eigen::Isometry3d pose = centre;
    pose.translation() += centre.linear() * Eigen::Vector3d(u, v, 0);
    bool excluded = false;
    for (const std::array<double, 3>& x : opts.else_excluded)
      excluded = excluded || (pose.translation() - Eigen::Vector3d(x[0], x[1], x[2])).norm() < 1e-9;
    if (excluded) continue;
    bool far = true;
    for (const Eigen::Isometry3d& other : w.positions)
      far = far && (other.translation() - pose.translation()).norm() >= er.min_separation;
    if (!far) continue;
    bool clear = true;
    for (std::size_t i = 0; i < scene.objects.size() && clear; ++i) clear = clear_of_statics(w, i, pose);
    if (!clear) continue;
    w.positions.push_back(pose);
    resize_grasp_tables(w);
    const auto p = static_cast<std::uint32_t>(w.positions.size() - 1);
    // The checker was made for fewer positions; only static geometry is used here.
    std::string what;
    if (!compute_position(world, w, *checker, p, what)) {
      ik_budget_error(w, er.loc, what, diags);
      return false;
    }
    if (every_object_graspable(w, p) && !blocks_other_positions(world, w, p)) {
      ++kept;
    } else {
      w.positions.pop_back();
      resize_grasp_tables(w);
    }
  }
  if (kept < er.samples)
    w.grasp_diags.warning(er.loc, "only " + std::to_string(kept) + " of " + std::to_string(er.samples) +
                                      " Else samples could be placed (" + std::to_string(draws) + " draws)",
                          "make the Else region larger, reachable, or lower `min_separation`");
  update_position_shapes(w);
  return true;
}

}  // namespace rsc::world_build

namespace rsc {

std::string encode_else_excluded(const std::vector<std::array<double, 3>>& xs) {
  std::string s;
  for (const auto& x : xs) {
    s += (s.empty() ? "" : ";") + format_general(x[0], 17) + "," + format_general(x[1], 17) + "," +
         format_general(x[2], 17);
  }
  return s;
}

std::optional<std::vector<std::array<double, 3>>> decode_else_excluded(const std::string& text) {
  std::vector<std::array<double, 3>> out;
  if (!text.empty() && text.back() == ';') return std::nullopt;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(';', at);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(at, end - at);
    std::array<double, 3> x{};
    int used = 0;
    if (std::sscanf(item.c_str(), "%lf,%lf,%lf%n", &x[0], &x[1], &x[2], &used) != 3 ||
        static_cast<std::size_t>(used) != item.size() || !std::isfinite(x[0]) || !std::isfinite(x[1]) ||
        !std::isfinite(x[2]))
      return std::nullopt;
    out.push_back(x);
    at = end + 1;
  }
  return out;
}

}  // namespace rsc
