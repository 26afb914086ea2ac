#pragma once
// Reading one SDF file's XML: where an element is (file, line, element), its numbers with the
// ranges faultnav accepts, and its <pose> in either of SDFormat's rotation formats.

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace faultnav::sdf_detail {

//! The largest coordinate, size or scale faultnav accepts (1000 km): beyond it a world is a typo,
//! and the geometry that follows would overflow the polygon clipper's integer grid.
inline constexpr double kMaxMagnitude = 1e6;

//! An SDFormat version, as <sdf version="1.6">: 1.7 and later resolve pose relative_to.
struct SdfVersion {
  int major = 1;
  int minor = 6;
  [[nodiscard]] bool has_frame_semantics() const { return major > 1 || minor >= 7; }
};

//! A <pose> read: its transform and the frame it is relative to (empty: the default one).
struct RawPose {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  std::string relative_to;
  //! SDFormat 1.4–1.6 `frame` attribute, which Gazebo Classic ignores (kept for a warning).
  std::string ignored_frame;
};

class XmlSource {
 public:
  //! Parses the file; throws faultnav::Error naming it when it is missing or malformed XML.
  explicit XmlSource(std::filesystem::path path);
  XmlSource(const XmlSource&) = delete;
  XmlSource& operator=(const XmlSource&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  //! The <sdf> element; throws when there is none.
  [[nodiscard]] const tinyxml2::XMLElement& sdf_root() const;
  [[nodiscard]] SdfVersion version() const { return version_; }

  //! "file:line: <name>" for messages.
  [[nodiscard]] std::string where(const tinyxml2::XMLElement& e) const;
  [[noreturn]] void fail(const tinyxml2::XMLElement& e, const std::string& what) const;

  //! The element's text, trimmed; `fallback` when it has none.
  [[nodiscard]] static std::string text(const tinyxml2::XMLElement& e, const std::string& fallback = "");
  //! Exactly `count` finite numbers of magnitude at most kMaxMagnitude.
  [[nodiscard]] std::vector<double> numbers(const tinyxml2::XMLElement& e, std::size_t count) const;
  //! A child's single number, or `fallback` when the child is absent; refused unless > 0
  //! (`positive`) or >= 0.
  [[nodiscard]] double child_number(const tinyxml2::XMLElement& parent, const char* name, double fallback,
                                    bool positive) const;
  [[nodiscard]] bool child_bool(const tinyxml2::XMLElement& parent, const char* name, bool fallback) const;
  //! The element's <pose> child (identity when absent), in this file's version.
  [[nodiscard]] RawPose pose_of(const tinyxml2::XMLElement& parent) const;
  //! A required name attribute.
  [[nodiscard]] std::string name_of(const tinyxml2::XMLElement& e) const;

 private:
  std::filesystem::path path_;
  tinyxml2::XMLDocument doc_;
  SdfVersion version_;
};

//! Child elements of `parent` named `name`, in document order.
template <typename F>
void for_each_child(const tinyxml2::XMLElement& parent, const char* name, F&& f) {
  for (const auto* c = parent.FirstChildElement(name); c != nullptr; c = c->NextSiblingElement(name)) f(*c);
}

//! Roll, pitch, yaw as SDFormat composes them (fixed axes: yaw · pitch · roll).
[[nodiscard]] Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw);

}  // namespace faultnav::sdf_detail
