#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/core/error.hpp"
#include "paper_map.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

using test::paper;

// Re-checks every recorded state with the collision world, independently of the loop.
void expect_collision_free(const RunResult& r, const CollisionWorld& world) {
  for (const auto& s : r.trajectory) ASSERT_TRUE(world.is_valid(s.state.pose)) << "t = " << s.time_s;
}

TEST(ClosedLoop, EveryControllableSetReachesTheGoalSafely) {
  // The paper's five scenarios and the other six controllable sets, with three noise seeds.
  for (const std::uint64_t seed : {1, 2, 3}) {
    for (const auto set : all_fault_sets()) {
      if (set.count() > 2) continue;
      const auto r = paper().run(set, {}, seed);
      SCOPED_TRACE("faults " + set.to_string() + " seed " + std::to_string(seed) + ": " + r.message);
      EXPECT_EQ(r.outcome, Outcome::reached);
      EXPECT_TRUE(r.reached);
      EXPECT_GT(r.time_to_goal_s, 0.0);
      EXPECT_EQ(r.collisions, 0);
      EXPECT_EQ(r.boundary_violations, 0);
      expect_collision_free(r, paper().world);
      EXPECT_EQ(r.fdi.false_alarms, 0);
      // Within 1.5 × the straight line, a lower bound on the shortest collision-free path (which
      // bench/shortest_path puts at 36.13 m), so the check is the stricter for it.
      const Mission& m = paper().scenario.missions[0];
      const double straight_m = std::hypot(m.goal.x() - m.start.x_m, m.goal.y() - m.start.y_m);
      EXPECT_LE(r.path_length_m, 1.5 * straight_m);
    }
  }
}

// The FDI reads the robot's torque constant K (eq. 7), not a copy of its own: with K = 20 N·m/A
// the current sensor's 0.2 A of noise is 4 N·m of residual, far above r* = 1.5 N·m, so a
// healthy run raises false alarms; with the omniRob's K = 0.5 it raises none.
TEST(ClosedLoop, TheFdiUsesTheRobotsTorqueConstant) {
  const auto& m = paper();
  RobotParameters strong = m.robot;
  strong.torque_constant_NmA = 20.0;
  const MecanumModel model(strong);
  RunOptions o;
  o.goal_tolerance_m = m.scenario.goal_tolerance_m;
  o.max_sim_time_s = 5.0;
  o.record_trajectory = false;
  const RunResult high_k = run_closed_loop(model, m.world, m.rules, m.scenario.missions[0], FaultSet{}, {}, o);
  EXPECT_GT(high_k.fdi.false_alarms, 0);
  const RunResult omnirob = run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], FaultSet{}, {}, o);
  EXPECT_EQ(omnirob.fdi.false_alarms, 0);
}

TEST(ClosedLoop, TheClearanceGridShortcutDrivesExactlyAsTheExactQuery) {
  // Beyond d_o the controller reads only "beyond d_o", so replacing the exact query there by the
  // grid's lower bound must leave every state, torque and the least clearance as they were.
  const auto& m = paper();
  for (const char* faults : {"none", "1", "24"}) {
    SCOPED_TRACE(faults);
    RunOptions o;
    o.goal_tolerance_m = m.scenario.goal_tolerance_m;
    o.exact_obstacle_distance = true;
    const RunResult exact =
        run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], FaultSet::parse(faults), {}, o);
    o.exact_obstacle_distance = false;
    const RunResult fast =
        run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], FaultSet::parse(faults), {}, o);
    ASSERT_EQ(exact.outcome, Outcome::reached);
    ASSERT_EQ(fast.outcome, exact.outcome);
    ASSERT_EQ(fast.trajectory.size(), exact.trajectory.size());
    std::size_t skipped = 0;
    for (std::size_t i = 0; i < exact.trajectory.size(); ++i) {
      const auto& a = exact.trajectory[i];
      const auto& b = fast.trajectory[i];
      ASSERT_EQ(a.state.pose.x_m, b.state.pose.x_m) << "t = " << a.time_s;
      ASSERT_EQ(a.state.pose.y_m, b.state.pose.y_m) << "t = " << a.time_s;
      ASSERT_EQ(a.state.pose.theta_rad, b.state.pose.theta_rad) << "t = " << a.time_s;
      ASSERT_EQ(a.applied_Nm, b.applied_Nm) << "t = " << a.time_s;
      if (std::isnan(b.obstacle_bearing_rad)) {
        ++skipped;
        EXPECT_GT(b.obstacle_distance_m, o.controller.influence_range_m);
        EXPECT_LE(b.obstacle_distance_m, a.obstacle_distance_m);
      } else {
        EXPECT_EQ(b.obstacle_distance_m, a.obstacle_distance_m);
      }
    }
    EXPECT_EQ(fast.min_clearance_m, exact.min_clearance_m);  // the robot passes within d_o
    EXPECT_EQ(fast.path_length_m, exact.path_length_m);
    // The shortcut must really be taken on this open map, or it is not tested.
    EXPECT_GT(static_cast<double>(skipped), 0.3 * static_cast<double>(exact.trajectory.size()));
  }
}

