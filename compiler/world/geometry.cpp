// Collision geometry: scene shapes as FCL primitives, meshes through assimp as BVH models.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>

#include "compiler/world/world_impl.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

// OBB rather than OBBRSS: FCL computes the bounding volume of a primitive in an OBB tree in
// closed form, while for OBBRSS it fits one by eigen decomposition on every query (measured:
// several times slower robot-vs-mesh checks).
using Model = fcl::BVHModel<fcl::OBBd>;

/// Depth of the node tree walked at most: a corrupt file cannot recurse without bound.
constexpr int kMaxNodeDepth = 256;

void collect(const aiScene* sc, const aiNode* node, const aiMatrix4x4& parent, const std::array<double, 3>& scale,
             std::vector<fcl::Vector3d>& verts, std::vector<fcl::Triangle>& tris, int depth, std::size_t cap) {
  // Past `cap` triangles or vertices (instanced meshes) the caller refuses the mesh anyway.
  if (!node || depth > kMaxNodeDepth || tris.size() > cap || verts.size() > cap) return;
  const aiMatrix4x4 m = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    if (node->mMeshes[k] >= sc->mNumMeshes) continue;
    const aiMesh* mesh = sc->mMeshes[node->mMeshes[k]];
    if (!mesh || !mesh->mVertices) continue;
    const std::size_t base = verts.size();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      aiVector3D p = m * mesh->mVertices[v];
      verts.emplace_back(p.x * scale[0], p.y * scale[1], p.z * scale[2]);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      if (face.mIndices[0] >= mesh->mNumVertices || face.mIndices[1] >= mesh->mNumVertices ||
          face.mIndices[2] >= mesh->mNumVertices)
        continue;  // a corrupt face
      tris.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(sc, node->mChildren[c], m, scale, verts, tris, depth + 1, cap);
}

std::string fmt(double v) { return format_general(v, 6); }

}  // namespace

Geometry load_mesh(const std::string& path, const std::array<double, 3>& scale, std::string& error,
                   std::size_t* triangles) {
  bool over_limit = false;
  return load_mesh(path, scale, error, triangles, MeshLimits{}, over_limit);
}

Geometry load_mesh(const std::string& path, const std::array<double, 3>& scale, std::string& error,
                   std::size_t* triangles, const MeshLimits& limits, bool& over_limit) {
  over_limit = false;
  auto counts_ok = [&](std::size_t tris, std::size_t verts) {
    if (tris > limits.max_triangles) {
      error = "it has " + std::to_string(tris) + " triangles; the limit is " + std::to_string(limits.max_triangles);
      over_limit = true;
      return false;
    }
    if (verts > limits.max_vertices) {
      error = "it has " + std::to_string(verts) + " vertices; the limit is " + std::to_string(limits.max_vertices);
      over_limit = true;
      return false;
    }
    return true;
  };
  // Meshes are immutable once built: share one model per (file, scale) across worlds.
  struct Cached {
    Geometry geom;
    std::size_t triangles = 0, vertices = 0;
  };
  static std::mutex mu;
  static std::map<std::pair<std::string, std::array<double, 3>>, Cached> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto key = std::make_pair(path, scale);
  if (auto it = cache.find(key); it != cache.end()) {
    if (!counts_ok(it->second.triangles, it->second.vertices)) return nullptr;
    if (triangles) *triangles = it->second.triangles;
    return it->second.geom;
  }
  // The size first: assimp reads the whole file into memory (huge meshes are
  // refused with the reason, before any work).
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    error = "cannot read it: " + ec.message();
    return nullptr;
  }
  if (size > limits.max_bytes) {
    error = "the file has " + std::to_string(size) + " bytes; the limit is " + std::to_string(limits.max_bytes);
    over_limit = true;
    return nullptr;
  }
  std::vector<fcl::Vector3d> verts;
  std::vector<fcl::Triangle> tris;
  try {
    Assimp::Importer importer;
    // aiProcess_ValidateDataStructure rejects out-of-range indices of a corrupt file.
    const aiScene* sc = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
    if (!sc || !sc->mRootNode) {
      error = importer.GetErrorString();
      if (error.empty()) error = "assimp could not read it";
      return nullptr;
    }
    std::size_t nv = 0, nt = 0;
    for (unsigned m = 0; m < sc->mNumMeshes; ++m) {
      if (!sc->mMeshes || !sc->mMeshes[m]) continue;
      nv += sc->mMeshes[m]->mNumVertices;
      nt += sc->mMeshes[m]->mNumFaces;
    }
    // Counted per mesh before the node walk, which may instance a mesh more than once.
    if (!counts_ok(nt, nv)) return nullptr;
    collect(sc, sc->mRootNode, aiMatrix4x4(), scale, verts, tris, 0,
            std::max(limits.max_triangles, limits.max_vertices));
  } catch (const std::exception& ex) {
    error = std::string("assimp failed: ") + ex.what();
    return nullptr;
  }
  if (tris.empty()) {
    error = "it has no triangles";
    return nullptr;
  }
  if (!counts_ok(tris.size(), verts.size())) return nullptr;
  for (const fcl::Vector3d& v : verts)
    if (!v.allFinite()) {
      error = "it has a vertex with a non-finite coordinate (a corrupt file?)";
      return nullptr;
    }
  auto model = std::make_shared<Model>();
  model->beginModel(static_cast<int>(tris.size()), static_cast<int>(verts.size()));
  model->addSubModel(verts, tris);
  model->endModel();
  model->computeLocalAABB();
  if (triangles) *triangles = tris.size();
  cache.emplace(key, Cached{Geometry(model), tris.size(), verts.size()});
  return model;
}

