#pragma once
// The strict check: libsdformat's own loader, whose every error (inertia, reserved names, frame
// semantics, …) is then an error. Its console output is kept from the user.

#include <filesystem>
#include <vector>

namespace faultnav::sdf_detail {

//! Throws faultnav::Error with sdformat's first errors, naming file and line.
void check_with_sdformat(const std::filesystem::path& path, const std::vector<std::filesystem::path>& model_dirs);

}  // namespace faultnav::sdf_detail
