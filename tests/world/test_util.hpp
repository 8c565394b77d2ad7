// Helpers of the world tests: a UR5 scene built in code (independent of the scene loader).
#pragma once

#include <string>

#include "compiler/world/world.hpp"
#include "lang/pose.hpp"

namespace rsc::test {

inline Pose pose(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  Pose p;
  p.xyz = {x, y, z};
  p.quat = quat_from_rpy(roll, pitch, yaw);
  return p;
}

/// The example UR5 (ee_link tool0, TCP `tcp`), no obstacles, no objects.
inline Scene ur5_scene(const Pose& tcp = pose(0, 0, 0.07)) {
  Scene s;
  s.name = "test";
  s.robot.urdf = std::string(RSC_EXAMPLES_DIR) + "/robots/ur5/ur5.urdf";
  s.robot.ee_link = "tool0";
  s.robot.tcp = tcp;
  s.robot.joints = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                    "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  s.robot.home = {0, -1.5708, 1.5708, -1.5708, -1.5708, 0};
  s.robot.allowed_collisions = {{"forearm_link", "wrist_2_link"}, {"wrist_1_link", "wrist_3_link"}};
  return s;
}

inline Shape box(double x, double y, double z) {
  Shape s;
  s.kind = Shape::Kind::Box;
  s.size = {x, y, z};
  return s;
}

inline Location location(const std::string& name, const Pose& pose) {
  Location l;
  l.name = name;
  l.pose = pose;
  return l;
}

/// A box object `x` by `y` by `z` standing on its frame (the shape centre z/2 above it),
/// initially at position `initial`.
inline Object box_object(const std::string& name, double x, double y, double z, int initial) {
  Object o;
  o.name = name;
  o.shape = box(x, y, z);
  o.shape_pose = pose(0, 0, z / 2);
  o.initial = initial;
  return o;
}

}  // namespace rsc::test