TEST(ClosedLoop, ATrapEndsAsStuckInBoundedTime) {
  const Scenario trap = load_scenario(test::source_path("maps/u_trap.yaml"));
  const auto& m = paper();
  const CollisionWorld world = make_collision_world(trap, m.robot);
  RunOptions o;
  const auto r = run_closed_loop(m.model, world, m.rules, trap.missions[0], {}, {}, o);
  EXPECT_EQ(r.outcome, Outcome::stuck);
  EXPECT_LT(r.time_s, o.stuck_time_s + 60.0);
  EXPECT_EQ(r.collisions, 0);
}

TEST(ClosedLoop, ThreeOrFourFailedWheelsAreRefused) {
  for (const char* set : {"123", "124", "134", "234", "1234"}) {
    const auto r = paper().run(FaultSet::parse(set));
    EXPECT_EQ(r.outcome, Outcome::uncontrollable) << set;
    EXPECT_FALSE(r.reached);
    EXPECT_EQ(r.steps, 0);
    EXPECT_NE(r.message.find("not controllable"), std::string::npos);
  }
  // A schedule that ends uncontrollable is refused up front too.
  EXPECT_EQ(paper().run(FaultSet::parse("12"), {{10.0, FaultSet::parse("3")}}).outcome, Outcome::uncontrollable);
}

// Non-finite inputs are refused at the door with the field named, not steered by.
TEST(ClosedLoop, NonFiniteInputsAreRefused) {
  const auto& p = paper();
  const double nan = std::nan("");
  const auto refuses = [&](Mission mission, const std::vector<FaultEvent>& schedule, RunOptions options,
                           const std::string& field) {
    try {
      static_cast<void>(run_closed_loop(p.model, p.world, p.rules, mission, FaultSet{}, schedule, options));
      ADD_FAILURE() << field << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const Mission good = p.scenario.missions[0];
  Mission m = good;
  m.start.theta_rad = nan;
  refuses(m, {}, {}, "start");
  m = good;
  m.goal.x() = std::numeric_limits<double>::infinity();
  refuses(m, {}, {}, "goal");
  m = good;
  m.via_m = {{nan, 3.0}};
  refuses(m, {}, {}, "via point");
  refuses(good, {{nan, FaultSet::parse("1")}}, {}, "time_s");
  RunOptions o;
  o.start_twist.vx_mps = nan;
  refuses(good, {}, o, "start_twist");
  o = {};
  o.controller.influence_range_m = nan;
  refuses(good, {}, o, "influence_range_m");
}

TEST(ClosedLoop, FaultsMidRunAreDetectedAndTheRunStaysSafe) {
  // Every single wheel and every pair, failing before, near and after wall 1: detected within
  // 100 ms with no false alarm, never a collision, and the goal is still reached.
  for (const auto faults : all_fault_sets()) {
    if (faults.empty() || faults.count() > 2) continue;
    for (const double t : {5.0, 20.0, 40.0}) {
      const auto r = paper().run(FaultSet{}, {{t, faults}}, 7);
      SCOPED_TRACE("wheels " + faults.to_string() + " at " + std::to_string(t) + " s: " + r.message);
      EXPECT_EQ(r.outcome, Outcome::reached);
      EXPECT_EQ(r.collisions, 0);
      EXPECT_EQ(r.boundary_violations, 0);
      EXPECT_EQ(r.fdi.false_alarms, 0);
      ASSERT_EQ(r.fdi.detections.size(), static_cast<std::size_t>(faults.count()));
      for (const auto& d : r.fdi.detections) {
        ASSERT_TRUE(d.latency_s().has_value()) << "wheel " << d.wheel << " not detected";
        EXPECT_LT(*d.latency_s(), 0.1);
      }
      // Γ switched only after the report: just before it the controller still used the wheel.
      bool used_after_fault = false;
      for (const auto& s : r.trajectory) {
        if (s.time_s >= t && s.time_s < t + 0.02 && (s.known_faults.mask() & faults.mask()) == 0) used_after_fault = true;
      }
      EXPECT_TRUE(used_after_fault);
      expect_collision_free(r, paper().world);
    }
  }
}

TEST(ClosedLoop, WithoutFdiTheControllerKnowsAtOnce) {
  RunOptions o;
  o.use_fdi = false;
  const auto& m = paper();
  const auto r = run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], FaultSet::parse("1"), {}, o);
  EXPECT_EQ(r.outcome, Outcome::reached);
  EXPECT_EQ(r.trajectory.front().known_faults, FaultSet::parse("1"));
}

