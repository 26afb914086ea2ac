#include "faultnav/robot/robot_scale.hpp"

#include <algorithm>
#include <cmath>

namespace faultnav {

RobotSize robot_size(const RobotParameters& robot) {
  RobotSize size;
  size.length_m = 0.5 * std::hypot(robot.footprint_length_m, robot.footprint_width_m);
  size.speed_mps = robot.max_wheel_torque_Nm * robot.wheel_radius_m / robot.wheel_friction_Nms;
  if (robot.max_wheel_speed_radps > 0.0) {
    size.speed_mps = std::min(size.speed_mps, robot.max_wheel_speed_radps * robot.wheel_radius_m);
  }
  const double r = robot.wheel_radius_m;
  size.acceleration_mps2 = 4.0 * robot.max_wheel_torque_Nm / (r * robot.mass_kg + 4.0 * robot.wheel_inertia_kgm2 / r);
  return size;
}

RobotScale robot_scale(const RobotParameters& robot) {
  const RobotSize size = robot_size(robot);
  const RobotSize reference = robot_size(RobotParameters{});
  const double length = size.length_m / reference.length_m;
  const double braking_speed = std::sqrt(size.acceleration_mps2 / reference.acceleration_mps2 * length);
  return {length, std::min(size.speed_mps / reference.speed_mps, braking_speed)};
}

FdiParameters fdi_parameters_for(const RobotParameters& robot) {
  // The fractions of τ_max that give FdiParameters{} for the omniRob.
  constexpr double kThresholdFraction = 0.15;
  constexpr double kTorqueNoiseFraction = 0.02;
  constexpr double kCurrentNoiseFraction = 0.01;
  FdiParameters fdi;
  const double tau_max = robot.max_wheel_torque_Nm;
  fdi.residual_threshold_Nm = kThresholdFraction * tau_max;
  fdi.torque_noise_std_Nm = kTorqueNoiseFraction * tau_max;
  fdi.current_noise_std_A = kCurrentNoiseFraction * tau_max / robot.torque_constant_NmA;
  return fdi;
}

}  // namespace faultnav
