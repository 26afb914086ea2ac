// Smoothing never leaves free space: on random box worlds, the shortcut of a pivot tree's path
// and the straightened path are drives an independent footprint check finds clear at the
// margin, that still end at the goal, with no more vertices than the path.

#include <gtest/gtest.h>

#include <chrono>

#include "pivot_tree.hpp"
#include "route_smoothing.hpp"
#include "route_test_support.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

void expect_clear(const test::BoxWorld& w, const detail::PivotMotion& motion, const std::vector<Pose2>& route) {
  for (std::size_t i = 1; i < route.size(); ++i) {
    EXPECT_GE(w.route_step_clearance(motion.kinematics(), route[i - 1], route[i]), motion.margin_m() - 1e-3) << i;
  }
  const Pose2& last = route.back();
  EXPECT_TRUE(motion.at_goal(world_point(last, motion.kinematics().pivot_m), last.theta_rad));
}

TEST(RouteSmoothing, ShortcutsAndStraightenedPathsStayClear) {
  test::Random random;
  int smoothed = 0;
  for (int trial = 0; trial < test::case_count(12); ++trial) {
    const test::BoxWorld w = test::random_box_world(random, {2, 8}, {2.0, 9.0}, {0.2, 1.5}, {0.2, 3.0});
    const CollisionWorld world = w.world();
    const DriveKinematics k = trial % 2 == 0 ? test::drive_along_x() : test::drive_along_y_about(0.4);
    const Pose2 start{1.0, random.uniform(1.0, 7.0), random.uniform(-3.0, 3.0)};
    const Eigen::Vector2d goal(11.0, random.uniform(1.0, 7.0));
    const double margin = 0.05;
    if (world.clearance(start) < margin || world.best_clearance_at(goal) < margin) continue;
    const detail::PivotMotion motion(world, k, goal, 0.3, margin);
    detail::PivotTree tree(motion, TreeParameters{}, static_cast<std::uint64_t>(trial));
    const auto path = tree.grow(start, {}, 40000, detail::SearchLimit::after(60.0));
    if (!path) continue;
    const auto route = detail::shortcut(motion, *path);
    ASSERT_TRUE(route.has_value()) << "trial " << trial;
    EXPECT_LE(route->size(), path->size());
    expect_clear(w, motion, *route);
    const auto straight = detail::straighten(motion, *path, 40);
    if (straight) {
      EXPECT_LE(straight->size(), path->size());
      expect_clear(w, motion, motion.poses(*straight));
    }
    ++smoothed;
  }
  EXPECT_GE(smoothed, 6);
}

// A zig-zag across open ground straightens to one drive.
TEST(RouteSmoothing, AZigZagOnOpenGroundBecomesOneDrive) {
  const test::BoxWorld w{Bounds2{0.0, 0.0, 12.0, 8.0}, {}, Footprint{1.2, 0.7}};
  const CollisionWorld world = w.world();
  const DriveKinematics k = test::drive_along_x();
  const detail::PivotMotion motion(world, k, {10.0, 4.0}, 0.2, 0.1);
  std::vector<detail::PivotNode> path{{{2.0, 4.0}, 0.0, -1}};
  for (int i = 1; i <= 8; ++i) {
    const Eigen::Vector2d to(2.0 + i, i == 8 ? 4.0 : (i % 2 == 0 ? 4.0 : 5.0));
    const auto heading = motion.clear(path.back(), to);
    ASSERT_TRUE(heading.has_value());
    path.push_back({to, *heading, static_cast<int>(path.size()) - 1});
  }
  const auto route = detail::shortcut(motion, path);
  ASSERT_TRUE(route.has_value());
  EXPECT_EQ(route->size(), 2U);
  const auto straight = detail::straighten(motion, path, 40);
  ASSERT_TRUE(straight.has_value());
  EXPECT_EQ(straight->size(), 2U);
}

// With an offset pivot, where the centre ends depends on the heading the robot arrives with: a
// shortcut to the last vertex from another direction would put the centre off the goal, so the
// smoother keeps the vertex before it.
TEST(RouteSmoothing, AShortcutKeepsTheCentreAtTheGoal) {
  const test::BoxWorld w{Bounds2{0.0, 0.0, 12.0, 10.0}, {}, Footprint{1.2, 0.7}};
  const CollisionWorld world = w.world();
  DriveKinematics k;  // along body x, turning about a point 0.8 m ahead of the centre
  k.pivot_m = Eigen::Vector2d(0.8, 0.0);
  const detail::PivotMotion motion(world, k, {8.0, 4.0}, 0.3, 0.1);
  std::vector<detail::PivotNode> path{{{2.0, 4.0}, 0.0, -1}};
  const Eigen::Vector2d via(5.0, 6.0);
  const auto via_heading = motion.clear(path.back(), via);
  ASSERT_TRUE(via_heading.has_value());
  path.push_back({via, *via_heading, 0});
  const Eigen::Vector2d last = motion.goal_pivot_from(path.back());
  const auto last_heading = motion.clear(path.back(), last);
  ASSERT_TRUE(last_heading.has_value());
  path.push_back({last, *last_heading, 1});
  ASSERT_TRUE(motion.at_goal(last, *last_heading));
  // Straight from the start the robot would arrive there turned otherwise, off the goal.
  const auto direct = motion.clear(path.front(), last);
  ASSERT_TRUE(direct.has_value());
  ASSERT_FALSE(motion.at_goal(last, *direct));
  const auto route = detail::shortcut(motion, path);
  ASSERT_TRUE(route.has_value());
  EXPECT_EQ(route->size(), 3U);
  EXPECT_TRUE(motion.at_goal(world_point(route->back(), k.pivot_m), route->back().theta_rad));
  const auto straight = detail::straighten(motion, path, 40);
  ASSERT_TRUE(straight.has_value());
  EXPECT_TRUE(motion.at_goal(straight->back().pivot, straight->back().heading_rad));
}

}  // namespace
}  // namespace faultnav
