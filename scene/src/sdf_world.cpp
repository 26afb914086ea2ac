#include "faultnav/scene/sdf_world.hpp"

#include <fmt/format.h>

#include <cstring>

#include "faultnav/core/error.hpp"
#include "sdf/frame_scope.hpp"
#include "sdf/model_library.hpp"
#include "sdf/sdformat_check.hpp"
#include "sdf/world_builder.hpp"

namespace faultnav {
namespace sdf_detail {

void Diagnostics::warn(const std::string& kind, const std::string& message) {
  if (strict_) throw Error(fmt::format("{} (an error with --strict; kind {})", message, kind));
  warnings_.push_back({kind, message});
}

}  // namespace sdf_detail

namespace {

using namespace sdf_detail;

void read_world(const XmlSource& source, const tinyxml2::XMLElement& world, ModelLibrary& library,
                WorldBuilder& builder, Diagnostics& diagnostics) {
  if (const char* name = world.Attribute("name"); name != nullptr && is_reserved_name(name)) {
    diagnostics.warn("reserved_name", fmt::format("{}: the world name '{}' is reserved in SDFormat",
                                                  source.where(world), name));
  }
  std::vector<ScopeMember> members;
  std::vector<FrameEntry> entries;
  for (const auto* c = world.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    if (std::strcmp(c->Name(), "model") == 0) {
      members.push_back(library.read_model(source, *c));
    } else if (std::strcmp(c->Name(), "include") == 0) {
      if (auto member = library.read_include(source, *c)) members.push_back(std::move(*member));
    } else if (std::strcmp(c->Name(), "frame") == 0 && source.version().has_frame_semantics()) {
      const char* attached = c->Attribute("attached_to");
      entries.push_back({source.name_of(*c), source.pose_of(*c), attached != nullptr ? attached : "", nullptr, "", c});
    } else if (std::strcmp(c->Name(), "population") == 0) {
      diagnostics.warn("unsupported_element",
                       fmt::format("{}: the models of a <population> are not placed", source.where(*c)));
    }
  }
  for (const auto& m : members) entries.push_back(m.entry);
  FrameScope scope(source, "world", std::move(entries));
  auto state = read_state(source, world);
  for (const auto& m : members) {
    const auto it = state.find(m.entry.name);
    builder.place(*m.model, m.entry.name, scope.pose_of(m.entry.name), it == state.end() ? nullptr : &it->second);
  }
  builder.report_unused(state, "");
}

}  // namespace

SdfReport& SdfReport::operator+=(const SdfReport& other) {
  warnings.insert(warnings.end(), other.warnings.begin(), other.warnings.end());
  skipped.insert(skipped.end(), other.skipped.begin(), other.skipped.end());
  dropped_planes += other.dropped_planes;
  state_model_poses += other.state_model_poses;
  state_link_poses += other.state_link_poses;
  model_files_read += other.model_files_read;
  mesh_files_read += other.mesh_files_read;
  return *this;
}

bool is_sdf_file(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".world" || ext == ".sdf";
}

SdfWorld load_sdf_world(const std::filesystem::path& path, const SdfOptions& options) {
  const XmlSource source(path);
  Diagnostics diagnostics(options.strict);
  const SearchPaths paths = SearchPaths::with_environment(options.model_paths);
  ModelLibrary library(paths, options, diagnostics);
  WorldBuilder builder(options, diagnostics, path.string());
  const auto& root = source.sdf_root();
  if (root.FirstChildElement("world") != nullptr) {
    for_each_child(root, "world", [&](const tinyxml2::XMLElement& w) {
      read_world(source, w, library, builder, diagnostics);
    });
  } else if (const auto* model = root.FirstChildElement("model")) {
    const ScopeMember member = library.read_model(source, *model);
    builder.place(*member.model, member.entry.name, member.entry.pose.transform, nullptr);
  } else {
    throw Error(fmt::format("{}: no <world> or <model> in the file", path.string()));
  }
  if (options.strict) check_with_sdformat(path, paths.model_dirs);
  SdfWorld out = builder.take();
  out.report.model_files_read = library.files_read();
  return out;
}

}  // namespace faultnav
