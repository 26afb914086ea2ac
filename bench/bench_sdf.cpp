// Loading a real Gazebo world: faultnav's SDF reader and what `faultnav check` does with it
// (reader, height band, collision world), beside libsdformat's own Root::Load of the same world,
// in one run. World: the AWS RoboMaker bookstore from ../shared/corpus (or
// FAULTNAV_WORLD_CORPUS); each benchmark is skipped with the reason where it is absent.

#include <benchmark/benchmark.h>
#include <sdf/Console.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Root.hh>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "faultnav/scene/scenario.hpp"
#include "faultnav/scene/sdf_world.hpp"

namespace {

using namespace faultnav;

std::filesystem::path bookstore_root() {
  const char* env = std::getenv("FAULTNAV_WORLD_CORPUS");
  const std::filesystem::path corpus =
      env ? std::filesystem::path(env) : std::filesystem::path(FAULTNAV_SOURCE_DIR) / ".." / "shared" / "corpus";
  return corpus / "aws-robomaker-bookstore-world";
}

std::filesystem::path bookstore_world() {
  return bookstore_root() / "worlds" / "bookstore.world";
}

bool skip_without_corpus(benchmark::State& state) {
  if (std::filesystem::exists(bookstore_world())) return false;
  state.SkipWithError(("no world corpus at " + bookstore_root().string()).c_str());
  return true;
}

SdfOptions bookstore_options() {
  SdfOptions options;
  options.model_paths = {bookstore_root() / "models"};
  options.skip_missing_models = true;  // one model names its mesh in another letter case
  return options;
}

void BM_FaultnavReadSdf(benchmark::State& state) {
  if (skip_without_corpus(state)) return;
  const SdfOptions options = bookstore_options();
  for (auto _ : state) benchmark::DoNotOptimize(load_sdf_world(bookstore_world(), options));
}
BENCHMARK(BM_FaultnavReadSdf)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// What `faultnav check WORLD --model-path … --skip-missing-models` does before it reports.
void BM_FaultnavCheckScene(benchmark::State& state) {
  if (skip_without_corpus(state)) return;
  ScenarioOverrides overrides;
  overrides.sdf = bookstore_options();
  overrides.validate_missions = false;  // a bare world has no missions to check
  for (auto _ : state) benchmark::DoNotOptimize(load_scene(bookstore_world(), overrides));
}
BENCHMARK(BM_FaultnavCheckScene)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// libsdformat's plain load of the same world (every include expanded, no meshes read).
void BM_SdformatRootLoad(benchmark::State& state) {
  if (skip_without_corpus(state)) return;
  sdf::Console::Instance()->SetQuiet(true);
  sdf::ParserConfig config;
  config.AddURIPath("model://", (bookstore_root() / "models").string());
  config.SetFindCallback([](const std::string&) { return std::string(); });  // never fetch
  std::size_t errors = 0;
  for (auto _ : state) {
    sdf::Root root;
    errors = root.Load(bookstore_world().string(), config).size();
    benchmark::DoNotOptimize(root);
  }
  state.counters["errors"] = static_cast<double>(errors);
}
BENCHMARK(BM_SdformatRootLoad)->Unit(benchmark::kMillisecond)->Iterations(3);

// The omniRob's exact footprint clearance in the bookstore (the route searches' query), at poses
// drawn in the free space near the shelves, where the many mesh pieces make it cost the most.
const Scene& bookstore_omnirob_scene() {
  static const Scene scene = [] {
    ScenarioOverrides overrides;
    overrides.validate_missions = false;
    return load_scene(std::filesystem::path(FAULTNAV_SOURCE_DIR) / "tests" / "corpus" / "bookstore.yaml", overrides);
  }();
  return scene;
}

std::vector<Pose2> free_poses_near_walls(const CollisionWorld& world, std::size_t count) {
  std::mt19937 rng(7);
  const Bounds2& b = world.bounds();
  std::uniform_real_distribution<double> x(b.x_min_m, b.x_max_m), y(b.y_min_m, b.y_max_m), t(-3.14, 3.14);
  std::vector<Pose2> poses;
  while (poses.size() < count) {
    const Pose2 pose{x(rng), y(rng), t(rng)};
    const double c = world.clearance(pose);
    if (c > 0.0 && c < 0.3) poses.push_back(pose);
  }
  return poses;
}

void BM_BookstoreFootprintClearance(benchmark::State& state) {
  if (skip_without_corpus(state)) return;
  const CollisionWorld& world = bookstore_omnirob_scene().world;
  const std::vector<Pose2> poses = free_poses_near_walls(world, 256);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world.clearance(poses[i++ % poses.size()]));
  state.counters["parts"] = static_cast<double>(world.ground_polygons().size());
}
BENCHMARK(BM_BookstoreFootprintClearance)->Unit(benchmark::kMicrosecond);

// Gathering the parts near the omniRob at the same poses, at the radius a motion check gathers
// (LocalClearance: twice half the circumradius plus the circumradius).
void BM_BookstoreGatherNear(benchmark::State& state) {
  if (skip_without_corpus(state)) return;
  const CollisionWorld& world = bookstore_omnirob_scene().world;
  const std::vector<Pose2> poses = free_poses_near_walls(world, 256);
  const double radius_m = 2.0 * world.footprint().circumradius_m();
  std::size_t i = 0;
  std::size_t parts = 0;
  for (auto _ : state) {
    const Pose2& p = poses[i++ % poses.size()];
    parts += world.ground_parts_near(Eigen::Vector2d(p.x_m, p.y_m), radius_m).size();
  }
  state.counters["parts_per_gather"] = static_cast<double>(parts) / static_cast<double>(std::max<std::size_t>(1, i));
}
BENCHMARK(BM_BookstoreGatherNear)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
