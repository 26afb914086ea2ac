// Nearest-obstacle query time against obstacle count (the fuzzy controller's sensor).
// Obstacles: random boxes at a constant density (one per 100 m²), so that a bigger map is a
// larger map, not a denser one. Query poses: 512 valid random poses per map.

#include <benchmark/benchmark.h>

#include <random>

#include "faultnav/collision/collision_world.hpp"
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
