// Robots other than the one faultnav was tuned on: every robot file of robot/ drives the
// paper's map under each of the 11 controllable fault sets with its derived defaults
// (default_run_options), and the FDI finds every failed wheel with no false alarm. The
// scaling itself leaves the omniRob's defaults exactly as they are.

#include <gtest/gtest.h>

#include <filesystem>

#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/robot/robot_scale.hpp"
#include "faultnav/scene/scenario.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

std::vector<std::filesystem::path> robot_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("robot"))) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RobotScale, TheOmniRobIsTheReference) {
  const RobotParameters omnirob = load_robot_parameters(test::source_path("robot/kuka_omnirob.yaml"));
  const RobotScale scale = robot_scale(omnirob);
  EXPECT_DOUBLE_EQ(scale.length, 1.0);
  EXPECT_DOUBLE_EQ(scale.speed, 1.0);
  EXPECT_EQ(fdi_parameters_for(omnirob), FdiParameters{});
  const RunOptions derived = default_run_options(omnirob);
  const RunOptions reference;
  EXPECT_DOUBLE_EQ(derived.controller.influence_range_m, reference.controller.influence_range_m);
  EXPECT_DOUBLE_EQ(derived.controller.max_yaw_rate_radps, reference.controller.max_yaw_rate_radps);
  EXPECT_DOUBLE_EQ(derived.controller.segment_stop_deceleration_mps2,
                   reference.controller.segment_stop_deceleration_mps2);
  EXPECT_EQ(derived.controller.escape_steps, reference.controller.escape_steps);
  EXPECT_DOUBLE_EQ(derived.stuck_time_s, reference.stuck_time_s);
  EXPECT_DOUBLE_EQ(hybrid_options_for(omnirob).reduced_mobility_clearance_m,
                   HybridOptions{}.reduced_mobility_clearance_m);
}

// A robot twice as large that drives three times as fast: distances × 2, speeds × 3, times
// × 2/3, rates × 3/2, decelerations × 9/2; the FDI follows τ_max.
TEST(RobotScale, DefaultsFollowSizeSpeedAndTorque) {
  RobotParameters big;
  big.footprint_length_m *= 2.0;
  big.footprint_width_m *= 2.0;
  big.wheel_radius_m *= 3.0;  // τ_max r / μ_k: three times the top speed
  big.max_wheel_torque_Nm = 40.0;
  big.wheel_friction_Nms *= 4.0;  // with 4 × τ_max, the same 3 × speed
  const RobotScale scale = robot_scale(big);
  EXPECT_DOUBLE_EQ(scale.length, 2.0);
  EXPECT_DOUBLE_EQ(scale.speed, 3.0);
  const ControllerParameters c = controller_parameters_for(big);
  const ControllerParameters ref;
  EXPECT_DOUBLE_EQ(c.influence_range_m, 2.0 * ref.influence_range_m);
  EXPECT_DOUBLE_EQ(c.rule_length_unit_m, 2.0);
  EXPECT_DOUBLE_EQ(c.max_speed_mps, 3.0 * ref.max_speed_mps);
  EXPECT_DOUBLE_EQ(c.max_yaw_rate_radps, 1.5 * ref.max_yaw_rate_radps);
  EXPECT_DOUBLE_EQ(c.look_ahead_time_s, ref.look_ahead_time_s * 2.0 / 3.0);
  EXPECT_EQ(c.escape_steps, 40);
  EXPECT_DOUBLE_EQ(c.segment_stop_deceleration_mps2, 4.5 * ref.segment_stop_deceleration_mps2);
  EXPECT_DOUBLE_EQ(c.reverse_angle_rad, ref.reverse_angle_rad);  // angles stay
  const FdiParameters fdi = fdi_parameters_for(big);
  EXPECT_DOUBLE_EQ(fdi.residual_threshold_Nm, 6.0);
  EXPECT_DOUBLE_EQ(fdi.torque_noise_std_Nm, 0.8);
  EXPECT_DOUBLE_EQ(fdi.current_noise_std_A, 0.4 / big.torque_constant_NmA);
  EXPECT_DOUBLE_EQ(hybrid_options_for(big).full_mobility_clearance_m, 2.0 * HybridOptions{}.full_mobility_clearance_m);
  // A wheel speed limit caps the speed scale.
  big.max_wheel_speed_radps = 5.0;  // 5 × 0.3 m = 1.5 m/s
  EXPECT_DOUBLE_EQ(robot_scale(big).speed, 1.5);
}

TEST(RobotFamily, SpansTheSizesTheIssueAsksFor) {
  double smallest = 1e9, largest = 0, lightest = 1e9, heaviest = 0, weakest = 1e9, strongest = 0;
  for (const auto& file : robot_files()) {
    const RobotParameters r = load_robot_parameters(file);
    smallest = std::min(smallest, r.footprint_length_m);
    largest = std::max(largest, r.footprint_length_m);
    lightest = std::min(lightest, r.mass_kg);
    heaviest = std::max(heaviest, r.mass_kg);
    weakest = std::min(weakest, r.max_wheel_torque_Nm);
    strongest = std::max(strongest, r.max_wheel_torque_Nm);
  }
  EXPECT_GE(robot_files().size(), 4u);
  EXPECT_LE(smallest, 0.3);
  EXPECT_GE(largest, 1.5);
  EXPECT_LE(lightest, 5.0);
  EXPECT_GE(heaviest, 300.0);
  EXPECT_LE(weakest, 0.3);
  EXPECT_GE(strongest, 50.0);
}

// Each robot of the family on the paper's map, every controllable set: reached without a
// collision, each failed wheel detected, no healthy wheel reported.
TEST(RobotFamily, EveryRobotReachesThePaperGoalUnderEveryFaultSet) {
  Scenario scenario = load_scenario(test::source_path("maps/paper.yaml"));
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  for (const auto& file : robot_files()) {
    const RobotParameters robot = load_robot_parameters(file);
    const MecanumModel model(robot);
    const CollisionWorld world = make_collision_world(scenario, robot);
    RunOptions o = run_options_for(scenario, default_run_options(robot));
    o.record_trajectory = false;
    for (const char* text : {"none", "1", "2", "3", "4", "12", "34", "23", "14", "13", "24"}) {
      const FaultSet set = FaultSet::parse(text);
      const RunResult r = run_closed_loop(model, world, rules, scenario.missions[0], set, {}, o);
      const std::string what = robot.name + ", faults " + set.to_string();
      EXPECT_EQ(r.outcome, Outcome::reached) << what << ": " << r.message;
      EXPECT_EQ(r.collisions, 0) << what;
      EXPECT_EQ(r.fdi.false_alarms, 0) << what;
      for (const auto& d : r.fdi.detections) EXPECT_TRUE(d.detection_time_s) << what << ", wheel " << d.wheel;
    }
  }
}

}  // namespace
}  // namespace faultnav
