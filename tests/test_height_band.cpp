// The height-band slicer against analytic references: what a ground robot meets of 3-D solids.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/height_band.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/scene/scenario.hpp"
#include "planar_reference.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

const Footprint kFootprint{1.2, 0.7};
const Bounds2 kBounds{-10, -10, 10, 10};

// A closed box mesh (12 triangles) with corners lo..hi, turned by `rotation` about `pivot`.
TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                      const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
                      const Eigen::Vector3d& pivot = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    m.vertices.push_back(pivot + rotation * (c - pivot));
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  m.source = "box";
  return m;
}

// A closed prism over a regular n-gon of radius r, from z0 to z1.
TriangleMesh cylinder_mesh(double r, double z0, double z1, int n, test::Polygon& outline) {
  TriangleMesh m;
  outline.clear();
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    outline.emplace_back(r * std::cos(a), r * std::sin(a));
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z0);
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z1);
  }
  m.vertices.emplace_back(0, 0, z0);
  m.vertices.emplace_back(0, 0, z1);
  const int bottom = 2 * n;
  const int top = 2 * n + 1;
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k;
    const int b = 2 * ((k + 1) % n);
    m.triangles.push_back({a, b, a + 1});
    m.triangles.push_back({b, b + 1, a + 1});
    m.triangles.push_back({bottom, b, a});
    m.triangles.push_back({top, a + 1, b + 1});
  }
  m.source = "cylinder";
  return m;
}

