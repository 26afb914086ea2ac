// Gazebo SDF worlds: collisions only, every pose resolved through the pose graph, includes
// through model paths, and the errors a user meets.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/scene/scenario.hpp"
#include "faultnav/scene/sdf_world.hpp"
#include "sdf_test_support.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

using test::sdf_data;

SdfOptions with_models() {
  SdfOptions o;
  o.model_paths = {sdf_data("models")};
  return o;
}

const Obstacle& named(const SdfWorld& w, const std::string& name) {
  for (const auto& o : w.obstacles) {
    if (o.name == name) return o;
  }
  throw Error("no obstacle " + name);
}

Eigen::Vector2d extent_centre(const Obstacle& o) {
  const Bounds2 e = planar_extent(o);
  return {0.5 * (e.x_min_m + e.x_max_m), 0.5 * (e.y_min_m + e.y_max_m)};
}

// walls at (1, 2, yaw 0.5); its link 0.5 m along the model's x; points in the model frame.
Eigen::Vector2d in_walls(const Eigen::Vector2d& model_point) {
  return Eigen::Vector2d(1, 2) + Eigen::Rotation2Dd(0.5) * model_point;
}

TEST(SdfWorld, CollisionsOnlyWithEveryPoseResolved) {
  const SdfWorld w = load_sdf_world(sdf_data("house.world"), with_models());
  EXPECT_EQ(w.obstacles.size(), 5U);  // the visual and the ground plane are not obstacles
  EXPECT_EQ(w.report.dropped_planes, 1U);
  // wall_a: model ∘ link (0.5, 0) ∘ collision (0, 0, 1); a 4 × 0.2 box turned with the model.
  const Obstacle& wall = named(w, "walls::link::wall_a");
  const Eigen::Vector2d centre = in_walls({0.5, 0.0});
  BoxObstacle reference{centre.x(), centre.y(), 4.0, 0.2, 0.5, 0.0, 2.0};
  const Bounds2 got = planar_extent(wall);
  const Bounds2 want = planar_extent(Obstacle{"ref", reference});
  EXPECT_NEAR(got.x_min_m, want.x_min_m, 1e-9);
  EXPECT_NEAR(got.x_max_m, want.x_max_m, 1e-9);
  EXPECT_NEAR(got.y_min_m, want.y_min_m, 1e-9);
  EXPECT_NEAR(got.y_max_m, want.y_max_m, 1e-9);
  const auto& mesh = std::get<TriangleMesh>(wall.shape);
  for (const auto& v : mesh.vertices) EXPECT_TRUE(std::abs(v.z()) < 1e-9 || std::abs(v.z() - 2.0) < 1e-9);
  // The nested post: walls ∘ nested (0, −3, yaw π/2) ∘ collision (1, 0): (0, −2) in walls' frame.
  const Eigen::Vector2d post = extent_centre(named(w, "walls::nested::post::c"));
  EXPECT_NEAR((post - in_walls({0.0, -2.0})).norm(), 0.0, 1e-9);
  // The included crate at (−3, −3) and its mesh handle, scaled by 0.5, 2 m along x.
  EXPECT_NEAR((extent_centre(named(w, "crate1::link::body")) - Eigen::Vector2d(-3, -3)).norm(), 0.0, 1e-9);
  const Bounds2 handle = planar_extent(named(w, "crate1::link::handle"));
  EXPECT_NEAR(handle.x_min_m, -1.0, 1e-9);
  EXPECT_NEAR(handle.x_max_m, 0.0, 1e-9);
  EXPECT_NEAR(handle.y_min_m, -2.25, 1e-9);
  EXPECT_NEAR(handle.y_max_m, -1.75, 1e-9);
}

TEST(SdfWorld, CylinderStandInContainsTheCylinder) {
  const SdfWorld w = load_sdf_world(sdf_data("house.world"), with_models());
  const CollisionWorld world(Bounds2{-10, -10, 10, 10}, {named(w, "walls::nested::post::c")}, Footprint{0.2, 0.2});
  const Eigen::Vector2d centre = in_walls({0.0, -2.0});
  test::Random rnd(5);
  for (int k = 0; k < 500; ++k) {
    const double a = rnd.uniform(-4, 4);
    const double gap = rnd.uniform(0.01, 2.0);
    // A small square whose nearest point to the centre is at radius 0.3 + gap: never closer to
    // the stand-in than gap − 0.3 (1/cos(π/64) − 1), never farther than gap.
    const double r = 0.3 + gap + 0.1;
    const Pose2 pose{centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), a};
    const double d = world.nearest_obstacle(pose).distance_m;
    EXPECT_LE(d, gap + 1e-9);
    EXPECT_GE(d, gap - 0.3 * (1 / std::cos(std::numbers::pi / 64) - 1) - 0.1 * (std::sqrt(2.0) - 1) - 1e-9);
  }
}

TEST(SdfWorld, DoorUnderTheLintelIsOpenUnlessTheBandReachesIt) {
  ScenarioOverrides overrides;
  overrides.sdf = with_models();
  Scenario s = load_scenario(sdf_data("house.world"), overrides);
  const RobotParameters robot;
  const Eigen::Vector2d under = in_walls({0.5, 3.0});
  const Pose2 pose{under.x(), under.y(), 0.5};
  EXPECT_TRUE(make_collision_world(s, robot).is_valid(pose));
  s.max_obstacle_height_m = 1.9;
  EXPECT_FALSE(make_collision_world(s, robot).is_valid(pose));
}

TEST(SdfWorld, ExcludedModelsAreLeftOut) {
  SdfOptions o = with_models();
  o.exclude_models = {"walls"};
  const SdfWorld w = load_sdf_world(sdf_data("house.world"), o);
  ASSERT_EQ(w.obstacles.size(), 2U);
  for (const auto& obstacle : w.obstacles) EXPECT_EQ(obstacle.name.rfind("crate1::", 0), 0U);
}

TEST(SdfWorld, BadWorldsAreRefusedNamingFileAndElement) {
  const std::string missing = test::sdf_error_of(sdf_data("missing_include.world"));
  EXPECT_NE(missing.find("missing_include.world"), std::string::npos) << missing;
  EXPECT_NE(missing.find("model://no_such_model"), std::string::npos) << missing;
  SdfOptions skip;
  skip.skip_missing_models = true;
  const SdfWorld partial = load_sdf_world(sdf_data("missing_include.world"), skip);
  EXPECT_EQ(partial.obstacles.size(), 1U);
  ASSERT_EQ(partial.report.warnings.size(), 1U);
  EXPECT_NE(partial.report.warnings[0].message.find("no_such_model"), std::string::npos);
  const std::string heightmap = test::sdf_error_of(sdf_data("heightmap.world"));
  EXPECT_NE(heightmap.find("heightmap"), std::string::npos) << heightmap;
  EXPECT_NE(heightmap.find("terrain::link::c"), std::string::npos) << heightmap;
  EXPECT_NE(test::sdf_error_of(sdf_data("malformed.world")).find("malformed.world"), std::string::npos);
  // Without the model path the include does not resolve.
  EXPECT_NE(test::sdf_error_of(sdf_data("house.world")).find("model://crate"), std::string::npos);
}

}  // namespace
}  // namespace faultnav
