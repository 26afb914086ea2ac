#pragma once
//! Loads any mesh file assimp reads (STL, OBJ, PLY, COLLADA, …) as world-frame triangles.

#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "faultnav/collision/geometry.hpp"

namespace faultnav {

//! How to place a mesh file in the world.
struct MeshPlacement {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
  //! Which axis of the imported scene points up: 'z' (default, as OMPL.app reads planar
  //! scenes), 'y' or 'x'; the mesh is rotated so that this axis becomes world z.
  char up_axis = 'z';
  //! Applied after up-axis and scale, before yaw and offset (a full 3-D pose, as SDF gives it).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  //! Non-empty: only assimp meshes of this name (SDF's <submesh><name>); an error when none is.
  std::string submesh;
};

//! Imports with assimp's default conventions (every node transform and the COLLADA unit
//! scale and up-axis handling applied), then up-axis, scale, yaw and offset.
//! Throws faultnav::Error naming the file when it is missing, unreadable, has no triangles,
//! or is degenerate (no planar extent, non-finite coordinates).
[[nodiscard]] TriangleMesh load_mesh(const std::filesystem::path& path, const MeshPlacement& placement = {});

}  // namespace faultnav
