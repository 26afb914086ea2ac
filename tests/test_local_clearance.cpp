// The clearance near one place (local_clearance.hpp) is the world's clearance, the same number,
// near the centre and far from it, in worlds small enough to scan and large enough for the tree.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/local_clearance.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"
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
        // With a cap: the clearance where it is below the cap, else the cap.
        const double cap_m = rnd.uniform(0.0, 1.5);
        ASSERT_EQ(local.clearance(pose, cap_m), std::min(world.clearance(pose), cap_m))
            << boxes << " boxes, cap " << cap_m << ", pose " << pose.x_m << " " << pose.y_m << " " << pose.theta_rad;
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

// The parts gathered come with the circles the world keeps: the same as computed from each polygon.
TEST(LocalClearance, GatheredPartsCarryTheirBoundingCircles) {
  test::Random rnd(12);
  const CollisionWorld world = random_world(rnd, 300);
  for (int n = 0; n < 50; ++n) {
    const Eigen::Vector2d centre(rnd.uniform(0, 30), rnd.uniform(0, 20));
    const double radius_m = rnd.uniform(0.5, 4.0);
    const auto parts = world.ground_parts_near(centre, radius_m);
    const auto polygons = world.ground_polygons_near(centre, radius_m);
    ASSERT_EQ(parts.size(), polygons.size());
    for (std::size_t i = 0; i < parts.size(); ++i) {
      ASSERT_EQ(parts[i].polygon.data(), polygons[i].data());
      const BoundingCircle circle = bounding_circle(parts[i].polygon);
      ASSERT_EQ(parts[i].circle.centre_m, circle.centre_m);
      ASSERT_EQ(parts[i].circle.radius_m, circle.radius_m);
    }
  }
}

// The gather (ground_parts_near) returns each part whose box overlaps the query's square once,
// and no other: small parts in many buckets, long walls across many, and a slab over most of the
// world (tested on every query), against every part's box.
TEST(LocalClearance, GathersExactlyThePartsWhoseBoxesOverlap) {
  test::Random rnd(13);
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < 3000; ++i) {
    obstacles.push_back({"grain" + std::to_string(i), BoxObstacle{rnd.uniform(0, 30), rnd.uniform(0, 20), 0.05, 0.05,
                                                                  rnd.uniform(-3, 3), 0.0, 1.0}});
  }
  obstacles.push_back({"wall", BoxObstacle{15.0, 3.0, 28.0, 0.2, 0.0, 0.0, 1.0}});
  obstacles.push_back({"slanted wall", BoxObstacle{15.0, 12.0, 20.0, 0.2, 0.6, 0.0, 1.0}});
  obstacles.push_back({"slab", BoxObstacle{15.0, 10.0, 25.0, 18.0, 0.0, 0.0, 1.0}});
  const CollisionWorld world(Bounds2{0, 0, 30, 20}, std::move(obstacles), Footprint{0.9, 0.5});
  const auto all = world.ground_polygons();
  ASSERT_GE(all.size(), 3003u);
  for (int n = 0; n < test::case_count(200); ++n) {
    const Eigen::Vector2d centre(rnd.uniform(-2, 32), rnd.uniform(-2, 22));
    const double radius_m = n % 10 == 0 ? 0.0 : rnd.uniform(0.0, 5.0);
    std::vector<const Eigen::Vector2d*> expected;
    for (const auto& polygon : all) {
      Eigen::Vector2d lo = polygon[0];
      Eigen::Vector2d hi = lo;
      for (const auto& v : polygon) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      if (((lo - centre).array() <= radius_m).all() && ((centre - hi).array() <= radius_m).all()) {
        expected.push_back(polygon.data());
      }
    }
    std::vector<const Eigen::Vector2d*> found;
    for (const GroundPart& part : world.ground_parts_near(centre, radius_m)) found.push_back(part.polygon.data());
    std::sort(expected.begin(), expected.end());
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected) << "centre (" << centre.transpose() << "), radius " << radius_m;
  }
}

// check_motion's conservative advancement as written with the world's own nearest query.
MotionCheck reference_motion_check(const CollisionWorld& world, const Pose2& a, const Pose2& b, double min_m) {
  const double sweep = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) +
                       world.footprint().circumradius_m() * std::abs(wrap_angle(b.theta_rad - a.theta_rad));
  MotionCheck result;
  for (double t = 0.0;;) {
    const NearestObstacle nearest = world.nearest(interpolate(a, b, t));
    if (nearest.in_collision || nearest.distance_m < min_m) return result;
    result.last_free_fraction = t;
    if (t >= 1.0 || sweep <= 0.0) break;
    t = std::min(1.0, t + 0.9 * nearest.distance_m / sweep);
  }
  return {true, 1.0};
}

// In a world of many parts check_motion asks the parts near the robot (gathered per window, or
// once for a turn): the verdict and the last free fraction are those of the world's own queries.
TEST(LocalClearance, MotionChecksKeepTheWorldsVerdicts) {
  test::Random rnd(23);
  std::vector<Obstacle> obstacles;  // small boxes, many: gaps about as wide as the robot
  for (int i = 0; i < 300; ++i) {
    obstacles.push_back({"box" + std::to_string(i), test::random_box(rnd, {2, 28, 2, 18, 0.1, 0.6, 0.1, 0.4, 3.2})});
  }
  const CollisionWorld world(Bounds2{0, 0, 30, 20}, std::move(obstacles), Footprint{0.9, 0.5});
  ASSERT_GE(world.ground_polygon_count(), kLocalClearanceParts);
  int free = 0;
  int blocked = 0;
  for (int c = 0; c < test::case_count(300); ++c) {
    const Pose2 a{rnd.uniform(0, 30), rnd.uniform(0, 20), rnd.uniform(-4, 4)};
    if (world.clearance(a) <= 0.0) continue;
    const bool turn = c % 2 == 0;  // a turn on the spot, or a drive of up to 3 m
    const Pose2 b =
        turn ? Pose2{a.x_m, a.y_m, a.theta_rad + rnd.uniform(-2, 2)}
             : Pose2{a.x_m + rnd.uniform(-3, 3), a.y_m + rnd.uniform(-3, 3), a.theta_rad + rnd.uniform(-0.5, 0.5)};
    const double min_m = rnd.uniform(0.0, 0.05);
    const MotionCheck expected = reference_motion_check(world, a, b, min_m);
    const MotionCheck got = check_motion(world, a, b, min_m);
    ASSERT_EQ(got.free, expected.free) << c;
    ASSERT_EQ(got.last_free_fraction, expected.last_free_fraction) << c;
    const LocalClearance local(world, {a.x_m, a.y_m}, 1.5 * world.footprint().circumradius_m());
    const MotionCheck through_local = check_motion(local, a, b, min_m);
    ASSERT_EQ(through_local.free, expected.free) << c;
    ASSERT_EQ(through_local.last_free_fraction, expected.last_free_fraction) << c;
    (expected.free ? free : blocked) += 1;
  }
  EXPECT_GT(free, 10);
  EXPECT_GT(blocked, 10);
}

}  // namespace
}  // namespace faultnav
