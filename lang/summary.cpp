// describe_scene: the summary `rsc check` prints for a valid scene (lang/summary.hpp).
#include "lang/summary.hpp"

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <array>
#include <map>
#include <sstream>

#include "lang/text.hpp"

namespace rsc {
namespace {

std::string num(double v) {
  if (std::abs(v) < 5e-7) v = 0;  // rounding noise of rpy -> quaternion -> rpy
  const std::string t = format_general(v, 6);
  return t == "-0" ? "0" : t;
}

std::string vec(const double* v, std::size_t n) {
  std::string out = "(";
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ", ";
    out += num(v[i]);
  }
  return out + ")";
}

bool identity_rotation(const Pose& p) { return p.quat[0] == 0 && p.quat[1] == 0 && p.quat[2] == 0; }

/// Roll, pitch, yaw (REP 103, the inverse of quat_from_rpy) of a unit quaternion.
std::array<double, 3> rpy(const std::array<double, 4>& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double sp = std::clamp(2 * (w * y - z * x), -1.0, 1.0);
  return {std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)), std::asin(sp),
          std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))};
}

/// Translation, and the rotation as rpy when it is not the identity.
std::string pose(const Pose& p) {
  std::string out = vec(p.xyz.data(), 3);
  if (!identity_rotation(p)) {
    std::array<double, 3> a = rpy(p.quat);
    out += " rpy " + vec(a.data(), 3);
  }
  return out;
}

std::string shape(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::Box: return "box " + num(s.size[0]) + " x " + num(s.size[1]) + " x " + num(s.size[2]);
    case Shape::Kind::Cylinder: return "cylinder r " + num(s.radius) + " l " + num(s.length);
    case Shape::Kind::Capsule: return "capsule r " + num(s.radius) + " l " + num(s.length);
    case Shape::Kind::Sphere: return "sphere r " + num(s.radius);
    case Shape::Kind::Mesh: {
      std::string out = "mesh " + std::filesystem::path(s.mesh).filename().string();
      if (s.scale != std::array<double, 3>{1, 1, 1}) out += " scale " + vec(s.scale.data(), 3);
      return out;
    }
  }
  return "?";
}

}  // namespace

std::string describe_scene(const Scene& s) {
  std::ostringstream o;
  o << "scene " << s.name << "\n";
  const RobotSpec& r = s.robot;
  o << "robot: " << std::filesystem::path(r.urdf).filename().string() << ", ee link " << r.ee_link;
  if (r.base.xyz != std::array<double, 3>{0, 0, 0} || !identity_rotation(r.base)) o << ", base " << pose(r.base);
  if (r.tcp.xyz != std::array<double, 3>{0, 0, 0} || !identity_rotation(r.tcp)) o << ", tcp " << pose(r.tcp);
  o << "\n  joints (" << r.joints.size() << "): " << join(r.joints) << "\n";
  std::vector<std::string> home;
  for (double h : r.home) home.push_back(num(h));
  o << "  home: [" << join(home) << "]\n";
  if (!r.allowed_collisions.empty()) {
    std::vector<std::string> pairs;
    for (const auto& [a, b] : r.allowed_collisions) pairs.push_back(a + "/" + b);
    o << "  allowed collisions: " << join(pairs) << "\n";
  }
  if (!s.world.empty()) {
    o << "world (" << s.world.size() << "):\n";
    for (const Obstacle& w : s.world) o << "  " << w.name << ": " << shape(w.shape) << " at " << pose(w.pose) << "\n";
  }
  o << "objects (" << s.objects.size() << "):\n";
  for (const Object& ob : s.objects) {
    o << "  " << ob.name;
    if (!ob.classes.empty()) o << " [" << join(ob.classes) << "]";
    o << ": " << shape(ob.shape) << ", starts at ";
    if (ob.initial >= 0) o << s.locations[static_cast<std::size_t>(ob.initial)].name;
    else o << "else " << (ob.else_pose ? pose(*ob.else_pose) : std::string("?"));
    o << "\n";
  }
  std::vector<std::string> cls = s.classes();
  if (!cls.empty()) {
    o << "classes:\n";
    for (const std::string& c : cls) {
      std::vector<std::string> members;
      for (const Object& ob : s.objects)
        for (const std::string& oc : ob.classes)
          if (oc == c) members.push_back(ob.name);
      o << "  " << c << ": " << join(members) << "\n";
    }
  }
  o << "locations (" << s.locations.size() << "):\n";
  for (const Location& l : s.locations) {
    o << "  " << l.name << ": " << pose(l.pose) << " +- " << num(l.tolerance) << " m, " << num(l.angle_tolerance)
      << " rad";
    if (!l.supported_by.empty()) {
      std::vector<std::string> sup;
      for (int x : l.supported_by) sup.push_back(s.locations[static_cast<std::size_t>(x)].name);
      o << ", rests on " << join(sup);
    }
    o << "\n";
  }
  if (s.else_region) {
    const ElseRegion& e = *s.else_region;
    o << "else: " << num(e.size[0]) << " x " << num(e.size[1]) << " m at " << pose(e.pose) << ", " << e.samples
      << " samples, min separation " << num(e.min_separation) << " m\n";
  } else {
    o << "else: no region declared\n";
  }
  o << "grasps (" << s.grasps.size() << "):\n";
  for (std::size_t g = 0; g < s.grasps.size(); ++g) {
    const Grasp& gr = s.grasps[g];
    std::vector<std::string> objs;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      std::vector<int> gs = s.grasps_for(static_cast<int>(i));
      for (int x : gs)
        if (x == static_cast<int>(g)) objs.push_back(s.objects[i].name);
    }
    o << "  " << gr.name << ": frame " << pose(gr.frame) << ", approach " << vec(gr.approach.data(), 3)
      << ", distance " << num(gr.distance) << " m; for "
      << (gr.classes.empty() ? std::string("every object") : join(gr.classes)) << " -> "
      << (objs.empty() ? std::string("no object") : join(objs)) << "\n";
  }
  o << "costs: grasp " << num(s.costs.grasp) << ", place " << num(s.costs.place) << ", per radian "
    << num(s.costs.per_radian) << ", metric " << metric_name(s.costs.metric);
  if (!s.costs.joint_weights.empty()) {
    std::vector<std::string> w;
    for (double x : s.costs.joint_weights) w.push_back(num(x));
    o << ", joint weights [" << join(w) << "]";
  }
  o << "\n";
  o << "task: budget E = " << num(s.task.budget) << ", human moves k = " << s.task.human_moves << "\n";
  o << "  formula: " << (s.task.formula.is_null() ? std::string("(none)") : to_string(s.task.formula)) << "\n";
  o << "  propositions (" << s.propositions.size() << "):\n";
  for (const Proposition& p : s.propositions) {
    std::vector<std::string> objs;
    for (int i : p.objects) objs.push_back(s.objects[static_cast<std::size_t>(i)].name);
    o << "    " << p.atom << ": " << (objs.empty() ? std::string("no object") : join(objs)) << "\n";
  }
  const PlannerSpec& pl = s.planner;
  o << "planner: " << algorithm_name(pl.algorithm) << ", " << pl.milestones << " milestones, " << pl.neighbors
    << " neighbors, seed " << pl.seed << ", resolution " << num(pl.resolution) << " rad, threads "
    << (pl.threads == 0 ? std::string("all") : std::to_string(pl.threads)) << ", ik timeout " << num(pl.ik_timeout)
    << " s\n";
  return o.str();
}

}  // namespace rsc
