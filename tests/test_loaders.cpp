#include <gtest/gtest.h>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/scene/mesh_loader.hpp"
#include "faultnav/scene/occupancy_grid.hpp"
#include "faultnav/scene/scenario.hpp"
#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace faultnav {
namespace {

struct Extent {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
};

Extent extent(const TriangleMesh& m) {
  Extent e;
  for (const auto& v : m.vertices) {
    e.lo = e.lo.cwiseMin(v);
    e.hi = e.hi.cwiseMax(v);
  }
  return e;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MeshLoader, ObjAndPlyGiveTheSameBox) {
  for (const char* name : {"tests/data/box.obj", "tests/data/box.ply"}) {
    const auto mesh = load_mesh(test::source_path(name));
    EXPECT_EQ(mesh.triangles.size(), 12U) << name;
    const auto e = extent(mesh);
    EXPECT_TRUE(e.lo.isApprox(Eigen::Vector3d(0, 1.5, 0))) << name;
    EXPECT_TRUE(e.hi.isApprox(Eigen::Vector3d(2, 2.5, 0.5))) << name;
  }
}

TEST(MeshLoader, PlacementScalesRotatesAndMoves) {
  MeshPlacement p;
  p.scale = Eigen::Vector3d(2, 1, 1);
  p.yaw_rad = M_PI / 2;
  p.x_m = 10;
  const auto e = extent(load_mesh(test::source_path("tests/data/box.obj"), p));
  // x ∈ [0, 4] after scale, y ∈ [1.5, 2.5]; yaw 90°: (x, y) → (−y, x); then +10 in x.
  EXPECT_NEAR(e.lo.x(), 10 - 2.5, 1e-9);
  EXPECT_NEAR(e.hi.x(), 10 - 1.5, 1e-9);
  EXPECT_NEAR(e.lo.y(), 0, 1e-9);
  EXPECT_NEAR(e.hi.y(), 4, 1e-9);
}

TEST(MeshLoader, SketchUpColladaWithNestedNodesAndInches) {
  // A unit cube under two nested node transforms (translate 100 in x; scale 40 × 20 × 10 and
  // translate 50 in y), in inches with Z_UP. assimp applies the unit and turns Z_UP into
  // Y_UP (x, y, z) → (x, z, −y); by default faultnav takes that scene's x, y as the plane.
  const auto path = test::source_path("tests/data/nested_inches.dae");
  const double inch = 0.0254;
  const auto imported = extent(load_mesh(path));
  EXPECT_NEAR(imported.lo.x(), 80 * inch, 1e-6);   // assimp stores floats
  EXPECT_NEAR(imported.hi.x(), 120 * inch, 1e-6);  // assimp stores floats
  EXPECT_NEAR(imported.lo.y(), 0, 1e-6);           // assimp stores floats
  EXPECT_NEAR(imported.hi.y(), 10 * inch, 1e-6);   // assimp stores floats
  // up_axis: y restores the file's own Z_UP plan: x ∈ [80, 120], y ∈ [40, 60], z ∈ [0, 10] in.
  MeshPlacement up_y;
  up_y.up_axis = 'y';
  const auto plan = extent(load_mesh(path, up_y));
  EXPECT_NEAR(plan.lo.x(), 80 * inch, 1e-6);   // assimp stores floats
  EXPECT_NEAR(plan.hi.x(), 120 * inch, 1e-6);  // assimp stores floats
  EXPECT_NEAR(plan.lo.y(), 40 * inch, 1e-6);   // assimp stores floats
  EXPECT_NEAR(plan.hi.y(), 60 * inch, 1e-6);   // assimp stores floats
  EXPECT_NEAR(plan.lo.z(), 0, 1e-6);           // assimp stores floats
  EXPECT_NEAR(plan.hi.z(), 10 * inch, 1e-6);   // assimp stores floats
}

TEST(MeshLoader, BadMeshesNameTheFile) {
  for (const char* name :
       {"tests/data/empty.stl", "tests/data/garbage.stl", "tests/data/degenerate.stl", "tests/data/no_such_mesh.stl"}) {
    const auto path = test::source_path(name);
    const auto message = error_of([&] { (void)load_mesh(path); });
    EXPECT_NE(message.find(path), std::string::npos) << name << ": " << message;
  }
  MeshPlacement bad;
  bad.scale.x() = 0;
  EXPECT_NE(error_of([&] { (void)load_mesh(test::source_path("tests/data/box.obj"), bad); }).find("scale"),
            std::string::npos);
}

// Walls are triangle sets projected onto the plane, so a mesh need not be closed or
// manifold: three vertical fins sharing one edge (a non-manifold edge) are a valid wall.
TEST(MeshLoader, NonManifoldOpenMeshIsAValidWall) {
  const auto path = std::filesystem::temp_directory_path() / "faultnav_non_manifold.obj";
  std::ofstream(path) << "v 0 0 0\nv 0 0 1\nv 2 0 0\nv 0 2 0\nv -2 0 0\nf 1 2 3\nf 1 2 4\nf 1 2 5\n";
  auto mesh = load_mesh(path);
  std::filesystem::remove(path);
  EXPECT_EQ(mesh.triangles.size(), 3U);
  const CollisionWorld world(Bounds2{-10, -10, 10, 10}, {Obstacle{"fins", std::move(mesh)}}, Footprint{1.2, 0.7});
  EXPECT_FALSE(world.is_valid({0.5, 0.5, 0}));
  EXPECT_FALSE(world.is_valid({1.0, -0.2, 0}));  // across the x-axis fin
  // Read through the default band (0.05 m, 0.6 m): a fin spans 2 (1 − z) m at height z, so the
  // one toward +y reaches (0, 1.9). Footprint corner (4.4, 4.65) to that point:
  const auto n = world.nearest_obstacle({5, 5, 0});
  EXPECT_NEAR(n.distance_m, std::hypot(4.4, 4.65 - 1.9), 1e-9);
}

TEST(OccupancyGrid, PgmAndPngAgree) {
  for (const char* name : {"tests/data/grid_pgm.yaml", "tests/data/grid_png.yaml"}) {
    const auto map = load_occupancy_grid(test::source_path(name));
    EXPECT_EQ(map.width_cells, 40) << name;
    EXPECT_EQ(map.height_cells, 30) << name;
    EXPECT_EQ(map.occupied_cells, 30U + 20U) << name;  // the unknown cell (205) stays free
    EXPECT_EQ(map.obstacles.size(), 2U) << name;       // merged: one wall, one block
    EXPECT_NEAR(map.extent.x_min_m, -1.0, 1e-12);
    EXPECT_NEAR(map.extent.y_max_m, 2.0 + 30 * 0.25, 1e-12);
    // The wall is image row 10 from the top = grid row 19 from the bottom, columns 5–34.
    const CollisionWorld world(map.extent, map.obstacles, {0.3, 0.3});
    EXPECT_TRUE(world.collides_with_obstacle({-1 + 20 * 0.25, 2 + 19.5 * 0.25, 0}));
    EXPECT_FALSE(world.collides_with_obstacle({-1 + 20 * 0.25, 2 + 15 * 0.25, 0}));
    EXPECT_NEAR(world.nearest_obstacle({-1 + 20 * 0.25, 2 + 15 * 0.25, 0}).distance_m, 4 * 0.25 - 0.15, 1e-9);
  }
}

TEST(OccupancyGrid, BadMapsNameFileAndField) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_grid_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& text) {
    std::ofstream(dir / "map.yaml") << text;
    return error_of([&] { (void)load_occupancy_grid(dir / "map.yaml"); });
  };
  EXPECT_NE(write("image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n").find("'image'"), std::string::npos);
  EXPECT_NE(write("image: x.pgm\nresolution: -1\norigin: [0, 0, 0]\n").find("'resolution'"), std::string::npos);
  EXPECT_NE(write("image: x.pgm\nresolution: 0.1\norigin: [0, 0]\n").find("'origin'"), std::string::npos);
  EXPECT_NE(write("image: [\n").find("malformed YAML"), std::string::npos);
  std::ofstream(dir / "bad.pgm") << "P5\n10 10\n255\nshort";
  EXPECT_NE(write("image: bad.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n").find("ends early"), std::string::npos);
}

