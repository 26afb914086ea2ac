#pragma once
//! Small value types for planar poses and body twists.

namespace faultnav {

//! Pose of the robot centre P in the world frame.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;  //!< heading, CCW positive
};

//! Body-frame twist ξ̇_R = (v_x, v_y, ω_z).
struct Twist2 {
  double vx_mps = 0.0;     //!< forward
  double vy_mps = 0.0;     //!< to the left
  double omega_radps = 0.0;  //!< CCW positive
};

//! Full planar state: pose in the world, twist in the body frame.
struct RobotState {
  Pose2 pose;
  Twist2 twist;
};

// Exact comparison (NaN is unequal to everything), written out to stay C++17.
constexpr bool operator==(const Pose2& a, const Pose2& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.theta_rad == b.theta_rad;
}
constexpr bool operator!=(const Pose2& a, const Pose2& b) { return !(a == b); }
constexpr bool operator==(const Twist2& a, const Twist2& b) {
  return a.vx_mps == b.vx_mps && a.vy_mps == b.vy_mps && a.omega_radps == b.omega_radps;
}
constexpr bool operator!=(const Twist2& a, const Twist2& b) { return !(a == b); }
constexpr bool operator==(const RobotState& a, const RobotState& b) { return a.pose == b.pose && a.twist == b.twist; }
constexpr bool operator!=(const RobotState& a, const RobotState& b) { return !(a == b); }

}  // namespace faultnav
