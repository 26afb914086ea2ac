#include "back_off.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "pivot_motion.hpp"

namespace faultnav::detail {

namespace {

// Directions the pivot may leave in, evenly around it (every 11.25°).
constexpr int kDirections = 32;
// Lengths tried per direction: up to the reach in this many steps.
constexpr int kSteps = 32;
// "Not closer than the start": less this, for the chords and the samples of the checks.
constexpr double kSlack_m = 0.002;

struct Move {
  Pose2 end;
  double cost = std::numeric_limits<double>::infinity();
};

// The shortest drive along `direction` whose end has `room_m`, if it is clear at `floor_m`.
std::optional<Move> move_along(const CollisionWorld& world, const DriveKinematics& k, const Pose2& start,
                               const Eigen::Vector2d& direction, double room_m, double reach_m, double floor_m) {
  const Eigen::Vector2d pivot = world_point(start, k.pivot_m);
  const double sweep_radius_m = turn_radius_m(world.footprint(), k.pivot_m);
  for (int step = 1; step <= kSteps; ++step) {
    const double length_m = reach_m * step / kSteps;
    const Eigen::Vector2d to = pivot + length_m * direction;
    const SegmentDrive drive = segment_drive(k, start.theta_rad, pivot, to);
    const Pose2 end = pose_with_point_at(to, drive.heading_rad, k.pivot_m);
    if (!world.inside_bounds(end) || world.clearance(end) < room_m) continue;
    // A longer drive this way passes over this one: where it is blocked, so are they.
    const auto heading = drive_is_clear(world, k, pivot, start.theta_rad, to, floor_m);
    if (!heading) return std::nullopt;
    const double turn_rad = std::abs(wrap_angle(*heading - start.theta_rad));
    return Move{end, length_m + turn_rad * sweep_radius_m};
  }
  return std::nullopt;
}

}  // namespace

std::optional<Pose2> back_off(const CollisionWorld& world, const DriveKinematics& kinematics, const Pose2& start,
                              double room_m, double reach_m) {
  const double floor_m = world.clearance(start) - kSlack_m;
  if (!(floor_m > 0.0) || !(reach_m > 0.0)) return std::nullopt;
  // Straight along the drive axis first: a turn about an offset pivot swings the far corners
  // closer before they move away, and the safety layer lets nothing come closer in there.
  Move best;
  const Eigen::Vector2d axis = Eigen::Rotation2Dd(start.theta_rad) * kinematics.drive_axis;
  for (const double sign : {1.0, -1.0}) {
    const auto move = move_along(world, kinematics, start, sign * axis, room_m, reach_m, floor_m);
    if (move && move->cost < best.cost) best = *move;
  }
  if (std::isfinite(best.cost)) return best.end;
  for (int i = 0; i < kDirections; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / kDirections;
    const auto move =
        move_along(world, kinematics, start, {std::cos(angle), std::sin(angle)}, room_m, reach_m, floor_m);
    if (move && move->cost < best.cost) best = *move;
  }
  if (!std::isfinite(best.cost)) return std::nullopt;
  return best.end;
}

}  // namespace faultnav::detail
