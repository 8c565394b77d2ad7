// CollisionChecker: FCL objects created once per checker and moved per query (paper Alg. 2
// line 2: collision against static obstacles; position obstacles of docs/semantics.md on demand).
#include <algorithm>
#include <cmath>

#include "compiler/world/world_impl.hpp"

namespace rsc {

CollisionChecker::CollisionChecker(const World& world) : impl_(std::make_unique<Impl>()) {
  Impl& c = *impl_;
  const World::Impl& w = world.impl();
  c.w = &w;
  c.robot.resize(w.links.size());
  for (std::size_t l = 0; l < w.links.size(); ++l)
    for (const Part& part : w.links[l].parts) c.robot[l].emplace_back(part.geom);
  for (const Part& ob : w.obstacles) {
    c.statics.emplace_back(ob.geom, ob.offset);
    c.statics.back().computeAABB();
  }
  c.positions.resize(w.position_shapes.size());
  c.position_objects.resize(w.position_shapes.size());
  for (std::size_t p = 0; p < w.position_shapes.size(); ++p)
    for (const PlacedShape& ps : w.position_shapes[p]) {
      c.positions[p].emplace_back(w.shape_geoms[static_cast<std::size_t>(ps.shape)], ps.pose);
      c.positions[p].back().computeAABB();
      c.position_objects[p].push_back(ps.objects);
    }
  for (const Geometry& g : w.shape_geoms) c.attached_objs.emplace_back(g);
  c.segs.resize(w.links.size());
  for (std::size_t l = 0; l < w.links.size(); ++l) c.segs[l].resize(w.links[l].parts.size());
  c.active.assign(w.position_shapes.size(), 0);
}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::set_attached(int shape, int grasp) {
  impl_->attached_shape = shape;
  impl_->attached_grasp = grasp;
}
void CollisionChecker::clear_attached() {
  impl_->attached_shape = -1;
  impl_->attached_grasp = -1;
}
void CollisionChecker::set_attached_offset(const Eigen::Isometry3d& world_offset) { impl_->attached_offset = world_offset; }

void CollisionChecker::set_obstacles(const std::vector<std::uint32_t>& positions) {
  std::fill(impl_->active.begin(), impl_->active.end(), 0);
  for (std::uint32_t p : positions)
    if (p < impl_->active.size()) impl_->active[p] = 1;
}

void CollisionChecker::set_objects(std::vector<std::pair<int, Eigen::Isometry3d>> shape_and_pose) {
  impl_->sim.clear();
  for (const auto& [s, pose] : shape_and_pose) {
    impl_->sim.emplace_back(impl_->w->shape_geoms[static_cast<std::size_t>(s)], pose);
    impl_->sim.back().computeAABB();
  }
}

void CollisionChecker::Impl::update(const double* q) {
  ++checks;
  w->link_poses(q, poses);
  for (std::size_t l = 0; l < robot.size(); ++l) {
    const auto& parts = w->links[l].parts;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const Eigen::Isometry3d t = poses[l] * parts[k].offset;
      robot[l][k].setTransform(t);
      robot[l][k].computeAABB();
      if (parts[k].core != Part::Core::None) {
        const Eigen::Vector3d half = t.linear().col(2) * parts[k].core_half;
        segs[l][k] = {t.translation() - half, t.translation() + half};
      }
    }
  }
  if (attached_shape >= 0) {
    const Eigen::Isometry3d tcp = poses[static_cast<std::size_t>(w->ee_link)] * w->tcp;
    auto& o = attached_objs[static_cast<std::size_t>(attached_shape)];
    o.setTransform(attached_offset * tcp * w->grasp_frame[static_cast<std::size_t>(attached_grasp)].inverse());
    o.computeAABB();
  }
}

/// Closest points of segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection 5.1.9):
/// returns the squared distance, the parameters s, t and whether each was clamped to an end.
double segment_distance2(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                         const Eigen::Vector3d& q2, bool& clamped1, bool& clamped2) {
  constexpr double eps = 1e-12;
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  clamped1 = clamped2 = true;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    t = f / e;
    clamped2 = t <= 0 || t >= 1;
    t = std::clamp(t, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = -c / a;
      clamped1 = s <= 0 || s >= 1;
      s = std::clamp(s, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      } else {
        clamped2 = false;
      }
      clamped1 = s <= 0 || s >= 1;
      clamped2 = clamped2 || t <= 0 || t >= 1;
    }
  }
  return (p1 + d1 * s - (p2 + d2 * t)).squaredNorm();
}

int core_test(const Part& pa, const Segment& sa, const Part& pb, const Segment& sb) {
  if (pa.core == Part::Core::None || pb.core == Part::Core::None) return -1;
  // Each part lies within `radius` of its segment, so a segment distance above the sum of the
  // radii separates them. Below it, they overlap if every cylinder's closest point is inside
  // its segment: the connecting line is then perpendicular to that axis, and its points near
  // the cylinder are inside it.
  bool c1 = false, c2 = false;
  const double d2 = segment_distance2(sa.first, sa.second, sb.first, sb.second, c1, c2);
  const double rr = pa.core_radius + pb.core_radius;
  if (d2 > rr * rr * (1 + 1e-9)) return 0;
  const bool ok1 = pa.core == Part::Core::Capsule || !c1;
  const bool ok2 = pb.core == Part::Core::Capsule || !c2;
  if (ok1 && ok2 && d2 < rr * rr * (1 - 1e-9)) return 1;
  return -1;
}

