#pragma once
//! Rigid-body dynamics of the robot, derived from J_v by Lagrange under no slip.
//!
//!   M_b ξ̈_R + C(ξ̇_R) ξ̇_R + J⁺ᵀ μ_k J⁺ ξ̇_R = J⁺ᵀ τ
//!   M_b = diag(m, m, I_z) + I_ω J⁺ᵀ J⁺,   C(ξ̇) ξ̇ = (−m ω_z v_y, m ω_z v_x, 0)
//!
//! The paper's eq. (6) mass matrix is inconsistent with its own J_v (1/(a+b) where
//! 1/(a+b)² belongs, and off-diagonal signs of another convention), so it is not used.
//! wheel_space_mass_matrix() gives the consistent wheel-space form M = J_vᵀ diag(m,m,I_z) J_v
//! + I_ω I, which agrees with this model on the no-slip subspace when ω_z = 0.

#include <Eigen/Core>

#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"
#include "faultnav/robot/robot_parameters.hpp"

namespace faultnav {

//! Immutable model built once from parameters (pinocchio-style Model; the state is separate).
class MecanumModel {
 public:
  //! Validates the parameters and refuses a robot whose stable step is below
  //! kShortestStableStep_s, naming the parameters that make it stiff (throws faultnav::Error).
  explicit MecanumModel(const RobotParameters& params);

  [[nodiscard]] const RobotParameters& parameters() const { return params_; }
  [[nodiscard]] const Eigen::Matrix<double, 3, 4>& forward_jacobian() const { return jv_; }
  [[nodiscard]] const Eigen::Matrix<double, 4, 3>& inverse_jacobian() const { return jinv_; }
  //! J⁺ᵀ (3×4): column i is the generalized force per N·m of wheel i.
  [[nodiscard]] const Eigen::Matrix<double, 3, 4>& force_map() const { return force_map_; }
  [[nodiscard]] const Eigen::Matrix3d& body_mass_matrix() const { return mass_body_; }
  //! J⁺ᵀ μ_k J⁺, the body-frame viscous damping.
  [[nodiscard]] const Eigen::Matrix3d& body_damping_matrix() const { return damping_body_; }
  [[nodiscard]] Eigen::Matrix4d wheel_space_mass_matrix() const;

  //! Generalized body force (F_x, F_y, M_z) produced by wheel torques.
  [[nodiscard]] BodyVector generalized_force(const WheelVector& torques_Nm) const;
  //! ξ̈_R for the body twist and wheel torques.
  [[nodiscard]] BodyVector body_acceleration(const BodyVector& twist, const WheelVector& torques_Nm) const;
  //! Kinetic energy ½ ξ̇ᵀ M_b ξ̇ (body plus wheel spin) [J].
  [[nodiscard]] double kinetic_energy(const BodyVector& twist) const;
  //! Steady body twist under constant torques when ω_z = 0 stays 0 (no rotating-frame term).
  [[nodiscard]] BodyVector steady_twist(const WheelVector& torques_Nm) const;
  //! Largest yaw rate the wheels can reach: all four at τ_max against friction,
  //! τ_max r / (μ_k (a+b)). No rotating-frame term acts on ω_z, so it never exceeds this.
  [[nodiscard]] double max_yaw_rate_radps() const { return max_yaw_rate_radps_; }
  //! Largest RK4 step that stays stable (with a 10 % margin) on the damping modes and on the
  //! rotating-frame oscillation at max_yaw_rate_radps().
  [[nodiscard]] double max_stable_step_s() const { return max_stable_step_s_; }

 private:
  RobotParameters params_;
  Eigen::Matrix<double, 3, 4> jv_;
  Eigen::Matrix<double, 4, 3> jinv_;
  Eigen::Matrix<double, 3, 4> force_map_;
  Eigen::Matrix3d mass_body_;
  Eigen::Matrix3d mass_body_inverse_;
  Eigen::Matrix3d damping_body_;
  double max_yaw_rate_radps_ = 0.0;
  double max_stable_step_s_ = 0.0;
};

//! Saturates each wheel torque to ±τ_max and, when a wheel speed limit is set, drops the
//! torque that would drive a wheel past it.
[[nodiscard]] WheelVector limit_torques(const WheelVector& torques_Nm, const WheelVector& wheel_speeds_radps,
                                        const RobotParameters& params);

//! What the wheels really apply for a command: limit_torques at the wheel speeds of `twist`,
//! and no torque on a failed wheel (the closed loop's plant and OMPL's propagator alike).
[[nodiscard]] WheelVector applied_torques(const MecanumModel& model, const WheelVector& commanded_Nm,
                                          const Twist2& twist, FaultSet failed);

//! The longest sub-step the simulations take by default: below every shipped robot's stable
//! step, it keeps RK4's error small, not only bounded.
inline constexpr double kDefaultLongestIntegrationStep_s = 0.01;
//! The shortest stable step a robot may have: below it a run would take millions of sub-steps
//! per simulated second, and MecanumModel refuses the robot.
inline constexpr double kShortestStableStep_s = 1e-5;

//! The integration step for a period of `period_s` (the closed loop's control period, a
//! propagation step): `requested_s` when it is > 0 (refused, naming what to do, when it exceeds
//! the robot's stable step), else the period split into equal sub-steps no longer than
//! kDefaultLongestIntegrationStep_s and the robot's stable step. Throws faultnav::Error.
[[nodiscard]] double integration_step_s(const MecanumModel& model, double period_s, double requested_s = 0.0);

//! One fixed-step RK4 step of pose and twist under constant wheel torques over `step_s`.
//! Throws faultnav::Error when step_s is not in (0, model.max_stable_step_s()].
[[nodiscard]] RobotState integrate_rk4(const MecanumModel& model, const RobotState& state,
                                       const WheelVector& torques_Nm, double step_s);

}  // namespace faultnav
