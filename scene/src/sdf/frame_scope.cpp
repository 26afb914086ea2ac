#include "frame_scope.hpp"

#include <fmt/format.h>

namespace faultnav::sdf_detail {

std::optional<Eigen::Isometry3d> ModelSpec::frame(const std::string& scoped_name) const {
  if (scoped_name == "__model__") return Eigen::Isometry3d::Identity();
  const auto split = scoped_name.find("::");
  const std::string head = scoped_name.substr(0, split);
  const auto it = frames.find(head);
  if (it == frames.end()) return std::nullopt;
  if (split == std::string::npos) return it->second;
  for (const NestedSpec& n : nested) {
    if (n.name != head) continue;
    const auto inner = n.model->frame(scoped_name.substr(split + 2));
    if (!inner) return std::nullopt;
    return it->second * *inner;
  }
  return std::nullopt;
}

FrameScope::FrameScope(const XmlSource& source, std::string scope_frame, std::vector<FrameEntry> entries)
    : source_(source),
      scope_frame_(std::move(scope_frame)),
      entries_(std::move(entries)),
      state_(entries_.size(), 0),
      resolved_(entries_.size(), Eigen::Isometry3d::Identity()) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto [it, inserted] = index_.emplace(entries_[i].name, i);
    if (!inserted) source_.fail(*entries_[i].element, fmt::format("the name '{}' is used twice in one scope", it->first));
  }
}

Eigen::Isometry3d FrameScope::pose_of(const std::string& name) {
  const std::size_t i = index_.at(name);
  if (state_[i] == 2) return resolved_[i];
  const FrameEntry& e = entries_[i];
  if (state_[i] == 1) source_.fail(*e.element, fmt::format("the poses of '{}' form a cycle of relative_to", name));
  state_[i] = 1;
  const std::string& reference = e.pose.relative_to.empty() ? e.default_relative_to : e.pose.relative_to;
  Eigen::Isometry3d pose = frame(reference, *e.element) * e.pose.transform;
  if (!e.placement_frame.empty() && e.model != nullptr) {
    const auto placed = e.model->frame(e.placement_frame);
    if (!placed) {
      source_.fail(*e.element, fmt::format("placement_frame '{}' names no frame of model '{}'", e.placement_frame,
                                           e.model->name));
    }
    pose = pose * placed->inverse();
  }
  resolved_[i] = pose;
  state_[i] = 2;
  return pose;
}

Eigen::Isometry3d FrameScope::frame(const std::string& reference, const tinyxml2::XMLElement& asking) {
  if (reference.empty() || reference == scope_frame_) return Eigen::Isometry3d::Identity();
  const auto split = reference.find("::");
  const std::string head = reference.substr(0, split);
  const auto it = index_.find(head);
  if (it == index_.end()) source_.fail(asking, fmt::format("relative_to '{}' names no frame in this scope", reference));
  const Eigen::Isometry3d head_pose = pose_of(head);
  if (split == std::string::npos) return head_pose;
  const ModelSpec* model = entries_[it->second].model;
  const auto inner = model != nullptr ? model->frame(reference.substr(split + 2)) : std::nullopt;
  if (!inner) source_.fail(asking, fmt::format("relative_to '{}' names no frame in this scope", reference));
  return head_pose * *inner;
}

}  // namespace faultnav::sdf_detail
