#include <gtest/gtest.h>

#include <random>

#include "nearest_point_grid.hpp"

namespace faultnav {
namespace {

std::size_t linear_nearest(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& q) {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - q).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  return nearest;
}

// The route tree relies on the grid answering exactly as a scan would (ties to the lowest
// index): clustered points, repeated points, points and queries outside the bounds.
TEST(NearestPointGrid, AnswersAsALinearScanDoes) {
  const Bounds2 bounds{-5.0, 15.0, 0.0, 8.0};
  detail::NearestPointGrid grid(bounds, 16);
  std::vector<Eigen::Vector2d> points;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-6.0, 16.0), y(-1.0, 9.0), near(-0.05, 0.05);
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector2d p(x(rng), y(rng));
    if (i % 3 == 0 && !points.empty())
      p = points[static_cast<std::size_t>(i) % points.size()] + Eigen::Vector2d(near(rng), near(rng));
    if (i % 17 == 0 && !points.empty()) p = points[static_cast<std::size_t>(i) / 2];  // a tie
    points.push_back(p);
    grid.add(p);
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector2d q = k == 0 ? p : Eigen::Vector2d(x(rng), y(rng));
      ASSERT_EQ(grid.nearest(q), linear_nearest(points, q)) << "after " << points.size() << " points, query " << k;
    }
  }
  EXPECT_EQ(grid.size(), points.size());
  grid.clear();
  EXPECT_EQ(grid.size(), 0u);
}

}  // namespace
}  // namespace faultnav
