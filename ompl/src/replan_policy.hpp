#pragma once
// When the hybrid planner does not re-plan a leg the safety layer stopped.

#include <cmath>

#include "faultnav/core/pose.hpp"
#include "faultnav/planner/mission_runner.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav::detail {

// Whether the robot stands where its leg began after the safety layer stopped it: a route
// planned from there again is the one just stopped (the planner is deterministic), and would be
// stopped again. "Where it began": within 5 cm and 0.05 rad.
[[nodiscard]] inline bool stopped_where_it_began(LegEnd end, const Pose2& leg_start, const Pose2& now) {
  constexpr double kStill_m = 0.05;
  constexpr double kStill_rad = 0.05;
  return end == LegEnd::guard_stopped && std::hypot(now.x_m - leg_start.x_m, now.y_m - leg_start.y_m) < kStill_m &&
         std::abs(wrap_angle(now.theta_rad - leg_start.theta_rad)) < kStill_rad;
}

}  // namespace faultnav::detail
