// Robots other than the one faultnav was tuned on: every robot file of robot/ drives the
// paper's map under each of the 11 controllable fault sets with its derived defaults
// (default_run_options), and the FDI finds every failed wheel with no false alarm. The
// scaling itself leaves the omniRob's defaults exactly as they are.

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <memory>

#include "faultnav/core/error.hpp"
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
  big.mass_kg = 40.0;             // light enough to brake from it (the speed scale is not braking-limited)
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

// A robot that reaches three times the omniRob's speed but accelerates as the omniRob does is
// driven only as fast as it can brake: speed √(1 × length), not 3 (decelerations scale by
// speed² / length, and its brakes do not).
TEST(RobotScale, ASluggishRobotIsDrivenAsFastAsItCanBrake) {
  RobotParameters fast;
  fast.wheel_friction_Nms /= 3.0;  // τ_max r / μ_k: three times the top speed, same torque and mass
  const RobotScale scale = robot_scale(fast);
  EXPECT_DOUBLE_EQ(scale.length, 1.0);
  EXPECT_DOUBLE_EQ(scale.speed, 1.0);
  fast.footprint_length_m *= 4.0;  // four times as long (and so farther to brake in): speed 2
  fast.footprint_width_m *= 4.0;
  EXPECT_NEAR(robot_scale(fast).speed, 2.0, 1e-12);
  EXPECT_NEAR(robot_size(fast).speed_mps, 3.0 * robot_size(RobotParameters{}).speed_mps, 1e-12);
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

constexpr std::array<const char*, 11> kControllableSets{"none", "1", "2", "3", "4", "12", "34", "23", "14", "13", "24"};

// Every recorded pose, re-checked against the world independently of the loop.
void expect_collision_free(const RunResult& r, const CollisionWorld& world, const std::string& what) {
  EXPECT_NE(r.outcome, Outcome::collision) << what << ": " << r.message;
  EXPECT_EQ(r.collisions, 0) << what;
  EXPECT_EQ(r.boundary_violations, 0) << what;
  for (const auto& sample : r.trajectory) {
    ASSERT_TRUE(world.is_valid(sample.state.pose)) << what << " at t = " << sample.time_s;
  }
}

// Faults the FDI never reports (r* far above any torque): the controller allocates for four
// wheels and the robot does not move as commanded. The safety layer keeps it off every
// obstacle: a run may end stuck, never in a collision (without it, the paper map's 13 and 24
// runs hit wall_4 and others).
TEST(SafetyLayer, UndetectedFaultsNeverCollide) {
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  for (const char* map : {"paper", "narrow_passage", "u_trap", "goal_near_wall"}) {
    const Scene scene = load_scene(test::source_path(std::string("maps/") + map + ".yaml"));
    const MecanumModel model(scene.robot);
    RunOptions o = run_options_for(scene.scenario, default_run_options(scene.robot));
    o.fdi.residual_threshold_Nm = 1e6;
    for (const char* text : kControllableSets) {
      const std::string what = std::string(map) + ", faults " + text + ", fuzzy";
      const RunResult r =
          run_closed_loop(model, scene.world, rules, scene.scenario.missions[0], FaultSet::parse(text), {}, o);
      expect_collision_free(r, scene.world, what);
    }
  }
}

// The same with route tracking, which trusts its route and switches the obstacle controller
// off: the robot drifts off the route, the safety layer stops it and hands the route back.
TEST(SafetyLayer, UndetectedFaultsNeverCollideOnATrackedRoute) {
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  const Scene scene = load_scene(test::source_path("maps/paper.yaml"));
  const MecanumModel model(scene.robot);
  RunOptions o = run_options_for(scene.scenario, default_run_options(scene.robot));
  o.fdi.residual_threshold_Nm = 1e6;
  HybridOptions hybrid = hybrid_options_for(scene.robot);
  hybrid.route_time_s = 0.25;  // the test is about safety, not about the best route
  hybrid.max_replans = 1;
  for (const char* text : {"1", "14", "24"}) {
    const std::string what = std::string("paper, faults ") + text + ", hybrid";
    const HybridRunResult r =
        run_hybrid(model, scene.world, rules, scene.scenario.missions[0], FaultSet::parse(text), {}, o, hybrid);
    expect_collision_free(r.run, scene.world, what);
  }
}

// The simulated robot is not the one the controller believes in: half as heavy again, 40 %
// more or less wheel friction, 20 % weaker motors. The paper's mission is still reached under
// every controllable fault set, with no collision: by the paper's controller, and with wheels
// 2 and 4 failed (S5, where it is stuck when heavier or on a slick floor) by the hybrid planner.
TEST(ModelError, ThePaperMissionIsReachedWithAWrongModel) {
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  const Scene scene = load_scene(test::source_path("maps/paper.yaml"));
  const MecanumModel believed(scene.robot);
  struct Variant {
    const char* name;
    RobotParameters robot;
  };
  std::vector<Variant> variants;
  RobotParameters heavy = scene.robot;
  heavy.mass_kg *= 1.5;
  heavy.yaw_inertia_kgm2 *= 1.5;
  variants.push_back({"mass +50 %", heavy});
  for (const double f : {0.6, 1.4}) {
    RobotParameters friction = scene.robot;
    friction.wheel_friction_Nms *= f;
    variants.push_back({f < 1 ? "friction -40 %" : "friction +40 %", friction});
  }
  RobotParameters weak = scene.robot;
  weak.max_wheel_torque_Nm *= 0.8;
  variants.push_back({"torque -20 %", weak});
  HybridOptions hybrid = hybrid_options_for(scene.robot);
  hybrid.route_time_s = 0.5;
  for (const Variant& v : variants) {
    RunOptions o = run_options_for(scene.scenario, default_run_options(scene.robot));
    o.plant_model = std::make_shared<const MecanumModel>(v.robot);
    o.record_trajectory = false;
    for (const char* text : kControllableSets) {
      const std::string what = std::string(v.name) + ", faults " + text;
      const Mission& mission = scene.scenario.missions[0];
      const FaultSet set = FaultSet::parse(text);
      const RunResult r = set == FaultSet::parse("24")
                              ? run_hybrid(believed, scene.world, rules, mission, set, {}, o, hybrid).run
                              : run_closed_loop(believed, scene.world, rules, mission, set, {}, o);
      EXPECT_EQ(r.outcome, Outcome::reached) << what << ": " << r.message;
      EXPECT_EQ(r.collisions, 0) << what;
    }
  }
  // The plant is what moves: a heavier robot under the same commands takes longer.
  RunOptions same = run_options_for(scene.scenario, default_run_options(scene.robot));
  same.record_trajectory = false;
  RunOptions heavier = same;
  heavier.plant_model = std::make_shared<const MecanumModel>(heavy);
  const Mission& mission = scene.scenario.missions[0];
  EXPECT_NE(run_closed_loop(believed, scene.world, rules, mission, {}, {}, same).time_to_goal_s,
            run_closed_loop(believed, scene.world, rules, mission, {}, {}, heavier).time_to_goal_s);
}

// The collision world is built for the believed footprint, so a plant with another one is
// refused rather than judged against the wrong shape.
TEST(ModelError, APlantWithAnotherFootprintIsRefused) {
  const Scene scene = load_scene(test::source_path("maps/paper.yaml"));
  const MecanumModel believed(scene.robot);
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  RobotParameters wider = scene.robot;
  wider.footprint_width_m += 0.2;
  RunOptions o = run_options_for(scene.scenario, default_run_options(scene.robot));
  o.plant_model = std::make_shared<const MecanumModel>(wider);
  EXPECT_THROW((void)run_closed_loop(believed, scene.world, rules, scene.scenario.missions[0], {}, {}, o), Error);
  EXPECT_NO_THROW(validate_plant(scene.robot, scene.robot, "test"));
}

}  // namespace
}  // namespace faultnav
