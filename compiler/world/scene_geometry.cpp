// The scene's own geometry for World::build: static obstacles and the distinct object
// shapes as FCL geometry (geometry.cpp), grasp frames and approach directions, and which
// grasps apply to which object.
#include <algorithm>

#include "compiler/world/build_steps.hpp"

namespace rsc::world_build {

void scene_geometry(World::Impl& w, Diagnostics& diags, const MeshLimits& mesh_limits) {
  const Scene& scene = w.scene;
  // Static obstacles.
  for (const Obstacle& ob : scene.world) {
    Part part;
    part.geom = make_geometry(ob.shape, diags, &part.triangles, mesh_limits);
    part.offset = to_iso(ob.pose);
    part.is_mesh = ob.shape.kind == Shape::Kind::Mesh;
    part.description = ob.name + ": " + describe_shape(ob.shape);
    if (part.is_mesh) part.description += " (" + std::to_string(part.triangles) + " triangles)";
    w.obstacles.push_back(std::move(part));
  }
  // Object shapes, grasps.
  for (const Object& o : scene.objects) {
    auto it = std::find(w.shapes.begin(), w.shapes.end(), o.shape);
    if (it == w.shapes.end()) {
      w.shapes.push_back(o.shape);
      w.shape_geoms.push_back(make_geometry(o.shape, diags, nullptr, mesh_limits));
      it = w.shapes.end() - 1;
    }
    w.object_shape.push_back(static_cast<int>(it - w.shapes.begin()));
    w.object_shape_pose.push_back(to_iso(o.shape_pose));
  }
  for (const Grasp& g : scene.grasps) {
    w.grasp_frame.push_back(to_iso(g.frame));
    Eigen::Vector3d a(g.approach[0], g.approach[1], g.approach[2]);
    w.grasp_approach.push_back(a.norm() > 0 ? a.normalized() : Eigen::Vector3d::UnitZ());
  }
  w.grasp_applies.assign(scene.objects.size(), std::vector<char>(scene.grasps.size(), 0));
  w.grasp_reference.assign(scene.grasps.size(), -1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    for (int g : scene.grasps_for(static_cast<int>(i))) {
      w.grasp_applies[i][static_cast<std::size_t>(g)] = 1;
      if (w.grasp_reference[static_cast<std::size_t>(g)] < 0) w.grasp_reference[static_cast<std::size_t>(g)] = static_cast<int>(i);
    }
}

}  // namespace rsc::world_build
