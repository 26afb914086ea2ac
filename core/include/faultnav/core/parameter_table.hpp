#pragma once
//! A parameter struct's fields described once: name, unit kind, range and doc line. Its
//! validate(), the robot scaling of its lengths, its OMPL parameter declarations and its tests
//! all read the one table.

#include <limits>
#include <string>
#include <string_view>

#include "faultnav/core/span.hpp"

namespace faultnav {

//! What a field measures, which says how it scales with the robot (robot_scale.hpp): lengths
//! × λ, speeds × ν, times × λ/ν, rates × ν/λ, decelerations × ν²/λ; `periods` is a count of
//! control periods, so a time (rounded, at least 1); `compute_time` is wall-clock seconds of
//! computation, not the robot's; it, angles, fractions, counts and factors stay. Torques and
//! currents are sized to the robot's motors (fdi_parameters_for), not by its size and speed.
//! A `flag` is a switch, 0 (false) or 1 (true).
enum class UnitKind {
  length,
  speed,
  time,
  rate,
  deceleration,
  angle,
  fraction,
  count,
  periods,
  factor,
  compute_time,
  torque,
  current,
  flag
};
[[nodiscard]] std::string_view to_string(UnitKind kind);

//! An interval of allowed values; an open end excludes its bound, an infinite end means any
//! finite value that way.
struct ParameterRange {
  double lowest = 0.0;
  double highest = 0.0;
  bool lowest_open = false;
  bool highest_open = false;
  [[nodiscard]] bool contains(double value) const;
  [[nodiscard]] std::string to_string() const;  //!< "(0, 1]", "[8, 65536]", "(0, inf)"
};

//! The ranges most fields have.
namespace parameter_ranges {
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();
inline constexpr ParameterRange positive{0.0, kUnbounded, true, true};       //!< (0, inf)
inline constexpr ParameterRange non_negative{0.0, kUnbounded, false, true};  //!< [0, inf)
inline constexpr ParameterRange unit_fraction{0.0, 1.0, true, false};        //!< (0, 1]
inline constexpr ParameterRange closed_fraction{0.0, 1.0, false, false};     //!< [0, 1]
inline constexpr ParameterRange at_least_one{1.0, kUnbounded, false, true};  //!< [1, inf)
inline constexpr ParameterRange switch_values{0.0, 1.0, false, false};       //!< a flag: 0 or 1
}  // namespace parameter_ranges

//! One field of `Struct`: read and written through `get` and `set` (a count is stored as an
//! integer, so `set` rounds nothing: a count's value must already be whole).
template <typename Struct>
struct Parameter {
  std::string_view name;       //!< its path in the struct, e.g. "tree.samples"
  std::string_view ompl_name;  //!< its OMPL parameter name, e.g. "route_tree_samples"
  UnitKind kind;
  ParameterRange range;
  std::string_view suggestion;  //!< OMPL range suggestion for a sweep, "lo:step:hi"
  std::string_view doc;
  double (*get)(const Struct&);
  void (*set)(Struct&, double);
  //! False for a field its kind would scale that must stay as tuned (say why in its doc).
  bool scales_with_robot = true;
};

//! The `get` and `set` of a Parameter<Struct> for the field at `path` (a member, or a nested one).
#define FAULTNAV_PARAMETER_FIELD(Struct, path)                 \
  [](const Struct& p) { return static_cast<double>(p.path); }, \
      [](Struct& p, double v) { p.path = static_cast<decltype(p.path)>(v); }

//! Whether `value` is allowed: finite, in the range, and whole for a count, periods or a flag.
[[nodiscard]] bool parameter_accepts(UnitKind kind, const ParameterRange& range, double value);

//! Throws faultnav::Error "{source}: field '{field}' must be ... , got {value}" unless accepted.
void check_parameter(UnitKind kind, const ParameterRange& range, double value, std::string_view source,
                     std::string_view field);

//! check_parameter on each field of `value` that `table` describes.
template <typename Struct>
void check_parameters(span<const Parameter<Struct>> table, const Struct& value, std::string_view source) {
  for (const Parameter<Struct>& e : table) check_parameter(e.kind, e.range, e.get(value), source, e.name);
}

}  // namespace faultnav
