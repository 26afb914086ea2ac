#include <gtest/gtest.h>

#include <regex>

#include "faultnav/core/error.hpp"
#include "faultnav/robot/robot_parameters.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

std::string error_of(std::string_view yaml) {
  try {
    (void)parse_robot_parameters(yaml, "robot.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RobotParameters, ShippedFileMatchesTheDocumentedDefaults) {
  const auto p = load_robot_parameters(test::source_path("robot/kuka_omnirob.yaml"));
  const RobotParameters d;
  EXPECT_EQ(p.wheel_radius_m, d.wheel_radius_m);
  EXPECT_EQ(p.half_track_m, d.half_track_m);
  EXPECT_EQ(p.half_wheelbase_m, d.half_wheelbase_m);
  EXPECT_EQ(p.mass_kg, d.mass_kg);
  EXPECT_EQ(p.yaw_inertia_kgm2, d.yaw_inertia_kgm2);
  EXPECT_EQ(p.wheel_inertia_kgm2, d.wheel_inertia_kgm2);
  EXPECT_EQ(p.wheel_friction_Nms, d.wheel_friction_Nms);
  EXPECT_EQ(p.max_wheel_torque_Nm, d.max_wheel_torque_Nm);
  EXPECT_EQ(p.footprint_length_m, d.footprint_length_m);
  EXPECT_EQ(p.footprint_width_m, d.footprint_width_m);
  EXPECT_EQ(p.torque_constant_NmA, d.torque_constant_NmA);
}

TEST(RobotParameters, BadValuesNameTheFileAndField) {
  EXPECT_NE(error_of("wheel_radius_m: -0.1").find("'wheel_radius_m'"), std::string::npos);
  EXPECT_NE(error_of("mass_kg: .nan").find("'mass_kg'"), std::string::npos);
  EXPECT_NE(error_of("mass_kg: .inf").find("'mass_kg'"), std::string::npos);
  EXPECT_NE(error_of("mass_kg: heavy").find("must be a number"), std::string::npos);
  EXPECT_NE(error_of("wheel_radius: 0.1").find("unknown field 'wheel_radius'"), std::string::npos);
  EXPECT_NE(error_of("wheel_radius_m: 100").find("plausible range"), std::string::npos);
  EXPECT_NE(error_of("mass_kg: [1, 2").find("malformed YAML"), std::string::npos);
  EXPECT_NE(error_of("- 1").find("expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("half_wheelbase_m: 3").find("outside the footprint"), std::string::npos);
  EXPECT_NE(error_of("mass_kg: -1").find("robot.yaml"), std::string::npos);
}

TEST(RobotParameters, EveryPhysicalFieldIsRequired) {
  const std::string full = test::read_file(test::source_path("robot/kuka_omnirob.yaml"));
  EXPECT_EQ(error_of(full), "");
  const std::string without_mass = std::regex_replace(full, std::regex("\nmass_kg:[^\n]*"), "");
  EXPECT_NE(error_of(without_mass).find("field 'mass_kg' is missing"), std::string::npos) << error_of(without_mass);
  const std::string without_speed = std::regex_replace(full, std::regex("\nmax_wheel_speed_radps:[^\n]*"), "");
  EXPECT_EQ(error_of(without_speed), "");  // optional: 0 = no limit
}

TEST(RobotParameters, ImplausibleCombinationsAreRefused) {
  EXPECT_NE(error_of("wheel_friction_Nms: 0.001").find("top speed"), std::string::npos);
  EXPECT_NE(error_of("yaw_inertia_kgm2: 1e300").find("'yaw_inertia_kgm2'"), std::string::npos);
  EXPECT_NE(error_of("torque_constant_NmA: 1e-9").find("'torque_constant_NmA'"), std::string::npos);
}

TEST(RobotParameters, MissingFile) {
  EXPECT_THROW((void)load_robot_parameters("/nonexistent/robot.yaml"), Error);
}

}  // namespace
}  // namespace faultnav
