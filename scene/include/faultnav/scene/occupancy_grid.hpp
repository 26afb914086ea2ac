#pragma once
//! ROS map_server occupancy maps (YAML + PGM/PNG) as box obstacles.

#include <filesystem>

#include "faultnav/collision/geometry.hpp"

namespace faultnav {

struct OccupancyGridMap {
  Bounds2 extent;                   //!< the grid's area in the world
  std::vector<Obstacle> obstacles;  //!< occupied cells merged into rectangles
  int width_cells = 0;
  int height_cells = 0;
  double resolution_m = 0.0;
  std::size_t occupied_cells = 0;
};

//! Reads the map_server YAML (image, resolution, origin [x, y, yaw], occupied_thresh,
//! free_thresh, negate, mode trinary/scale/raw) and its PGM (P2/P5) or PNG image. A cell is
//! occupied when its occupancy p = (255 − v)/255 (v/255 with negate) exceeds occupied_thresh
//! (raw mode: v ≥ 100 and v ≤ 100 meaning percent, 255 unknown = free). Rows of occupied
//! cells are merged into maximal rectangles, so a wall is a few boxes, not thousands.
//! `wall_height_m` sets the boxes' height. Throws faultnav::Error naming the file and field.
[[nodiscard]] OccupancyGridMap load_occupancy_grid(const std::filesystem::path& yaml_path, double wall_height_m = 1.0);

}  // namespace faultnav
