// The guide route against brute force: on random box worlds, it exists exactly where a
// breadth-first search over the clearance grid's open cells reaches the goal, it starts at the
// start and ends at the goal, and it keeps the room it promises.

#include <gtest/gtest.h>

#include <deque>

#include "faultnav/collision/clearance_grid.hpp"
#include "guide_route.hpp"
#include "route_test_support.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

// Cells open to the centre, as the guide route defines them: room for the half width plus the
// margin, less the grid's error; the start's and goal's cells always.
bool bfs_reaches(const ClearanceGrid& grid, const Footprint& footprint, const Pose2& start,
                 const Eigen::Vector2d& goal, double arrive_within_m, double margin_m) {
  const double needed = 0.5 * std::min(footprint.length_m, footprint.width_m) + margin_m - 2.0 * grid.error_bound_m();
  const auto [sc, sr] = grid.cell({start.x_m, start.y_m});
  const auto [gc, gr] = grid.cell(goal);
  std::vector<char> seen(static_cast<std::size_t>(grid.columns() * grid.rows()), 0);
  std::deque<std::array<int, 2>> queue{{sc, sr}};
  seen[grid.index(sc, sr)] = 1;
  while (!queue.empty()) {
    const auto [c, r] = queue.front();
    queue.pop_front();
    if ((c == gc && r == gr) || (grid.centre(c, r) - goal).norm() <= arrive_within_m) return true;
    for (int dc = -1; dc <= 1; ++dc) {
      for (int dr = -1; dr <= 1; ++dr) {
        const int nc = c + dc;
        const int nr = r + dr;
        if (nc < 0 || nr < 0 || nc >= grid.columns() || nr >= grid.rows()) continue;
        const std::size_t i = grid.index(nc, nr);
        const bool open = grid.clearance_m(i) >= needed || (nc == gc && nr == gr);
        if (seen[i] != 0 || !open) continue;
        seen[i] = 1;
        queue.push_back({nc, nr});
      }
    }
  }
  return false;
}

TEST(GuideRoute, ExistsExactlyWhereBreadthFirstSearchReachesTheGoal) {
  test::Random random;
  int found = 0;
  int refused = 0;
  for (int trial = 0; trial < test::case_count(60); ++trial) {
    const test::BoxWorld w = test::random_box_world(random, {3, 12}, {0.0, 11.0}, {0.3, 4.0}, {0.3, 4.0});
    const CollisionWorld world = w.world();
    const ClearanceGrid& grid = world.clearance_grid();
    const double margin = random.uniform(0.0, 0.4);
    Pose2 start;
    Eigen::Vector2d goal;
    do {
      start = {random.uniform(0.5, 11.5), random.uniform(0.5, 7.5), random.uniform(-3.0, 3.0)};
    } while (world.clearance(start) < margin);
    do {
      goal = {random.uniform(0.5, 11.5), random.uniform(0.5, 7.5)};
    } while (world.best_clearance_at(goal) < margin);
    const double arrive_within = 0.25;
    const auto route = detail::guide_route(world, grid, test::drive_along_x(), start, goal, arrive_within, margin, {});
    const bool expected = bfs_reaches(grid, w.footprint, start, goal, arrive_within, margin);
    ASSERT_EQ(route.has_value(), expected) << "trial " << trial;
    if (!route) {
      ++refused;
      continue;
    }
    ++found;
    EXPECT_EQ(route->front().x_m, start.x_m);
    EXPECT_EQ(route->front().y_m, start.y_m);
    EXPECT_EQ(route->front().theta_rad, start.theta_rad);
    const Pose2& last = route->back();
    EXPECT_LE(std::hypot(last.x_m - goal.x(), last.y_m - goal.y()), arrive_within + grid.error_bound_m());
    // Each later vertex faces the next (the last, along its arrival).
    for (std::size_t i = 1; i < route->size(); ++i) {
      const Pose2& a = (*route)[i - 1];
      const Pose2& b = (*route)[i];
      const Pose2& towards = i + 1 < route->size() ? (*route)[i + 1] : b;
      const Pose2& from = i + 1 < route->size() ? b : a;
      if (std::hypot(towards.x_m - from.x_m, towards.y_m - from.y_m) < 1e-9) continue;
      EXPECT_NEAR(b.theta_rad, std::atan2(towards.y_m - from.y_m, towards.x_m - from.x_m), 1e-12);
    }
  }
  // Both answers occur, so both sides are tested.
  EXPECT_GT(found, 5);
  EXPECT_GT(refused, 5);
}

// A wall with one door: the guide goes through it when the door has room for the half width
// plus the margin, and there is none when it has not.
TEST(GuideRoute, GoesThroughADoorOnlyWhenItHasRoom) {
  for (const double door_m : {0.6, 1.0, 1.6}) {
    SCOPED_TRACE(door_m);
    const double low = 4.0 - 0.5 * door_m;
    const test::BoxWorld w{Bounds2{0.0, 0.0, 10.0, 8.0}, {{4.8, 0.0, 5.2, low}, {4.8, low + door_m, 5.2, 8.0}},
                           Footprint{1.2, 0.7}};
    const CollisionWorld world = w.world();
    const double margin = 0.1;
    const auto route = detail::guide_route(world, world.clearance_grid(), test::drive_along_x(), {2.0, 2.0, 0.0},
                                           {8.0, 6.0}, 0.25, margin, {});
    // The centre needs 0.35 m + 0.1 m a side (less the grid's error): a door of about 0.9 m.
    EXPECT_EQ(route.has_value(), door_m > 0.8);
    if (route) {
      bool through_door = false;
      for (std::size_t i = 1; i < route->size(); ++i) {
        const Pose2& a = (*route)[i - 1];
        const Pose2& b = (*route)[i];
        if ((a.x_m - 5.0) * (b.x_m - 5.0) > 0.0) continue;
        const double y = a.y_m + (b.y_m - a.y_m) * (5.0 - a.x_m) / (b.x_m - a.x_m);
        through_door = y > low + 0.3 && y < low + door_m - 0.3;
      }
      EXPECT_TRUE(through_door);
    }
  }
}

// Inner points that continue the line before them go; the first step is kept whatever it is,
// and a reversal (at (4, 3)) is a turn, not a continuation.
TEST(GuideRoute, MergeCollinearKeepsTurnsAndTheFirstStep) {
  const std::vector<Eigen::Vector2d> points{{0, 0}, {1, 0}, {2, 0}, {3, 1}, {4, 2}, {4, 3}, {4, 2}, {4, 1}};
  const std::vector<Eigen::Vector2d> merged = detail::merge_collinear(points);
  const std::vector<Eigen::Vector2d> expected{{0, 0}, {1, 0}, {2, 0}, {4, 2}, {4, 3}, {4, 1}};
  ASSERT_EQ(merged.size(), expected.size());
  for (std::size_t i = 0; i < merged.size(); ++i) EXPECT_EQ(merged[i], expected[i]) << i;
}

}  // namespace
}  // namespace faultnav
