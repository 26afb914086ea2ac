#include "pivot_motion.hpp"

#include <algorithm>
#include <cmath>

#include "faultnav/collision/local_clearance.hpp"

namespace faultnav::detail {

int turn_chords(double turn_rad) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(turn_rad) / kTurnChord_rad)));
}

bool turn_is_clear(const CollisionWorld& world, const Eigen::Vector2d& pivot_world, const Eigen::Vector2d& pivot_body,
                   double from_rad, double to_rad, double margin_m) {
  const double turn = wrap_angle(to_rad - from_rad);
  const int chords = turn_chords(turn);
  const double delta = turn / chords;
  const double sagitta = pivot_body.norm() * delta * delta / 8.0;
  // The whole turn stays in one place: in a world of many parts, the parts near it are gathered
  // once for every chord (the same verdicts, fewer broadphase queries).
  std::optional<LocalClearance> local;
  if (chords > 1 && world.ground_polygon_count() >= kLocalClearanceParts) {
    const double circumradius = world.footprint().circumradius_m();
    local.emplace(world, pivot_world, pivot_body.norm() + 1.5 * circumradius);
  }
  Pose2 previous = pose_with_point_at(pivot_world, from_rad, pivot_body);
  for (int k = 1; k <= chords; ++k) {
    const Pose2 next = pose_with_point_at(pivot_world, from_rad + k * delta, pivot_body);
    const MotionCheck chord = local ? check_motion(*local, previous, next, margin_m + sagitta)
                                    : check_motion(world, previous, next, margin_m + sagitta);
    if (!chord.free) return false;
    previous = next;
  }
  return true;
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
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(x, y), Eigen::Vector2d(-x, y), Eigen::Vector2d(-x, -y),
                                       Eigen::Vector2d(x, -y)}) {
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
