#include <gtest/gtest.h>

#include <numbers>
#include <thread>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/planar_distance.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"
#include "faultnav/robot/robot_parameters.hpp"
#include "faultnav/scene/scenario.hpp"
#include "planar_reference.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

test::Polygon polygon(const std::array<Eigen::Vector2d, 4>& c) {
  return {c.begin(), c.end()};
}

struct RandomBoxWorld {
  Bounds2 bounds{0, 0, 30, 20};
  std::vector<Obstacle> obstacles;
  std::vector<test::Polygon> polygons;
};

RandomBoxWorld make_world(test::Random& rnd, int count) {
  RandomBoxWorld w;
  for (int i = 0; i < count; ++i) {
    BoxObstacle b = test::random_box(rnd);
    b.z_min_m = rnd.uniform(-1, 1.5);
    b.height_m = rnd.uniform(0.05, 3);
    w.obstacles.push_back({"box" + std::to_string(i), b});
    // The default band (0.05 m, 0.6 m): a box blocks when it reaches into it, at any height.
    const HeightBand band;
    const bool in_band = b.z_min_m < band.max_obstacle_height_m && b.z_min_m + b.height_m > band.min_obstacle_height_m;
    w.polygons.push_back(in_band ? polygon(corners(b)) : test::Polygon{});  // empty: not an obstacle
  }
  return w;
}

TEST(CollisionWorld, AgreesWithAnalyticBoxWorlds) {
  test::Random rnd;
  const Footprint footprint{1.2, 0.7};
  int checked_distance = 0;
  int checked_collision = 0;
  const int worlds = 20;
  const int poses_per_world = test::case_count(10000) / worlds + 1;
  for (int wi = 0; wi < worlds; ++wi) {
    const auto w = make_world(rnd, rnd.integer(1, 12));
    const CollisionWorld world(w.bounds, w.obstacles, footprint);
    for (int k = 0; k < poses_per_world; ++k) {
      const Pose2 pose{rnd.uniform(-1, 31), rnd.uniform(-1, 21), rnd.uniform(-4, 4)};
      const auto robot = polygon(world.footprint_corners(pose));
      // Reference: nearest obstacle, overlap, and the boundary as an obstacle.
      bool overlaps = false;
      test::PlanarDistance best;
      int best_index = -1;
      double second = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < w.polygons.size(); ++i) {
        if (w.polygons[i].empty()) continue;
        if (test::overlap(robot, w.polygons[i])) {
          overlaps = true;
          continue;
        }
        const auto d = test::distance(robot, w.polygons[i]);
        if (d.distance < best.distance) {
          second = best.distance;
          best = d;
          best_index = static_cast<int>(i);
        } else {
          second = std::min(second, d.distance);
        }
      }
      bool inside = true;
      for (const auto& c : robot) inside = inside && w.bounds.contains(c.x(), c.y());
      ASSERT_EQ(world.inside_bounds(pose), inside);
      if (!overlaps && best.distance < 1e-6) continue;  // touching: either answer is right
      ASSERT_EQ(world.collides_with_obstacle(pose), overlaps) << "pose " << pose.x_m << "," << pose.y_m;
      ++checked_collision;
      if (overlaps) {
        EXPECT_TRUE(world.nearest_obstacle(pose).in_collision);
        continue;
      }
      const auto got = world.nearest_obstacle(pose);
      if (std::isinf(best.distance)) {  // every box out of the band
        ASSERT_TRUE(std::isinf(got.distance_m));
        continue;
      }
      ASSERT_NEAR(got.distance_m, best.distance, 1e-6);
      ++checked_distance;
      if (second - best.distance > 1e-6 && best.distance > 1e-3) {
        EXPECT_EQ(got.obstacle_index, best_index);
        const Eigen::Vector2d v = best.on_q - best.on_p;
        const double bearing = wrap_angle(std::atan2(v.y(), v.x()) - pose.theta_rad);
        EXPECT_NEAR(wrap_angle(got.bearing_rad - bearing), 0.0, 1e-4);
        EXPECT_NEAR((got.point_on_obstacle - got.point_on_robot).norm(), best.distance, 1e-6);
      }
      // nearest() adds the boundary.
      if (inside) {
        double boundary = std::numeric_limits<double>::infinity();
        for (const auto& c : robot) {
          boundary = std::min({boundary, c.x() - w.bounds.x_min_m, w.bounds.x_max_m - c.x(), c.y() - w.bounds.y_min_m,
                               w.bounds.y_max_m - c.y()});
        }
        const auto both = world.nearest(pose);
        EXPECT_NEAR(both.distance_m, std::min(boundary, best.distance), 1e-6);
        EXPECT_EQ(both.is_boundary(), boundary < best.distance);
      }
    }
  }
  EXPECT_GE(checked_collision, test::case_count(10000) * 9 / 10);
  EXPECT_GE(checked_distance, test::case_count(10000) / 4);
}

