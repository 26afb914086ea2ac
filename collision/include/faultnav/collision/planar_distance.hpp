#pragma once
//! Exact planar distance between the robot's footprint rectangle and a convex polygon.
//!
//! faultnav computes D_O in the plane itself rather than with FCL's 3-D narrow phase: the
//! semantics are planar anyway, FCL 0.7's GJK box–box distance is wrong by up to decimetres
//! (fcl#508), and its exact mesh–mesh distance costs 30–60 µs a query on the paper map
//! against about 1 µs here (bench_collision). FCL's broadphase still culls the candidates.

#include <Eigen/Core>
#include <span>

namespace faultnav {

//! A rectangle centred at `center`, rotated by `yaw`, with half sizes along its own axes.
struct PlanarRectangle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double half_length_m = 0.5;
  double half_width_m = 0.5;
};

struct PlanarDistance {
  double distance_m = 0.0;
  Eigen::Vector2d on_rectangle = Eigen::Vector2d::Zero();
  Eigen::Vector2d on_polygon = Eigen::Vector2d::Zero();
};

//! Distance between a rectangle and a convex polygon (1 point, 2 points = a segment, or ≥ 3
//! vertices in either order) that do not overlap. For disjoint convex shapes the minimum is
//! attained between a vertex of one and an edge of the other; overlap is decided elsewhere.
[[nodiscard]] PlanarDistance rectangle_polygon_distance(const PlanarRectangle& rectangle,
                                                        std::span<const Eigen::Vector2d> polygon);

//! Whether a rectangle and a convex polygon overlap (separating axis test; touching counts).
[[nodiscard]] bool rectangle_polygon_overlap(const PlanarRectangle& rectangle, std::span<const Eigen::Vector2d> polygon);

}  // namespace faultnav
