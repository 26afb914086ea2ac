#include "faultnav/scene/mesh_loader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "faultnav/core/error.hpp"

namespace faultnav {
namespace {

Eigen::Matrix3d up_axis_rotation(char up_axis, const std::string& source) {
  switch (up_axis) {
    case 'z': return Eigen::Matrix3d::Identity();
    case 'y': return Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();   // +y → +z
    case 'x': return Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // +x → +z
    default: throw Error(fmt::format("{}: up_axis must be x, y or z, got '{}'", source, up_axis));
  }
}

// Triangles, finite vertices, and an extent in the ground plane.
void check_extent(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.triangles.empty()) throw Error(fmt::format("{}: mesh has no (non-degenerate) triangles", source));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw Error(fmt::format("{}: mesh has non-finite vertex coordinates", source));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d extent = hi - lo;
  if (std::max(extent.x(), extent.y()) <= 1e-9) {
    throw Error(
        fmt::format("{}: mesh is degenerate: it has no extent in the ground plane (is up_axis right?)", source));
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& path, const MeshPlacement& placement) {
  const std::string source = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("{}: mesh file not found", source));
  if (!(placement.scale.array() > 0).all() || !placement.scale.allFinite()) {
    throw Error(fmt::format("{}: scale must be finite and > 0", source));
  }
  Assimp::Importer importer;
  // Keep only triangles: points and lines carry no area to collide with.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  const aiScene* scene = importer.ReadFile(source, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                       aiProcess_SortByPType | aiProcess_FindDegenerates);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    throw Error(fmt::format("{}: cannot read mesh: {}", source, importer.GetErrorString()));
  }
  const Eigen::Matrix3d up = up_axis_rotation(placement.up_axis, source);
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(placement.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d offset(placement.x_m, placement.y_m, placement.z_m);

  TriangleMesh mesh;
  mesh.source = source;
  // Walk the node tree so that every node transform (nested groups, COLLADA unit scale and
  // up-axis on the root) is applied, as assimp users expect.
  std::function<void(const aiNode*, const aiMatrix4x4&)> visit = [&](const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 transform = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* part = scene->mMeshes[node->mMeshes[m]];
      if (!placement.submesh.empty() && placement.submesh != part->mName.C_Str()) continue;
      const int base = static_cast<int>(mesh.vertices.size());
      for (unsigned v = 0; v < part->mNumVertices; ++v) {
        const aiVector3D p = transform * part->mVertices[v];
        const Eigen::Vector3d local(p.x, p.y, p.z);
        mesh.vertices.push_back(yaw * (placement.rotation * placement.scale.cwiseProduct(up * local)) + offset);
      }
      for (unsigned f = 0; f < part->mNumFaces; ++f) {
        const aiFace& face = part->mFaces[f];
        if (face.mNumIndices != 3) continue;
        mesh.triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2])});
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], transform);
  };
  visit(scene->mRootNode, aiMatrix4x4());

  if (!placement.submesh.empty() && mesh.triangles.empty()) {
    throw Error(fmt::format("{}: no submesh named '{}'", source, placement.submesh));
  }
  check_extent(mesh, source);
  return mesh;
}

}  // namespace faultnav
