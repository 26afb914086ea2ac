#pragma once
//! Exact planar distance between the robot's footprint rectangle and a convex polygon.
//!
//! faultnav computes D_O in the plane itself rather than with FCL's 3-D narrow phase: the
//! semantics are planar anyway, FCL 0.7's GJK box–box distance is wrong by up to decimetres
//! (fcl#508), and its exact mesh–mesh distance costs 30–60 µs a query on the paper map
//! against about 1 µs here (bench_collision). FCL's broadphase still culls the candidates.

#include <cmath>
#include <limits>
#include "faultnav/core/span.hpp"

#include <Eigen/Core>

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
                                                        span<const Eigen::Vector2d> polygon);

//! Whether a rectangle and a convex polygon overlap (separating axis test; touching counts).
[[nodiscard]] bool rectangle_polygon_overlap(const PlanarRectangle& rectangle, span<const Eigen::Vector2d> polygon);

//! A rectangle with its rotation evaluated once, for many polygons against one footprint (the
//! nearest-obstacle query tests each candidate the broadphase leaves).
class RectangleFrame {
 public:
  explicit RectangleFrame(const PlanarRectangle& rectangle)
      : RectangleFrame(rectangle, std::cos(rectangle.yaw_rad), std::sin(rectangle.yaw_rad)) {}
  //! With cos and sin of the yaw already at hand.
  RectangleFrame(const PlanarRectangle& rectangle, double cos_yaw, double sin_yaw)
      : rectangle_(rectangle), cos_(cos_yaw), sin_(sin_yaw) {}
  [[nodiscard]] const PlanarRectangle& rectangle() const { return rectangle_; }
  [[nodiscard]] Eigen::Vector2d to_local(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - rectangle_.center;
    return {cos_ * d.x() + sin_ * d.y(), -sin_ * d.x() + cos_ * d.y()};
  }
  [[nodiscard]] Eigen::Vector2d to_world(const Eigen::Vector2d& p) const {
    return {rectangle_.center.x() + cos_ * p.x() - sin_ * p.y(), rectangle_.center.y() + sin_ * p.x() + cos_ * p.y()};
  }

 private:
  PlanarRectangle rectangle_;
  double cos_;
  double sin_;
};

//! A circle holding every vertex of a polygon: the cheapest test of whether it can be near.
struct BoundingCircle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};
//! A planar piece of an obstacle with its bounding circle (CollisionWorld::ground_parts_near).
struct GroundPart {
  span<const Eigen::Vector2d> polygon;
  BoundingCircle circle;
};
//! Centred on the polygon's bounding box, widened by a rounding allowance.
[[nodiscard]] BoundingCircle bounding_circle(span<const Eigen::Vector2d> polygon);
//! Whether every point of the circle is farther than `distance_m` from the rectangle.
[[nodiscard]] bool is_farther_than(const RectangleFrame& frame, const BoundingCircle& circle, double distance_m);

//! Overlap, or else the distance: rectangle_polygon_overlap and rectangle_polygon_distance in one
//! pass over the polygon. `distance` is meaningful only without overlap and when not `beyond`.
struct PlanarSeparation {
  bool overlap = false;
  //! The polygon's bounding box, in the rectangle's frame, is at least `nearer_than_m` away: the
  //! polygon is not nearer than that, and nothing more was computed.
  bool beyond = false;
  PlanarDistance distance;
};
//! With `nearer_than_m` the caller's best distance so far: a polygon that cannot beat it costs a
//! box test only (the nearest-obstacle query meets many of those among a mesh's pieces).
[[nodiscard]] PlanarSeparation rectangle_polygon_separation(
    const RectangleFrame& frame, span<const Eigen::Vector2d> polygon,
    double nearer_than_m = std::numeric_limits<double>::infinity());

}  // namespace faultnav
