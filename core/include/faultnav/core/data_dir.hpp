#pragma once
//! Where faultnav's shipped data (robot files, rule bases, maps, meshes) is found at run time.
//!
//! The search order, first match wins:
//!  1. the environment variable FAULTNAV_DATA_DIR;
//!  2. `share/faultnav` of the prefix this library is installed in, found from the library's own
//!     location (so a relocated install, e.g. `cmake --install --prefix /opt/x`, still works);
//!  3. the install prefix the library was configured for (CMAKE_INSTALL_PREFIX);
//!  4. the source tree it was built from (a build tree in use).

#include <filesystem>
#include <vector>

namespace faultnav {

//! The candidate data roots in search order (those that exist).
[[nodiscard]] std::vector<std::filesystem::path> data_search_path();

//! The first data root that holds the shipped default robot; throws faultnav::Error otherwise.
[[nodiscard]] std::filesystem::path data_dir();

//! `relative` (e.g. "planner/rules", "maps/paper.yaml") under the first data root that has it;
//! throws faultnav::Error naming the file and FAULTNAV_DATA_DIR when none has.
[[nodiscard]] std::filesystem::path find_data_file(const std::filesystem::path& relative);

}  // namespace faultnav
