#pragma once
// Where Gazebo finds the files a world names (the order is in docs/worlds.md):
// - model://NAME/REST: under each model directory, in order: --model-path, GAZEBO_MODEL_PATH,
//   SDF_PATH, GZ_SIM_RESOURCE_PATH, IGN_GAZEBO_RESOURCE_PATH;
// - file://PATH and plain relative paths: against the folder of the file that names them, then
//   each resource directory (GAZEBO_RESOURCE_PATH, then each model directory and its parent),
//   then the working directory; absolute paths as they are.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace faultnav::sdf_detail {

struct SearchPaths {
  std::vector<std::filesystem::path> model_dirs;
  std::vector<std::filesystem::path> resource_dirs;
  //! `model_paths` first, then the environment variables above.
  [[nodiscard]] static SearchPaths with_environment(const std::vector<std::filesystem::path>& model_paths);
};

struct Lookup {
  std::optional<std::filesystem::path> found;
  std::vector<std::filesystem::path> searched;  //!< every place tried, in order
  std::optional<std::filesystem::path> case_hint;  //!< a file that differs only in letter case
  //! "'URI' not found; searched: …" (and the case hint), for messages.
  [[nodiscard]] std::string describe_miss(const std::string& uri) const;
};

//! True for URIs that name a network resource (http://, https://, Fuel): never fetched.
[[nodiscard]] bool is_remote_uri(const std::string& uri);

//! A file named by a mesh (or any file URI) in the file `named_in`.
[[nodiscard]] Lookup find_file(const std::string& uri, const std::filesystem::path& named_in, const SearchPaths& paths);

//! The SDF file of an <include> URI: a model directory (its model.config's <sdf>, else
//! model.sdf) or an SDF file.
[[nodiscard]] Lookup find_model_file(const std::string& uri, const std::filesystem::path& named_in,
                                     const SearchPaths& paths);

}  // namespace faultnav::sdf_detail
