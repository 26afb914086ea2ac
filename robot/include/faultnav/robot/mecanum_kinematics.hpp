#pragma once
//! Mecanum kinematics of the paper's eq. (4), as free functions.
//!
//! Wheels: 1 front-left, 2 front-right, 3 rear-right, 4 rear-left; rollers at 45°.
//!   ξ̇_R = J_v ω,  J_v = r/4 · [[1, 1, −1, −1], [1, −1, −1, 1], [1/(a+b) ×4]]
//!   ω   = J⁺ ξ̇_R, J⁺  = 1/r · [[1, 1, a+b], [1, −1, a+b], [−1, −1, a+b], [−1, 1, a+b]]
//! J_v is the Moore–Penrose pseudo-inverse of J⁺, and J_v J⁺ = I₃.

#include <Eigen/Core>

#include "faultnav/core/pose.hpp"

namespace faultnav {

using WheelVector = Eigen::Vector4d;   //!< one value per wheel, index 0 = wheel 1
using BodyVector = Eigen::Vector3d;    //!< (v_x, v_y, ω_z) or (F_x, F_y, M_z)

//! J_v (3×4): wheel speeds [rad/s] → body twist.
[[nodiscard]] Eigen::Matrix<double, 3, 4> forward_jacobian(double wheel_radius_m, double lever_arm_m);
//! J⁺ (4×3): body twist → wheel speeds [rad/s] under no slip.
[[nodiscard]] Eigen::Matrix<double, 4, 3> inverse_jacobian(double wheel_radius_m, double lever_arm_m);

[[nodiscard]] BodyVector to_vector(const Twist2& twist);
[[nodiscard]] Twist2 to_twist(const BodyVector& v);

//! Body→world rotation of eq. (2), corrected: the paper prints its transpose.
//! A pure v_x at θ = 90° moves the robot along +y.
[[nodiscard]] Eigen::Vector3d body_to_world(double theta_rad, const BodyVector& body);
[[nodiscard]] Eigen::Vector3d world_to_body(double theta_rad, const Eigen::Vector3d& world);

//! Wraps an angle to (−π, π].
[[nodiscard]] double wrap_angle(double angle_rad);

}  // namespace faultnav
