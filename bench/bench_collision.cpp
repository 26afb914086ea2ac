// Nearest-obstacle query time against obstacle count (the fuzzy controller's sensor).
// Obstacles: random boxes at a constant density (one per 100 m²), so that a bigger map is a
// larger map, not a denser one. Query poses: 512 valid random poses per map.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/scene/mesh_loader.hpp"
#include "faultnav/scene/scenario.hpp"

namespace {

using namespace faultnav;

struct BoxField {
  std::unique_ptr<CollisionWorld> world;
  std::vector<Pose2> poses;
};

BoxField make_field(int count) {
  std::mt19937_64 rng(42);
  const double side = std::sqrt(100.0 * count);
  std::uniform_real_distribution<double> pos(0.0, side);
  std::uniform_real_distribution<double> size(0.3, 3.0);
  std::uniform_real_distribution<double> yaw(-3.14, 3.14);
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < count; ++i) {
    BoxObstacle b;
    b.center_x_m = pos(rng);
    b.center_y_m = pos(rng);
    b.length_m = size(rng);
    b.width_m = size(rng);
    b.yaw_rad = yaw(rng);
    obstacles.push_back({"box", b});
  }
  BoxField field;
  field.world = std::make_unique<CollisionWorld>(Bounds2{0, 0, side, side}, std::move(obstacles), Footprint{1.2, 0.7});
  while (field.poses.size() < 512) {
    const Pose2 p{pos(rng), pos(rng), yaw(rng)};
    if (field.world->is_valid(p)) field.poses.push_back(p);
  }
  return field;
}

void BM_NearestObstacle(benchmark::State& state) {
  const auto field = make_field(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.world->nearest(field.poses[i++ & 511]));
  }
  state.counters["obstacles"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_NearestObstacle)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_Collides(benchmark::State& state) {
  const auto field = make_field(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(field.world->is_valid(field.poses[i++ & 511]));
}
BENCHMARK(BM_Collides)->Arg(10)->Arg(10000)->Unit(benchmark::kMicrosecond);

// A closed box mesh (12 triangles) over a box obstacle's rectangle, from z0 to z1.
TriangleMesh box_mesh(const BoxObstacle& b, double z0, double z1) {
  TriangleMesh m;
  for (const double z : {z0, z1}) {
    for (const auto& c : corners(b)) m.vertices.emplace_back(c.x(), c.y(), z);
  }
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}, {4, 7, 6}, {0, 4, 1}, {1, 4, 5},
                 {1, 5, 2}, {2, 5, 6}, {2, 6, 3}, {3, 6, 7}, {3, 7, 0}, {0, 7, 4}};
  m.source = "box";
  return m;
}

// The same random box field with every box a closed 2 m mesh read through the height band:
// the sliced geometry is the boxes' rectangles, so this compares with BM_NearestObstacle.
void BM_SlicedMeshNearest(benchmark::State& state) {
  auto boxes = make_field(static_cast<int>(state.range(0)));
  std::vector<Obstacle> meshes;
  for (const Obstacle& o : boxes.world->obstacles())
    meshes.push_back({"mesh", box_mesh(std::get<BoxObstacle>(o.shape), 0.0, 2.0)});
  const CollisionWorld world(boxes.world->bounds(), std::move(meshes), boxes.world->footprint());
  boxes.world.reset();  // one world in memory, as in BM_NearestObstacle
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world.nearest(boxes.poses[i++ & 511]));
  state.counters["obstacles"] = static_cast<double>(state.range(0));
  state.counters["pieces"] = static_cast<double>(world.ground_polygons().size());
}
BENCHMARK(BM_SlicedMeshNearest)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

// One mesh of about 10^6 triangles: 83 334 closed boxes with random heights (a third below the
// band, a third across it, a third above).
TriangleMesh million_triangle_mesh() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(0.0, 1000.0);
  std::uniform_real_distribution<double> size(0.3, 2.0);
  std::uniform_real_distribution<double> base(-1.0, 2.0);
  TriangleMesh mesh;
  mesh.source = "million";
  for (int k = 0; k < 83334; ++k) {
    BoxObstacle b;
    b.center_x_m = pos(rng);
    b.center_y_m = pos(rng);
    b.length_m = size(rng);
    b.width_m = size(rng);
    const double z0 = base(rng);
    const TriangleMesh box = box_mesh(b, z0, z0 + 0.5);
    const int offset = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), box.vertices.begin(), box.vertices.end());
    for (const auto& t : box.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return mesh;
}

// Slicing it and building the world's broadphase.
void BM_SliceMillionTriangleMesh(benchmark::State& state) {
  const TriangleMesh mesh = million_triangle_mesh();
  for (auto _ : state) {
    const CollisionWorld world({-1, -1, 1001, 1001}, {{"million", mesh}}, Footprint{1.2, 0.7});
    benchmark::DoNotOptimize(world.ground_polygons().size());
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_SliceMillionTriangleMesh)->Unit(benchmark::kMillisecond)->Iterations(2);

// The same mesh from a binary STL file: assimp's import, then slicing and the world.
void BM_LoadAndSliceMillionTriangleStl(benchmark::State& state) {
  const TriangleMesh mesh = million_triangle_mesh();
  const auto path = std::filesystem::temp_directory_path() / "faultnav_bench_million.stl";
  {
    std::ofstream out(path, std::ios::binary);
    const std::string header(80, ' ');
    out.write(header.data(), 80);
    const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& t : mesh.triangles) {
      float record[12] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c)
          record[3 + 3 * k + c] = static_cast<float>(mesh.vertices[static_cast<std::size_t>(t[k])][c]);
      }
      out.write(reinterpret_cast<const char*>(record), sizeof record);
      const std::uint16_t attributes = 0;
      out.write(reinterpret_cast<const char*>(&attributes), 2);
    }
  }
  for (auto _ : state) {
    const CollisionWorld world({-1, -1, 1001, 1001}, {{"million", load_mesh(path)}}, Footprint{1.2, 0.7});
    benchmark::DoNotOptimize(world.ground_polygons().size());
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_LoadAndSliceMillionTriangleStl)->Unit(benchmark::kMillisecond)->Iterations(2);

// The paper map: four wall meshes of 12 triangles each.
void BM_PaperMapNearest(benchmark::State& state) {
  const auto scenario = load_scenario(std::string(FAULTNAV_SOURCE_DIR) + "/maps/paper.yaml");
  const auto world = make_collision_world(scenario, RobotParameters{});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(1.0, 44.0);
  std::vector<Pose2> poses;
  while (poses.size() < 512) {
    const Pose2 p{pos(rng), pos(rng), pos(rng)};
    if (world.is_valid(p)) poses.push_back(p);
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world.nearest(poses[i++ & 511]));
}
BENCHMARK(BM_PaperMapNearest)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
