#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/core/error.hpp"
#include "planar_reference.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

// The exact clearance of a point: 0 inside an obstacle, else the distance to the nearest
// obstacle polygon or the boundary (the analytic reference, not the world's queries).
double point_clearance(const Eigen::Vector2d& p, const Bounds2& bounds, const std::vector<test::Polygon>& polygons) {
  double best =
      std::min({p.x() - bounds.x_min_m, bounds.x_max_m - p.x(), p.y() - bounds.y_min_m, bounds.y_max_m - p.y()});
  for (const auto& polygon : polygons) {
    if (test::overlap({p}, polygon)) return 0.0;
    best = std::min(best, test::distance({p}, polygon).distance);
  }
  return std::max(0.0, best);
}

TEST(ClearanceGrid, IsWithinItsErrorBoundOfTheExactPointClearance) {
  test::Random rnd(11);
  const Bounds2 bounds{0, 0, 30, 20};
  std::vector<Obstacle> obstacles;
  std::vector<test::Polygon> polygons;
  for (int i = 0; i < 40; ++i) {
    // Down to walls far thinner than a cell.
    const BoxObstacle b = test::random_box(rnd, {.length_lo_m = 0.02, .length_hi_m = 3, .width_lo_m = 0.02});
    obstacles.push_back({"box" + std::to_string(i), b});
    const auto c = corners(b);
    polygons.emplace_back(c.begin(), c.end());
  }
  const CollisionWorld world(bounds, obstacles, Footprint{});
  for (const double resolution : {0.05, 0.13, 0.5}) {
    SCOPED_TRACE(resolution);
    const ClearanceGrid grid(world, resolution);
    EXPECT_EQ(grid.columns(), static_cast<int>(std::ceil(30.0 / resolution)));
    EXPECT_EQ(grid.rows(), static_cast<int>(std::ceil(20.0 / resolution)));
    double worst = 0.0;
    for (int n = 0; n < 3000; ++n) {
      const int column = rnd.integer(0, grid.columns() - 1);
      const int row = rnd.integer(0, grid.rows() - 1);
      const Eigen::Vector2d centre = grid.centre(column, row);
      if (!bounds.contains(centre.x(), centre.y())) continue;  // the last column/row may overhang
      const double exact = point_clearance(centre, bounds, polygons);
      const double error = std::abs(grid.clearance_m(column, row) - exact);
      worst = std::max(worst, error);
      ASSERT_LE(error, grid.error_bound_m() + 1e-5) << "cell " << column << ", " << row << " exact " << exact;
    }
    // A bound that is never approached would hide a grid that is off by a constant.
    EXPECT_GT(worst, 0.2 * grid.error_bound_m());
  }
}

TEST(ClearanceGrid, BoundsTheFootprintClearanceFromBelowWithinItsSlack) {
  test::Random rnd(12);
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < 25; ++i) {
    obstacles.push_back(
        {"box" + std::to_string(i), test::random_box(rnd, {.length_lo_m = 0.02, .length_hi_m = 3, .width_lo_m = 0.02})});
  }
  // The omniRob's footprint and a wide one (discs along body y).
  for (const Footprint footprint : {Footprint{1.2, 0.7}, Footprint{0.5, 1.6}}) {
    const CollisionWorld world({0, 0, 30, 20}, obstacles, footprint);
    for (const double resolution : {0.05, 0.2}) {
      SCOPED_TRACE(::testing::Message() << footprint.length_m << " x " << footprint.width_m << " at " << resolution);
      const ClearanceGrid grid(world, resolution);
      int invalid = 0;
      int positive = 0;
      for (int n = 0; n < 4000; ++n) {
        const Pose2 pose{rnd.uniform(-0.5, 30.5), rnd.uniform(-0.5, 20.5), rnd.uniform(-3.2, 3.2)};
        const double bound = grid.footprint_clearance_lower_bound_m(pose);
        const NearestObstacle exact = world.nearest(pose);
        ASSERT_GE(bound, 0.0);
        if (exact.in_collision) {
          ++invalid;
          ASSERT_EQ(bound, 0.0) << pose.x_m << ", " << pose.y_m << ", " << pose.theta_rad;
          continue;
        }
        ASSERT_LE(bound, exact.distance_m + 1e-9) << pose.x_m << ", " << pose.y_m << ", " << pose.theta_rad;
        ASSERT_GE(bound, exact.distance_m - grid.footprint_bound_slack_m() - 1e-5)
            << pose.x_m << ", " << pose.y_m << ", " << pose.theta_rad;
        if (bound > 0.0) ++positive;
      }
      EXPECT_GT(invalid, 100);
      EXPECT_GT(positive, 1000);
    }
  }
  const CollisionWorld omnirob({0, 0, 30, 20}, obstacles, Footprint{1.2, 0.7});
  EXPECT_NEAR(ClearanceGrid(omnirob, 0.1).footprint_bound_slack_m(),
              0.5 * std::hypot(0.6, 0.7) - 0.3 + 0.2 * std::sqrt(2.0), 1e-12);
}

TEST(ClearanceGrid, AThinWallIsNeverMissed) {
  // A mesh wall seen edge-on is a segment on the ground: no cell centre lies inside it.
  TriangleMesh wall;
  wall.vertices = {{2.03, 1.0, 0.0}, {2.03, 9.0, 0.0}, {2.03, 9.0, 1.0}, {2.03, 1.0, 1.0}};
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  wall.source = "wall.obj";
  const CollisionWorld world({0, 0, 10, 10}, {{"wall", wall}}, Footprint{});
  const ClearanceGrid grid(world, 0.25);
  for (int row = 4; row < 36; ++row) {
    const auto [column, r] = grid.cell({2.03, (row + 0.5) * 0.25});
    EXPECT_EQ(grid.clearance_m(column, r), 0.0) << "row " << row;
  }
  EXPECT_NEAR(grid.clearance_m(grid.cell({4.0, 5.0})[0], grid.cell({4.0, 5.0})[1]), 4.125 - 2.03, grid.error_bound_m());
}

TEST(ClearanceGrid, RefusesABadResolution) {
  const CollisionWorld world({0, 0, 10, 10}, {}, Footprint{});
  for (const double bad : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity(), 1e-6}) {
    EXPECT_THROW(ClearanceGrid(world, bad), Error) << bad;
  }
  // No obstacle: the boundary alone.
  const ClearanceGrid grid(world, 1.0);
  EXPECT_DOUBLE_EQ(grid.clearance_m(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(grid.clearance_m(4, 5), 4.5);
}

TEST(ClearanceGrid, TheWorldBuildsItsGridOnceAtTheDefaultResolution) {
  const CollisionWorld world({0, 0, 300, 100}, {}, Footprint{});
  const ClearanceGrid& grid = world.clearance_grid();
  EXPECT_EQ(&grid, &world.clearance_grid());
  EXPECT_DOUBLE_EQ(grid.resolution_m(), std::sqrt(300.0 * 100.0 / 1e5));
  EXPECT_NEAR(static_cast<double>(grid.columns()) * grid.rows(), 1e5, 1e3);
  EXPECT_DOUBLE_EQ(ClearanceGrid::default_resolution_m({0, 0, 5, 5}), 0.05);  // never finer than 5 cm
}

}  // namespace
}  // namespace faultnav
