// The robot model of World::build: the URDF (urdfdom) as links, joints and FCL collision
// parts, the planning joints and the kinematic chain, and the link pairs checked for
// self-collision; warnings about the robot at home.
#include <algorithm>
#include <filesystem>
#include <functional>

#include "compiler/world/build_steps.hpp"
#include "lang/urdf_read.hpp"

namespace rsc {

namespace {

Eigen::Isometry3d from_urdf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

int link_index(const World::Impl& w, const std::string& name) {
  for (std::size_t l = 0; l < w.links.size(); ++l)
    if (w.links[l].name == name) return static_cast<int>(l);
  return -1;
}

}  // namespace

std::string resolve_urdf_mesh(const std::string& filename, const std::string& urdf_dir) {
  std::string f = filename;
  if (f.rfind("file://", 0) == 0) return f.substr(7);
  if (f.rfind("package://", 0) == 0) {
    // package://<pkg>/<rest>: resolved against the URDF's directory and its ancestors.
    std::string rest = f.substr(10);
    auto slash = rest.find('/');
    rest = slash == std::string::npos ? rest : rest.substr(slash + 1);
    std::filesystem::path dir(urdf_dir);
    for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
      if (std::filesystem::exists(dir / rest)) return (dir / rest).string();
      if (dir == dir.parent_path()) break;
    }
    return (std::filesystem::path(urdf_dir) / rest).string();
  }
  if (!f.empty() && f[0] == '/') return f;
  return (std::filesystem::path(urdf_dir) / f).lexically_normal().string();
}

namespace world_build {

bool read_urdf(World::Impl& w, Diagnostics& diags, const MeshLimits& mesh_limits) {
  const Scene& scene = w.scene;
  const WorldOptions& opts = w.opts;
  const SrcLoc& rloc = scene.robot.loc;
  {
    // The URDF is parsed in memory as a whole: refuse a huge one first.
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(scene.robot.urdf, ec);
    if (!ec && size > opts.max_urdf_bytes) {
      diags.limit_error(rloc,
                  "URDF `" + scene.robot.urdf + "` is too large (" +
                      std::to_string(size) + " bytes; the limit is " + std::to_string(opts.max_urdf_bytes) + ")",
                  "a URDF is a short XML file that references its meshes; check that this is the right file");
      return false;
    }
  }
  std::string urdf_error;
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_quietly(scene.robot.urdf, urdf_error);
  if (!model || !model->getRoot()) {
    diags.error(rloc, "cannot load URDF `" + scene.robot.urdf + "`" + (urdf_error.empty() ? "" : ": " + urdf_error));
    return false;
  }
  const std::string urdf_dir = std::filesystem::path(scene.robot.urdf).parent_path().string();

  // Links depth-first from the root, children ordered by name.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent_joint) {
    const int li = static_cast<int>(w.links.size());
    LinkInfo info;
    info.name = link.name;
    info.parent_joint = parent_joint;
    for (const urdf::CollisionSharedPtr& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      Part part;
      part.offset = from_urdf(c->origin);
      Shape shape;
      shape.loc = rloc;
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE:
          shape.kind = Shape::Kind::Sphere;
          shape.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          break;
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          shape.kind = Shape::Kind::Box;
          shape.size = {b.dim.x, b.dim.y, b.dim.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.kind = Shape::Kind::Cylinder;
          shape.radius = cy.radius;
          shape.length = cy.length;
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
          shape.kind = Shape::Kind::Mesh;
          shape.mesh = resolve_urdf_mesh(m.filename, urdf_dir);
          shape.scale = {m.scale.x, m.scale.y, m.scale.z};
          break;
        }
        default:
          continue;
      }
      part.geom = make_geometry(shape, diags, &part.triangles, mesh_limits);
      if (!part.geom) continue;
      if (shape.kind == Shape::Kind::Cylinder || shape.kind == Shape::Kind::Sphere) {
        part.core = shape.kind == Shape::Kind::Cylinder ? Part::Core::Cylinder : Part::Core::Capsule;
        part.core_radius = shape.radius;
        part.core_half = shape.kind == Shape::Kind::Cylinder ? shape.length / 2 : 0.0;
      }
      part.is_mesh = shape.kind == Shape::Kind::Mesh;
      part.description = describe_shape(shape);
      if (part.is_mesh) part.description += " (" + std::to_string(part.triangles) + " triangles)";
      info.parts.push_back(std::move(part));
    }
    w.links.push_back(std::move(info));
    std::vector<urdf::JointSharedPtr> kids = link.child_joints;
    std::sort(kids.begin(), kids.end(),
              [](const urdf::JointSharedPtr& a, const urdf::JointSharedPtr& b) { return a->child_link_name < b->child_link_name; });
    for (const urdf::JointSharedPtr& j : kids) {
      urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
      if (!child) continue;
      JointInfo ji;
      ji.name = j->name;
      ji.parent_link = li;
      ji.origin = from_urdf(j->parent_to_joint_origin_transform);
      ji.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      if (ji.axis.norm() > 0) ji.axis.normalize();
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
          ji.type = JointInfo::Type::Revolute;
          break;
        case urdf::Joint::CONTINUOUS:
          ji.type = JointInfo::Type::Continuous;
          break;
        case urdf::Joint::PRISMATIC:
          ji.type = JointInfo::Type::Prismatic;
          break;
        default:
          ji.type = JointInfo::Type::Fixed;  // fixed; floating/planar joints are held at 0
          break;
      }
      if (ji.type == JointInfo::Type::Continuous || !j->limits) {
        ji.lower = -kTwoPi;
        ji.upper = kTwoPi;
      } else {
        ji.lower = j->limits->lower;
        ji.upper = j->limits->upper;
      }
      const int jidx = static_cast<int>(w.joints.size());
      w.joints.push_back(ji);
      w.joints.back().child_link = static_cast<int>(w.links.size());
      visit(*child, jidx);
    }
  };
  visit(*model->getRoot(), -1);
  for (const LinkInfo& l : w.links) w.link_names.push_back(l.name);
  return true;
}

