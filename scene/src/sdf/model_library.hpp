#pragma once
// Reads <model> elements and the model files <include>s name into ModelSpecs: each distinct
// file once, whatever number of times it is included.

#include <tinyxml2.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "faultnav/scene/sdf_world.hpp"
#include "frame_scope.hpp"
#include "model_spec.hpp"
#include "resource_finder.hpp"
#include "xml_source.hpp"

namespace faultnav::sdf_detail {

//! A model placed in a scope: its frame entry (name, pose, placement) and what it holds.
struct ScopeMember {
  FrameEntry entry;
  std::shared_ptr<const ModelSpec> model;
};

class ModelLibrary {
 public:
  ModelLibrary(SearchPaths paths, const SdfOptions& options, Diagnostics& diagnostics);

  //! An inline <model> of `source`, with its nested models and includes.
  [[nodiscard]] ScopeMember read_model(const XmlSource& source, const tinyxml2::XMLElement& model);
  //! What an <include> of `source` places; nullopt when it is skipped as missing.
  [[nodiscard]] std::optional<ScopeMember> read_include(const XmlSource& source, const tinyxml2::XMLElement& include);
  [[nodiscard]] std::size_t files_read() const { return cache_.size(); }

 private:
  std::shared_ptr<const ModelSpec> model_file(const std::filesystem::path& file, const XmlSource& source,
                                              const tinyxml2::XMLElement& asking);
  std::optional<ScopeMember> builtin(const std::string& uri, const tinyxml2::XMLElement& include) const;
  std::vector<ScopeMember> members_of(const XmlSource& source, const tinyxml2::XMLElement& model);
  std::optional<Shape> read_shape(const XmlSource& source, const tinyxml2::XMLElement& geometry,
                                  const std::string& where);
  std::optional<Shape> read_mesh_shape(const XmlSource& source, const tinyxml2::XMLElement& geometry,
                                       const std::string& where);
  std::optional<CollisionSpec> read_collision(const XmlSource& source, const tinyxml2::XMLElement& collision,
                                              const std::string& prefix);
  void check_link(const XmlSource& source, const tinyxml2::XMLElement& link, const std::string& name);
  void check_name(const XmlSource& source, const tinyxml2::XMLElement& e, const std::string& name);

  SearchPaths paths_;
  const SdfOptions& options_;
  Diagnostics& diagnostics_;
  std::map<std::filesystem::path, std::shared_ptr<const ModelSpec>> cache_;
  std::vector<std::filesystem::path> reading_;  // the include chain, to refuse a cycle
};

//! Gazebo's built-in ground_plane: one horizontal plane at z = 0.
[[nodiscard]] std::shared_ptr<ModelSpec> ground_plane_model_spec();

//! SDFormat's reserved names: "world" and any "__name__".
[[nodiscard]] bool is_reserved_name(const std::string& name);

}  // namespace faultnav::sdf_detail
