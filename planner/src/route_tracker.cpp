#include "faultnav/planner/route_tracker.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {

namespace {

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(RouteTracking, path)

const std::array<Parameter<RouteTracking>, 6> kTrackingTable{{
    {"tracking.look_ahead_m", "tracking_look_ahead", UnitKind::length, parameter_ranges::positive, "0.1:0.1:1.0",
     "pure-pursuit distance along the segment", FAULTNAV_FIELD(look_ahead_m)},
    {"tracking.heading_tolerance_rad", "tracking_heading_tolerance", UnitKind::angle, parameter_ranges::positive,
     "0.01:0.01:0.1", "a turn ends this close to its heading", FAULTNAV_FIELD(heading_tolerance_rad)},
    {"tracking.arrival_tolerance_m", "tracking_arrival_tolerance", UnitKind::length, parameter_ranges::positive,
     "0.01:0.01:0.05",
     "a segment ends this close to its end; not scaled: the route was checked turning at the vertex itself",
     FAULTNAV_FIELD(arrival_tolerance_m), false},
    {"tracking.rest_speed_mps", "tracking_rest_speed", UnitKind::speed, parameter_ranges::positive, "0.005:0.005:0.05",
     "a brake ends below this speed (and the rest yaw rate)", FAULTNAV_FIELD(rest_speed_mps)},
    {"tracking.rest_yaw_rate_radps", "tracking_rest_yaw_rate", UnitKind::rate, parameter_ranges::positive,
     "0.005:0.005:0.05", "and below this yaw rate", FAULTNAV_FIELD(rest_yaw_rate_radps)},
    {"tracking.longest_brake_s", "tracking_longest_brake", UnitKind::time, parameter_ranges::positive, "2:2:20",
     "or after this long; then the leg hands the route back", FAULTNAV_FIELD(longest_brake_s)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<RouteTracking>> route_tracking_table() { return kTrackingTable; }

void validate(const RouteTracking& t, std::string_view source) {
  check_parameters(route_tracking_table(), t, source);
}

RouteTracking scaled(RouteTracking t, const RobotScale& scale) {
  return scaled_by_table(route_tracking_table(), t, scale);
}

RouteTracker::RouteTracker(const MecanumModel& model, const Mission& mission, const TrackedRoute* route,
                           double via_radius_m, const SafetyGuard* guard)
    : route_(route), guard_(guard), via_radius_m_(via_radius_m), points_(mission.via_m) {
  if (route_ != nullptr) {
    kinematics_ = route_drive_kinematics(model, route_->faults);
    points_.clear();
    for (std::size_t i = 1; i < route_->poses.size(); ++i) {
      const Eigen::Vector2d from = world_point(route_->poses[i - 1], kinematics_.pivot_m);
      const Eigen::Vector2d to = world_point(route_->poses[i], kinematics_.pivot_m);
      drives_.push_back(segment_drive(kinematics_, route_->poses[i - 1].theta_rad, from, to));
      points_.push_back(to);
    }
    if (!drives_.empty()) phase_ = Phase::turn_to_segment;
  }
  points_.push_back(mission.goal);
  remaining_after_m_.assign(points_.size(), 0.0);
  for (std::size_t i = points_.size() - 1; i-- > 0;) {
    remaining_after_m_[i] = remaining_after_m_[i + 1] + (points_[i + 1] - points_[i]).norm();
  }
}

// Tracking a route, the robot's pivot point follows it; otherwise its centre.
Eigen::Vector2d RouteTracker::reference_point(const Pose2& pose) const {
  return route_ != nullptr ? world_point(pose, kinematics_.pivot_m) : Eigen::Vector2d(pose.x_m, pose.y_m);
}

// Where segment i starts: the route's first pivot point, then the previous segment's end.
Eigen::Vector2d RouteTracker::segment_start(std::size_t i) const {
  return i == 0 ? world_point(route_->poses[0], kinematics_.pivot_m) : points_[i - 1];
}

bool RouteTracker::heading_reached(double heading_rad, const Pose2& pose) const {
  return std::abs(wrap_angle(heading_rad - pose.theta_rad)) <= route_->tracking.heading_tolerance_rad;
}

double RouteTracker::advance_target(const Pose2& pose) {
  const Eigen::Vector2d reference = reference_point(pose);
  if (route_ == nullptr) {
    while (target_ + 1 < points_.size() && (points_[target_] - reference).norm() <= via_radius_m_) ++target_;
  } else {
    target_ = phase_ == Phase::done ? points_.size() - 1 : segment_;
  }
  return (points_[target_] - reference).norm() + remaining_after_m_[target_];
}

void RouteTracker::brake_on_unplanned_faults(FaultSet known_faults, double time_s) {
  if (route_ == nullptr || phase_ == Phase::done || phase_ == Phase::brake) return;
  if ((known_faults.mask() & ~route_->faults.mask()) == 0) return;
  phase_ = Phase::brake;
  brake_start_s_ = time_s;
}

bool RouteTracker::brake_finished(const Twist2& twist, double time_s) const {
  const RouteTracking& t = route_->tracking;
  const bool at_rest = std::hypot(twist.vx_mps, twist.vy_mps) < t.rest_speed_mps &&
                       std::abs(twist.omega_radps) < t.rest_yaw_rate_radps;
  return at_rest || time_s - brake_start_s_ > t.longest_brake_s;
}

void RouteTracker::advance_phase(const Pose2& pose) {
  for (bool advanced = true; advanced && route_ != nullptr && phase_ != Phase::done && phase_ != Phase::brake;) {
    advanced = false;
    if (phase_ == Phase::turn_to_segment && heading_reached(drives_[segment_].heading_rad, pose)) {
      phase_ = Phase::drive;
      advanced = true;
    } else if (phase_ == Phase::drive) {
      const Eigen::Vector2d from = segment_start(segment_);
      const Eigen::Vector2d along = points_[segment_] - from;
      const double length = along.norm();
      const double left = length > 1e-9 ? length - (reference_point(pose) - from).dot(along / length) : 0.0;
      if (left <= route_->tracking.arrival_tolerance_m) {
        phase_ = Phase::turn_at_vertex;
        advanced = true;
      }
    } else if (phase_ == Phase::turn_at_vertex && heading_reached(route_->poses[segment_ + 1].theta_rad, pose)) {
      ++segment_;
      phase_ = segment_ < drives_.size() ? Phase::turn_to_segment : Phase::done;
      advanced = true;
    }
  }
}

double RouteTracker::drive_speed_limit_mps(const NearestObstacle& nearest) const {
  if (guard_ == nullptr || !guard_->parameters().enabled) return std::numeric_limits<double>::infinity();
  // The closing speed is the drive's speed along the nearest point's direction; a segment
  // driving along a wall or away from it is not limited.
  const double sign = drives_[segment_].sign;
  const double closing = std::cos(nearest.bearing_rad - kinematics_.drive_angle_rad(sign));
  if (closing <= 0.0) return std::numeric_limits<double>::infinity();
  const double room_m = nearest.distance_m - guard_->parameters().margin_m;
  return guard_->stoppable_speed_mps(sign * kinematics_.drive_axis, room_m) / closing;
}

ControlCommand RouteTracker::command(FaultTolerantController& controller, const RobotState& state,
                                     const NearestObstacle& nearest) const {
  switch (phase_) {
    case Phase::turn_to_segment: return controller.turn_to(state, drives_[segment_].heading_rad);
    case Phase::drive:
      return controller.follow_segment(state, segment_start(segment_), points_[segment_], drives_[segment_].sign,
                                       route_->tracking.look_ahead_m, drive_speed_limit_mps(nearest));
    case Phase::turn_at_vertex: return controller.turn_to(state, route_->poses[segment_ + 1].theta_rad);
    case Phase::brake: return controller.hold(state);
    case Phase::done: break;
  }
  return controller.compute(state, points_[target_], nearest);
}

}  // namespace faultnav
