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

// The polygon in the rectangle's frame, where the rectangle is [−hl, hl] × [−hw, hw]: on the stack
// when it is small (most parts are), else in scratch per thread. The hot loop's queries allocate
// nothing.
class LocalPolygon {
 public:
  LocalPolygon(const RectangleFrame& frame, span<const Eigen::Vector2d> polygon) {
    Eigen::Vector2d* out = small_.data();
    if (polygon.size() > small_.size()) {
      thread_local std::vector<Eigen::Vector2d> large;
      large.resize(polygon.size());
      out = large.data();
    }
    for (std::size_t i = 0; i < polygon.size(); ++i) out[i] = frame.to_local(polygon[i]);
    points_ = {out, polygon.size()};
  }
  LocalPolygon(const LocalPolygon&) = delete;
  LocalPolygon& operator=(const LocalPolygon&) = delete;
  [[nodiscard]] span<const Eigen::Vector2d> points() const { return points_; }

 private:
  std::array<Eigen::Vector2d, 16> small_;
  span<const Eigen::Vector2d> points_;
};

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
  const std::array<Eigen::Vector2d, 4> corners{
      Eigen::Vector2d(r.half_length_m, r.half_width_m), Eigen::Vector2d(-r.half_length_m, r.half_width_m),
      Eigen::Vector2d(-r.half_length_m, -r.half_width_m), Eigen::Vector2d(r.half_length_m, -r.half_width_m)};
  const std::size_t n = local.size();
  const std::size_t edges = n < 2 ? 0 : (n == 2 ? 1 : n);
  for (std::size_t e = 0; e < edges; ++e) {
    const Eigen::Vector2d& a = local[e];
    const Eigen::Vector2d& b = local[(e + 1) % n];
    // No point of the edge is nearer than the edge's box; the allowance keeps every skipped
    // edge one whose computed distances would not have won either.
    const double gap_x =
        std::max({std::min(a.x(), b.x()) - r.half_length_m, -r.half_length_m - std::max(a.x(), b.x()), 0.0});
    const double gap_y =
        std::max({std::min(a.y(), b.y()) - r.half_width_m, -r.half_width_m - std::max(a.y(), b.y()), 0.0});
    if (gap_x * gap_x + gap_y * gap_y > best2 * (1.0 + 1e-9)) continue;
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
  const LocalPolygon local(frame, polygon);
  return distance_local(frame, local.points());
}

bool rectangle_polygon_overlap(const PlanarRectangle& r, span<const Eigen::Vector2d> polygon) {
  const RectangleFrame frame(r);
  const LocalPolygon local(frame, polygon);
  return overlap_local(r, local.points());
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
  PlanarSeparation out;
  if (polygon.empty()) {  // no material: nothing is nearer
    out.beyond = true;
    return out;
  }
  const LocalPolygon local_polygon(frame, polygon);
  const span<const Eigen::Vector2d> local = local_polygon.points();
  const PlanarRectangle& r = frame.rectangle();
  // The gap between the rectangle and the polygon's box in the rectangle's frame: no point of
  // the polygon is nearer, and where it is positive they are apart on one of the rectangle's axes.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : local) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double gap_x = std::max({lo.x() - r.half_length_m, -r.half_length_m - hi.x(), 0.0});
  const double gap_y = std::max({lo.y() - r.half_width_m, -r.half_width_m - hi.y(), 0.0});
  if (gap_x * gap_x + gap_y * gap_y >= nearer_than_m * nearer_than_m) {
    out.beyond = true;
    return out;
  }
  out.overlap = gap_x == 0.0 && gap_y == 0.0 && overlap_local(r, local);
  if (!out.overlap) out.distance = distance_local(frame, local);
  return out;
}

}  // namespace faultnav
