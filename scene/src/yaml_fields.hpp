#pragma once
// Reading typed fields from YAML with errors that name the file, line and field.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav::detail {

class YamlFile {
 public:
  static constexpr double kMaxMagnitude = 1e6;

  explicit YamlFile(std::string source) : source_(std::move(source)) {}

  [[nodiscard]] YAML::Node load() const {
    const std::string text = read_text_file(source_, "file");
    try {
      return YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw Error(fmt::format("{}:{}: malformed YAML: {}", source_, e.mark.line + 1, e.msg));
    }
  }

  [[noreturn]] void fail(const YAML::Node& node, std::string_view field, std::string_view what) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    if (line > 0) throw Error(fmt::format("{}:{}: field '{}' {}", source_, line, field, what));
    throw Error(fmt::format("{}: field '{}' {}", source_, field, what));
  }

  [[nodiscard]] double number(const YAML::Node& node, std::string_view field) const {
    if (!node.IsDefined()) fail(node, field, "is missing (a number)");
    if (!node.IsScalar()) fail(node, field, "must be a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, field, fmt::format("must be a number, got '{}'", node.Scalar()));
    }
    if (!std::isfinite(v)) fail(node, field, "must be finite");
    // Scenes are in metres and seconds: beyond 1000 km (or 11 days) a value is a slip, and
    // positions that large lose the millimetre precision the collision checks need.
    if (std::abs(v) > kMaxMagnitude) fail(node, field, fmt::format("= {} is beyond the limit ±{:g}", v, kMaxMagnitude));
    return v;
  }

  [[nodiscard]] double positive(const YAML::Node& node, std::string_view field) const {
    const double v = number(node, field);
    if (v <= 0.0) fail(node, field, fmt::format("must be > 0, got {}", v));
    return v;
  }

  [[nodiscard]] double non_negative(const YAML::Node& node, std::string_view field) const {
    const double v = number(node, field);
    if (v < 0.0) fail(node, field, fmt::format("must be >= 0, got {}", v));
    return v;
  }

  [[nodiscard]] std::vector<double> numbers(const YAML::Node& node, std::string_view field, std::size_t min_count,
                                            std::size_t max_count) const {
    if (!node.IsDefined()) fail(node, field, "is missing (a list of numbers)");
    if (!node.IsSequence() || node.size() < min_count || node.size() > max_count) {
      fail(node, field,
           min_count == max_count ? fmt::format("must be a list of {} numbers", min_count)
                                  : fmt::format("must be a list of {} to {} numbers", min_count, max_count));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(number(node[i], fmt::format("{}[{}]", field, i)));
    return out;
  }

  [[nodiscard]] std::string text(const YAML::Node& node, std::string_view field) const {
    if (!node.IsDefined()) fail(node, field, "is missing (a string)");
    if (!node.IsScalar()) fail(node, field, "must be a string");
    return node.Scalar();
  }

  [[nodiscard]] bool boolean(const YAML::Node& node, std::string_view field) const {
    const std::string v = text(node, field);
    if (v == "true" || v == "yes" || v == "on") return true;
    if (v == "false" || v == "no" || v == "off") return false;
    fail(node, field, fmt::format("must be true or false, got '{}'", v));
  }

  //! A mapping key as text; keys that are lists or maps (valid YAML) are an error here.
  [[nodiscard]] std::string key(const YAML::Node& node, std::string_view where) const {
    if (!node.IsScalar()) fail(node, where, "has a key that is not a plain name");
    return node.Scalar();
  }

  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  std::string source_;
};

}  // namespace faultnav::detail
