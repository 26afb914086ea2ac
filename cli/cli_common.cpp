#include "cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <vector>

#include "faultnav/robot/error.hpp"

namespace faultnav::cli {
namespace {
std::filesystem::path executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : exe.parent_path();
}
}  // namespace

std::filesystem::path find_data_file(const std::filesystem::path& relative) {
  std::vector<std::filesystem::path> roots;
  if (const char* env = std::getenv("FAULTNAV_DATA_DIR"); env != nullptr && *env != '\0') roots.emplace_back(env);
  if (const auto dir = executable_dir(); !dir.empty()) roots.push_back(dir / ".." / "share" / "faultnav");
  roots.emplace_back(FAULTNAV_SOURCE_DIR);
  for (const auto& root : roots) {
    const auto candidate = root / relative;
    if (std::filesystem::exists(candidate)) return candidate.lexically_normal();
  }
  throw Error(fmt::format("{}: shipped data file not found (set FAULTNAV_DATA_DIR to the faultnav share directory)",
                          relative.string()));
}

RobotParameters robot_from_option(const std::string& robot_file) {
  return load_robot_parameters(robot_file.empty() ? find_data_file("robot/kuka_omnirob.yaml")
                                                  : std::filesystem::path(robot_file));
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto temporary = path.string() + fmt::format(".tmp{}", ::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(fmt::format("{}: cannot write output file", path.string()));
    out << text;
    out.flush();
    if (!out) {
      std::filesystem::remove(temporary);
      throw Error(fmt::format("{}: write failed", path.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw Error(fmt::format("{}: cannot rename output into place: {}", path.string(), ec.message()));
  }
}

}  // namespace faultnav::cli
