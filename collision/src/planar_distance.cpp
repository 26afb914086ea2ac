#include "faultnav/collision/planar_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace faultnav {
namespace {

Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

// The polygon in the rectangle's frame, where the rectangle is [−hl, hl] × [−hw, hw]. Scratch per
// thread: the hot loop's queries allocate nothing.
span<const Eigen::Vector2d> to_local(const RectangleFrame& frame, span<const Eigen::Vector2d> polygon) {
  thread_local std::vector<Eigen::Vector2d> local;
  local.resize(polygon.size());
  for (std::size_t i = 0; i < polygon.size(); ++i) local[i] = frame.to_local(polygon[i]);
  return local;
}

// Separating axes: the rectangle's two and the polygon's edge normals.
bool overlap_local(const PlanarRectangle& r, span<const Eigen::Vector2d> local) {
  const auto separated_on = [&](const Eigen::Vector2d& axis) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const auto& p : local) {
      lo = std::min(lo, axis.dot(p));
      hi = std::max(hi, axis.dot(p));
    }
    const double extent = std::abs(axis.x()) * r.half_length_m + std::abs(axis.y()) * r.half_width_m;
    return lo > extent || hi < -extent;
  };
  if (separated_on({1, 0}) || separated_on({0, 1})) return false;
  const std::size_t n = local.size();
  for (std::size_t e = 0; e < n; ++e) {
    const Eigen::Vector2d edge = local[(e + 1) % n] - local[e];
    if (edge.squaredNorm() == 0.0) continue;
    if (separated_on({-edge.y(), edge.x()})) return false;
  }
  return true;
}

// For disjoint convex shapes the minimum is between a vertex of one and an edge of the other.
PlanarDistance distance_local(const RectangleFrame& frame, span<const Eigen::Vector2d> local) {
  const PlanarRectangle& r = frame.rectangle();
  PlanarDistance best;
  double best2 = std::numeric_limits<double>::infinity();
  // Polygon vertices against the rectangle: clamp in the rectangle's frame.
  for (const auto& p : local) {
    const Eigen::Vector2d q(std::clamp(p.x(), -r.half_length_m, r.half_length_m),
                            std::clamp(p.y(), -r.half_width_m, r.half_width_m));
    const double d2 = (q - p).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best.on_rectangle = q;
      best.on_polygon = p;
    }
  }
  // Rectangle corners against the polygon's edges.
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(r.half_length_m, r.half_width_m),
                                               Eigen::Vector2d(-r.half_length_m, r.half_width_m),
                                               Eigen::Vector2d(-r.half_length_m, -r.half_width_m),
                                               Eigen::Vector2d(r.half_length_m, -r.half_width_m)};
  const std::size_t n = local.size();
  const std::size_t edges = n < 2 ? 0 : (n == 2 ? 1 : n);
  for (std::size_t e = 0; e < edges; ++e) {
    const Eigen::Vector2d& a = local[e];
    const Eigen::Vector2d& b = local[(e + 1) % n];
    for (const auto& corner : corners) {
      const Eigen::Vector2d q = closest_on_segment(corner, a, b);
      const double d2 = (q - corner).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        best.on_rectangle = corner;
        best.on_polygon = q;
      }
    }
  }
  best.distance_m = std::sqrt(best2);
  best.on_rectangle = frame.to_world(best.on_rectangle);
  best.on_polygon = frame.to_world(best.on_polygon);
  return best;
}

}  // namespace

PlanarDistance rectangle_polygon_distance(const PlanarRectangle& r, span<const Eigen::Vector2d> polygon) {
  const RectangleFrame frame(r);
  return distance_local(frame, to_local(frame, polygon));
}

bool rectangle_polygon_overlap(const PlanarRectangle& r, span<const Eigen::Vector2d> polygon) {
  const RectangleFrame frame(r);
  return overlap_local(r, to_local(frame, polygon));
}

BoundingCircle bounding_circle(span<const Eigen::Vector2d> polygon) {
  if (polygon.empty()) return {};
  Eigen::Vector2d lo = polygon[0];
  Eigen::Vector2d hi = lo;
  for (const auto& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  BoundingCircle circle{0.5 * (lo + hi), 0.0};
  for (const auto& v : polygon) circle.radius_m = std::max(circle.radius_m, (v - circle.centre_m).norm());
  circle.radius_m = circle.radius_m * (1.0 + 1e-12) + 1e-12;
  return circle;
}

bool is_farther_than(const RectangleFrame& frame, const BoundingCircle& circle, double distance_m) {
  const PlanarRectangle& r = frame.rectangle();
  const Eigen::Vector2d c = frame.to_local(circle.centre_m);
  const double dx = std::max(std::abs(c.x()) - r.half_length_m, 0.0);
  const double dy = std::max(std::abs(c.y()) - r.half_width_m, 0.0);
  const double reach = distance_m + circle.radius_m;
  return dx * dx + dy * dy > reach * reach;
}

PlanarSeparation rectangle_polygon_separation(const RectangleFrame& frame, span<const Eigen::Vector2d> polygon,
                                              double nearer_than_m) {
  const auto local = to_local(frame, polygon);
  const PlanarRectangle& r = frame.rectangle();
  // The gap between the rectangle and the polygon's box in the rectangle's frame: no point of
  // the polygon is nearer, and where it is positive they are apart on one of the rectangle's axes.
  Eigen::Vector2d lo = local[0];
  Eigen::Vector2d hi = lo;
  for (const auto& p : local) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double gap_x = std::max({lo.x() - r.half_length_m, -r.half_length_m - hi.x(), 0.0});
  const double gap_y = std::max({lo.y() - r.half_width_m, -r.half_width_m - hi.y(), 0.0});
  PlanarSeparation out;
  if (gap_x * gap_x + gap_y * gap_y >= nearer_than_m * nearer_than_m) {
    out.beyond = true;
    return out;
  }
  out.overlap = gap_x == 0.0 && gap_y == 0.0 && overlap_local(r, local);
  if (!out.overlap) out.distance = distance_local(frame, local);
  return out;
}

}  // namespace faultnav