// The plant zeroes a failed wheel's torque anyway, so what counts is what the controller
// commands: nothing to a wheel once it knows the wheel failed (at once without the FDI, after
// the detection with it).
TEST(ClosedLoop, FailedWheelsGetNoTorque) {
  const auto& m = paper();
  for (const bool use_fdi : {false, true}) {
    SCOPED_TRACE(use_fdi ? "with the FDI" : "faults known");
    RunOptions o;
    o.goal_tolerance_m = m.scenario.goal_tolerance_m;
    o.use_fdi = use_fdi;
    const auto r = run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], FaultSet::parse("24"), {}, o);
    ASSERT_EQ(r.outcome, Outcome::reached) << r.message;
    std::size_t known = 0;
    // A sample's known_faults include what the FDI reported after measuring that period's
    // command, so a command follows the known faults of the sample before it.
    FaultSet reported = use_fdi ? FaultSet{} : FaultSet::parse("24");
    for (const auto& s : r.trajectory) {
      EXPECT_EQ(s.applied_Nm[1], 0.0);
      EXPECT_EQ(s.applied_Nm[3], 0.0);
      EXPECT_LE(s.applied_Nm.cwiseAbs().maxCoeff(), m.robot.max_wheel_torque_Nm);
      if (reported.failed(2)) {
        EXPECT_EQ(s.commanded_Nm[1], 0.0) << "t = " << s.time_s;
      }
      if (reported.failed(4)) {
        EXPECT_EQ(s.commanded_Nm[3], 0.0) << "t = " << s.time_s;
      }
      if (reported.failed(2) && reported.failed(4)) ++known;
      reported = s.known_faults;
    }
    // Known from the start without the FDI; within a few control periods with it.
    EXPECT_GE(known + (use_fdi ? 10 : 0), r.trajectory.size());
  }
}

TEST(ClosedLoop, BadOptionsAreRefused) {
  RunOptions o;
  o.control_period_s = 0.0;
  const auto& m = paper();
  EXPECT_THROW((void)run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], {}, {}, o), Error);
  o = {};
  o.integration_step_s = 0.05;  // more than the control period
  EXPECT_THROW((void)run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], {}, {}, o), Error);
  o = {};
  o.controller.influence_range_m = std::nan("");
  EXPECT_THROW((void)run_closed_loop(m.model, m.world, m.rules, m.scenario.missions[0], {}, {}, o), Error);
}

