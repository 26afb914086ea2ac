#pragma once
// The fuzz targets read their input through files, as users call the loaders: a directory of
// this process's own (so that parallel fuzzers do not share files) and the bytes written there.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace faultnav::fuzz {

//! temp/faultnav_fuzz_<tag>_<pid>, created on first use.
inline std::filesystem::path process_directory(const std::string& tag) {
  auto dir = std::filesystem::temp_directory_path() / ("faultnav_fuzz_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

//! Replaces `path` with `size` bytes from `data`.
inline void write_bytes(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace faultnav::fuzz
