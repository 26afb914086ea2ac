#include "faultnav/core/parameter_table.hpp"

#include <fmt/format.h>

#include <cmath>

#include "faultnav/core/error.hpp"

namespace faultnav {

std::string_view to_string(UnitKind kind) {
  switch (kind) {
    case UnitKind::length: return "length";
    case UnitKind::speed: return "speed";
    case UnitKind::time: return "time";
    case UnitKind::rate: return "rate";
    case UnitKind::deceleration: return "deceleration";
    case UnitKind::angle: return "angle";
    case UnitKind::periods: return "periods";
    case UnitKind::compute_time: return "compute_time";
    case UnitKind::fraction: return "fraction";
    case UnitKind::count: return "count";
    case UnitKind::factor: return "factor";
    case UnitKind::torque: return "torque";
    case UnitKind::current: return "current";
    case UnitKind::flag: return "flag";
  }
  return "?";
}

bool ParameterRange::contains(double value) const {
  const bool above = lowest_open ? value > lowest : value >= lowest;
  const bool below = highest_open ? value < highest : value <= highest;
  return above && below;
}

std::string ParameterRange::to_string() const {
  const auto bound = [](double v) {
    return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : fmt::format("{}", v);
  };
  return fmt::format("{}{}, {}{}", lowest_open ? '(' : '[', bound(lowest), bound(highest), highest_open ? ')' : ']');
}

namespace {
bool is_whole(UnitKind kind) {
  return kind == UnitKind::count || kind == UnitKind::periods || kind == UnitKind::flag;
}
}  // namespace

bool parameter_accepts(UnitKind kind, const ParameterRange& range, double value) {
  return std::isfinite(value) && range.contains(value) && (!is_whole(kind) || value == std::floor(value));
}

void check_parameter(UnitKind kind, const ParameterRange& range, double value, std::string_view source,
                     std::string_view field) {
  if (parameter_accepts(kind, range, value)) return;
  if (kind == UnitKind::flag) {
    throw Error(fmt::format("{}: field '{}' must be 0 (false) or 1 (true), got {}", source, field, value));
  }
  throw Error(fmt::format("{}: field '{}' must be {}in {}, got {}", source, field,
                          is_whole(kind) ? "a whole number " : "a finite number ", range.to_string(), value));
}

}  // namespace faultnav
