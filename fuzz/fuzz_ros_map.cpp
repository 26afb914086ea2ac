// libFuzzer target: the ROS map_server loader. The input is split at the first NUL byte into
// the YAML and the image (PGM), both written as files, as map_server users ship them.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "faultnav/robot/error.hpp"
#include "faultnav/scene/occupancy_grid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("faultnav_fuzz_map_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto* split = std::find(data, data + size, std::uint8_t{0});
  {
    std::ofstream yaml(dir / "map.yaml", std::ios::binary | std::ios::trunc);
    yaml.write(reinterpret_cast<const char*>(data), split - data);
    std::ofstream image(dir / "map.pgm", std::ios::binary | std::ios::trunc);
    if (split != data + size) image.write(reinterpret_cast<const char*>(split + 1), data + size - split - 1);
  }
  try {
    const auto map = faultnav::load_occupancy_grid(dir / "map.yaml");
    (void)map;
  } catch (const faultnav::Error&) {
  }
  return 0;
}
