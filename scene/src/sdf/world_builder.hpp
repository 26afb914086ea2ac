#pragma once
// Places models in the world frame (applying a world's <state> as Gazebo Classic does) and turns
// their collisions into obstacles, reading each mesh file once.

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>

#include "faultnav/scene/sdf_world.hpp"
#include "model_spec.hpp"
#include "xml_source.hpp"

namespace faultnav::sdf_detail {

//! What a world's <state> blocks say of one model: world poses of it, its links and nested models.
struct StateNode {
  std::optional<Eigen::Isometry3d> pose;
  std::map<std::string, Eigen::Isometry3d> links;
  std::map<std::string, StateNode> models;
  std::string where;
  bool used = false;
  std::set<std::string> used_links;
};

//! Every <state> of a world, later blocks overriding earlier ones; empty when it has none.
[[nodiscard]] std::map<std::string, StateNode> read_state(const XmlSource& source, const tinyxml2::XMLElement& world);

class WorldBuilder {
 public:
  WorldBuilder(const SdfOptions& options, Diagnostics& diagnostics, std::string primitive_source);

  //! Places `model` named `name` at `pose` (world frame), overridden by `state` where given.
  void place(const ModelSpec& model, const std::string& name, Eigen::Isometry3d pose, StateNode* state);
  //! Warns of state entries that named nothing placed.
  void report_unused(const std::map<std::string, StateNode>& state, const std::string& prefix);
  [[nodiscard]] SdfWorld take();

 private:
  void emit(const std::string& name, const Eigen::Isometry3d& pose, const CollisionSpec& c);
  const TriangleMesh& mesh(const MeshRef& ref, const std::string& where);

  const SdfOptions& options_;
  Diagnostics& diagnostics_;
  std::string primitive_source_;
  SdfWorld out_;
  std::map<std::tuple<std::string, std::string, bool>, TriangleMesh> meshes_;
};

}  // namespace faultnav::sdf_detail
