#include "faultnav/robot/mecanum_dynamics.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "faultnav/core/error.hpp"

namespace faultnav {

MecanumModel::MecanumModel(const RobotParameters& params) : params_(params) {
  validate(params_, "robot parameters");
  const double r = params_.wheel_radius_m;
  const double l = params_.lever_arm_m();
  jv_ = faultnav::forward_jacobian(r, l);
  jinv_ = faultnav::inverse_jacobian(r, l);
  force_map_ = jinv_.transpose();
  const Eigen::Matrix3d rigid = Eigen::Vector3d(params_.mass_kg, params_.mass_kg, params_.yaw_inertia_kgm2).asDiagonal();
  mass_body_ = rigid + params_.wheel_inertia_kgm2 * force_map_ * jinv_;
  mass_body_inverse_ = mass_body_.inverse();
  damping_body_ = params_.wheel_friction_Nms * force_map_ * jinv_;
  max_yaw_rate_radps_ = params_.max_wheel_torque_Nm * r / (params_.wheel_friction_Nms * l);
  // RK4 alone is stable for h·|λ| ≤ 2.78 (real axis) and ≤ 2.82 (imaginary: the Coriolis
  // terms rotate (v_x, v_y) at ω_z). But ω_z is itself a fast mode, and the rotation of
  // (v_x, v_y) sees its poorly resolved stage values: near that limit energy grows without
  // bound (the full-range property test measured 240× in 500 steps at h·|λ| = 2.5, and
  // 1 % overshoots at 1.0). h·|λ| ≤ 0.5 keeps E within its physical bound over the whole
  // allowed parameter range, and still allows 77 ms steps for the omniRob.
  // The translational modes have eigenvalues −λ ± iω_z, so bound by their modulus. M⁻¹D's own
  // eigenvalues λ are real (M symmetric positive definite, D symmetric): those of (D, M).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> rates(damping_body_, mass_body_,
                                                                        Eigen::EigenvaluesOnly);
  const double fastest_damping = rates.eigenvalues().cwiseAbs().maxCoeff();
  max_stable_step_s_ = 0.5 / std::hypot(fastest_damping, max_yaw_rate_radps_);
  if (max_stable_step_s_ < kShortestStableStep_s) {
    throw Error(fmt::format(
        "robot '{}' is too stiff to simulate: its stable RK4 step is {:.3g} s, below {:g} s. "
        "Its fastest damping mode decays at {:.4g} 1/s (wheel_friction_Nms {:g} against wheel_inertia_kgm2 {:g}, "
        "mass_kg {:g}, yaw_inertia_kgm2 {:g}) and its top yaw rate is {:.4g} rad/s (max_wheel_torque_Nm {:g}, "
        "wheel_radius_m {:g}, wheel_friction_Nms {:g}): check their units",
        params_.name, max_stable_step_s_, kShortestStableStep_s, fastest_damping, params_.wheel_friction_Nms,
        params_.wheel_inertia_kgm2, params_.mass_kg, params_.yaw_inertia_kgm2, max_yaw_rate_radps_,
        params_.max_wheel_torque_Nm, r, params_.wheel_friction_Nms));
  }
}

Eigen::Matrix4d MecanumModel::wheel_space_mass_matrix() const {
  const Eigen::Matrix3d rigid = Eigen::Vector3d(params_.mass_kg, params_.mass_kg, params_.yaw_inertia_kgm2).asDiagonal();
  return jv_.transpose() * rigid * jv_ + params_.wheel_inertia_kgm2 * Eigen::Matrix4d::Identity();
}

BodyVector MecanumModel::generalized_force(const WheelVector& torques_Nm) const { return force_map_ * torques_Nm; }

BodyVector MecanumModel::body_acceleration(const BodyVector& twist, const WheelVector& torques_Nm) const {
  const double m = params_.mass_kg;
  // Rotating-frame (Coriolis) terms of a rigid body written in its own frame.
  const BodyVector coriolis(-m * twist.z() * twist.y(), m * twist.z() * twist.x(), 0.0);
  return mass_body_inverse_ * (force_map_ * torques_Nm - coriolis - damping_body_ * twist);
}