bool CollisionChecker::Impl::parts_hit(std::size_t la, std::size_t ka, std::size_t lb, std::size_t kb) {
  const auto& oa = robot[la][ka];
  const auto& ob = robot[lb][kb];
  if (!oa.getAABB().overlap(ob.getAABB())) return false;
  const int fast = core_test(w->links[la].parts[ka], segs[la][ka], w->links[lb].parts[kb], segs[lb][kb]);
  if (fast >= 0) {
    ++fast_decisions;
    return fast == 1;
  }
  return collide(oa, ob);
}

bool CollisionChecker::Impl::robot_hits(const fcl::CollisionObjectd& o, bool include_root) {
  for (std::size_t l = 0; l < robot.size(); ++l) {
    if (!include_root && !w->link_vs_static[l]) continue;
    for (const auto& part : robot[l])
      if (collide(part, o)) return true;
  }
  return attached_shape >= 0 && collide(attached_objs[static_cast<std::size_t>(attached_shape)], o);
}

bool CollisionChecker::Impl::free(bool with_active) {
  // self-collision
  for (const auto& [a, b] : w->self_pairs) {
    const auto la = static_cast<std::size_t>(a), lb = static_cast<std::size_t>(b);
    for (std::size_t ka = 0; ka < robot[la].size(); ++ka)
      for (std::size_t kb = 0; kb < robot[lb].size(); ++kb)
        if (parts_hit(la, ka, lb, kb)) return false;
  }
  if (attached_shape >= 0) {
    const auto& o = attached_objs[static_cast<std::size_t>(attached_shape)];
    for (std::size_t l = 0; l < robot.size(); ++l) {
      if (!w->link_vs_attached[l]) continue;
      for (const auto& part : robot[l])
        if (collide(part, o)) return false;
    }
  }
  // static obstacles (the root body never moves: see World::build)
  for (const auto& s : statics)
    if (robot_hits(s, false)) return false;
  if (!with_active) return true;
  for (std::size_t p = 0; p < positions.size(); ++p) {
    if (!active[p]) continue;
    for (const auto& o : positions[p])
      if (robot_hits(o, true)) return false;
  }
  for (const auto& o : sim)
    if (robot_hits(o, true)) return false;
  return true;
}

bool CollisionChecker::valid(const double* q) {
  const World::Impl& w = *impl_->w;
  for (std::size_t k = 0; k < w.dof; ++k)
    if (!(q[k] >= w.lower[k] && q[k] <= w.upper[k])) {
      ++impl_->checks;
      return false;
    }
  impl_->update(q);
  return impl_->free(true);
}

std::vector<std::uint32_t> CollisionChecker::colliding_positions(const double* q,
                                                                 const std::vector<std::uint32_t>& candidates) {
  impl_->update(q);
  std::vector<std::uint32_t> out;
  for (std::uint32_t p : candidates) {
    if (p >= impl_->positions.size()) continue;
    for (const auto& o : impl_->positions[p])
      if (impl_->robot_hits(o, true)) {
        out.push_back(p);
        break;
      }
  }
  return out;
}

CollisionChecker::Contact CollisionChecker::first_contact(const double* q) {
  Impl& c = *impl_;
  const World::Impl& w = *c.w;
  Contact out;
  for (std::size_t k = 0; k < w.dof; ++k)
    if (!(q[k] >= w.lower[k] && q[k] <= w.upper[k])) {
      out.kind = Contact::Kind::Limits;
      return out;
    }
  c.update(q);
  auto link = [&](std::size_t l, int& index, std::string& name) {
    index = static_cast<int>(l);
    name = w.links[l].name;
  };
  for (const auto& [a, b] : w.self_pairs) {
    const auto la = static_cast<std::size_t>(a), lb = static_cast<std::size_t>(b);
    for (std::size_t ka = 0; ka < c.robot[la].size(); ++ka)
      for (std::size_t kb = 0; kb < c.robot[lb].size(); ++kb)
        if (c.parts_hit(la, ka, lb, kb)) {
          out.kind = Contact::Kind::Link;
          link(la, out.link, out.link_name);
          link(lb, out.other_link, out.other_name);
          return out;
        }
  }
  const fcl::CollisionObjectd* held =
      c.attached_shape >= 0 ? &c.attached_objs[static_cast<std::size_t>(c.attached_shape)] : nullptr;
  if (held != nullptr)
    for (std::size_t l = 0; l < c.robot.size(); ++l) {
      if (!w.link_vs_attached[l]) continue;
      for (const auto& part : c.robot[l])
        if (collide(part, *held)) {
          out.kind = Contact::Kind::Link;
          link(l, out.other_link, out.other_name);
          return out;
        }
    }
  // Who of the robot (a link, else the held object) touches o.
  auto hit = [&](const fcl::CollisionObjectd& o, bool include_root) {
    for (std::size_t l = 0; l < c.robot.size(); ++l) {
      if (!include_root && !w.link_vs_static[l]) continue;
      for (const auto& part : c.robot[l])
        if (collide(part, o)) {
          link(l, out.link, out.link_name);
          return true;
        }
    }
    return held != nullptr && collide(*held, o);
  };
  auto found = [&](Contact::Kind kind, std::size_t index) {
    out.kind = kind;
    out.index = static_cast<int>(index);
    return out;
  };
  for (std::size_t k = 0; k < c.statics.size(); ++k)
    if (hit(c.statics[k], false)) {
      out.other_name = k < w.scene.world.size() ? w.scene.world[k].name : std::to_string(k);
      return found(Contact::Kind::Obstacle, k);
    }
  for (std::size_t p = 0; p < c.positions.size(); ++p) {
    if (!c.active[p]) continue;
    for (const auto& o : c.positions[p])
      if (hit(o, true)) return found(Contact::Kind::Position, p);
  }
  for (std::size_t k = 0; k < c.sim.size(); ++k)
    if (hit(c.sim[k], true)) return found(Contact::Kind::Object, k);
  return out;
}

