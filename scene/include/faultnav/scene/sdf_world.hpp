#pragma once
//! Gazebo SDF worlds (.world, .sdf) read with libsdformat: the collision geometry of every
//! model (static or not, nested, included), never the visuals, placed in the world frame by
//! resolving each pose through SDFormat's pose graph. Each collision becomes one obstacle,
//! named model::link::collision, which the collision world then reads through the height band.
//!
//! Geometry: box (exact), mesh (assimp; scale and submesh; COLLADA files arrive Y-up from assimp
//! and are turned Z-up, as Gazebo reads them), and cylinder, sphere, capsule and ellipsoid as
//! polyhedra that contain them (64 sides around, so a cylinder of radius r grows by at most
//! 0.0012 r: conservative). A plane is ground and is dropped when it lies horizontal at or
//! below the band's bottom; a tilted plane, or one in or above the band, is an error, as are
//! heightmaps and polylines.

#include <filesystem>
#include <string>
#include <vector>

#include "faultnav/collision/geometry.hpp"

namespace faultnav {

struct SdfOptions {
  //! Directories holding models, for model:// URIs (searched before SDF_PATH,
  //! GZ_SIM_RESOURCE_PATH and IGN_GAZEBO_RESOURCE_PATH).
  std::vector<std::filesystem::path> model_paths;
  //! Models to leave out by name (the robot itself, often placed in the world).
  std::vector<std::string> exclude_models;
  //! An <include> that does not resolve is a warning instead of an error.
  bool skip_missing_models = false;
  //! Where the band starts: a horizontal plane at or below it is ground.
  double min_obstacle_height_m = 0.05;
};

struct SdfWorld {
  std::vector<Obstacle> obstacles;
  std::vector<std::string> warnings;  //!< skipped includes and the like, for the user
  std::size_t dropped_planes = 0;     //!< ground planes dropped
};

//! Throws faultnav::Error naming the file (and line, where SDFormat gives one) and the element.
[[nodiscard]] SdfWorld load_sdf_world(const std::filesystem::path& path, const SdfOptions& options = {});

//! True for the file endings read as SDF: .world and .sdf.
[[nodiscard]] bool is_sdf_file(const std::filesystem::path& path);

}  // namespace faultnav