double MecanumModel::kinetic_energy(const BodyVector& twist) const { return 0.5 * twist.dot(mass_body_ * twist); }

BodyVector MecanumModel::steady_twist(const WheelVector& torques_Nm) const {
  return damping_body_.ldlt().solve(force_map_ * torques_Nm);
}

WheelVector limit_torques(const WheelVector& torques_Nm, const WheelVector& wheel_speeds_radps,
                          const RobotParameters& params) {
  WheelVector limited = torques_Nm.cwiseMax(-params.max_wheel_torque_Nm).cwiseMin(params.max_wheel_torque_Nm);
  if (params.max_wheel_speed_radps > 0.0) {
    for (int i = 0; i < 4; ++i) {
      const bool at_limit = std::abs(wheel_speeds_radps[i]) >= params.max_wheel_speed_radps;
      if (at_limit && limited[i] * wheel_speeds_radps[i] > 0.0) limited[i] = 0.0;
    }
  }
  return limited;
}

WheelVector applied_torques(const MecanumModel& model, const WheelVector& commanded_Nm, const Twist2& twist,
                            FaultSet failed) {
  const WheelVector wheel_speeds = model.inverse_jacobian() * to_vector(twist);
  WheelVector applied = limit_torques(commanded_Nm, wheel_speeds, model.parameters());
  for (int w = 1; w <= 4; ++w) {
    if (failed.failed(w)) applied[w - 1] = 0.0;
  }
  return applied;
}

namespace {
using StateVector = Eigen::Matrix<double, 6, 1>;  // x, y, θ, v_x, v_y, ω_z

StateVector derivative(const MecanumModel& model, const StateVector& s, const WheelVector& torques) {
  const BodyVector twist = s.tail<3>();
  StateVector ds;
  ds.head<3>() = body_to_world(s[2], twist);
  ds.tail<3>() = model.body_acceleration(twist, torques);
  return ds;
}
}  // namespace

double integration_step_s(const MecanumModel& model, double period_s, double requested_s) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw Error(fmt::format("integration: the period must be a finite positive number of seconds, got {}", period_s));
  }
  const double stable_s = model.max_stable_step_s();
  if (requested_s > 0.0) {
    if (requested_s > stable_s) {
      throw Error(fmt::format(
          "integration step {:g} s exceeds the stable RK4 step {:.4g} s of robot '{}': give a shorter step, or none "
          "(the period is then split into steps the robot allows)",
          requested_s, stable_s, model.parameters().name));
    }
    return requested_s;
  }
  if (std::isnan(requested_s) || requested_s < 0.0) {
    throw Error(fmt::format("integration step must be positive (or 0: follow the robot), got {}", requested_s));
  }
  const double longest_s = std::min(kDefaultLongestIntegrationStep_s, stable_s);
  return period_s / std::ceil(period_s / longest_s - 1e-9);
}

RobotState integrate_rk4(const MecanumModel& model, const RobotState& state, const WheelVector& torques_Nm,
                         double step_s) {
  if (!(step_s > 0.0) || step_s > model.max_stable_step_s()) {
    throw Error(fmt::format("integration step {} s is outside (0, {:.6g}] s, the RK4 stability limit of this robot",
                            step_s, model.max_stable_step_s()));
  }
  StateVector s;
  s << state.pose.x_m, state.pose.y_m, state.pose.theta_rad, state.twist.vx_mps, state.twist.vy_mps,
      state.twist.omega_radps;
  const StateVector k1 = derivative(model, s, torques_Nm);
  const StateVector k2 = derivative(model, s + 0.5 * step_s * k1, torques_Nm);
  const StateVector k3 = derivative(model, s + 0.5 * step_s * k2, torques_Nm);
  const StateVector k4 = derivative(model, s + step_s * k3, torques_Nm);
  s += (step_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return RobotState{Pose2{s[0], s[1], wrap_angle(s[2])}, Twist2{s[3], s[4], s[5]}};
}

}  // namespace faultnav
