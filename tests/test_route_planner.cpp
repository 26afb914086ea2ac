// The margin schedule (plan_drivable_route): through a door the robot fits, a route keeping the
// margin; through one it does not, none, with a report of where and by how much; to a goal
// walled off, none, saying so.

#include <gtest/gtest.h>

#include "faultnav/route/route_planner.hpp"
#include "route_test_support.hpp"

namespace faultnav {
namespace {

// A 0.4 m wall at x = 5 with a door centred on y = 4.
test::BoxWorld door_world(double door_m) {
  const double low = 4.0 - 0.5 * door_m;
  return {Bounds2{0.0, 0.0, 10.0, 8.0}, {{4.8, 0.0, 5.2, low}, {4.8, low + door_m, 5.2, 8.0}}, Footprint{1.2, 0.7}};
}

RouteRequest through_the_door() {
  RouteRequest r;
  r.start = {2.0, 2.0, 0.0};
  r.goal = {8.0, 6.0};
  r.tolerance_m = 0.3;
  r.clearance_m = 0.3;
  r.time_s = 10.0;
  return r;
}

TEST(RoutePlanner, ARouteThroughADoorKeepsWhatTheDoorLeaves) {
  const test::BoxWorld w = door_world(1.2);  // 0.25 m a side for the 0.7 m wide robot
  const CollisionWorld world = w.world();
  const DriveKinematics k = test::drive_along_x();
  RouteReport report;
  const auto route = plan_drivable_route(world, k, through_the_door(), {}, &report);
  ASSERT_TRUE(route.has_value());
  // The margin came down from 0.3 m to what the door leaves, and the route keeps it.
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < route->size(); ++i) {
    least = std::min(least, w.route_step_clearance(k, (*route)[i - 1], (*route)[i]));
  }
  EXPECT_GE(least, RouteParameters{}.margins.smallest_m - 1e-3);
  EXPECT_LT(least, 0.25 + 1e-3);
  const Pose2& last = route->back();
  EXPECT_LE(std::hypot(last.x_m - 8.0, last.y_m - 6.0), 0.3 + 1e-9);
}

TEST(RoutePlanner, NoRouteThroughATooNarrowDoorAndTheReportSaysWhere) {
  const CollisionWorld world = door_world(0.74).world();  // 2 cm a side: below the 3 cm floor
  RouteReport report;
  RouteParameters small_budgets;  // the same answer, sooner: nothing fits through
  small_budgets.tree.samples = 2000;
  small_budgets.shuffle.expansions = 2000;
  EXPECT_FALSE(plan_drivable_route(world, test::drive_along_x(), through_the_door(), small_budgets, &report));
  EXPECT_TRUE(report.centre_gets_through);
  EXPECT_NEAR(report.narrowest_point.x(), 5.0, 0.3);  // in the door, at a wall's face
  EXPECT_NEAR(report.narrowest_point.y(), 4.0, 0.1);
  EXPECT_NEAR(report.centre_room_m, 0.37, 0.05);
  EXPECT_DOUBLE_EQ(report.swept_width_m, 0.7);
  EXPECT_FALSE(report.timed_out);
  EXPECT_NE(report.explanation().find("sweeps 0.70 m"), std::string::npos) << report.explanation();
  EXPECT_NE(report.explanation().find("within the search budgets"), std::string::npos) << report.explanation();
  EXPECT_NEAR(report.narrowest_clearance_m, 0.02, 0.01);
  EXPECT_DOUBLE_EQ(report.needed_clearance_m, RouteParameters{}.margins.smallest_m);
  EXPECT_NE(report.explanation().find("narrowest passage on the way is at (4."), std::string::npos)
      << report.explanation();
}

// A 2 × 2 m room whose way out is a 0.78 m gap: 4 cm a side for the 0.7 m wide robot, less than
// the shuffle search's 5 cm. It tries every pose in the room, on its lattice and on the one twice
// as fine, and the report says so.
TEST(RoutePlanner, ASearchThatTriedEveryPoseSaysSo) {
  const double gap_m = 0.78;
  const test::BoxWorld w{Bounds2{0.0, 0.0, 5.0, 2.0},
                         {{2.0, 0.0, 2.1, 1.0 - 0.5 * gap_m}, {2.0, 1.0 + 0.5 * gap_m, 2.1, 2.0}},
                         Footprint{1.2, 0.7}};
  RouteRequest request = through_the_door();
  request.start = {1.0, 1.0, 0.0};
  request.goal = {4.0, 1.0};
  request.time_s = 60.0;  // the searches run out of poses first, also under the sanitizers
  RouteParameters parameters;
  parameters.tree.samples = 2000;  // the tree has no way to say it tried everything
  parameters.margins.smallest_m = 0.05;
  for (const auto& [refinements, said] :
       {std::pair{0, "by turns of 5° and drives of 0.16 m"}, std::pair{1, "by turns of 2.5° and drives of 0.08 m"}}) {
    parameters.shuffle.refinements = refinements;
    RouteReport report;
    EXPECT_FALSE(plan_drivable_route(w.world(), test::drive_along_x(), request, parameters, &report));
    EXPECT_TRUE(report.shuffle_exhausted);
    EXPECT_FALSE(report.timed_out);
    EXPECT_NE(report.explanation().find(std::string("tried every pose it reaches from here ") + said),
              std::string::npos)
        << report.explanation();
    EXPECT_EQ(report.explanation().find("so a route may exist"), std::string::npos) << report.explanation();
  }
}

// A 0.81 m door (5.5 cm a side at the 5 cm margin) that no pose on the 5° / 0.16 m lattice
// from this start lines up with: the lattice twice as fine threads it, keeping the margin.
TEST(RoutePlanner, AFinerLatticeThreadsADoorTheCoarseOneCannot) {
  const test::BoxWorld w = door_world(0.81);
  const CollisionWorld world = w.world();
  const DriveKinematics k = test::drive_along_x();
  RouteRequest request = through_the_door();
  request.start = {2.0, 2.0, 0.3};
  request.time_s = 60.0;  // the budgets end the searches, also under the sanitizers
  RouteParameters parameters;
  parameters.tree.samples = 2000;
  parameters.margins.smallest_m = 0.05;
  parameters.shuffle.refinements = 0;
  RouteReport coarse;
  EXPECT_FALSE(plan_drivable_route(world, k, request, parameters, &coarse));
  EXPECT_TRUE(coarse.shuffle_exhausted);
  parameters.shuffle.refinements = 1;
  RouteReport finer;
  const auto route = plan_drivable_route(world, k, request, parameters, &finer);
  ASSERT_TRUE(route.has_value()) << finer.explanation();
  for (std::size_t i = 1; i < route->size(); ++i) {
    EXPECT_GE(w.route_step_clearance(k, (*route)[i - 1], (*route)[i]), 0.05 - 1e-3) << "step " << i;
  }
  EXPECT_LE(std::hypot(route->back().x_m - 8.0, route->back().y_m - 6.0), 0.3 + 1e-9);
}

TEST(RoutePlanner, AWalledOffGoalIsReportedAsSuch) {
  const CollisionWorld world = door_world(0.3).world();  // narrower than the robot's narrow side
  RouteReport report;
  EXPECT_FALSE(plan_drivable_route(world, test::drive_along_x(), through_the_door(), {}, &report).has_value());
  EXPECT_FALSE(report.guide_found);
  EXPECT_FALSE(report.centre_gets_through);
  EXPECT_NE(report.explanation().find("walled off"), std::string::npos);
}

}  // namespace
}  // namespace faultnav