bool planning_joints(World::Impl& w, Diagnostics& diags, std::size_t errors_before) {
  const Scene& scene = w.scene;
  const SrcLoc& rloc = scene.robot.loc;
  w.dof = scene.robot.joints.size();
  w.lower.assign(w.dof, 0);
  w.upper.assign(w.dof, 0);
  std::vector<std::string> joint_names;
  for (const JointInfo& j : w.joints) joint_names.push_back(j.name);
  for (std::size_t k = 0; k < w.dof; ++k) {
    const std::string& name = scene.robot.joints[k];
    auto it = std::find(joint_names.begin(), joint_names.end(), name);
    if (it == joint_names.end()) {
      diags.error(rloc, "joint `" + name + "` is not in URDF `" + scene.robot.urdf + "`", did_you_mean(name, joint_names));
      continue;
    }
    JointInfo& j = w.joints[static_cast<std::size_t>(it - joint_names.begin())];
    if (j.type == JointInfo::Type::Fixed) {
      diags.error(rloc, "joint `" + name + "` is not movable (fixed, floating or planar)");
      continue;
    }
    if (j.planning >= 0) {
      diags.error(rloc, "joint `" + name + "` is listed twice");
      continue;
    }
    j.planning = static_cast<int>(k);
    w.lower[k] = j.lower;
    w.upper[k] = j.upper;
  }
  w.ee_link = link_index(w, scene.robot.ee_link);
  if (w.ee_link < 0) diags.error(rloc, "link `" + scene.robot.ee_link + "` is not in URDF `" + scene.robot.urdf + "`",
                                 did_you_mean(scene.robot.ee_link, w.link_names));
  if (diags.error_count() > errors_before) return false;
  for (int l = w.ee_link; w.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int j = w.links[static_cast<std::size_t>(l)].parent_joint;
    w.chain.push_back(j);
    l = w.joints[static_cast<std::size_t>(j)].parent_link;
  }
  std::reverse(w.chain.begin(), w.chain.end());
  w.base = to_iso(scene.robot.base);
  w.tcp = to_iso(scene.robot.tcp);
  w.home = scene.robot.home;
  if (w.home.size() != w.dof) {
    diags.error(rloc, "home has " + std::to_string(w.home.size()) + " values for " + std::to_string(w.dof) + " joints");
    return false;
  }
  for (std::size_t k = 0; k < w.dof; ++k)
    if (w.home[k] < w.lower[k] || w.home[k] > w.upper[k])
      diags.error(rloc, "home value " + std::to_string(w.home[k]) + " of joint `" + scene.robot.joints[k] +
                            "` is outside its limits [" + std::to_string(w.lower[k]) + ", " + std::to_string(w.upper[k]) + "]");
  w.weights = scene.costs.joint_weights.size() == w.dof ? scene.costs.joint_weights : Config(w.dof, 1.0);
  return true;
}

