// libFuzzer target: the MATLAB .fis reader, then the engine on what it accepted.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const faultnav::SugenoSystem system =
        faultnav::parse_fis(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.fis");
    if (system.inputs.size() > 16 || system.rules.size() > 4096) return 0;  // keep each run short
    const faultnav::SugenoEngine engine(system);
    std::vector<double> x;
    for (const auto& in : system.inputs) x.push_back(0.5 * (in.range_min + in.range_max));
    std::vector<double> y(system.outputs.size());
    engine.evaluate(x, y);
    (void)faultnav::format_fis(system);
  } catch (const faultnav::Error&) {
  }
  return 0;
}
