// libFuzzer target: the scene YAML loader (through a file, as users call it) and the world.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "faultnav/robot/error.hpp"
#include "faultnav/scene/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("faultnav_fuzz_scene_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto path = dir / "scene.yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    faultnav::ScenarioOverrides overrides;
    overrides.validate_missions = false;  // checked below, against the default robot
    const faultnav::Scenario scenario = faultnav::load_scenario(path, overrides);
    if (scenario.obstacles.size() > 10000) return 0;
    const faultnav::CollisionWorld world = faultnav::make_collision_world(scenario, faultnav::RobotParameters{});
    faultnav::validate_missions(scenario, world);
    for (const auto& m : scenario.missions) (void)world.nearest(m.start);
  } catch (const faultnav::Error&) {
  }
  return 0;
}