TEST(Scenario, PaperMapLoadsAndIsValid) {
  const auto s = load_scenario(test::source_path("maps/paper.yaml"));
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.obstacles.size(), 4U);
  ASSERT_EQ(s.missions.size(), 1U);
  EXPECT_DOUBLE_EQ(s.missions[0].start.x_m, 10);
  EXPECT_DOUBLE_EQ(s.missions[0].goal.y(), 35);
  const auto robot = load_robot_parameters(s.robot_file);
  const auto world = make_collision_world(s, robot);
  EXPECT_NO_THROW(validate_missions(s, world));
  EXPECT_EQ(world.triangle_count(), 48U);
  // The straight line from start to goal is blocked by a wall.
  bool blocked = false;
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 100.0;
    blocked = blocked || !world.is_valid({10 + 25 * t, 10 + 25 * t, M_PI / 4});
  }
  EXPECT_TRUE(blocked);
}

TEST(Scenario, OverridesAreCheckedBeforeTheyAreUsed) {
  const std::string paper = test::source_path("maps/paper.yaml");
  const auto refused = [&](const ScenarioOverrides& o) {
    std::string scenario_error = error_of([&] { (void)load_scenario(paper, o); });
    EXPECT_EQ(scenario_error, error_of([&] { (void)load_scene(paper, o); }));
    return scenario_error;
  };
  ScenarioOverrides o;
  o.start = Pose2{std::nan(""), 10.0, 0.0};
  EXPECT_NE(refused(o).find("start"), std::string::npos);
  o = {};
  o.goal = Eigen::Vector2d(35.0, INFINITY);
  EXPECT_NE(refused(o).find("goal must be finite"), std::string::npos);
  o = {};
  o.bounds = Bounds2{10, 10, 5, 50};
  EXPECT_NE(refused(o).find("bounds need finite x_min < x_max"), std::string::npos);
  o.bounds = Bounds2{0, 0, 45, std::nan("")};
  EXPECT_NE(refused(o).find("bounds"), std::string::npos);
  o = {};
  o.min_obstacle_height_m = -0.1;
  EXPECT_NE(refused(o).find("min_obstacle_height"), std::string::npos);
  o = {};
  o.max_obstacle_height_m = 0.0;
  EXPECT_NE(refused(o).find("max_obstacle_height"), std::string::npos);
  o = {};
  o.sdf.model_paths = {"/nonexistent/models"};
  EXPECT_NE(refused(o).find("model path '/nonexistent/models' is not a directory"), std::string::npos);
  o = {};
  o.bounds = Bounds2{0, 0, 45, 45};
  o.max_obstacle_height_m = 1.0;
  EXPECT_NO_THROW((void)load_scene(paper, o));
}

