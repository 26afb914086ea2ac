#include "faultnav/core/text_input.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "faultnav/core/error.hpp"

namespace faultnav {

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open {}", path.string(), what));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::optional<double> parse_finite_number(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace faultnav
