// Collision geometry: scene shapes as FCL primitives, meshes through assimp as BVH models.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "compiler/world/world_impl.hpp"

namespace rsc {

namespace {

// OBB rather than OBBRSS: FCL computes the bounding volume of a primitive in an OBB tree in
// closed form, while for OBBRSS it fits one by eigen decomposition on every query (measured:
// several times slower robot-vs-mesh checks).
using Model = fcl::BVHModel<fcl::OBBd>;

void collect(const aiScene* sc, const aiNode* node, const aiMatrix4x4& parent, const std::array<double, 3>& scale,
             std::vector<fcl::Vector3d>& verts, std::vector<fcl::Triangle>& tris) {
  const aiMatrix4x4 m = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* mesh = sc->mMeshes[node->mMeshes[k]];
    const std::size_t base = verts.size();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      aiVector3D p = m * mesh->mVertices[v];
      verts.emplace_back(p.x * scale[0], p.y * scale[1], p.z * scale[2]);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      tris.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(sc, node->mChildren[c], m, scale, verts, tris);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

Geometry load_mesh(const std::string& path, const std::array<double, 3>& scale, std::string& error,
                   std::size_t* triangles) {
  // Meshes are immutable once built: share one model per (file, scale) across worlds.
  static std::mutex mu;
  static std::map<std::pair<std::string, std::array<double, 3>>, std::pair<Geometry, std::size_t>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto key = std::make_pair(path, scale);
  if (auto it = cache.find(key); it != cache.end()) {
    if (triangles) *triangles = it->second.second;
    return it->second.first;
  }
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!sc || !sc->mRootNode) {
    error = importer.GetErrorString();
    if (error.empty()) error = "assimp could not read it";
    return nullptr;
  }
  std::vector<fcl::Vector3d> verts;
  std::vector<fcl::Triangle> tris;
  collect(sc, sc->mRootNode, aiMatrix4x4(), scale, verts, tris);
  if (tris.empty()) {
    error = "it has no triangles";
    return nullptr;
  }
  auto model = std::make_shared<Model>();
  model->beginModel(static_cast<int>(tris.size()), static_cast<int>(verts.size()));
  model->addSubModel(verts, tris);
  model->endModel();
  model->computeLocalAABB();
  if (triangles) *triangles = tris.size();
  cache.emplace(key, std::make_pair(Geometry(model), tris.size()));
  return model;
}

Geometry make_geometry(const Shape& s, Diagnostics& diags, std::size_t* triangles) {
  Geometry g;
  switch (s.kind) {
    case Shape::Kind::Box:
      g = std::make_shared<fcl::Boxd>(s.size[0], s.size[1], s.size[2]);
      break;
    case Shape::Kind::Cylinder:
      g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
      break;
    case Shape::Kind::Sphere:
      g = std::make_shared<fcl::Sphered>(s.radius);
      break;
    case Shape::Kind::Capsule:
      g = std::make_shared<fcl::Capsuled>(s.radius, s.length);
      break;
    case Shape::Kind::Mesh: {
      std::string err;
      g = load_mesh(s.mesh, s.scale, err, triangles);
      if (!g) diags.error(s.loc, "cannot load mesh `" + s.mesh + "`: " + err);
      return g;
    }
  }
  if (g) g->computeLocalAABB();
  return g;
}

Eigen::Isometry3d to_iso(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]);
  Eigen::Quaterniond q(p.quat[3], p.quat[0], p.quat[1], p.quat[2]);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

std::string describe_shape(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::Box:
      return "box " + fmt(s.size[0]) + " x " + fmt(s.size[1]) + " x " + fmt(s.size[2]);
    case Shape::Kind::Cylinder:
      return "cylinder r " + fmt(s.radius) + " l " + fmt(s.length);
    case Shape::Kind::Sphere:
      return "sphere r " + fmt(s.radius);
    case Shape::Kind::Capsule:
      return "capsule r " + fmt(s.radius) + " l " + fmt(s.length);
    case Shape::Kind::Mesh:
      return "mesh " + std::filesystem::path(s.mesh).filename().string();  // no machine-specific paths
  }
  return {};
}

bool collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  if (!a.getAABB().overlap(b.getAABB())) return false;
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(&a, &b, req, res);
  return res.isCollision();
}

}  // namespace rsc
