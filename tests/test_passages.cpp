// Passages: a guide route that passes a door off its middle still finds the line through the
// door's middle, with the clearance the footprint keeps there.

#include <gtest/gtest.h>

#include "passages.hpp"
#include "route_test_support.hpp"

namespace faultnav {
namespace {

// A 0.4 m wall at x = 5 with a 1.5 m door centred on y = 4; the omniRob drives along body x
// through it, keeping (1.5 − 0.7) / 2 = 0.4 m a side.
test::BoxWorld door_world() {
  return {Bounds2{0.0, 0.0, 10.0, 8.0}, {{4.8, 0.0, 5.2, 3.25}, {4.8, 4.75, 5.2, 8.0}}, Footprint{1.2, 0.7}};
}

TEST(Passages, FindTheLineThroughADoorOffTheGuideRoute) {
  const test::BoxWorld w = door_world();
  const CollisionWorld world = w.world();
  const std::vector<Pose2> guide{{2.0, 4.3, 0.0}, {8.0, 4.3, 0.0}};  // 0.3 m off the door's middle
  const detail::Passages p = detail::find_passages(world, test::drive_along_x(), guide, 0.2, {});
  EXPECT_NEAR(p.bottleneck_m, 0.4, 0.02);
  EXPECT_NEAR(p.bottleneck_point.y(), 4.0, 0.03);
  EXPECT_NEAR(p.bottleneck_point.x(), 5.0, 1.5);  // the first probe of least clearance, near the wall
  ASSERT_FALSE(p.seeds.empty());
  // The samples lie on the door's line, before, in and after it.
  double least_x = 10.0, most_x = 0.0;
  for (const Eigen::Vector2d& s : p.seeds) {
    EXPECT_NEAR(s.y(), 4.0, 0.1) << s.transpose();
    least_x = std::min(least_x, s.x());
    most_x = std::max(most_x, s.x());
  }
  EXPECT_LT(least_x, 4.0);
  EXPECT_GT(most_x, 6.0);
}

// A margin beyond what the door leaves: the bottleneck says so, and no samples are offered.
TEST(Passages, ADoorTighterThanTheMarginIsTheBottleneck) {
  const CollisionWorld world = door_world().world();
  const std::vector<Pose2> guide{{2.0, 4.0, 0.0}, {8.0, 4.0, 0.0}};
  const detail::Passages p = detail::find_passages(world, test::drive_along_x(), guide, 0.5, {});
  EXPECT_LT(p.bottleneck_m, 0.5);
  EXPECT_TRUE(p.seeds.empty());
}

// Open ground (every spot keeps the margin plus the room): no passages at all.
TEST(Passages, OpenGroundHasNone) {
  const test::BoxWorld w{Bounds2{0.0, 0.0, 10.0, 8.0}, {}, Footprint{1.2, 0.7}};
  const CollisionWorld world = w.world();
  const detail::Passages p = detail::find_passages(world, test::drive_along_x(), {{3.0, 4.0, 0.0}, {7.0, 4.0, 0.0}},
                                                   0.3, {});
  EXPECT_TRUE(p.seeds.empty());
  EXPECT_TRUE(std::isinf(p.bottleneck_m));
}

}  // namespace
}  // namespace faultnav
