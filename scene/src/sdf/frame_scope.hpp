#pragma once
// The named frames of one scope (a model, or a world) and their poses in the scope's own frame,
// resolved through SDFormat 1.7's pose graph: each pose is relative to the frame it names, or to
// its default (the scope for links, models and includes; attached_to for frames; the child link
// for joints). A placement_frame moves the included model so that frame lands on the pose.

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <string>
#include <unordered_map>
#include <vector>

#include "model_spec.hpp"
#include "xml_source.hpp"

namespace faultnav::sdf_detail {

struct FrameEntry {
  std::string name;
  RawPose pose;
  std::string default_relative_to;  //!< empty: the scope's own frame
  const ModelSpec* model = nullptr;  //!< a nested model or include: its frames are reachable as name::frame
  std::string placement_frame;
  const tinyxml2::XMLElement* element = nullptr;
};

class FrameScope {
 public:
  //! `scope_frame` names the scope itself ("__model__" or "world").
  FrameScope(const XmlSource& source, std::string scope_frame, std::vector<FrameEntry> entries);

  //! The pose of the entry named `name` in the scope frame.
  [[nodiscard]] Eigen::Isometry3d pose_of(const std::string& name);
  //! The frame a relative_to names (empty: the scope), asked by `asking` for messages.
  [[nodiscard]] Eigen::Isometry3d frame(const std::string& reference, const tinyxml2::XMLElement& asking);
  [[nodiscard]] const std::vector<FrameEntry>& entries() const { return entries_; }

 private:
  const XmlSource& source_;
  std::string scope_frame_;
  std::vector<FrameEntry> entries_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<int> state_;  // 0 unresolved, 1 resolving, 2 resolved
  std::vector<Eigen::Isometry3d> resolved_;
};

}  // namespace faultnav::sdf_detail
