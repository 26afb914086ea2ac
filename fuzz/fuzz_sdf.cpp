// libFuzzer target: the SDF world reader (through a file, as users call it). Seeds are the
// corpus worlds and the test worlds; includes resolve against the test models (small meshes,
// so executions stay fast) and every other include or mesh is skipped as missing.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "faultnav/core/error.hpp"
#include "faultnav/scene/sdf_world.hpp"
#include "fuzz_files.hpp"

#ifndef FAULTNAV_FUZZ_SDF_DATA
#error "FAULTNAV_FUZZ_SDF_DATA must name tests/data/sdf"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = faultnav::fuzz::process_directory("sdf");
  const auto path = dir / "world.world";
  faultnav::fuzz::write_bytes(path, data, size);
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
