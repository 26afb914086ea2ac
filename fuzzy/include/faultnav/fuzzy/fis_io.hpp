#pragma once
//! MATLAB Fuzzy Logic Toolbox `.fis` files (Sugeno systems): read and write.

#include <filesystem>
#include <string>
#include <string_view>

#include "faultnav/fuzzy/sugeno.hpp"

namespace faultnav {

//! Parses `.fis` text. Throws faultnav::Error naming `source`, the line and the key on any
//! malformed line, unknown method, non-Sugeno type, or count mismatch.
[[nodiscard]] SugenoSystem parse_fis(std::string_view text, std::string_view source);
[[nodiscard]] SugenoSystem load_fis(const std::filesystem::path& path);
//! Writes the system as MATLAB does (numbers at full precision, so a round trip is exact).
[[nodiscard]] std::string format_fis(const SugenoSystem& system);

}  // namespace faultnav
