#pragma once
//! Geometric, inertial and actuator parameters of a four-Mecanum-wheel robot.

#include <filesystem>
#include <string>
#include <string_view>

namespace faultnav {

struct RobotParameters {
  std::string name = "kuka_omnirob_like";
  double wheel_radius_m = 0.1;            //!< r
  double half_track_m = 0.28;             //!< a: wheel centre to the body x axis
  double half_wheelbase_m = 0.39;         //!< b: wheel centre to the body y axis
  double mass_kg = 150.0;                 //!< m, total including wheels
  double yaw_inertia_kgm2 = 24.1;         //!< I_z about the vertical axis through P
  double wheel_inertia_kgm2 = 0.025;      //!< I_ω, one wheel about its axle
  double wheel_friction_Nms = 1.0;        //!< μ_k, viscous, per wheel [N·m·s/rad]
  double max_wheel_torque_Nm = 10.0;      //!< τ_max, per wheel
  double max_wheel_speed_radps = 0.0;     //!< optional limit; 0 = none
  double footprint_length_m = 1.2;        //!< along body x
  double footprint_width_m = 0.7;         //!< along body y
  double footprint_height_m = 0.6;
  double torque_constant_NmA = 0.5;       //!< K of eq. (7), wheel torque per motor ampere

  //! a + b, the lever arm of the rotation column of J.
  [[nodiscard]] double lever_arm_m() const { return half_track_m + half_wheelbase_m; }
};

//! Throws faultnav::Error naming `source` and the field when a value is NaN, infinite,
//! non-positive where it must be positive, or implausible.
void validate(const RobotParameters& params, std::string_view source);

//! Parses YAML text (a mapping of the field names above); unknown keys are an error.
[[nodiscard]] RobotParameters parse_robot_parameters(std::string_view yaml_text, std::string_view source);

//! Loads and validates a robot parameter YAML file.
[[nodiscard]] RobotParameters load_robot_parameters(const std::filesystem::path& path);

//! The shipped default robot (robot/kuka_omnirob.yaml under data_dir()), read from that file;
//! `RobotParameters{}` holds the same figures but not its file's name.
[[nodiscard]] RobotParameters load_robot_parameters();

}  // namespace faultnav
