// The clearance near one place (local_clearance.hpp) is the world's clearance, the same number,
// near the centre and far from it, in worlds small enough to scan and large enough for the tree.

#include <gtest/gtest.h>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/local_clearance.hpp"
#include "planar_reference.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

CollisionWorld random_world(test::Random& rnd, int boxes) {
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < boxes; ++i) obstacles.push_back({"box" + std::to_string(i), test::random_box(rnd)});
  return CollisionWorld(Bounds2{0, 0, 30, 20}, std::move(obstacles), Footprint{0.9, 0.5});
}

TEST(LocalClearance, IsTheWorldsClearanceEverywhere) {
  test::Random rnd(17);
  for (const int boxes : {0, 3, 20, 200}) {  // 200 boxes: more parts than a scan, the tree gathers
    const CollisionWorld world = random_world(rnd, boxes);
    int near_cases = 0;
    for (int c = 0; c < test::case_count(40); ++c) {
      const Eigen::Vector2d centre(rnd.uniform(0, 30), rnd.uniform(0, 20));
      const double radius_m = rnd.uniform(0.0, 4.0);
      const LocalClearance local(world, centre, radius_m);
      if (boxes == 200) {
        EXPECT_LT(local.part_count(), world.ground_polygons().size());
      }
      for (int k = 0; k < 50; ++k) {
        // Half the poses within the radius, half anywhere (those may need the world itself).
        const bool near = k % 2 == 0;
        const Pose2 pose = near ? Pose2{centre.x() + rnd.uniform(-radius_m, radius_m),
                                        centre.y() + rnd.uniform(-radius_m, radius_m), rnd.uniform(-4, 4)}
                                : Pose2{rnd.uniform(-1, 31), rnd.uniform(-1, 21), rnd.uniform(-4, 4)};
        near_cases += near ? 1 : 0;
        ASSERT_EQ(local.clearance(pose), world.clearance(pose))
            << boxes << " boxes, centre (" << centre.transpose() << "), radius " << radius_m << ", pose " << pose.x_m
            << " " << pose.y_m << " " << pose.theta_rad;
      }
    }
    EXPECT_GT(near_cases, 0);
  }
}

TEST(LocalClearance, KeepsOnlyThePartsNearTheCentre) {
  std::vector<Obstacle> obstacles;
  obstacles.push_back({"near", BoxObstacle{5.0, 5.0, 1.0, 1.0, 0.0, 0.0, 1.0}});
  obstacles.push_back({"far", BoxObstacle{25.0, 15.0, 1.0, 1.0, 0.0, 0.0, 1.0}});
  const CollisionWorld world(Bounds2{0, 0, 30, 20}, std::move(obstacles), Footprint{0.9, 0.5});
  EXPECT_EQ(LocalClearance(world, {5.0, 7.0}, 2.0).part_count(), 1u);
  EXPECT_EQ(LocalClearance(world, {15.0, 10.0}, 1.0).part_count(), 0u);
  EXPECT_EQ(LocalClearance(world, {15.0, 10.0}, 20.0).part_count(), 2u);
  // Beside the far box with only the near one gathered: the world is asked, the answer is exact.
  const LocalClearance local(world, {5.0, 7.0}, 2.0);
  const Pose2 beside_far{25.0, 13.5, 0.0};
  EXPECT_EQ(local.clearance(beside_far), world.clearance(beside_far));
  EXPECT_NEAR(local.clearance(beside_far), 0.75, 1e-9);
}

}  // namespace
}  // namespace faultnav
