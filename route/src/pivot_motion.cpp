#include "pivot_motion.hpp"

#include <algorithm>
#include <cmath>

namespace faultnav::detail {

int turn_chords(double turn_rad) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(turn_rad) / kTurnChord_rad)));
}

PlaceChecks::PlaceChecks(const CollisionWorld& world, const Eigen::Vector2d& centre_m, double reach_m,
                         bool worth_gathering)
    : world_(world),
      centre_m_(centre_m),
      // Parts up to half a circumradius from the footprint anywhere in reach are gathered.
      radius_m_(reach_m + 1.5 * world.footprint().circumradius_m()),
      scan_(worth_gathering && world.ground_polygon_count() >= kLocalClearanceParts) {}

MotionCheck PlaceChecks::check(const Pose2& a, const Pose2& b, double min_clearance_m) {
  if (!scan_) return check_motion(world_, a, b, min_clearance_m);
  if (!local_) local_.emplace(world_, centre_m_, radius_m_);
  return check_motion_with(world_, a, b, min_clearance_m, [this](const Pose2& pose) { return clearance(pose); });
}

double PlaceChecks::clearance(const Pose2& pose) {
  for (std::size_t i = 0; i < recent_count_; ++i) {
    const auto& [seen, clearance_m] = recent_[i];
    if (seen.x_m == pose.x_m && seen.y_m == pose.y_m && seen.theta_rad == pose.theta_rad) return clearance_m;
  }
  const double clearance_m = local_->clearance(pose);
  recent_[recent_next_] = {pose, clearance_m};
  recent_next_ = (recent_next_ + 1) % recent_.size();
  recent_count_ = std::min(recent_count_ + 1, recent_.size());
  return clearance_m;
}

bool turn_is_clear(PlaceChecks& checks, const Eigen::Vector2d& pivot_world, const Eigen::Vector2d& pivot_body,
                   double from_rad, double to_rad, double margin_m) {
  const double turn = wrap_angle(to_rad - from_rad);
  const int chords = turn_chords(turn);
  const double delta = turn / chords;
  const double sagitta = pivot_body.norm() * delta * delta / 8.0;
  Pose2 previous = pose_with_point_at(pivot_world, from_rad, pivot_body);
  for (int k = 1; k <= chords; ++k) {
    const Pose2 next = pose_with_point_at(pivot_world, from_rad + k * delta, pivot_body);
    if (!checks.check(previous, next, margin_m + sagitta).free) return false;
    previous = next;
  }
  return true;
}

bool turn_is_clear(const CollisionWorld& world, const Eigen::Vector2d& pivot_world, const Eigen::Vector2d& pivot_body,
                   double from_rad, double to_rad, double margin_m) {
  // One chord takes a few steps: gathering would cost more than it saves.
  const bool worth_gathering = turn_chords(wrap_angle(to_rad - from_rad)) > 1;
  PlaceChecks checks(world, pivot_world, pivot_body.norm(), worth_gathering);
  return turn_is_clear(checks, pivot_world, pivot_body, from_rad, to_rad, margin_m);
}

std::optional<double> drive_is_clear(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& from,
                                     double heading_rad, const Eigen::Vector2d& to, double margin_m) {
  const SegmentDrive drive = segment_drive(k, heading_rad, from, to);
  if (!turn_is_clear(world, from, k.pivot_m, heading_rad, drive.heading_rad, margin_m)) return std::nullopt;
  if (!check_motion(world, pose_with_point_at(from, drive.heading_rad, k.pivot_m),
                    pose_with_point_at(to, drive.heading_rad, k.pivot_m), margin_m)
           .free) {
    return std::nullopt;
  }
  return drive.heading_rad;
}

double turn_radius_m(const Footprint& footprint, const Eigen::Vector2d& pivot_body) {
  const double x = 0.5 * footprint.length_m;
  const double y = 0.5 * footprint.width_m;
  double radius = 0.0;
  for (const Eigen::Vector2d& corner :
       {Eigen::Vector2d(x, y), Eigen::Vector2d(-x, y), Eigen::Vector2d(-x, -y), Eigen::Vector2d(x, -y)}) {
    radius = std::max(radius, (corner - pivot_body).norm());
  }
  return radius;
}

bool PivotMotion::at_goal(const Eigen::Vector2d& pivot, double heading_rad) const {
  const Pose2 p = pose_with_point_at(pivot, heading_rad, k_.pivot_m);
  return std::hypot(p.x_m - goal_.x(), p.y_m - goal_.y()) <= tolerance_m_;
}

// Where the pivot must stop depends on the heading it arrives with, which depends on where it
// stops: a few fixed-point steps settle it.
Eigen::Vector2d PivotMotion::goal_pivot_from(const PivotNode& from) const {
  constexpr int kFixedPointSteps = 5;
  Eigen::Vector2d target = goal_;
  for (int it = 0; it < kFixedPointSteps; ++it) {
    const double heading = segment_drive(k_, from.heading_rad, from.pivot, target).heading_rad;
    target = goal_ + world_point({0.0, 0.0, heading}, k_.pivot_m);
  }
  return target;
}

std::vector<Pose2> PivotMotion::poses(const std::vector<PivotNode>& nodes) const {
  std::vector<Pose2> route;
  route.reserve(nodes.size());
  for (const PivotNode& n : nodes) route.push_back(pose_with_point_at(n.pivot, n.heading_rad, k_.pivot_m));
  return route;
}

}  // namespace faultnav::detail