std::string CollisionChecker::describe_collision(const double* q) {
  const Contact c = first_contact(q);
  const std::string who = c.link >= 0 ? "link `" + c.link_name + "`" : "the held object";
  switch (c.kind) {
    case Contact::Kind::None: return "";
    case Contact::Kind::Limits: return "a joint is outside its limits";
    case Contact::Kind::Link: return who + " touches link `" + c.other_name + "`";
    case Contact::Kind::Obstacle: return who + " touches obstacle `" + c.other_name + "`";
    case Contact::Kind::Position: return who + " touches the object at position " + std::to_string(c.index);
    case Contact::Kind::Object: return who + " touches the object standing there";
  }
  return "";
}

std::uint64_t CollisionChecker::colliding_objects(const double* q, std::uint32_t p) {
  impl_->update(q);
  if (p >= impl_->positions.size()) return 0;
  std::uint64_t out = 0;
  const auto& objs = impl_->positions[p];
  const auto& masks = impl_->position_objects[p];
  for (std::size_t k = 0; k < objs.size(); ++k)
    if ((out & masks[k]) != masks[k] && impl_->robot_hits(objs[k], true)) out |= masks[k];
  return out;
}

std::uint64_t CollisionChecker::position_objects(std::uint32_t p) const {
  if (p >= impl_->position_objects.size()) return 0;
  std::uint64_t all = 0;
  for (std::uint64_t m : impl_->position_objects[p]) all |= m;
  return all;
}

namespace {

/// Number of segments so that consecutive states differ by at most `resolution` per joint.
int segments(const double* a, const double* b, std::size_t dof, double resolution) {
  double d = 0;
  for (std::size_t k = 0; k < dof; ++k) d = std::max(d, std::abs(b[k] - a[k]));
  if (!(resolution > 0)) return 1;
  return std::max(1, static_cast<int>(std::ceil(d / resolution)));
}

}  // namespace

bool CollisionChecker::motion_valid(const double* a, const double* b, double resolution) {
  const std::size_t dof = impl_->w->dof;
  if (!valid(a) || !valid(b)) return false;
  const int n = segments(a, b, dof, resolution);
  Config q(dof);
  // Bisection order finds collisions in the middle of an edge early.
  std::vector<std::pair<int, int>> stack{{0, n}};
  while (!stack.empty()) {
    auto [lo, hi] = stack.back();
    stack.pop_back();
    if (hi - lo < 2) continue;
    const int mid = (lo + hi) / 2;
    const double t = static_cast<double>(mid) / n;
    for (std::size_t k = 0; k < dof; ++k) q[k] = a[k] + t * (b[k] - a[k]);
    if (!valid(q.data())) return false;
    stack.emplace_back(lo, mid);
    stack.emplace_back(mid, hi);
  }
  return true;
}

std::vector<std::uint32_t> CollisionChecker::motion_colliding_positions(const double* a, const double* b,
                                                                        double resolution,
                                                                        const std::vector<std::uint32_t>& candidates) {
  const std::size_t dof = impl_->w->dof;
  const int n = segments(a, b, dof, resolution);
  std::vector<std::uint32_t> out;
  Config q(dof);
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    for (std::size_t k = 0; k < dof; ++k) q[k] = a[k] + t * (b[k] - a[k]);
    std::vector<std::uint32_t> rest;
    for (std::uint32_t p : candidates)
      if (!std::binary_search(out.begin(), out.end(), p)) rest.push_back(p);
    if (rest.empty()) break;
    for (std::uint32_t p : colliding_positions(q.data(), rest)) out.insert(std::upper_bound(out.begin(), out.end(), p), p);
  }
  return out;
}

std::uint64_t CollisionChecker::checks() const { return impl_->checks; }

}  // namespace rsc
