#pragma once
//! Small input helpers shared by the file readers and the CLI.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace faultnav {

//! The whole file as text; throws faultnav::Error "<path>: cannot open <what>".
[[nodiscard]] std::string read_text_file(const std::filesystem::path& path, std::string_view what);

//! The number the whole of `text` spells, if it is one and finite ("1e3" yes, "1x", "nan" no).
[[nodiscard]] std::optional<double> parse_finite_number(const std::string& text);

}  // namespace faultnav
