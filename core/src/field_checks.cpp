#include "faultnav/core/field_checks.hpp"

#include <fmt/format.h>

#include <cmath>

#include "faultnav/core/error.hpp"

namespace faultnav {

void require_positive(double value, std::string_view source, std::string_view field) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw Error(fmt::format("{}: field '{}' must be a finite positive number, got {}", source, field, value));
  }
}

void require_non_negative(double value, std::string_view source, std::string_view field) {
  if (!std::isfinite(value) || value < 0.0) {
    throw Error(fmt::format("{}: field '{}' must be finite and >= 0, got {}", source, field, value));
  }
}

void require_fraction(double value, std::string_view source, std::string_view field) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    throw Error(fmt::format("{}: field '{}' must be in [0, 1], got {}", source, field, value));
  }
}

void require_finite(const Pose2& pose, std::string_view source, std::string_view field) {
  if (!is_finite(pose)) {
    throw Error(fmt::format("{}: field '{}' must be finite, got ({}, {}, {})", source, field, pose.x_m, pose.y_m,
                            pose.theta_rad));
  }
}

void require_finite(const Twist2& twist, std::string_view source, std::string_view field) {
  if (!is_finite(twist)) {
    throw Error(fmt::format("{}: field '{}' must be finite, got ({}, {}, {})", source, field, twist.vx_mps,
                            twist.vy_mps, twist.omega_radps));
  }
}

}  // namespace faultnav