TEST(CollisionWorld, ConcurrentQueriesOnOneWorldAgreeWithSequentialOnes) {
  // OMPL's parallel planners share one validity checker, so one world answers many threads at
  // once: meshes (FCL's BVH contact test), the distance broadphase, and the lazily built grid.
  const Scenario scenario = load_scenario(test::source_path("maps/paper.yaml"));
  const CollisionWorld world = make_collision_world(scenario, load_robot_parameters(scenario.robot_file));
  test::Random rnd(3);
  std::vector<Pose2> poses;
  for (int n = 0; n < 3000; ++n) poses.push_back({rnd.uniform(-1, 46), rnd.uniform(-1, 46), rnd.uniform(-4, 4)});
  struct Answer {
    double distance_m = 0.0;
    double bearing_rad = 0.0;
    bool valid = false;
    double grid_bound_m = 0.0;
    bool operator==(const Answer&) const = default;
  };
  const auto answer = [&](const Pose2& pose) {
    const NearestObstacle nearest = world.nearest(pose);
    return Answer{nearest.distance_m, nearest.bearing_rad, world.is_valid(pose),
                  world.clearance_grid().footprint_clearance_lower_bound_m(pose)};
  };
  constexpr int kThreads = 4;
  std::vector<std::vector<Answer>> answers(kThreads);
  {
    std::vector<std::jthread> threads;
    for (int k = 0; k < kThreads; ++k) {
      threads.emplace_back([&, k] {
        for (std::size_t i = 0; i < poses.size(); ++i)
          answers[k].push_back(answer(poses[(i + 977 * k) % poses.size()]));
      });
    }
  }
  int valid = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Answer expected = answer(poses[i]);
    valid += expected.valid ? 1 : 0;
    for (int k = 0; k < kThreads; ++k) {
      ASSERT_EQ(answers[k][(i + poses.size() - (977 * k) % poses.size()) % poses.size()], expected) << "pose " << i;
    }
  }
  EXPECT_GT(valid, 1000);
  EXPECT_LT(valid, 2990);
}

TEST(CollisionWorld, BearingSignConvention) {
  // A wall straight to the robot's left (robot heading +x): bearing +90°.
  BoxObstacle wall;
  wall.center_x_m = 5;
  wall.center_y_m = 8;
  wall.length_m = 6;
  wall.width_m = 0.2;
  const CollisionWorld world({0, 0, 10, 10}, {{"wall", wall}}, {1.0, 0.6});
  const auto left = world.nearest_obstacle({5, 5, 0});
  EXPECT_NEAR(left.bearing_rad, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(left.distance_m, 8 - 0.1 - 5 - 0.3, 1e-9);
  // Turn the robot to face +y: the wall is straight ahead.
  EXPECT_NEAR(world.nearest_obstacle({5, 5, std::numbers::pi / 2}).bearing_rad, 0.0, 1e-9);
  // Facing −x: it is to the right.
  EXPECT_NEAR(world.nearest_obstacle({5, 5, std::numbers::pi}).bearing_rad, -std::numbers::pi / 2, 1e-9);
}

TEST(CollisionWorld, BoundaryCountsAsAnObstacle) {
  const CollisionWorld world({0, 0, 10, 10}, {}, {1.0, 0.6});
  const auto n = world.nearest({9, 5, 0});
  EXPECT_TRUE(n.is_boundary());
  EXPECT_NEAR(n.distance_m, 0.5, 1e-12);
  EXPECT_NEAR(n.bearing_rad, 0.0, 1e-12);
  EXPECT_FALSE(world.is_valid({9.6, 5, 0}));
  EXPECT_TRUE(world.nearest({9.6, 5, 0}).in_collision);
  EXPECT_TRUE(std::isinf(world.nearest_obstacle({5, 5, 0}).distance_m));
}

TEST(CollisionWorld, RejectsEmptyBounds) {
  EXPECT_THROW(CollisionWorld({0, 0, 0, 10}, {}, {1, 1}), Error);
  EXPECT_THROW(CollisionWorld({0, 0, 10, std::nan("")}, {}, {1, 1}), Error);
}

}  // namespace
}  // namespace faultnav

