// describe_world: the world summary `rsc check` prints.
#include <sstream>

#include "compiler/world/world_impl.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

std::string num(double v) { return format_general(v, 6); }

const char* type_name(JointInfo::Type t) {
  switch (t) {
    case JointInfo::Type::Fixed:
      return "fixed";
    case JointInfo::Type::Revolute:
      return "revolute";
    case JointInfo::Type::Continuous:
      return "continuous";
    case JointInfo::Type::Prismatic:
      return "prismatic";
  }
  return "?";
}

}  // namespace

std::string describe_world(const World& world) {
  const World::Impl& w = world.impl();
  std::ostringstream out;
  std::size_t meshes = 0, parts = 0;
  for (const LinkInfo& l : w.links)
    for (const Part& p : l.parts) {
      ++parts;
      meshes += p.is_mesh ? 1 : 0;
    }
  out << "robot: " << w.links.size() << " links, " << w.joints.size() << " joints, " << w.dof
      << " planning joints, " << parts << " collision parts (" << meshes << " meshes), end effector `"
      << w.scene.robot.ee_link << "`\n";
  out << "  links:\n";
  for (const LinkInfo& l : w.links) {
    out << "    " << l.name;
    if (l.parts.empty()) out << " (no collision geometry)";
    out << "\n";
    for (const Part& p : l.parts) out << "      " << p.description << "\n";
  }
  out << "  joints:\n";
  for (const JointInfo& j : w.joints) {
    out << "    " << j.name << ": " << type_name(j.type) << " " << w.links[static_cast<std::size_t>(j.parent_link)].name
        << " -> " << w.links[static_cast<std::size_t>(j.child_link)].name;
    if (j.type != JointInfo::Type::Fixed) {
      out << " [" << num(j.lower) << ", " << num(j.upper) << "]";
      out << (j.planning >= 0 ? " planning #" + std::to_string(j.planning) : std::string(" held at 0"));
    }
    out << "\n";
  }
  out << "  self-collision pairs checked: " << w.self_pairs.size() << "\n";
  out << "world: " << w.obstacles.size() << " static obstacles\n";
  for (const Part& p : w.obstacles) out << "    " << p.description << "\n";
  out << "positions: " << w.num_locations << " locations";
  if (w.opts.compute_grasps)
    out << ", " << (w.positions.size() - w.num_locations) << " Else samples\n";
  else
    out << " (Else samples, pre-grasps and primitives not computed)\n";
  return out.str();
}

}  // namespace rsc
