#pragma once
//! Where a closed-loop run steers each control period: the mission's via points and then its
//! goal, or a tracked route (turn, drive a segment, turn) and then the goal.

#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "faultnav/core/pose.hpp"
#include "faultnav/planner/fault_tolerant_controller.hpp"
#include "faultnav/planner/safety_guard.hpp"
#include "faultnav/robot/drive_kinematics.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/robot_scale.hpp"
#include "faultnav/scene/scenario.hpp"

namespace faultnav {

//! How a route is tracked (tuned on the omniRob; RouteTracking::scaled for another robot).
struct RouteTracking {
  double look_ahead_m = 0.4;  //!< pure-pursuit distance along the segment
  double heading_tolerance_rad = 0.03;
  //! A segment ends this close to its end. Not scaled with the robot: the route was checked
  //! turning at the vertex itself, and every centimetre short of it is off the checked route
  //! (at 3.8 cm, the 1.5 m AGV's S5 zig-zag through the office's doors did not get through; at
  //! 3 cm, the safety layer stopped the omniRob's S5 zig-zags between the bookstore's shelves).
  double arrival_tolerance_m = 0.02;
  //! Braking for a fault the route was not planned for ends at rest (below both rates) or
  //! after longest_brake_s; then the leg hands the route back.
  double rest_speed_mps = 0.01;
  double rest_yaw_rate_radps = 0.01;
  double longest_brake_s = 10.0;
};

//! Every field of RouteTracking, once: name, OMPL name, unit kind, range and doc line.
//! validate(), scaled() and the fuzzy planner's OMPL parameters read it.
[[nodiscard]] span<const Parameter<RouteTracking>> route_tracking_table();
//! Throws faultnav::Error naming the field.
void validate(const RouteTracking& tracking, std::string_view source);
//! The look-ahead, rest speeds and longest brake of `tracking` scaled to a robot by their kinds
//! in route_tracking_table() (the arrival tolerance stays; see robot_scale.hpp).
[[nodiscard]] RouteTracking scaled(RouteTracking tracking, const RobotScale& scale);

//! A route for the robot to track instead of steering to via points (the hybrid planner's
//! routes for the fault set the FDI has reported): poses joined the way DriveKinematics drives —
//! turn about the pivot, drive straight, turn — as plan_route checks them.
struct TrackedRoute {
  std::vector<Pose2> poses;  //!< the first is where the robot starts
  FaultSet faults;           //!< the fault set the route was planned for
  RouteTracking tracking;
};

//! Progress is the distance left along the route (to the current target, then point to point
//! to the goal), so following a detour away from the goal is not mistaken for being stuck.
//! Keeps references to `model` and `route`: both must outlive the tracker.
class RouteTracker {
 public:
  enum class Phase { turn_to_segment, drive, turn_at_vertex, brake, done };

  //! `route` null: steer to `mission.via_m` (each passed within `via_radius_m`), then the goal.
  //! Otherwise track `route`'s segments, then steer to the goal; its pivot points replace the via points.
  //! With `guard`, a segment's drive closes on the nearest obstacle no faster than the guard lets
  //! it coast to rest short of the margin (SafetyGuard::stoppable_speed_mps); it must outlive the tracker.
  RouteTracker(const MecanumModel& model, const Mission& mission, const TrackedRoute* route, double via_radius_m,
               const SafetyGuard* guard = nullptr);
  RouteTracker(const MecanumModel&&, const Mission&, const TrackedRoute*, double,
               const SafetyGuard* = nullptr) = delete;

  //! Moves the target on to the route point the robot at `pose` heads for next, and returns
  //! the distance left along the route from the robot's reference point [m].
  double advance_target(const Pose2& pose);
  //! Brakes (Phase::brake from `time_s`) when `known_faults` has a wheel the tracked route was
  //! not planned for.
  void brake_on_unplanned_faults(FaultSet known_faults, double time_s);
  //! Braking (Phase::brake) has brought the robot with `twist` to rest, or has lasted the longest
  //! brake by `time_s`: the route is handed back.
  [[nodiscard]] bool brake_finished(const Twist2& twist, double time_s) const;
  //! Advances the turn / drive / turn sequence as far as the robot at `pose` already is.
  void advance_phase(const Pose2& pose);
  //! This period's command: the tracking manoeuvre, a brake, or the fuzzy controller to the target.
  [[nodiscard]] ControlCommand command(FaultTolerantController& controller, const RobotState& state,
                                       const NearestObstacle& nearest) const;

  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] bool tracking() const { return route_ != nullptr; }
  [[nodiscard]] double brake_start_s() const { return brake_start_s_; }
  [[nodiscard]] std::size_t segment() const { return segment_; }
  [[nodiscard]] const Eigen::Vector2d& target() const { return points_[target_]; }
  //! Via points (or segment ends), then the goal.
  [[nodiscard]] const std::vector<Eigen::Vector2d>& points() const { return points_; }

 private:
  [[nodiscard]] Eigen::Vector2d reference_point(const Pose2& pose) const;
  [[nodiscard]] Eigen::Vector2d segment_start(std::size_t i) const;
  [[nodiscard]] bool heading_reached(double heading_rad, const Pose2& pose) const;
  //! The drive's speed limit from the guard for the nearest obstacle (infinite without a guard).
  [[nodiscard]] double drive_speed_limit_mps(const NearestObstacle& nearest) const;

  const TrackedRoute* route_;
  const SafetyGuard* guard_;
  double via_radius_m_;
  DriveKinematics kinematics_;
  std::vector<SegmentDrive> drives_;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> remaining_after_m_;  //!< route length from point i to the goal
  std::size_t target_ = 0;
  std::size_t segment_ = 0;
  Phase phase_ = Phase::done;
  double brake_start_s_ = 0.0;
};

}  // namespace faultnav