namespace faultnav {
namespace {

TEST(PlanarDistance, HandComputedCases) {
  // Unit square footprint at the origin; a vertical segment at x = 2 from y = −5 to 5: the
  // nearest points are the right edge (x = 0.5) and the segment, 1.5 apart.
  const PlanarRectangle r{{0, 0}, 0.0, 0.5, 0.5};
  const std::array<Eigen::Vector2d, 2> segment{Eigen::Vector2d(2, -5), Eigen::Vector2d(2, 5)};
  const auto d = rectangle_polygon_distance(r, segment);
  EXPECT_NEAR(d.distance_m, 1.5, 1e-15);
  EXPECT_NEAR(d.on_polygon.x(), 2.0, 1e-15);
  // A point diagonal from a corner: distance to the corner (0.5, 0.5).
  const std::array<Eigen::Vector2d, 1> point{Eigen::Vector2d(1.5, 1.5)};
  EXPECT_NEAR(rectangle_polygon_distance(r, point).distance_m, std::sqrt(2.0), 1e-15);
  // Rotated by 45°: the corner points at +x, reaching x = √0.5.
  const PlanarRectangle diamond{{0, 0}, M_PI / 4, 0.5, 0.5};
  EXPECT_NEAR(rectangle_polygon_distance(diamond, segment).distance_m, 2 - std::sqrt(0.5), 1e-12);
  // Overlap and touching count as overlap; a small gap does not.
  const std::array<Eigen::Vector2d, 3> triangle{Eigen::Vector2d(0.4, 0), Eigen::Vector2d(3, -1), Eigen::Vector2d(3, 1)};
  EXPECT_TRUE(rectangle_polygon_overlap(r, triangle));
  const std::array<Eigen::Vector2d, 2> touching{Eigen::Vector2d(0.5, -1), Eigen::Vector2d(0.5, 1)};
  EXPECT_TRUE(rectangle_polygon_overlap(r, touching));
  const std::array<Eigen::Vector2d, 2> near_miss{Eigen::Vector2d(0.5 + 1e-9, -1), Eigen::Vector2d(0.5 + 1e-9, 1)};
  EXPECT_FALSE(rectangle_polygon_overlap(r, near_miss));
}

PlanarRectangle rectangle_of(const BoxObstacle& box) {
  return {{box.center_x_m, box.center_y_m}, box.yaw_rad, 0.5 * box.length_m, 0.5 * box.width_m};
}

// A segment, a triangle or a box from a random box's corners; or a regular polygon of 5 to 40
// vertices (beyond the 16 the distance keeps on the stack, with edges far from the rectangle
// that it skips by their boxes).
test::Polygon random_convex_polygon(test::Random& rnd) {
  if (rnd.integer(0, 2) > 0) {
    const auto c = corners(test::random_box(rnd, {-3, 3, -3, 3, 0.01, 2, 0.01, 2, 4}));
    return test::Polygon(c.begin(), c.begin() + rnd.integer(2, 4));
  }
  const int count = rnd.integer(5, 40);
  const Eigen::Vector2d centre(rnd.uniform(-4, 4), rnd.uniform(-4, 4));
  const double radius_m = rnd.uniform(0.05, 2.0);
  const double phase = rnd.uniform(0, 6.28);
  test::Polygon polygon;
  for (int k = 0; k < count; ++k) {
    const double a = phase + 6.283185307179586 * k / count;
    polygon.push_back(centre + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return polygon;
}

TEST(PlanarDistance, TheOnePassSeparationAgreesWithTheReference) {
  test::Random rnd(5);
  int overlaps = 0;
  for (int n = 0; n < 3000; ++n) {
    const BoxObstacle footprint = test::random_box(rnd, {-2, 2, -2, 2, 0.2, 2, 0.2, 2, 4});
    const PlanarRectangle r = rectangle_of(footprint);
    const test::Polygon reference_polygon = random_convex_polygon(rnd);
    const span<const Eigen::Vector2d> polygon(reference_polygon.data(), reference_polygon.size());
    const auto fc = corners(footprint);
    const test::Polygon reference_rectangle(fc.begin(), fc.end());
    const PlanarSeparation one_pass = rectangle_polygon_separation(RectangleFrame(r), polygon);
    const bool reference_overlap = test::overlap(reference_rectangle, reference_polygon);
    const double reference_distance = test::distance(reference_rectangle, reference_polygon).distance;
    if (std::abs(reference_distance) < 1e-9) continue;  // touching: either answer is right
    ASSERT_EQ(one_pass.overlap, reference_overlap) << n;
    ASSERT_EQ(one_pass.overlap, rectangle_polygon_overlap(r, polygon)) << n;
    if (one_pass.overlap) {
      ++overlaps;
      continue;
    }
    ASSERT_NEAR(one_pass.distance.distance_m, reference_distance, 1e-9) << n;
    ASSERT_NEAR((one_pass.distance.on_polygon - one_pass.distance.on_rectangle).norm(), reference_distance, 1e-9) << n;
    ASSERT_EQ(one_pass.distance.distance_m, rectangle_polygon_distance(r, polygon).distance_m) << n;
  }
  EXPECT_GT(overlaps, 150);
  EXPECT_LT(overlaps, 2850);
}

// The skips of the nearest-obstacle query: a polygon called `beyond` a distance, or whose bounding
// circle is farther than it, is no nearer; one that is nearer is measured as without the bound.
TEST(PlanarDistance, ThePruningBoundsNeverSkipANearerPolygon) {
  test::Random rnd(6);
  int skipped = 0;
  int measured = 0;
  for (int n = 0; n < 4000; ++n) {
    const BoxObstacle footprint = test::random_box(rnd, {-2, 2, -2, 2, 0.2, 2, 0.2, 2, 4});
    const PlanarRectangle r = rectangle_of(footprint);
    const RectangleFrame frame(r);
    const auto c = corners(test::random_box(rnd, {-4, 4, -4, 4, 0.01, 2, 0.01, 2, 4}));
    const span<const Eigen::Vector2d> polygon(c.data(), static_cast<std::size_t>(rnd.integer(1, 4)));
    const PlanarSeparation exact = rectangle_polygon_separation(frame, polygon);
    const double distance_m = exact.overlap ? 0.0 : exact.distance.distance_m;
    const double bound_m = distance_m + rnd.uniform(-0.5, 0.5);  // near the distance, either side
    const PlanarSeparation bounded = rectangle_polygon_separation(frame, polygon, bound_m);
    if (bounded.beyond) {
      ++skipped;
      ASSERT_GE(distance_m, bound_m - 1e-12) << n;
    } else {
      ++measured;
      ASSERT_EQ(bounded.overlap, exact.overlap) << n;
      if (!exact.overlap) {
        ASSERT_EQ(bounded.distance.distance_m, distance_m) << n;
      }
    }
    if (is_farther_than(frame, bounding_circle(polygon), bound_m)) {
      ASSERT_GT(distance_m, bound_m) << n;
    }
  }
  EXPECT_GT(skipped, 500);
  EXPECT_GT(measured, 500);
}

}  // namespace
}  // namespace faultnav

namespace faultnav {
namespace {
TEST(CollisionWorld, NonFinitePosesAreNowhere) {
  const CollisionWorld world({0, 0, 10, 10}, {{"wall", BoxObstacle{5, 5, 1, 1, 0, 0, 1}}}, {1.2, 0.7});
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  for (const Pose2 p : {Pose2{nan, 1, 0}, Pose2{1, nan, 0}, Pose2{2, 2, nan}, Pose2{inf, 2, 0}}) {
    EXPECT_FALSE(world.is_valid(p));
    EXPECT_FALSE(world.inside_bounds(p));
    EXPECT_TRUE(world.collides_with_obstacle(p));
    EXPECT_TRUE(world.nearest(p).in_collision);
    EXPECT_TRUE(world.nearest_obstacle(p).in_collision);
    EXPECT_EQ(world.clearance(p), 0.0);
    EXPECT_FALSE(check_motion(world, {2, 2, 0}, p).free);
    EXPECT_FALSE(check_motion(world, p, {2, 2, 0}).free);
  }
  EXPECT_TRUE(check_motion(world, {2, 2, 0}, {2, 3, 0}).free);
}

// A motion along a wall's face, touching it or a hair off it, with no clearance asked for: the
// check ends (its steps do not shrink to nothing) and passes the hair's gap; one a hair into the
// wall is not free.
TEST(CollisionWorld, AMotionGrazingAWallEnds) {
  const CollisionWorld world({0, 0, 10, 10}, {{"wall", BoxObstacle{5.5, 5, 1, 1, 0, 0, 1}}}, {1.2, 0.7});
  const double touching_x = 5.0 - 0.6;  // the footprint's front on the wall's face at x = 5
  for (const double gap_m : {0.0, 1e-12, 1e-7}) {
    const MotionCheck grazing = check_motion(world, {touching_x - gap_m, 2, 0}, {touching_x - gap_m, 8, 0}, 0.0);
    EXPECT_GT(grazing.last_free_fraction, (4.5 - 0.35 - 2.0) / 6.0 - 1e-5) << "gap " << gap_m;
    if (gap_m > 0.0) {
      EXPECT_TRUE(grazing.free) << "gap " << gap_m;
    }
  }
  EXPECT_FALSE(check_motion(world, {touching_x + 1e-7, 2, 0}, {touching_x + 1e-7, 8, 0}, 0.0).free);
}
}  // namespace
}  // namespace faultnav
