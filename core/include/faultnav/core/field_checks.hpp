#pragma once
//! The checks every validate(params, source) makes, with one wording for every message:
//! "<source>: field '<field>' must be ..., got <value>".

#include <cmath>
#include <string_view>

#include "faultnav/core/pose.hpp"

namespace faultnav {

//! Throws faultnav::Error unless `value` is finite and > 0.
void require_positive(double value, std::string_view source, std::string_view field);
//! Throws faultnav::Error unless `value` is finite and >= 0.
void require_non_negative(double value, std::string_view source, std::string_view field);
//! Throws faultnav::Error unless `value` is finite and in [0, 1].
void require_fraction(double value, std::string_view source, std::string_view field);
//! Throws faultnav::Error unless every coordinate is finite.
void require_finite(const Pose2& pose, std::string_view source, std::string_view field);
void require_finite(const Twist2& twist, std::string_view source, std::string_view field);

//! Every coordinate finite (a pose with a NaN is nowhere: never valid, never free). Inline: every
//! geometric query asks it first.
[[nodiscard]] inline bool is_finite(const Pose2& pose) {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.theta_rad);
}
[[nodiscard]] inline bool is_finite(const Twist2& twist) {
  return std::isfinite(twist.vx_mps) && std::isfinite(twist.vy_mps) && std::isfinite(twist.omega_radps);
}

}  // namespace faultnav
