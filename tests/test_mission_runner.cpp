// The mission runner and its parts: one clock and one fault monitor over every leg, a finished
// mission drives no more, the progress monitor's stuck and time-out tests, the safety guard's
// halvings, and a route drive that closes on a wall as the guard allows.

#include <gtest/gtest.h>

#include <cmath>

#include "faultnav/core/error.hpp"
#include "faultnav/planner/fault_monitor.hpp"
#include "faultnav/planner/mission_runner.hpp"
#include "faultnav/planner/progress_monitor.hpp"
#include "faultnav/robot/allocation.hpp"
#include "paper_map.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

using test::paper;

// A straight route ahead of the paper map's start, planned for a healthy robot (it drives along
// body x, which the paper map's start faces).
TrackedRoute healthy_route_ahead(const Pose2& start, double length_m) {
  TrackedRoute route;
  route.poses = {start,
                 {start.x_m + length_m * std::cos(start.theta_rad), start.y_m + length_m * std::sin(start.theta_rad),
                  start.theta_rad}};
  return route;
}

TEST(MissionRunner, LegsShareOneClockAndOneFaultMonitor) {
  // Wheels 2 and 4 fail at t = 0; the first leg tracks a route planned for none (what the FDI
  // has reported at the start). The detection ends it; the second leg steers to the goal and
  // starts out knowing the faults.
  const FaultSet failed = FaultSet::parse("24");
  RunOptions options;
  options.goal_tolerance_m = paper().scenario.goal_tolerance_m;
  MissionRunner runner(paper().model, paper().world, paper().rules, paper().mission(), failed, {}, options);
  EXPECT_EQ(runner.known_faults(), FaultSet{});
  LegGuidance first;
  first.route = healthy_route_ahead(paper().mission().start, 5.0);
  EXPECT_EQ(runner.drive_leg(first), LegEnd::route_invalidated) << runner.result().message;
  EXPECT_EQ(runner.known_faults(), failed);
  const double handed_back_s = runner.time_s();
  EXPECT_GT(handed_back_s, 0.0);
  EXPECT_EQ(runner.drive_leg(LegGuidance{}), LegEnd::mission_over);
  const RunResult r = std::move(runner).finish();
  ASSERT_EQ(r.outcome, Outcome::reached) << r.message;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_NEAR(r.time_s, options.control_period_s * static_cast<double>(r.steps), 1e-6);
  ASSERT_EQ(r.trajectory.size(), static_cast<std::size_t>(r.steps));
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    ASSERT_NEAR(r.trajectory[i].time_s - r.trajectory[i - 1].time_s, options.control_period_s, 1e-9) << i;
    if (r.trajectory[i].time_s >= handed_back_s) {
      ASSERT_EQ(r.trajectory[i].known_faults, failed) << i;
    }
  }
  // One detector: each wheel reported once, its latency from t = 0.
  ASSERT_EQ(r.fdi.detections.size(), 2U);
  for (const auto& d : r.fdi.detections) {
    ASSERT_TRUE(d.latency_s().has_value());
    EXPECT_LT(*d.latency_s(), 0.1);
  }
  EXPECT_EQ(r.fdi.false_alarms, 0);
}

TEST(MissionRunner, AFinishedMissionDrivesNoMore) {
  MissionRunner runner(paper().model, paper().world, paper().rules, paper().mission(), FaultSet{}, {}, RunOptions{});
  runner.end(Outcome::no_route, "no route from here");
  EXPECT_TRUE(runner.over());
  EXPECT_EQ(runner.drive_leg(LegGuidance{}), LegEnd::mission_over);
  const RunResult r = std::move(runner).finish();
  EXPECT_EQ(r.outcome, Outcome::no_route);
  EXPECT_EQ(r.message, "no route from here");
  EXPECT_EQ(r.steps, 0);
  EXPECT_FALSE(r.min_clearance_m.has_value());
  EXPECT_TRUE(r.trajectory.empty());
}

