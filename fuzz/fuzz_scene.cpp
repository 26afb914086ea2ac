// libFuzzer target: the scene YAML loader (through a file, as users call it) and the world.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "faultnav/core/error.hpp"
#include "faultnav/scene/scenario.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = faultnav::fuzz::process_directory("scene");
  const auto path = dir / "scene.yaml";
  faultnav::fuzz::write_bytes(path, data, size);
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