TEST(Scenario, MissionChecksCanBeLeftToTheCaller) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_scene_unchecked";
  std::filesystem::create_directories(dir);
  const auto path = dir / "scene.yaml";
  std::ofstream(path) << "bounds: [0, 0, 20, 20]\nstart: [5, 5, 0]\ngoal: [15, 15]\n"
                         "missions:\n  - {name: bad, start: [5, 5, 0], goal: [10, 10]}\n"
                         "obstacles:\n  - box: {center: [10, 10], size: [2, 2]}\n";
  EXPECT_NE(error_of([&] { (void)load_scenario(path); }).find("field 'missions[0].goal'"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)load_scene(path); }).find("field 'missions[0].goal'"), std::string::npos);
  ScenarioOverrides unchecked;
  unchecked.validate_missions = false;
  const Scenario s = load_scenario(path, unchecked);
  ASSERT_EQ(s.missions.size(), 2U);
  EXPECT_EQ(s.missions[1].field("goal"), "missions[0].goal");
  EXPECT_EQ(s.missions[0].field("goal"), "goal");
  const Scene scene = load_scene(path, unchecked);
  // No robot: in the file: the shipped default.
  EXPECT_EQ(scene.robot.footprint_length_m, load_robot_parameters().footprint_length_m);
  EXPECT_EQ(scene.robot.mass_kg, load_robot_parameters().mass_kg);
  EXPECT_FALSE(scene.world.fits_at_some_heading(s.missions[1].goal));
  EXPECT_TRUE(scene.world.fits_at_some_heading(s.missions[0].goal));
  EXPECT_THROW(validate_missions(scene.scenario, scene.world), Error);
}

TEST(Scenario, BareMeshWithStartAndGoal) {
  ScenarioOverrides o;
  o.start = Pose2{-0.5, 2, 0};
  o.goal = Eigen::Vector2d(2.5, 2);
  o.validate_missions = false;  // the 1.2 m default robot does not fit at -0.5 m: bounds are the point here
  const auto s = load_scenario(test::source_path("tests/data/box.obj"), o);
  EXPECT_NEAR(s.bounds.x_min_m, -1.0, 1e-12);  // mesh extent + 1 m
  EXPECT_NEAR(s.bounds.y_max_m, 3.5, 1e-12);
  ASSERT_EQ(s.missions.size(), 1U);
}