TEST(MissionRunner, BadInputIsRefusedBeforeTheStart) {
  Mission nan_goal = paper().mission();
  nan_goal.goal.x() = std::nan("");
  EXPECT_THROW(
      { MissionRunner runner(paper().model, paper().world, paper().rules, nan_goal, FaultSet{}, {}, RunOptions{}); },
      Error);
  RunOptions bad;
  bad.control_period_s = -1.0;
  EXPECT_THROW(
      { MissionRunner runner(paper().model, paper().world, paper().rules, paper().mission(), FaultSet{}, {}, bad); },
      Error);
}

TEST(FaultMonitor, WithoutFdiTheActualFaultsAreKnownAtEachPeriod) {
  FaultMonitor monitor(FdiParameters{}, 0.5, 0.5, 1, false, FaultSet::parse("1"), {{2.0, FaultSet::parse("3")}});
  EXPECT_EQ(monitor.known(), FaultSet::parse("1"));
  monitor.begin_period(2.0);
  EXPECT_EQ(monitor.known(), FaultSet::parse("13"));
  EXPECT_EQ(monitor.final_faults(), FaultSet::parse("13"));
}

TEST(FaultMonitor, TheDetectorReportsACommandedFailedWheelAfterItsDebounce) {
  const FdiParameters fdi;  // r* 1.5 N·m, 3 samples
  FaultMonitor monitor(fdi, 0.5, 0.5, 7, true, FaultSet::parse("2"), {});
  const WheelVector commanded = WheelVector::Constant(6.0);  // 4 r* above the failed wheel's torque
  int samples = 0;
  for (; samples < 20 && monitor.known().empty(); ++samples) monitor.observe(commanded, 0.02 * samples);
  EXPECT_EQ(monitor.known(), FaultSet::parse("2"));
  EXPECT_EQ(samples, fdi.debounce_samples);
  const FdiReport report = monitor.report();
  ASSERT_EQ(report.detections.size(), 1U);
  EXPECT_EQ(report.false_alarms, 0);
}

TEST(ProgressMonitor, StuckWithoutProgressAndTimedOutAtTheLimit) {
  ProgressMonitor progress(10.0, 0.5, 100.0);
  progress.start_leg(0.0);
  progress.record(0.0, 20.0);
  progress.record(9.0, 19.8);  // less than 0.5 m of progress
  EXPECT_FALSE(progress.stuck(10.0));
  EXPECT_TRUE(progress.stuck(10.5));
  progress.record(10.5, 19.0);  // progress: the clock restarts
  EXPECT_FALSE(progress.stuck(20.0));
  progress.start_leg(30.0);  // a new leg's distances are along new guidance
  progress.record(30.0, 40.0);
  EXPECT_FALSE(progress.stuck(39.0));
  EXPECT_FALSE(progress.timed_out(99.0));
  EXPECT_TRUE(progress.timed_out(100.0));
  progress.extend_limit(50.0);  // never shortened
  EXPECT_DOUBLE_EQ(progress.time_limit_s(), 100.0);
  progress.extend_limit(150.0);
  EXPECT_FALSE(progress.timed_out(120.0));
}

// The wall at x = 12 to 12.5 across a 20 m room.
CollisionWorld walled_room(const RobotParameters& robot) {
  return CollisionWorld(Bounds2{0, 0, 20, 20}, {{"wall", BoxObstacle{12.25, 10.0, 0.5, 20.0, 0.0, 0.0, 1.0}}},
                        Footprint{robot.footprint_length_m, robot.footprint_width_m});
}

