#pragma once
// Shared helpers of the faultnav command-line tool.

#include <filesystem>
#include <string>

#include "faultnav/robot/robot_parameters.hpp"

namespace faultnav::cli {

//! Exit codes users script against.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

//! Finds a data file shipped with faultnav (robot/…, maps/…): $FAULTNAV_DATA_DIR, the
//! install share dir next to the binary, then the source tree it was built from.
[[nodiscard]] std::filesystem::path find_data_file(const std::filesystem::path& relative);

//! The robot parameters named by --robot, or the shipped default.
[[nodiscard]] RobotParameters robot_from_option(const std::string& robot_file);

//! Writes text to path through a temporary file and a rename, so a reader never sees half.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace faultnav::cli
