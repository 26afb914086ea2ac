#include "faultnav/fuzzy/membership.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "faultnav/core/error.hpp"

namespace faultnav {
namespace {

constexpr std::array<std::string_view, 12> kNames{"trimf",  "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf",
                                                  "dsigmf", "psigmf", "smf",     "zmf",      "pimf",    "rampmf"};
constexpr std::array<std::size_t, 12> kParamCounts{3, 4, 2, 4, 3, 2, 4, 4, 2, 2, 4, 2};

// fuzzylite's Ramp: 0 up to `start`, 1 from `end` on, linear between (either direction).
double ramp(double x, double start, double end) {
  if (start < end) {
    if (x <= start) return 0.0;
    if (x >= end) return 1.0;
    return (x - start) / (end - start);
  }
  if (x >= start) return 0.0;
  if (x <= end) return 1.0;
  return (start - x) / (start - end);
}

double sigmoid(double x, double slope, double inflection) {
  return 1.0 / (1.0 + std::exp(-slope * (x - inflection)));
}

double s_shape(double x, double a, double b) {
  if (x <= a) return 0.0;
  if (x >= b) return 1.0;
  const double mid = 0.5 * (a + b);
  if (x <= mid) {
    const double t = (x - a) / (b - a);
    return 2.0 * t * t;
  }
  const double t = (x - b) / (b - a);
  return 1.0 - 2.0 * t * t;
}

double z_shape(double x, double a, double b) {
  if (x <= a) return 1.0;
  if (x >= b) return 0.0;
  const double mid = 0.5 * (a + b);
  if (x <= mid) {
    const double t = (x - a) / (b - a);
    return 1.0 - 2.0 * t * t;
  }
  const double t = (x - b) / (b - a);
  return 2.0 * t * t;
}

}  // namespace

std::string_view to_string(MembershipKind kind) {
  return kNames.at(static_cast<std::size_t>(kind));
}

MembershipKind parse_membership_kind(std::string_view name, std::string_view where) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<MembershipKind>(i);
  }
  throw Error(
      fmt::format("{}: unknown membership function '{}' (supported: trimf, trapmf, gaussmf, gauss2mf, "
                  "gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, rampmf)",
                  where, name));
}

std::size_t parameter_count(MembershipKind kind) {
  return kParamCounts.at(static_cast<std::size_t>(kind));
}

double MembershipFunction::operator()(double x) const {
  return evaluate_membership(kind, params.data(), x);
}

double evaluate_membership(MembershipKind kind, const double* p, double x) {
  switch (kind) {
    case MembershipKind::trimf: {
      const double a = p[0], b = p[1], c = p[2];
      if (x < a || x > c) return 0.0;
      if (x == b) return 1.0;
      if (x < b) return (x - a) / (b - a);
      return (c - x) / (c - b);
    }
    case MembershipKind::trapmf: {
      const double a = p[0], b = p[1], c = p[2], d = p[3];
      if (x < a || x > d) return 0.0;
      if (x < b) return (x - a) / (b - a);
      if (x <= c) return 1.0;
      if (x < d) return (d - x) / (d - c);
      return 0.0;
    }
    case MembershipKind::gaussmf: {
      const double t = (x - p[1]) / p[0];
      return std::exp(-0.5 * t * t);
    }
    case MembershipKind::gauss2mf: {
      double left = 1.0;
      double right = 1.0;
      if (x < p[1]) {
        const double t = (x - p[1]) / p[0];
        left = std::exp(-0.5 * t * t);
      }
      if (x > p[3]) {
        const double t = (x - p[3]) / p[2];
        right = std::exp(-0.5 * t * t);
      }
      return left * right;
    }
    case MembershipKind::gbellmf: return 1.0 / (1.0 + std::pow(std::abs((x - p[2]) / p[0]), 2.0 * p[1]));
    case MembershipKind::sigmf: return sigmoid(x, p[0], p[1]);
    case MembershipKind::dsigmf: return std::abs(sigmoid(x, p[0], p[1]) - sigmoid(x, p[2], p[3]));
    case MembershipKind::psigmf: return sigmoid(x, p[0], p[1]) * sigmoid(x, p[2], p[3]);
    case MembershipKind::smf: return s_shape(x, p[0], p[1]);
    case MembershipKind::zmf: return z_shape(x, p[0], p[1]);
    case MembershipKind::pimf: return s_shape(x, p[0], p[1]) * z_shape(x, p[2], p[3]);
    case MembershipKind::rampmf: return ramp(x, p[0], p[1]);
  }
  return 0.0;
}

std::array<double, 2> MembershipFunction::support() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (kind) {
    case MembershipKind::trimf: return {params[0], params[2]};
    case MembershipKind::trapmf: return {params[0], params[3]};
    case MembershipKind::smf: return {params[0], inf};
    case MembershipKind::zmf: return {-inf, params[1]};
    case MembershipKind::pimf: return {params[0], params[3]};
    case MembershipKind::rampmf:
      return params[0] < params[1] ? std::array{params[0], inf} : std::array{-inf, params[0]};
    default: return {-inf, inf};
  }
}

}  // namespace faultnav
