// The route tracker on its own: via points taken in order, progress measured along the route,
// the turn / drive / turn sequence of a tracked route, and braking for an unplanned fault.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "faultnav/core/error.hpp"
#include "faultnav/planner/route_tracker.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

const MecanumModel& omnirob() {
  static const MecanumModel model{load_robot_parameters(test::source_path("robot/kuka_omnirob.yaml"))};
  return model;
}

Mission mission_to(Eigen::Vector2d goal, std::vector<Eigen::Vector2d> via = {}) {
  Mission m;
  m.goal = goal;
  m.via_m = std::move(via);
  return m;
}

TEST(RouteTracker, ViaPointsAreTakenInOrderAndProgressIsAlongTheRoute) {
  const Mission m = mission_to({10, 10}, {{5, 0}, {10, 0}});
  RouteTracker tracker(omnirob(), m, nullptr, 1.0);
  EXPECT_FALSE(tracker.tracking());
  EXPECT_EQ(tracker.phase(), RouteTracker::Phase::done);
  ASSERT_EQ(tracker.points().size(), 3U);
  EXPECT_DOUBLE_EQ(tracker.advance_target({0, 0, 0}), 5 + 5 + 10);
  EXPECT_EQ(tracker.target(), Eigen::Vector2d(5, 0));
  // Moving away from the goal toward the first via point is progress.
  EXPECT_DOUBLE_EQ(tracker.advance_target({3, -1, 0}), std::hypot(2.0, 1.0) + 15);
  // Within via_radius_m of a via point the next one is the target.
  EXPECT_DOUBLE_EQ(tracker.advance_target({4.5, 0, 0}), 5.5 + 10);
  EXPECT_EQ(tracker.target(), Eigen::Vector2d(10, 0));
  EXPECT_DOUBLE_EQ(tracker.advance_target({10, 0.5, 0}), 9.5);
  EXPECT_EQ(tracker.target(), Eigen::Vector2d(10, 10));
  // A target once passed stays passed.
  EXPECT_DOUBLE_EQ(tracker.advance_target({0, 0, 0}), std::hypot(10.0, 10.0));
  // Untracked, an unplanned fault changes nothing: the fuzzy controller adapts to it.
  tracker.brake_on_unplanned_faults(FaultSet::parse("2"), 1.0);
  EXPECT_EQ(tracker.phase(), RouteTracker::Phase::done);
}

TEST(RouteTracker, ATrackedRouteTurnsDrivesAndTurnsAtEachVertex) {
  TrackedRoute route;  // all wheels healthy: drive along body x, turn about the centre
  route.poses = {{0, 0, 0.3}, {5, 0, 0.3}, {5, 5, std::numbers::pi / 2}};
  const Mission m = mission_to({5, 8});
  RouteTracker tracker(omnirob(), m, &route, 1.0);
  using Phase = RouteTracker::Phase;
  ASSERT_TRUE(tracker.tracking());
  ASSERT_EQ(tracker.points().size(), 3U);  // two segment ends, then the goal
  EXPECT_EQ(tracker.phase(), Phase::turn_to_segment);
  tracker.advance_phase({0, 0, 0.3});
  EXPECT_EQ(tracker.phase(), Phase::turn_to_segment);  // heading 0 (the shorter turn) not reached
  tracker.advance_phase({0, 0, 0.01});
  EXPECT_EQ(tracker.phase(), Phase::drive);
  EXPECT_DOUBLE_EQ(tracker.advance_target({2, 0, 0}), 3 + 5 + 3);  // to the segment end, then on
  tracker.advance_phase({4.9, 0, 0});
  EXPECT_EQ(tracker.phase(), Phase::drive);  // 0.1 m left > arrival_tolerance_m
  tracker.advance_phase({4.98, 0, 0});
  EXPECT_EQ(tracker.phase(), Phase::turn_at_vertex);  // to the vertex pose's heading 0.3
  tracker.advance_phase({4.98, 0, 0.3});
  EXPECT_EQ(tracker.segment(), 1U);
  EXPECT_EQ(tracker.phase(), Phase::turn_to_segment);  // heading π/2 for the second segment
  tracker.advance_phase({4.98, 0, std::numbers::pi / 2});
  EXPECT_EQ(tracker.phase(), Phase::drive);
  // Arrived and already at the last vertex's heading: the phases advance in one call.
  tracker.advance_phase({5, 4.99, std::numbers::pi / 2});
  EXPECT_EQ(tracker.phase(), Phase::done);
  EXPECT_DOUBLE_EQ(tracker.advance_target({5, 5, 0}), 3);
  EXPECT_EQ(tracker.target(), Eigen::Vector2d(5, 8));
  tracker.brake_on_unplanned_faults(FaultSet::parse("1"), 9.0);  // done: the fuzzy controller drives
  EXPECT_EQ(tracker.phase(), Phase::done);
}

