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

}  // namespace faultnav
