// The workcell as a static picture (SVG, written by hand: no layout needed): a top view
// (x right, y up) and a side view (x right, z up, seen along +y), on one scale. It shows the
// static obstacles, the objects where they start, the locations, the Else region and its
// samples, the pre-grasp heights, and the swept volume of one witness motion: the robot's
// collision geometry (and the held object) at every interpolated configuration, drawn
// translucent, with the TCP's trace. Deterministic: same world and motion, same bytes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "compiler/motion/costmap.hpp"
#include "compiler/world/world.hpp"

namespace rsc {

/// A motion to draw: joint waypoints and, when the hand holds an object, its shape
/// (World::shapes index) and grasp.
struct SceneSvgMotion {
  std::vector<Config> path;
  int held_shape = -1;
  int grasp = -1;
  std::string caption;  ///< e.g. "step 3 of the nominal play: transfer(support_2), cost 0.489"
};

/// Convex hull of points in the plane (Andrew's monotone chain), counter-clockwise from the
/// lowest-leftmost point, duplicates removed; fewer than 3 distinct points come back as they are.
[[nodiscard]] std::vector<std::array<double, 2>> convex_hull(std::vector<std::array<double, 2>> pts);

/// The picture. `motion` may be null (then only the scene).
std::string scene_to_svg(const World& world, const SceneSvgMotion* motion);

}  // namespace rsc