Geometry make_geometry(const Shape& s, Diagnostics& diags, std::size_t* triangles) {
  return make_geometry(s, diags, triangles, MeshLimits{});
}

Geometry make_geometry(const Shape& s, Diagnostics& diags, std::size_t* triangles, const MeshLimits& limits) {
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
      bool over_limit = false;
      g = load_mesh(s.mesh, s.scale, err, triangles, limits, over_limit);
      if (!g && over_limit)
        diags.limit_error(s.loc, "mesh `" + s.mesh + "` is too large: " + err,
                    "decimate the mesh (e.g. quadric edge collapse in MeshLab or Blender) to a few thousand "
                    "triangles, or use a primitive shape (`box`, `cylinder`, `capsule`, `sphere`)");
      else if (!g)
        diags.error(s.loc, "cannot load mesh `" + s.mesh + "`: " + err);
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

namespace {

std::vector<Eigen::Vector3d> mesh_vertices(const Geometry& g) {
  std::vector<Eigen::Vector3d> out;
  const auto* m = dynamic_cast<const Model*>(g.get());
  if (!m || !m->vertices) return out;
  out.reserve(static_cast<std::size_t>(m->num_vertices));
  for (int v = 0; v < m->num_vertices; ++v) out.push_back(m->vertices[v]);
  return out;
}

}  // namespace

bool World::shapes_intersect(int s, const Eigen::Isometry3d& a, int t, const Eigen::Isometry3d& b) const {
  const Geometry& gs = impl_->shape_geoms[static_cast<std::size_t>(s)];
  const Geometry& gt = impl_->shape_geoms[static_cast<std::size_t>(t)];
  if (!gs || !gt) return false;
  fcl::CollisionObjectd oa(gs, a), ob(gt, b);
  oa.computeAABB();
  ob.computeAABB();
  return collide(oa, ob);
}

std::vector<Eigen::Vector3d> World::shape_mesh_vertices(int s) const {
  return mesh_vertices(impl_->shape_geoms[static_cast<std::size_t>(s)]);
}

std::vector<Eigen::Vector3d> World::obstacle_mesh_vertices(std::size_t k) const {
  return mesh_vertices(impl_->obstacles[k].geom);
}

}  // namespace rsc