TEST(RouteTracker, OnlyAFaultTheRouteWasNotPlannedForBrakes) {
  TrackedRoute route;
  route.faults = FaultSet::parse("24");
  route.poses = {{0, 0, 0}, {5, 0, 0}};
  RouteTracker tracker(omnirob(), mission_to({8, 0}), &route, 1.0);
  tracker.brake_on_unplanned_faults(FaultSet::parse("2"), 1.0);
  EXPECT_NE(tracker.phase(), RouteTracker::Phase::brake);  // planned for
  tracker.brake_on_unplanned_faults(FaultSet::parse("23"), 2.5);
  EXPECT_EQ(tracker.phase(), RouteTracker::Phase::brake);
  EXPECT_DOUBLE_EQ(tracker.brake_start_s(), 2.5);
  tracker.brake_on_unplanned_faults(FaultSet::parse("123"), 4.0);  // already braking: the start stays
  EXPECT_DOUBLE_EQ(tracker.brake_start_s(), 2.5);
  tracker.advance_phase({5, 0, 0});  // braking does not advance, wherever the robot is
  EXPECT_EQ(tracker.phase(), RouteTracker::Phase::brake);

  const CollisionWorld world(Bounds2{-5, -5, 15, 5}, {}, Footprint{1.2, 0.7});
  const FuzzyRuleBases rules = FuzzyRuleBases::load(test::source_path("planner/rules"));
  FaultTolerantController controller(omnirob(), rules, ControllerParameters{}, &world);
  const RobotState moving{{1, 0, 0}, {0.5, 0, 0}};
  const ControlCommand brake = tracker.command(controller, moving, world.nearest(moving.pose));
  EXPECT_EQ(brake.torques_Nm, controller.hold(moving).torques_Nm);
  EXPECT_GT(brake.torques_Nm.norm(), 0.0);  // moving: the brake acts
}

TEST(RouteTracker, TrackingScalesWithTheRobot) {
  const RouteTracking reference;
  const RouteTracking t = scaled(reference, RobotScale{2.0, 0.5});
  EXPECT_DOUBLE_EQ(t.look_ahead_m, 2.0 * reference.look_ahead_m);
  EXPECT_DOUBLE_EQ(t.arrival_tolerance_m, reference.arrival_tolerance_m);  // the route's checks do not scale
  EXPECT_DOUBLE_EQ(t.rest_speed_mps, 0.5 * reference.rest_speed_mps);
  EXPECT_DOUBLE_EQ(t.rest_yaw_rate_radps, 0.25 * reference.rest_yaw_rate_radps);
  EXPECT_DOUBLE_EQ(t.longest_brake_s, 4.0 * reference.longest_brake_s);
  EXPECT_DOUBLE_EQ(t.heading_tolerance_rad, reference.heading_tolerance_rad);  // an angle
  RouteTracking bad;
  bad.look_ahead_m = 0.0;
  EXPECT_THROW(validate(bad, "test"), Error);
}

TEST(RouteTracker, ABrakeEndsAtRestOrAfterTheLongestBrake) {
  TrackedRoute route;
  route.poses = {{0, 0, 0}, {5, 0, 0}};
  RouteTracker tracker(omnirob(), mission_to({8, 0}), &route, 1.0);
  tracker.brake_on_unplanned_faults(FaultSet::parse("1"), 1.0);
  ASSERT_EQ(tracker.phase(), RouteTracker::Phase::brake);
  EXPECT_FALSE(tracker.brake_finished({0.5, 0.0, 0.0}, 2.0));
  EXPECT_TRUE(tracker.brake_finished({0.001, 0.0, 0.001}, 2.0));
  EXPECT_FALSE(tracker.brake_finished({0.0, 0.0, 0.1}, 2.0));  // still turning
  EXPECT_TRUE(tracker.brake_finished({0.5, 0.0, 0.0}, 1.0 + route.tracking.longest_brake_s + 0.01));
}

}  // namespace
}  // namespace faultnav