test::Polygon rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// Compares the world with reference polygons (the exact projection of what lies in the band)
// at random poses: overlap, and distance to 1e-9 m.
void expect_matches(const CollisionWorld& world, const std::vector<test::Polygon>& reference,
                    const Bounds2& sampled = {-8, -8, 8, 8}, int poses = 3000) {
  test::Random rnd(7);
  int compared = 0;
  for (int k = 0; k < poses; ++k) {
    const Pose2 pose{rnd.uniform(sampled.x_min_m, sampled.x_max_m), rnd.uniform(sampled.y_min_m, sampled.y_max_m),
                     rnd.uniform(-4, 4)};
    const auto corners = world.footprint_corners(pose);
    const test::Polygon robot(corners.begin(), corners.end());
    bool overlaps = false;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& poly : reference) {
      if (test::overlap(robot, poly))
        overlaps = true;
      else
        best = std::min(best, test::distance(robot, poly).distance);
    }
    if (!overlaps && best < 1e-7) continue;  // touching: either answer is right
    ASSERT_EQ(world.collides_with_obstacle(pose), overlaps) << pose.x_m << ", " << pose.y_m << ", " << pose.theta_rad;
    const auto nearest = world.nearest_obstacle(pose);
    ASSERT_EQ(nearest.in_collision, overlaps);
    if (!overlaps) {
      if (std::isinf(best)) {
        ASSERT_TRUE(std::isinf(nearest.distance_m));
      } else {
        ASSERT_NEAR(nearest.distance_m, best, 1e-9) << pose.x_m << ", " << pose.y_m << ", " << pose.theta_rad;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, poses / 4);
}

CollisionWorld world_of(std::vector<Obstacle> obstacles, HeightBand band = {}) {
  return CollisionWorld(kBounds, std::move(obstacles), kFootprint, band);
}

TEST(HeightBand, WallCrossingTheBandBlocksWithItsOutline) {
  const auto world = world_of({{"wall", box_mesh({-3, 1, 0}, {4, 1.3, 1.0})}});
  EXPECT_EQ(world.band_counts()[0], (BandCounts{8, 2, 2}));
  expect_matches(world, {rectangle(-3, 1, 4, 1.3)});
}

TEST(HeightBand, FootprintInsideAThickColumnIsInCollision) {
  // The column spans the whole band: only its vertical sides reach into it, and its filled
  // cross-section makes a footprint well inside it a collision.
  const auto world = world_of({{"column", box_mesh({-3, -3, -1}, {3, 3, 2})}});
  EXPECT_TRUE(world.collides_with_obstacle({0, 0, 0.3}));
  EXPECT_TRUE(world.nearest({0, 0, 0.3}).in_collision);
  EXPECT_FALSE(world.is_valid({0, 0, 0.3}));
  expect_matches(world, {rectangle(-3, -3, 3, 3)});
}

// Two closed boxes that overlap, in one mesh (a building's walls meeting at a corner): each
// shell is filled on its own, so the overlap is filled too (one even-odd fill over both would
// cancel it).
TEST(HeightBand, OverlappingShellsInOneMeshAreUnioned) {
  TriangleMesh walls = box_mesh({-4, -1, 0}, {4, 1, 2});
  const TriangleMesh other = box_mesh({-1, -4, 0}, {1, 4, 2});
  const int base = static_cast<int>(walls.vertices.size());
  walls.vertices.insert(walls.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) walls.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const auto world = world_of({{"cross", walls}}, {0.05, 0.6});
  EXPECT_TRUE(world.collides_with_obstacle({0, 0, 0.0}));  // well inside the overlap
  expect_matches(world, {rectangle(-4, -1, 4, 1), rectangle(-1, -4, 1, 4)});
}

TEST(HeightBand, CylinderIsItsPolygonalCrossSection) {
  test::Polygon outline;
  const auto world = world_of({{"cylinder", cylinder_mesh(2.5, -0.5, 3.0, 48, outline)}});
  EXPECT_TRUE(world.collides_with_obstacle({0.2, -0.1, 1.0}));
  expect_matches(world, {outline});
}

TEST(HeightBand, FloorAndBeamAreNotObstacles) {
  // The new-user world: one mesh with an open floor quad and a wall, a floor slab, and a
  // beam 2 m up. (A mesh that is flat as a whole is a planar drawing and blocks: see below.)
  TriangleMesh room = box_mesh({2, -6, 0}, {2.2, 6, 2.5});
  const int base = static_cast<int>(room.vertices.size());
  for (const auto& v : {Eigen::Vector3d(-9, -9, 0.02), {9, -9, 0.02}, {9, 9, 0.02}, {-9, 9, 0.02}}) {
    room.vertices.push_back(v);
  }
  room.triangles.push_back({base, base + 1, base + 2});
  room.triangles.push_back({base, base + 2, base + 3});
  const auto world = world_of({{"slab", box_mesh({-9, -9, -0.2}, {9, 9, 0.0})},
                               {"room", room},
                               {"beam", box_mesh({-9, -0.2, 2.0}, {9, 0.2, 2.3})}});
  EXPECT_EQ(world.band_counts()[0].dropped_ground, 12U);
  EXPECT_EQ(world.band_counts()[1], (BandCounts{8, 4, 2}));  // the quad and the wall's bottom are ground
  EXPECT_EQ(world.band_counts()[2].dropped_overhead, 12U);
  EXPECT_TRUE(world.is_valid({-4, 0, 0}));  // under the beam, on the floor
  expect_matches(world, {rectangle(2, -6, 2.2, 6)});
  // Raise the band's top into the beam and it blocks.
  const auto tall = world_of({{"beam", box_mesh({-9, -0.2, 2.0}, {9, 0.2, 2.3})}}, {0.05, 2.1});
  EXPECT_FALSE(tall.is_valid({-4, 0, 0}));
}

TEST(HeightBand, ShortRobotPassesUnderATableATallOneDoesNot) {
  std::vector<Obstacle> table{{"top", box_mesh({-1, -1, 0.7}, {1, 1, 0.75})}};
  std::vector<test::Polygon> legs;
  for (const double x : {-1.0, 0.95}) {
    for (const double y : {-1.0, 0.95}) {
      table.push_back({"leg", box_mesh({x, y, 0}, {x + 0.05, y + 0.05, 0.7})});
      legs.push_back(rectangle(x, y, x + 0.05, y + 0.05));
    }
  }
  const auto short_robot = world_of(table, {0.05, 0.6});
  EXPECT_TRUE(short_robot.is_valid({0, 0, 0}));
  expect_matches(short_robot, legs);
  const auto tall_robot = world_of(table, {0.05, 0.9});
  EXPECT_FALSE(tall_robot.is_valid({0, 0, 0}));
}

// A box turned 30° about x crosses both band edges with sloped faces: its shadow within the band
// is x in [x0, x1] times the y-range of (turned square ∩ slab) in the y–z plane, computed here
// from the square's vertices and its edges' crossings of the two planes.
TEST(HeightBand, TiltedBoxCrossingTheBandEdges) {
  const double angle = std::numbers::pi / 6;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d pivot(0, 0, 0.3);
  const auto mesh = box_mesh({-2, -0.5, -0.2}, {3, 0.5, 0.8}, turn, pivot);
  const HeightBand band{0.05, 0.6};
  std::vector<Eigen::Vector2d> square;  // (y, z), in order around the square
  for (const auto& [y, z] : {std::pair{-0.5, -0.2}, {0.5, -0.2}, {0.5, 0.8}, {-0.5, 0.8}}) {
    const Eigen::Vector3d p = pivot + turn * (Eigen::Vector3d(0, y, z) - pivot);
    square.emplace_back(p.y(), p.z());
  }
  double y_lo = std::numeric_limits<double>::infinity();
  double y_hi = -y_lo;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = square[i];
    const Eigen::Vector2d b = square[(i + 1) % 4];
    if (a.y() >= band.min_obstacle_height_m && a.y() <= band.max_obstacle_height_m) {
      y_lo = std::min(y_lo, a.x());
      y_hi = std::max(y_hi, a.x());
    }
    for (const double plane : {band.min_obstacle_height_m, band.max_obstacle_height_m}) {
      if ((a.y() - plane) * (b.y() - plane) < 0) {
        const double y = a.x() + (plane - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        y_lo = std::min(y_lo, y);
        y_hi = std::max(y_hi, y);
      }
    }
  }
  const auto world = world_of({{"tilted", mesh}}, band);
  expect_matches(world, {rectangle(-2, y_lo, 3, y_hi)});
}

// A wall exported as a double-sided quad: every edge is shared by two triangles, but it encloses
// no volume, so it is a sheet that blocks along its segment.
TEST(HeightBand, DoubleSidedSheetIsAWall) {
  TriangleMesh sheet;
  sheet.vertices = {{-3, 1, 0}, {3, 1, 0}, {3, 1, 2}, {-3, 1, 2}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  sheet.source = "sheet";
  const auto world = world_of({{"sheet", sheet}});
  expect_matches(world, {test::Polygon{{-3, 1}, {3, 1}}});
}

TEST(HeightBand, FlatDrawingBlocksWhateverTheBand) {
  TriangleMesh drawing;  // a wall drawn as a flat rectangle at z = 0
  drawing.vertices = {{-1, 2, 0}, {5, 2, 0}, {5, 2.4, 0}, {-1, 2.4, 0}};
  drawing.triangles = {{0, 1, 2}, {0, 2, 3}};
  drawing.source = "drawing";
  const auto world = world_of({{"drawing", drawing}});
  EXPECT_EQ(world.band_counts()[0].kept, 2U);
  expect_matches(world, {rectangle(-1, 2, 5, 2.4)});
}

TEST(HeightBand, ObstacleLimitsOverrideTheWorldBand) {
  Obstacle beam{"beam", box_mesh({-9, -0.2, 2.0}, {9, 0.2, 2.3})};
  beam.max_obstacle_height_m = 2.5;
  const auto world = world_of({beam});
  EXPECT_FALSE(world.is_valid({0, 0, 0}));
  Obstacle bad = beam;
  bad.min_obstacle_height_m = 3.0;
  EXPECT_THROW((void)world_of({bad}), Error);
  EXPECT_THROW((void)world_of({}, {0.5, 0.5}), Error);
  EXPECT_THROW((void)world_of({}, {std::nan(""), 0.5}), Error);
}

// The paper's extruded walls sliced through the band give what their full outlines gave: the
// convex hull of each wall's vertices (the walls are boxes), distances to 1e-9 m.
TEST(HeightBand, PaperMapWallsAreTheirOutlines) {
  const Scenario scenario = load_scenario(test::source_path("maps/paper.yaml"));
  const RobotParameters robot = load_robot_parameters(scenario.robot_file);
  const CollisionWorld world = make_collision_world(scenario, robot);
  std::vector<test::Polygon> hulls;
  for (const Obstacle& o : scenario.obstacles) {
    std::vector<Eigen::Vector2d> points;
    for (const auto& v : std::get<TriangleMesh>(o.shape).vertices) points.push_back(v.head<2>());
    std::sort(points.begin(), points.end(),
              [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    const auto cross = [](const Eigen::Vector2d& o2, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o2).x() * (b - o2).y() - (a - o2).y() * (b - o2).x();
    };
    test::Polygon hull;  // Andrew's monotone chain, counter-clockwise
    for (int pass = 0; pass < 2; ++pass) {
      const std::size_t start = hull.size();
      for (const auto& p : points) {
        while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0) hull.pop_back();
        hull.push_back(p);
      }
      hull.pop_back();
      std::reverse(points.begin(), points.end());
    }
    hulls.push_back(hull);
  }
  expect_matches(world, hulls, {0, 0, 45, 45}, 4000);
}

// The solids of real exporters (OMPL.app's scenes, COLLADA from modelling tools): every face
// written twice, bottoms left out, T-junctions, faces that cut through the solid. Each is still a
// solid: a footprint inside it is in collision.
TriangleMesh with_faces(TriangleMesh mesh, std::vector<std::array<int, 3>> triangles) {
  mesh.triangles = std::move(triangles);
  return mesh;
}

const std::vector<std::array<int, 3>> kBoxSides{{0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                                {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};

TEST(HeightBandExported, EveryFaceWrittenTwiceIsOneFace) {
  const TriangleMesh box = box_mesh({-3, -2, 0}, {3, 2, 2});
  std::vector<std::array<int, 3>> reversed = box.triangles;
  std::vector<std::array<int, 3>> repeated = box.triangles;
  for (const auto& t : box.triangles) {
    reversed.push_back({t[0], t[2], t[1]});  // the back side: the signed volume cancels
    repeated.push_back(t);                   // written twice over: it doubles
  }
  for (const auto& faces : {reversed, repeated}) {
    const auto world = world_of({{"box", with_faces(box, faces)}}, {0.05, 0.6});
    EXPECT_FALSE(world.is_valid({0, 0, 0}));
    expect_matches(world, {rectangle(-3, -2, 3, 2)});
  }
}

TEST(HeightBandExported, SolidWithoutABottomIsSolid) {
  const TriangleMesh box = box_mesh({-3, -2, 0}, {3, 2, 2});
  std::vector<std::array<int, 3>> faces = kBoxSides;
  faces.push_back({4, 5, 6});
  faces.push_back({5, 7, 6});  // the top; no bottom
  const auto world = world_of({{"open", with_faces(box, faces)}}, {0.05, 0.6});
  expect_matches(world, {rectangle(-3, -2, 3, 2)});
}

TEST(HeightBandExported, TJunctionInTheTopAndAFaceThroughTheSolid) {
  TriangleMesh box = box_mesh({-3, -2, 0}, {3, 2, 2});
  box.vertices.emplace_back(0, -2, 2);  // 8: on the top's edge 4-5, which the side keeps whole
  std::vector<std::array<int, 3>> faces = kBoxSides;
  for (const std::array<int, 3> top : {std::array{4, 8, 6}, {8, 7, 6}, {8, 5, 7}}) faces.push_back(top);
  faces.push_back({0, 2, 1});
  faces.push_back({1, 2, 3});
  faces.push_back({0, 3, 7});  // a face along the diagonal, through the solid (written once)
  faces.push_back({0, 7, 4});
  const auto world = world_of({{"exported", with_faces(box, faces)}}, {0.05, 0.6});
  expect_matches(world, {rectangle(-3, -2, 3, 2)});
}

// What is open stays open: a room of single-sheet walls on a floor (a box without its top), and a
// table top on legs joined to it at its corners.
TEST(HeightBandExported, RoomWithAFloorAndATableOnLegsStayOpen) {
  const TriangleMesh box = box_mesh({-3, -2, 0}, {3, 2, 2});
  std::vector<std::array<int, 3>> faces = kBoxSides;
  faces.push_back({0, 2, 1});
  faces.push_back({1, 2, 3});  // the floor; no ceiling
  const auto room = world_of({{"room", with_faces(box, faces)}}, {0.05, 0.6});
  EXPECT_TRUE(room.is_valid({0, 0, 0}));
  expect_matches(room, {test::Polygon{{-3, -2}, {3, -2}}, test::Polygon{{3, -2}, {3, 2}},
                        test::Polygon{{3, 2}, {-3, 2}}, test::Polygon{{-3, 2}, {-3, -2}}});
  TriangleMesh table;  // a top at 0.7 m on four open square legs whose outer edges meet its corners
  table.source = "table";
  std::vector<test::Polygon> legs;
  const auto vertex = [&table](double x, double y, double z) {
    table.vertices.emplace_back(x, y, z);
    return static_cast<int>(table.vertices.size()) - 1;
  };
  const int c0 = vertex(-2, -1, 0.7), c1 = vertex(2, -1, 0.7), c2 = vertex(2, 1, 0.7), c3 = vertex(-2, 1, 0.7);
  table.triangles = {{c0, c1, c2}, {c0, c2, c3}};
  for (const auto& [corner, sx, sy] : {std::tuple{c0, 1.0, 1.0}, {c1, -1.0, 1.0}, {c2, -1.0, -1.0}, {c3, 1.0, -1.0}}) {
    const Eigen::Vector3d p = table.vertices[static_cast<std::size_t>(corner)];
    const std::array<Eigen::Vector2d, 4> square{Eigen::Vector2d(p.x(), p.y()),
                                                {p.x() + 0.1 * sx, p.y()},
                                                {p.x() + 0.1 * sx, p.y() + 0.1 * sy},
                                                {p.x(), p.y() + 0.1 * sy}};
    std::array<int, 4> top{corner, 0, 0, 0};
    std::array<int, 4> bottom{};
    for (std::size_t i = 0; i < 4; ++i) {
      if (i > 0) top[i] = vertex(square[i].x(), square[i].y(), 0.7);
      bottom[i] = vertex(square[i].x(), square[i].y(), 0.0);
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t j = (i + 1) % 4;
      table.triangles.push_back({bottom[i], bottom[j], top[j]});
      table.triangles.push_back({bottom[i], top[j], top[i]});
    }
    test::Polygon outline(square.begin(), square.end());
    legs.push_back(outline);
  }
  const auto under = world_of({{"table", table}}, {0.05, 0.6});
  EXPECT_TRUE(under.is_valid({0, 0, 0}));
  expect_matches(under, legs);
}

}  // namespace
}  // namespace faultnav
