#pragma once
//! Gazebo SDF worlds (.world, .sdf, SDFormat 1.4–1.10): the collision geometry of every model
//! (static or not, nested, included), never the visuals, placed in the world frame, read as
//! Gazebo Classic 11 and Gazebo Sim read them. Each collision becomes one obstacle, named
//! model::link::collision, which the collision world then reads through the height band.
//!
//! - Poses: <pose> in either rotation format; from SDFormat 1.7 on, relative_to, <frame>
//!   attached_to and placement_frame; a world's <state> (what Gazebo Classic's Save World
//!   writes) overrides model, nested-model and link poses, as Gazebo Classic applies it.
//! - Files: found as Gazebo finds them (sdf_detail/resource_finder.hpp; docs/worlds.md). Each
//!   distinct model file is read once however often it is included, and each mesh file once.
//! - Geometry: box (exact), mesh (assimp; scale, submesh and its centre; COLLADA arrives Y-up
//!   from assimp and is turned Z-up, as Gazebo reads it), and cylinder, sphere, capsule and
//!   ellipsoid as polyhedra that contain them (64 sides around, so a cylinder of radius r
//!   grows by at most 0.0012 r: conservative). A horizontal plane at or below the band's bottom
//!   is ground and is dropped; a tilted plane, one in or above the band, a heightmap or a
//!   polyline is an error.
//! - What does not change collision geometry (link inertia, reserved names, a model without
//!   links, a 1.6 pose `frame` attribute) is a warning, as Gazebo loads such worlds; `strict`
//!   makes warnings errors and also refuses what libsdformat's own checks refuse.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "faultnav/collision/geometry.hpp"

namespace faultnav {

struct SdfOptions {
  //! Directories holding models, for model:// URIs (searched before GAZEBO_MODEL_PATH,
  //! SDF_PATH, GZ_SIM_RESOURCE_PATH and IGN_GAZEBO_RESOURCE_PATH).
  std::vector<std::filesystem::path> model_paths;
  //! Models to leave out by name (the robot itself, often placed in the world).
  std::vector<std::string> exclude_models;
  //! An <include> or a collision mesh that is not found is skipped with a warning.
  bool skip_missing_models = false;
  //! Warnings are errors, and so is whatever libsdformat's checks refuse.
  bool strict = false;
  //! Where the band starts: a horizontal plane at or below it is ground.
  double min_obstacle_height_m = 0.05;
};

//! Something the loader passed over. `kind` is one of: link_inertia, reserved_name,
//! model_without_link, pose_frame_ignored, state_unknown_model, state_unknown_link,
//! missing_include, missing_mesh, builtin_model, unsupported_element.
struct SdfWarning {
  std::string kind;
  std::string message;
};

//! What loading an SDF world met, for the user (`faultnav check`).
struct SdfReport {
  std::vector<SdfWarning> warnings;
  std::vector<std::string> skipped;   //!< URIs of includes and meshes skipped as missing
  std::size_t dropped_planes = 0;     //!< ground planes dropped
  std::size_t state_model_poses = 0;  //!< model poses taken from the world's <state>
  std::size_t state_link_poses = 0;   //!< link poses taken from the world's <state>
  std::size_t model_files_read = 0;   //!< distinct model files read (each once)
  std::size_t mesh_files_read = 0;    //!< distinct mesh files read (each once)
  SdfReport& operator+=(const SdfReport& other);
};

struct SdfWorld {
  std::vector<Obstacle> obstacles;
  SdfReport report;
};

//! Throws faultnav::Error naming the file, line and element.
[[nodiscard]] SdfWorld load_sdf_world(const std::filesystem::path& path, const SdfOptions& options = {});

//! True for the file endings read as SDF: .world and .sdf.
[[nodiscard]] bool is_sdf_file(const std::filesystem::path& path);

}  // namespace faultnav