TEST(Scenario, BadScenesNameFileAndField) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_scene_test";
  std::filesystem::create_directories(dir);
  const auto scene_error = [&](const std::string& text) {
    const auto path = dir / "scene.yaml";
    std::ofstream(path) << text;
    return error_of([&] { (void)load_scenario(path); });  // load_scenario checks the missions itself
  };
  const std::string base = "bounds: [0, 0, 20, 20]\n";
  EXPECT_NE(
      scene_error(base + "start: [5, 5, 0]\ngoal: [15, 15]\nobstacles:\n  - box: {center: [5, 5], size: [2, 2]}\n")
          .find("'start'"),
      std::string::npos);
  EXPECT_NE(scene_error(base + "start: [5, 5, 0]\ngoal: [25, 15]\n").find("'goal'"), std::string::npos);
  EXPECT_NE(scene_error(base + "start: [0.1, 5, 0]\ngoal: [15, 15]\n").find("outside the bounds"), std::string::npos);
  EXPECT_NE(
      scene_error(base + "start: [5, 5, 0]\ngoal: [15, 15]\nobstacles:\n  - box: {center: [15, 15], size: [3, 3]}\n")
          .find("'goal'"),
      std::string::npos);
  EXPECT_NE(scene_error(base + "start: [5, .nan, 0]\ngoal: [15, 15]\n").find("'start[1]'"), std::string::npos);
  EXPECT_NE(scene_error(base + "start: [5, 5]\ngoal: [15, 15]\nfaults: \"15\"\n").find("wheel 5"), std::string::npos);
  EXPECT_NE(scene_error(base + "stat: [5, 5]\n").find("'stat'"), std::string::npos);
  EXPECT_NE(scene_error(base + "obstacles:\n  - mesh: nothere.stl\n").find("nothere.stl"), std::string::npos);
  EXPECT_NE(scene_error(base + "obstacles:\n  - box: {center: [1, 1], size: [0, 1]}\n").find("obstacles[0].box.size"),
            std::string::npos);
  EXPECT_NE(scene_error("bounds: [0, 0, -1, 5]\n").find("'bounds'"), std::string::npos);
  EXPECT_NE(scene_error("bounds: [0, 0, 10, 10]\nstart: [1, 1\n").find("malformed YAML"), std::string::npos);
  EXPECT_NE(scene_error(base + "start: [5, 5, 0]\ngoal: [15, 15]\nmissions:\n  - {start: [30, 5], goal: [1, 1]}\n")
                .find("missions[0].start"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)load_scenario(dir / "none.yaml"); }).find("not found"), std::string::npos);
}

TEST(FuzzRegressions, FuzzerInputsGiveClearErrors) {
  // From fuzz/fuzz_scene: a mapping key that is itself a list (yaml-cpp throws on it).
  const auto scene = test::source_path("tests/data/fuzz_scene_crash_1.yaml");
  EXPECT_NE(error_of([&] { (void)load_scenario(scene); }).find(scene), std::string::npos);
  // From fuzz/fuzz_scene: a fault_schedule entry without wheels (the list form of faults must
  // not ask an undefined node for its type).
  const auto schedule = test::source_path("tests/data/fuzz_scene_crash_2.yaml");
  EXPECT_NE(error_of([&] { (void)load_scenario(schedule); }).find("'fault_schedule[0].wheels' is missing"),
            std::string::npos)
      << error_of([&] { (void)load_scenario(schedule); });
  // From fuzz/fuzz_scene: a fault_schedule entry that is a scalar (yaml-cpp throws BadSubscript
  // on scalar["time_s"]; missions are read the same way).
  const auto scalar_entry = test::source_path("tests/data/fuzz_scene_crash_3.yaml");
  EXPECT_NE(error_of([&] { (void)load_scenario(scalar_entry); }).find(scalar_entry), std::string::npos);
  // From fuzz/fuzz_ros_map: an image name the file system rejects (is_regular_file throws on it).
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_fuzz_regression";
  std::filesystem::create_directories(dir);
  std::ifstream in(test::source_path("tests/data/fuzz_ros_map_crash_1"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "map.yaml", std::ios::binary) << bytes.substr(0, bytes.find('\0'));
  EXPECT_NO_FATAL_FAILURE({
    try {
      (void)load_occupancy_grid(dir / "map.yaml");
    } catch (const Error&) {
    }
  });
  // Key types in the other YAML readers.
  EXPECT_THROW((void)parse_robot_parameters("[a, b]: 1\n", "robot.yaml"), Error);
}

}  // namespace
}  // namespace faultnav
