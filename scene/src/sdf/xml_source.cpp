#include "xml_source.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>

#include "faultnav/core/error.hpp"

namespace faultnav::sdf_detail {
namespace {

std::vector<std::string> tokens(const std::string& text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])) != 0) ++i;
    std::size_t j = i;
    while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j])) == 0) ++j;
    if (j > i) out.push_back(text.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<double> parse_double(const std::string& token) {
  double value = 0.0;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

SdfVersion parse_version(const std::string& text) {
  SdfVersion v;
  const auto dot = text.find('.');
  if (dot == std::string::npos) return v;
  try {
    v.major = std::stoi(text.substr(0, dot));
    v.minor = std::stoi(text.substr(dot + 1));
  } catch (const std::exception&) {
    return SdfVersion{};
  }
  return v;
}

bool is_true(const char* value) {
  return value != nullptr && (std::strcmp(value, "true") == 0 || std::strcmp(value, "1") == 0);
}

}  // namespace

Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

XmlSource::XmlSource(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) throw Error(fmt::format("{}: SDF file not found", path_.string()));
  if (doc_.LoadFile(path_.string().c_str()) != tinyxml2::XML_SUCCESS) {
    throw Error(fmt::format("{}:{}: not a readable SDF file (malformed XML): {}", path_.string(), doc_.ErrorLineNum(),
                            doc_.ErrorStr() != nullptr ? doc_.ErrorStr() : "unknown error"));
  }
  const auto* root = doc_.RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "sdf") != 0) {
    throw Error(fmt::format("{}: not an SDF file: no <sdf> root element", path_.string()));
  }
  const char* version = root->Attribute("version");
  if (version == nullptr) fail(*root, "<sdf> has no version attribute");
  version_ = parse_version(version);
}

const tinyxml2::XMLElement& XmlSource::sdf_root() const { return *doc_.RootElement(); }

std::string XmlSource::where(const tinyxml2::XMLElement& e) const {
  return fmt::format("{}:{}: <{}>", path_.string(), e.GetLineNum(), e.Name());
}

void XmlSource::fail(const tinyxml2::XMLElement& e, const std::string& what) const {
  throw Error(fmt::format("{}: {}", where(e), what));
}

std::string XmlSource::text(const tinyxml2::XMLElement& e, const std::string& fallback) {
  const char* t = e.GetText();
  if (t == nullptr) return fallback;
  std::string s(t);
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return fallback;
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<double> XmlSource::numbers(const tinyxml2::XMLElement& e, std::size_t count) const {
  const auto items = tokens(text(e));
  if (items.size() != count) fail(e, fmt::format("expected {} numbers, got '{}'", count, text(e)));
  std::vector<double> out;
  out.reserve(count);
  for (const auto& item : items) {
    const auto v = parse_double(item);
    if (!v || !std::isfinite(*v)) fail(e, fmt::format("'{}' is not a finite number", item));
    if (std::abs(*v) > kMaxMagnitude) {
      fail(e, fmt::format("{} is beyond the accepted range (|value| <= {:g})", item, kMaxMagnitude));
    }
    out.push_back(*v);
  }
  return out;
}

double XmlSource::child_number(const tinyxml2::XMLElement& parent, const char* name, double fallback,
                               bool positive) const {
  const auto* c = parent.FirstChildElement(name);
  if (c == nullptr) return fallback;
  const double v = numbers(*c, 1)[0];
  if (positive ? !(v > 0.0) : !(v >= 0.0)) fail(*c, fmt::format("must be {} 0, got {}", positive ? ">" : ">=", v));
  return v;
}

bool XmlSource::child_bool(const tinyxml2::XMLElement& parent, const char* name, bool fallback) const {
  const auto* c = parent.FirstChildElement(name);
  if (c == nullptr) return fallback;
  const std::string t = text(*c);
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  fail(*c, fmt::format("'{}' is not a boolean (true, false, 1 or 0)", t));
}

RawPose XmlSource::pose_of(const tinyxml2::XMLElement& parent) const {
  RawPose pose;
  const auto* p = parent.FirstChildElement("pose");
  if (p == nullptr) return pose;
  const char* format = p->Attribute("rotation_format");
  const bool quaternion = format != nullptr && std::strcmp(format, "quat_xyzw") == 0;
  if (format != nullptr && !quaternion && std::strcmp(format, "euler_rpy") != 0) {
    fail(*p, fmt::format("rotation_format '{}' is neither euler_rpy nor quat_xyzw", format));
  }
  const auto v = text(*p).empty() ? std::vector<double>(quaternion ? 7 : 6, 0.0) : numbers(*p, quaternion ? 7 : 6);
  pose.transform.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  if (quaternion) {
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (!(q.norm() > 1e-12)) fail(*p, "the quaternion is zero");
    pose.transform.linear() = q.normalized().toRotationMatrix();
  } else {
    const double unit = is_true(p->Attribute("degrees")) ? std::numbers::pi / 180.0 : 1.0;
    pose.transform.linear() = rpy_rotation(v[3] * unit, v[4] * unit, v[5] * unit);
  }
  if (const char* rel = p->Attribute("relative_to"); rel != nullptr && version_.has_frame_semantics()) {
    pose.relative_to = rel;
  }
  if (const char* frame = p->Attribute("frame"); frame != nullptr && *frame != '\0' && !version_.has_frame_semantics()) {
    pose.ignored_frame = frame;
  }
  return pose;
}

std::string XmlSource::name_of(const tinyxml2::XMLElement& e) const {
  const char* n = e.Attribute("name");
  if (n == nullptr || *n == '\0') fail(e, "has no name attribute");
  return n;
}

}  // namespace faultnav::sdf_detail
