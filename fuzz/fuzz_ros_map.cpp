// libFuzzer target: the ROS map_server loader. The input is split at the first NUL byte into
// the YAML and the image (PGM), both written as files, as map_server users ship them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "faultnav/core/error.hpp"
#include "faultnav/scene/occupancy_grid.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = faultnav::fuzz::process_directory("map");
  const auto* split = std::find(data, data + size, std::uint8_t{0});
  const auto yaml_size = static_cast<std::size_t>(split - data);
  const std::size_t separator = split == data + size ? 0 : 1;  // no NUL: an empty image
  faultnav::fuzz::write_bytes(dir / "map.yaml", data, yaml_size);
  faultnav::fuzz::write_bytes(dir / "map.pgm", split + separator, size - yaml_size - separator);
  try {
    const auto map = faultnav::load_occupancy_grid(dir / "map.yaml");
    (void)map;
  } catch (const faultnav::Error&) {
  }
  return 0;
}