TEST(RuleBases, EverySampleRowOfThePaperTablesIsARule) {
  const auto rtg = load_fis(test::source_path("planner/rules/run_to_goal.fis"));
  const auto oa = load_fis(test::source_path("planner/rules/obstacle_avoidance.fis"));
  EXPECT_EQ(rtg.rules.size(), 36U);
  EXPECT_EQ(oa.rules.size(), 324U);
  const auto index = [](const auto& terms, const std::string& name) {
    for (std::size_t i = 0; i < terms.size(); ++i) {
      if (terms[i].name == name) return static_cast<int>(i) + 1;
    }
    return -1;
  };
  const auto has_rule = [&](const SugenoSystem& s, const std::vector<std::string>& in, const std::string& out) {
    std::vector<int> a;
    for (std::size_t i = 0; i < in.size(); ++i) a.push_back(index(s.inputs[i].terms, in[i]));
    const int c = index(s.outputs[0].terms, out);
    for (const auto& r : s.rules) {
      if (r.antecedents == a && r.consequents[0] == c) return true;
    }
    return false;
  };
  const std::vector<std::array<std::string, 3>> table1{{"HighRight", "VeryClose", "VeryLargeRight"},
                                                       {"Right", "VeryClose", "VeryLargeRight"},
                                                       {"QuitRight", "VeryClose", "VeryLargeRight"},
                                                       {"CloseRight", "VeryClose", "VeryLargeRight"},
                                                       {"HighRight", "Close", "VeryLargeRight"},
                                                       {"Right", "Close", "LargeRight"},
                                                       {"QuitRight", "Close", "Right"},
                                                       {"CloseRight", "Far", "SmallRight"},
                                                       {"Forward", "Far", "Forward"},
                                                       {"Forward", "VeryClose", "Forward"},
                                                       {"Left", "VeryFar", "SmallLeft"},
                                                       {"Left", "VeryClose", "VeryLargeLeft"}};
  for (const auto& row : table1) EXPECT_TRUE(has_rule(rtg, {row[0], row[1]}, row[2])) << row[0] << " " << row[1];
  // Table 2's "HighRight" output is VeryLargeRight.
  const std::vector<std::array<std::string, 4>> table2{{"HighRight", "VeryClose", "HighRight", "VeryLargeLeft"},
                                                       {"Right", "VeryClose", "Right", "VeryLargeLeft"},
                                                       {"QuitRight", "VeryClose", "CloseRight", "VeryLargeLeft"},
                                                       {"CloseRight", "VeryClose", "Forward", "VeryLargeRight"},
                                                       {"HighRight", "Close", "HighRight", "VeryLargeLeft"},
                                                       {"Right", "Close", "Left", "LargeRight"},
                                                       {"QuitRight", "Close", "CloseLeft", "Right"},
                                                       {"CloseRight", "Far", "Forward", "SmallRight"},
                                                       {"Forward", "Far", "CloseRight", "SmallLeft"},
                                                       {"Forward", "VeryClose", "Left", "VeryLargeRight"},
                                                       {"Left", "VeryFar", "Right", "SmallLeft"},
                                                       {"Left", "VeryClose", "Right", "VeryLargeLeft"}};
  for (const auto& row : table2)
    EXPECT_TRUE(has_rule(oa, {row[0], row[1], row[2]}, row[3])) << row[0] << " " << row[1] << " " << row[2];
  // Inputs in the paper's column order.
  EXPECT_EQ(rtg.inputs[0].name, "AngleToGoal");
  EXPECT_EQ(rtg.inputs[1].name, "DistanceToGoal");
  EXPECT_EQ(oa.inputs[1].name, "DistanceToObstacle");
  EXPECT_EQ(oa.inputs[2].name, "AngleToObstacle");
}

}  // namespace
}  // namespace faultnav

namespace faultnav {
namespace {

// A long mission is not cut by the 600 s default: the limit grows to the distance at the fault
// set's speed cap (RunOptions::time_limit_fits_mission). An explicit limit stays the limit.
TEST(ClosedLoop, TheTimeLimitFitsALongMission) {
  const MecanumModel& model = paper().model;
  const RobotParameters& robot = paper().robot;
  const CollisionWorld world(Bounds2{0, 0, 600, 8}, {}, Footprint{robot.footprint_length_m, robot.footprint_width_m});
  Mission m;
  m.start = {2, 4, 0};
  m.goal = {590, 4};
  const FaultSet wheel1 = FaultSet::parse("1");
  RunOptions o;
  o.record_trajectory = false;
  const double speed = drive_speed_cap_mps(model, o.controller, wheel1);
  ASSERT_GT(588.0 / speed, o.max_sim_time_s);  // the drive alone needs more than the default
  const RunResult fitted = run_closed_loop(model, world, paper().rules, m, wheel1, {}, o);
  EXPECT_EQ(fitted.outcome, Outcome::reached) << fitted.message;
  EXPECT_GT(fitted.time_s, o.max_sim_time_s);
  EXPECT_DOUBLE_EQ(time_limit_s(model, o, wheel1, 588.0), o.time_limit_margin * 588.0 / speed);
  EXPECT_DOUBLE_EQ(time_limit_s(model, o, wheel1, 10.0), o.max_sim_time_s);  // never below the default
  o.time_limit_fits_mission = false;
  const RunResult fixed = run_closed_loop(model, world, paper().rules, m, wheel1, {}, o);
  EXPECT_EQ(fixed.outcome, Outcome::timeout) << fixed.message;
  EXPECT_NEAR(fixed.time_s, o.max_sim_time_s, 0.05);
  // A scene's time_limit_s is explicit too.
  Scenario timed;
  timed.time_limit_s = 900.0;
  EXPECT_FALSE(run_options_for(timed).time_limit_fits_mission);
  EXPECT_TRUE(run_options_for(Scenario{}).time_limit_fits_mission);
}

}  // namespace
}  // namespace faultnav
