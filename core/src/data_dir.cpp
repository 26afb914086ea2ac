#include "faultnav/core/data_dir.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>

#include "faultnav/core/error.hpp"

namespace faultnav {
namespace {

constexpr const char* kDefaultRobot = "robot/kuka_omnirob.yaml";

// The directory of the binary (shared library or executable) this function is linked into.
std::filesystem::path this_binary_dir() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&this_binary_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const auto file = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::filesystem::path{} : file.parent_path();
}

}  // namespace

std::vector<std::filesystem::path> data_search_path() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("FAULTNAV_DATA_DIR"); env != nullptr && *env != '\0') candidates.emplace_back(env);
  // FAULTNAV_LIB_TO_DATA: the data dir relative to the library dir (lib/ → ../share/faultnav).
  if (const auto dir = this_binary_dir(); !dir.empty()) candidates.push_back(dir / FAULTNAV_LIB_TO_DATA);
  candidates.emplace_back(FAULTNAV_INSTALL_DATA_DIR);
  candidates.emplace_back(FAULTNAV_SOURCE_DIR);
  std::vector<std::filesystem::path> roots;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (std::filesystem::is_directory(c, ec)) roots.push_back(c.lexically_normal());
  }
  return roots;
}

std::filesystem::path data_dir() {
  for (const auto& root : data_search_path()) {
    std::error_code ec;
    if (std::filesystem::exists(root / kDefaultRobot, ec)) return root;
  }
  throw Error(fmt::format("faultnav data directory not found (no {} under FAULTNAV_DATA_DIR, {} or {})", kDefaultRobot,
                          FAULTNAV_INSTALL_DATA_DIR, FAULTNAV_SOURCE_DIR));
}

std::filesystem::path find_data_file(const std::filesystem::path& relative) {
  for (const auto& root : data_search_path()) {
    std::error_code ec;
    if (std::filesystem::exists(root / relative, ec)) return (root / relative).lexically_normal();
  }
  throw Error(fmt::format("{}: shipped data file not found (set FAULTNAV_DATA_DIR to the faultnav share directory)",
                          relative.string()));
}

}  // namespace faultnav