void collision_pairs(World::Impl& w, Diagnostics& diags) {
  const Scene& scene = w.scene;
  const SrcLoc& rloc = scene.robot.loc;
  // Rigid bodies: links joined by non-planning joints move together.
  for (std::size_t l = 0; l < w.links.size(); ++l) {
    const int pj = w.links[l].parent_joint;
    w.links[l].body = (pj >= 0 && w.joints[static_cast<std::size_t>(pj)].planning < 0)
                          ? w.links[static_cast<std::size_t>(w.joints[static_cast<std::size_t>(pj)].parent_link)].body
                          : static_cast<int>(l);
  }
  std::vector<std::pair<int, int>> adjacent;
  for (const JointInfo& j : w.joints)
    if (j.planning >= 0) {
      const int a = w.links[static_cast<std::size_t>(j.parent_link)].body, b = w.links[static_cast<std::size_t>(j.child_link)].body;
      adjacent.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::vector<std::pair<int, int>> allowed;
  for (const auto& [a, b] : scene.robot.allowed_collisions) {
    const int la = link_index(w, a), lb = link_index(w, b);
    if (la < 0 || lb < 0) {
      diags.warning(rloc, "allowed collision pair names a link not in the URDF: `" + (la < 0 ? a : b) + "`",
                    did_you_mean(la < 0 ? a : b, w.link_names));
      continue;
    }
    allowed.emplace_back(std::min(la, lb), std::max(la, lb));
  }
  const int root_body = w.links[0].body;
  const int hand_body = w.links[static_cast<std::size_t>(w.ee_link)].body;
  for (std::size_t a = 0; a < w.links.size(); ++a) {
    for (std::size_t b = a + 1; b < w.links.size(); ++b) {
      const LinkInfo& la = w.links[a];
      const LinkInfo& lb = w.links[b];
      if (la.parts.empty() || lb.parts.empty() || la.body == lb.body) continue;
      const std::pair<int, int> bodies(std::min(la.body, lb.body), std::max(la.body, lb.body));
      if (std::find(adjacent.begin(), adjacent.end(), bodies) != adjacent.end()) continue;
      const std::pair<int, int> pair(static_cast<int>(a), static_cast<int>(b));
      if (std::find(allowed.begin(), allowed.end(), pair) != allowed.end()) continue;
      w.self_pairs.push_back(pair);
    }
  }
  for (const LinkInfo& l : w.links) {
    w.link_vs_static.push_back(l.body != root_body ? 1 : 0);
    w.link_vs_attached.push_back(l.body != hand_body ? 1 : 0);
  }
}

void check_home(World::Impl& w, Diagnostics& diags) {
  const Scene& scene = w.scene;
  const SrcLoc& rloc = scene.robot.loc;
  // The robot's root body never moves: a collision with a static obstacle there is constant.
  {
    std::vector<Eigen::Isometry3d> poses;
    w.link_poses(w.home.data(), poses);
    for (std::size_t l = 0; l < w.links.size(); ++l) {
      if (w.link_vs_static[l]) continue;
      for (const Part& part : w.links[l].parts) {
        fcl::CollisionObjectd a(part.geom, poses[l] * part.offset);
        a.computeAABB();
        for (std::size_t o = 0; o < w.obstacles.size(); ++o) {
          fcl::CollisionObjectd b(w.obstacles[o].geom, w.obstacles[o].offset);
          b.computeAABB();
          if (collide(a, b))
            diags.warning(scene.world[o].loc, "robot base link `" + w.links[l].name + "` collides with obstacle `" +
                                                  scene.world[o].name + "`; that contact is ignored");
        }
      }
    }
  }

  // A home configuration in collision makes every motion from it impossible: say why.
  {
    std::vector<Eigen::Isometry3d> poses;
    w.link_poses(w.home.data(), poses);
    auto object = [&](std::size_t l, const Part& part) {
      fcl::CollisionObjectd o(part.geom, poses[l] * part.offset);
      o.computeAABB();
      return o;
    };
    std::vector<std::string> hits;
    for (const auto& [a, b] : w.self_pairs)
      for (const Part& pa : w.links[static_cast<std::size_t>(a)].parts)
        for (const Part& pb : w.links[static_cast<std::size_t>(b)].parts)
          if (collide(object(static_cast<std::size_t>(a), pa), object(static_cast<std::size_t>(b), pb)))
            hits.push_back("`" + w.links[static_cast<std::size_t>(a)].name + "` with `" + w.links[static_cast<std::size_t>(b)].name + "`");
    for (std::size_t l = 0; l < w.links.size(); ++l) {
      if (!w.link_vs_static[l]) continue;
      for (const Part& part : w.links[l].parts)
        for (std::size_t o = 0; o < w.obstacles.size(); ++o) {
          fcl::CollisionObjectd b(w.obstacles[o].geom, w.obstacles[o].offset);
          b.computeAABB();
          if (collide(object(l, part), b)) hits.push_back("`" + w.links[l].name + "` with obstacle `" + scene.world[o].name + "`");
        }
    }
    if (!hits.empty()) {
      std::string list;
      for (std::size_t k = 0; k < hits.size(); ++k) list += (k ? ", " : "") + hits[k];
      diags.warning(rloc, "the home configuration is in collision: " + list,
                    "links that always overlap can be listed in `allowed_collisions`");
    }
  }
}

}  // namespace world_build

}  // namespace rsc
