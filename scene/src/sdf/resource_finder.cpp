#include "resource_finder.hpp"

#include <fmt/format.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

namespace faultnav::sdf_detail {
namespace fs = std::filesystem;
namespace {

constexpr std::string_view kModelScheme = "model://";
constexpr std::string_view kFileScheme = "file://";

std::vector<fs::path> split_paths(const char* value) {
  std::vector<fs::path> out;
  if (value == nullptr) return out;
  std::stringstream in(value);
  for (std::string item; std::getline(in, item, ':');) {
    if (!item.empty()) out.emplace_back(item);
  }
  return out;
}

bool same_ignoring_case(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// The existing path that equals `path` but for letter case, component by component.
std::optional<fs::path> case_insensitive_match(const fs::path& path) {
  const fs::path absolute = path.is_absolute() ? path : fs::current_path() / path;
  fs::path at = absolute.root_path();
  std::error_code ec;
  for (const auto& part : absolute.relative_path()) {
    if (part == "." || part.empty()) continue;
    if (fs::exists(at / part, ec)) {
      at /= part;
      continue;
    }
    std::optional<fs::path> match;
    for (fs::directory_iterator it(at, ec), end; !ec && it != end; it.increment(ec)) {
      if (same_ignoring_case(it->path().filename().string(), part.string())) {
        match = it->path();
        break;
      }
    }
    if (!match) return std::nullopt;
    at = *match;
  }
  if (!fs::is_regular_file(at, ec) && !fs::is_directory(at, ec)) return std::nullopt;
  return at;
}

bool usable(const fs::path& p, bool want_directory) {
  std::error_code ec;
  return want_directory ? fs::is_directory(p, ec) : fs::is_regular_file(p, ec);
}

Lookup search(const std::vector<fs::path>& candidates, bool want_directory) {
  Lookup out;
  for (const auto& c : candidates) {
    out.searched.push_back(c);
    if (usable(c, want_directory)) {
      out.found = c;
      return out;
    }
  }
  for (const auto& c : candidates) {
    if (auto hint = case_insensitive_match(c); hint && usable(*hint, want_directory)) {
      out.case_hint = hint;
      break;
    }
  }
  return out;
}

std::vector<fs::path> candidates_for(const std::string& uri, const fs::path& named_in, const SearchPaths& paths) {
  std::vector<fs::path> out;
  if (uri.rfind(kModelScheme, 0) == 0) {
    const std::string rest = uri.substr(kModelScheme.size());
    for (const auto& dir : paths.model_dirs) out.push_back(dir / rest);
    return out;
  }
  const fs::path p(uri.rfind(kFileScheme, 0) == 0 ? uri.substr(kFileScheme.size()) : uri);
  if (p.is_absolute()) return {p};
  out.push_back(named_in.parent_path() / p);
  for (const auto& dir : paths.resource_dirs) out.push_back(dir / p);
  out.push_back(fs::current_path() / p);
  return out;
}

// The SDF file a model directory holds: model.config's <sdf> (the newest version when several),
// else model.sdf.
std::optional<fs::path> model_file_in(const fs::path& dir) {
  tinyxml2::XMLDocument config;
  if (config.LoadFile((dir / "model.config").string().c_str()) == tinyxml2::XML_SUCCESS &&
      config.RootElement() != nullptr) {
    std::optional<fs::path> best;
    double best_version = -1.0;
    for (const auto* e = config.RootElement()->FirstChildElement("sdf"); e; e = e->NextSiblingElement("sdf")) {
      const double version = e->DoubleAttribute("version", 0.0);
      if (e->GetText() != nullptr && version > best_version && usable(dir / e->GetText(), false)) {
        best = dir / e->GetText();
        best_version = version;
      }
    }
    if (best) return best;
  }
  if (usable(dir / "model.sdf", false)) return dir / "model.sdf";
  return std::nullopt;
}

}  // namespace

SearchPaths SearchPaths::with_environment(const std::vector<fs::path>& model_paths) {
  SearchPaths out;
  out.model_dirs = model_paths;
  for (const char* var : {"GAZEBO_MODEL_PATH", "SDF_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH"}) {
    for (auto& d : split_paths(std::getenv(var))) out.model_dirs.push_back(std::move(d));
  }
  out.resource_dirs = split_paths(std::getenv("GAZEBO_RESOURCE_PATH"));
  for (const auto& dir : out.model_dirs) {
    out.resource_dirs.push_back(dir);
    out.resource_dirs.push_back(dir.lexically_normal().parent_path());
  }
  return out;
}

std::string Lookup::describe_miss(const std::string& uri) const {
  std::vector<std::string> places;
  places.reserve(searched.size());
  for (const auto& p : searched) places.push_back(p.string());
  std::string out = fmt::format("'{}' not found; searched: {}", uri,
                                places.empty() ? std::string("no model path (give --model-path or GAZEBO_MODEL_PATH)")
                                               : fmt::format("{}", fmt::join(places, ", ")));
  if (case_hint) out += fmt::format("; '{}' differs only in letter case", case_hint->string());
  return out;
}

bool is_remote_uri(const std::string& uri) {
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return false;
  const std::string s = uri.substr(0, scheme);
  return s != "model" && s != "file";
}

Lookup find_file(const std::string& uri, const fs::path& named_in, const SearchPaths& paths) {
  return search(candidates_for(uri, named_in, paths), false);
}

Lookup find_model_file(const std::string& uri, const fs::path& named_in, const SearchPaths& paths) {
  const auto candidates = candidates_for(uri, named_in, paths);
  Lookup out;
  for (const auto& c : candidates) {
    out.searched.push_back(c);
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) {
      out.found = c;
      return out;
    }
    if (fs::is_directory(c, ec)) {
      if (auto file = model_file_in(c)) {
        out.found = *file;
        return out;
      }
    }
  }
  Lookup hinted = search(candidates, true);
  out.case_hint = hinted.case_hint;
  return out;
}

}  // namespace faultnav::sdf_detail
