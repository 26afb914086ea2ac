// A start closer to a wall than the smallest margin (back_off.hpp): the move away keeps at
// least the start's clearance all the way and ends with the room asked for; where there is none,
// nothing; and the route planned from such a start begins with it.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "back_off.hpp"
#include "faultnav/route/route_planner.hpp"
#include "route_test_support.hpp"

namespace faultnav {
namespace {

// A 10 x 8 m room with a wall across it at x = 6.
test::BoxWorld wall_world() {
  return {Bounds2{0.0, 0.0, 10.0, 8.0}, {{6.0, 0.0, 6.4, 8.0}}, Footprint{1.2, 0.7}};
}

constexpr double kRoom_m = 0.06;

// 1 cm from the wall at `heading_rad`.
Pose2 tight_start(double heading_rad) {
  const double reach_m = 0.6 * std::abs(std::cos(heading_rad)) + 0.35 * std::abs(std::sin(heading_rad));
  return {6.0 - 0.01 - reach_m, 4.0, heading_rad};
}

TEST(BackOff, MovesAwayWithoutComingCloser) {
  const test::BoxWorld w = wall_world();
  const CollisionWorld world = w.world();
  // The drive axis at the wall, then at 30° to it (a turn first, or a drive at a slant).
  const std::pair<DriveKinematics, double> robots[] = {{test::drive_along_x(), 0.0},
                                                       {test::drive_along_y_about(0.4), 0.5 * std::numbers::pi}};
  for (const auto& [k, axis_at_wall_rad] : robots) {
    for (const Pose2& start : {tight_start(axis_at_wall_rad), tight_start(axis_at_wall_rad + 0.5)}) {
      const double start_clearance_m = w.clearance(start);
      ASSERT_NEAR(start_clearance_m, 0.01, 1e-6);
      const auto off = detail::back_off(world, k, start, kRoom_m, 1.0);
      ASSERT_TRUE(off.has_value()) << "heading " << start.theta_rad;
      EXPECT_GE(w.clearance(*off), kRoom_m - 1e-9);
      // The route follower's motion there (turn about the pivot, then drive): never closer than
      // the start, up to the checks' 2 mm.
      EXPECT_GE(w.route_step_clearance(k, start, *off), start_clearance_m - 2e-3) << "heading " << start.theta_rad;
      // No farther than needed: the room is reached within a few centimetres of driving.
      EXPECT_LT(std::hypot(off->x_m - start.x_m, off->y_m - start.y_m), 0.15);
    }
  }
}

// Straight back along the drive axis where that is enough: no turn.
TEST(BackOff, BacksStraightOutWhereItCan) {
  const CollisionWorld world = wall_world().world();
  const Pose2 start = tight_start(0.0);
  const auto off = detail::back_off(world, test::drive_along_x(), start, kRoom_m, 1.0);
  ASSERT_TRUE(off.has_value());
  EXPECT_DOUBLE_EQ(off->theta_rad, start.theta_rad);
  EXPECT_LT(off->x_m, start.x_m);
  EXPECT_NEAR(off->y_m, start.y_m, 1e-9);
}

// In a slot 2 cm wider than the robot, nothing gives it 6 cm: no move.
TEST(BackOff, NoneWhereNoMoveGivesTheRoom) {
  const test::BoxWorld w{
      Bounds2{0.0, 0.0, 10.0, 8.0}, {{0.0, 0.0, 10.0, 3.64}, {0.0, 4.36, 10.0, 8.0}}, Footprint{1.2, 0.7}};
  const CollisionWorld world = w.world();
  const Pose2 start{5.0, 4.0, 0.0};
  ASSERT_NEAR(w.clearance(start), 0.01, 1e-6);
  EXPECT_FALSE(detail::back_off(world, test::drive_along_x(), start, kRoom_m, 1.0).has_value());
}

// The route from a start 1 cm from the wall backs away first, then keeps the smallest margin.
TEST(BackOff, ARouteFromATightStartBeginsWithIt) {
  const test::BoxWorld w = wall_world();
  const CollisionWorld world = w.world();
  const DriveKinematics k = test::drive_along_x();
  RouteRequest request;
  request.start = tight_start(0.0);
  request.goal = {2.0, 7.0};
  request.tolerance_m = 0.3;
  request.clearance_m = 0.3;
  request.time_s = 10.0;
  const auto route = plan_drivable_route(world, k, request, {});
  ASSERT_TRUE(route.has_value());
  ASSERT_GE(route->size(), 3U);
  EXPECT_EQ(route->front().x_m, request.start.x_m);
  const double smallest_m = RouteParameters{}.margins.smallest_m;
  // Straight back a few centimetres, then on with the smallest margin's room.
  const Pose2& off = (*route)[1];
  EXPECT_LT(std::hypot(off.x_m - request.start.x_m, off.y_m - request.start.y_m), 0.15);
  EXPECT_DOUBLE_EQ(off.theta_rad, request.start.theta_rad);
  EXPECT_GE(w.clearance(off), smallest_m / RouteParameters{}.margins.room_fraction - 1e-9);
  for (std::size_t i = 2; i < route->size(); ++i) {
    EXPECT_GE(w.route_step_clearance(k, (*route)[i - 1], (*route)[i]), smallest_m - 1e-3) << "step " << i;
  }
}

}  // namespace
}  // namespace faultnav
