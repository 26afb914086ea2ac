// libFuzzer target: the SDF world reader (through a file, as users call it). Seeds are the
// corpus worlds and the test worlds; includes resolve against the test models (small meshes,
// so executions stay fast) and every other include or mesh is skipped as missing.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "faultnav/robot/error.hpp"
#include "faultnav/scene/sdf_world.hpp"

#ifndef FAULTNAV_FUZZ_SDF_DATA
#error "FAULTNAV_FUZZ_SDF_DATA must name tests/data/sdf"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("faultnav_fuzz_sdf_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto path = dir / "world.world";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  faultnav::SdfOptions options;
  const std::filesystem::path sdf_data = FAULTNAV_FUZZ_SDF_DATA;
  options.model_paths = {sdf_data / "models", sdf_data / "resource_pkg" / "models"};
  options.skip_missing_models = true;
  try {
    const faultnav::SdfWorld world = faultnav::load_sdf_world(path, options);
    for (const auto& obstacle : world.obstacles) (void)faultnav::planar_extent(obstacle);
  } catch (const faultnav::Error&) {
  }
  return 0;
}