TEST(MissionRunner, ARouteSegmentEndingNearAWallClosesOnItAsTheGuardAllows) {
  // Wheels 2 and 4 failed, known from the start: the robot drives along its body diagonal. A
  // route segment of 0.4 m straight at the wall, ending 3.5 cm from it, as the shuffle search's
  // zig-zags between shelves do, then back past the start to the goal. The drive closes on the
  // wall no faster than the robot can coast to rest short of the guard's margin, so the guard
  // has nothing to withhold.
  const RobotParameters robot;
  const MecanumModel model(robot);
  const CollisionWorld world = walled_room(robot);
  const FaultSet failed = FaultSet::parse("24");
  const DriveKinematics drive = route_drive_kinematics(model, failed);
  const double heading = -drive.drive_angle_rad(1.0);
  const Pose2 probe{10.0, 10.0, heading};
  const Pose2 end{probe.x_m + world.clearance(probe) - 0.035, 10.0, heading};
  const Pose2 start{end.x_m - 0.4, 10.0, heading};
  const Pose2 back{start.x_m - 0.3, 10.0, heading};
  Mission mission;
  mission.start = start;
  mission.goal = Eigen::Vector2d(back.x_m, back.y_m);
  RunOptions options;
  options.use_fdi = false;
  options.goal_tolerance_m = 0.05;
  MissionRunner runner(model, world, paper().rules, mission, failed, {}, options);
  LegGuidance guidance;
  guidance.route = TrackedRoute{{start, end, back}, failed, RouteTracking{}};
  EXPECT_EQ(runner.drive_leg(guidance), LegEnd::mission_over);
  const RunResult r = std::move(runner).finish();
  ASSERT_EQ(r.outcome, Outcome::reached) << r.message;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.safety_withheld, 0) << "of " << r.steps << " periods";
  ASSERT_TRUE(r.min_clearance_m.has_value());
  EXPECT_GT(*r.min_clearance_m, options.safety.margin_m);
  EXPECT_LT(*r.min_clearance_m, 0.06);  // it did drive to the segment's end
}

TEST(SafetyGuard, ACommandIsHalvedUntilSafeOrWithheld) {
  const RobotParameters robot;
  const MecanumModel model(robot);
  const CollisionWorld world = walled_room(robot);
  const SafetyGuard guard(model, world, SafetyParameters{});
  const WheelVector forward =
      saturate_uniformly(allocation_matrix(model, FaultSet{}) * BodyVector(1e4, 0.0, 0.0), robot.max_wheel_torque_Nm);
  int cut = 0;
  int withheld = 0;
  for (double x = 2.0; x < 11.5; x += 0.05) {
    for (const double speed : {0.0, 0.3, 0.8}) {
      const RobotState s{{x, 10.0, 0.0}, {speed, 0.0, 0.0}};
      const double clearance = world.clearance(s.pose);
      const GuardedCommand verdict = guard.guard(s, forward, FaultSet{}, 0.02, clearance);
      // The first of full, half, quarter torque that passes, else none.
      WheelVector expected = WheelVector::Zero();
      for (int k = 0; k <= SafetyParameters{}.halvings; ++k) {
        const WheelVector candidate = forward * std::pow(0.5, k);
        if (guard.command_is_safe(s, candidate, FaultSet{}, 0.02, clearance)) {
          expected = candidate;
          break;
        }
      }
      ASSERT_EQ(verdict.torques_Nm, expected) << "x " << x << " v " << speed;
      EXPECT_EQ(verdict.cut, expected != forward);
      EXPECT_EQ(verdict.withheld, expected.isZero());
      cut += verdict.cut ? 1 : 0;
      withheld += verdict.withheld ? 1 : 0;
    }
  }
  EXPECT_GT(withheld, 0);
  EXPECT_GT(cut, withheld);  // some were only halved
  SafetyParameters off;
  off.enabled = false;
  const SafetyGuard disabled(model, world, off);
  const GuardedCommand passed = disabled.guard({{11.0, 10.0, 0.0}, {0.8, 0, 0}}, forward, FaultSet{}, 0.02, 0.05);
  EXPECT_EQ(passed.torques_Nm, forward);
  EXPECT_FALSE(passed.cut);
}

}  // namespace
}  // namespace faultnav
