#pragma once
// A model as read from SDF, before it is placed: links with their collisions in the model frame,
// nested models, and every named frame of its scope. One is read per distinct model file and
// shared by every <include> of it.

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "faultnav/scene/sdf_world.hpp"
#include "xml_source.hpp"

namespace faultnav::sdf_detail {

enum class ShapeKind { box, cylinder, sphere, capsule, ellipsoid, mesh, plane };

struct MeshRef {
  std::filesystem::path file;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::string submesh;
  bool center_submesh = false;
};

struct Shape {
  ShapeKind kind = ShapeKind::box;
  //! box: size; sphere: (r, r, r); ellipsoid: radii; cylinder and capsule: (r, length, 0);
  //! plane: its normal.
  Eigen::Vector3d dims = Eigen::Vector3d::Zero();
  MeshRef mesh;
};

struct CollisionSpec {
  std::string name;
  Eigen::Isometry3d pose_in_link = Eigen::Isometry3d::Identity();
  Shape shape;
  std::string where;  //!< file:line: <collision>, for messages
};

struct LinkSpec {
  std::string name;
  Eigen::Isometry3d pose_in_model = Eigen::Isometry3d::Identity();
  std::vector<CollisionSpec> collisions;
};

struct ModelSpec;

struct NestedSpec {
  std::string name;  //!< the instance's name (an <include>'s <name> overrides the model's)
  Eigen::Isometry3d pose_in_parent = Eigen::Isometry3d::Identity();
  std::shared_ptr<const ModelSpec> model;
};

struct ModelSpec {
  std::string name;
  RawPose own_pose;  //!< the model's own <pose>: where an <include> without a <pose> puts it
  std::vector<LinkSpec> links;
  std::vector<NestedSpec> nested;
  std::map<std::string, Eigen::Isometry3d> frames;  //!< links, frames, joints, nested models

  //! A frame of this scope in the model frame; "a::b" looks into nested model a.
  [[nodiscard]] std::optional<Eigen::Isometry3d> frame(const std::string& scoped_name) const;
};

//! Warnings collected while reading; in strict mode the first one throws.
class Diagnostics {
 public:
  explicit Diagnostics(bool strict) : strict_(strict) {}
  void warn(const std::string& kind, const std::string& message);
  void skipped(const std::string& what) { skipped_.push_back(what); }
  [[nodiscard]] std::vector<SdfWarning> take_warnings() { return std::move(warnings_); }
  [[nodiscard]] std::vector<std::string> take_skipped() { return std::move(skipped_); }

 private:
  bool strict_;
  std::vector<SdfWarning> warnings_;
  std::vector<std::string> skipped_;
};

}  // namespace faultnav::sdf_detail
