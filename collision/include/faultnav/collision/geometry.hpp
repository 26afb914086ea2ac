#pragma once
//! Value types of planar scenes: bounds, triangle meshes and obstacle descriptions.
//! Free of FCL and assimp so that users do not inherit them.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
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

constexpr bool operator==(const Bounds2& a, const Bounds2& b) {
  return a.x_min_m == b.x_min_m && a.y_min_m == b.y_min_m && a.x_max_m == b.x_max_m && a.y_max_m == b.y_max_m;
}
constexpr bool operator!=(const Bounds2& a, const Bounds2& b) { return !(a == b); }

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

//! The open band of world z in which an obstacle blocks the robot (the names Nav2's costmap
//! uses): a solid blocks only where it reaches into (min, max). Below is ground, above is
//! overhead (a table top or lintel whose underside is at or above max can be driven under).
struct HeightBand {
  double min_obstacle_height_m = 0.05;
  double max_obstacle_height_m = 0.6;  //!< by default the robot's footprint_height_m
};

constexpr bool operator==(const HeightBand& a, const HeightBand& b) {
  return a.min_obstacle_height_m == b.min_obstacle_height_m && a.max_obstacle_height_m == b.max_obstacle_height_m;
}
constexpr bool operator!=(const HeightBand& a, const HeightBand& b) { return !(a == b); }

//! Throws faultnav::Error naming `source` unless 0 <= min < max, both finite.
void validate(const HeightBand& band, std::string_view source);

//! One obstacle of a scene, resolved to geometry.
struct Obstacle {
  Obstacle() = default;
  Obstacle(std::string obstacle_name, std::variant<BoxObstacle, TriangleMesh> obstacle_shape)
      : name(std::move(obstacle_name)), shape(std::move(obstacle_shape)) {}
  std::string name;
  std::variant<BoxObstacle, TriangleMesh> shape;
  //! This obstacle's own band limits; unset: the world's.
  std::optional<double> min_obstacle_height_m;
  std::optional<double> max_obstacle_height_m;
};

//! Planar axis-aligned extent of an obstacle (used for bounds inference and plotting).
[[nodiscard]] Bounds2 planar_extent(const Obstacle& obstacle);
//! The four corners of a box obstacle, counter-clockwise.
[[nodiscard]] std::array<Eigen::Vector2d, 4> corners(const BoxObstacle& box);

}  // namespace faultnav
