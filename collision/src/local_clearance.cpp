#include "faultnav/collision/local_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "faultnav/collision/planar_distance.hpp"
#include "faultnav/core/field_checks.hpp"

namespace faultnav {
namespace {
// Up to this many parts the order they are scanned in hardly matters.
constexpr std::size_t kUnsortedParts = 32;
}  // namespace

LocalClearance::LocalClearance(const CollisionWorld& world, const Eigen::Vector2d& centre_m, double radius_m)
    : world_(&world), centre_m_(centre_m), radius_m_(radius_m), parts_(world.ground_parts_near(centre_m, radius_m)) {
  // Many parts: nearest the centre first, so that a query near the centre meets its nearest part
  // early and skips the rest by their circles.
  if (parts_.size() <= kUnsortedParts) return;
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(parts_.size());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    order.emplace_back((parts_[i].circle.centre_m - centre_m).norm() - parts_[i].circle.radius_m, i);
  }
  std::sort(order.begin(), order.end());
  std::vector<GroundPart> parts;
  parts.reserve(parts_.size());
  for (const auto& [distance_m, i] : order) parts.push_back(parts_[i]);
  parts_ = std::move(parts);
}

double LocalClearance::clearance(const Pose2& pose, double cap_m) const {
  if (!is_finite(pose)) return world_->clearance(pose);
  const Footprint& footprint = world_->footprint();
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  const double hl = 0.5 * footprint.length_m;
  const double hw = 0.5 * footprint.width_m;
  // The boundary: the nearest point of a convex footprint to a bounding line is a corner (the
  // corners as CollisionWorld::footprint_corners computes them, with this cos and sin).
  const Bounds2& b = world_->bounds();
  // Parts no nearer than the cap cost a circle test only.
  double best = cap_m;
  for (const auto& [lx, ly] : {std::pair{hl, hw}, std::pair{-hl, hw}, std::pair{-hl, -hw}, std::pair{hl, -hw}}) {
    const double x = pose.x_m + c * lx - s * ly;
    const double y = pose.y_m + s * lx + c * ly;
    best = std::min({best, x - b.x_min_m, b.x_max_m - x, y - b.y_min_m, b.y_max_m - y});
  }
  if (best <= 0.0) return 0.0;
  const RectangleFrame frame({Eigen::Vector2d(pose.x_m, pose.y_m), pose.theta_rad, hl, hw}, c, s);
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    // As the world's query skips them: parts that cannot be nearer, even by rounding.
    const double beat_m = best + 1e-9;
    if (is_farther_than(frame, parts_[i].circle, beat_m)) continue;
    const PlanarSeparation separation = rectangle_polygon_separation(frame, parts_[i].polygon, beat_m);
    if (separation.beyond) continue;
    if (separation.overlap) return 0.0;
    best = std::min(best, separation.distance.distance_m);
  }
  // Every part left out is at least radius_m_ from the centre (less a rounding allowance); the
  // footprint is within its circumradius of the pose.
  const double unseen_m = radius_m_ * (1.0 - 1e-12) - 1e-9 - (Eigen::Vector2d(pose.x_m, pose.y_m) - centre_m_).norm() -
                          footprint.circumradius_m();
  return best <= unseen_m ? best : std::min(cap_m, world_->clearance(pose));
}

}  // namespace faultnav
