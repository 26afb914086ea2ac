#pragma once
//! Value types of planar scenes: bounds, triangle meshes and obstacle descriptions.
//! Free of FCL and assimp so that users do not inherit them.

#include <array>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace faultnav {

//! Axis-aligned workspace rectangle; it counts as an obstacle (the robot must stay inside).
struct Bounds2 {
  double x_min_m = 0.0;
  double y_min_m = 0.0;
  double x_max_m = 0.0;
  double y_max_m = 0.0;
  [[nodiscard]] double width_m() const { return x_max_m - x_min_m; }
  [[nodiscard]] double height_m() const { return y_max_m - y_min_m; }
  [[nodiscard]] bool contains(double x, double y) const {
    return x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m;
  }
};

//! Triangles in world coordinates (z is height).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::string source;  //!< file it came from, for messages
};

//! A box primitive: planar centre, planar size, yaw, and a vertical extent.
struct BoxObstacle {
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  double length_m = 1.0;  //!< along its own x
  double width_m = 1.0;   //!< along its own y
  double yaw_rad = 0.0;
  double z_min_m = 0.0;
  double height_m = 1.0;
};

//! One obstacle of a scene, resolved to geometry.
struct Obstacle {
  std::string name;
  std::variant<BoxObstacle, TriangleMesh> shape;
};

//! Planar axis-aligned extent of an obstacle (used for bounds inference and plotting).
[[nodiscard]] Bounds2 planar_extent(const Obstacle& obstacle);
//! The four corners of a box obstacle, counter-clockwise.
[[nodiscard]] std::array<Eigen::Vector2d, 4> corners(const BoxObstacle& box);

}  // namespace faultnav
