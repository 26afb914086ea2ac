#pragma once
// Shared by the SDF world tests: their data folder, and the message a load fails with.

#include <filesystem>
#include <string>

#include "faultnav/core/error.hpp"
#include "faultnav/scene/sdf_world.hpp"
#include "test_support.hpp"

namespace faultnav::test {

inline std::filesystem::path sdf_data(const std::string& name) { return source_path("tests/data/sdf/" + name); }

//! The error loading `path` throws; empty when it loads.
inline std::string sdf_error_of(const std::filesystem::path& path, const SdfOptions& o = {}) {
  try {
    (void)load_sdf_world(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace faultnav::test
