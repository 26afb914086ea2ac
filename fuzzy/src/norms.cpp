// The Octave toolkit's and MATLAB's T-norms and S-norms by name, and Octave's hedges.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "faultnav/fuzzy/sugeno.hpp"

namespace faultnav {

namespace {
constexpr std::array<std::string_view, 7> kAndNames{"min",
                                                    "prod",
                                                    "algebraic_product",
                                                    "einstein_product",
                                                    "hamacher_product",
                                                    "bounded_difference",
                                                    "drastic_product"};
constexpr std::array<std::string_view, 7> kOrNames{"max",          "probor",      "algebraic_sum", "einstein_sum",
                                                   "hamacher_sum", "bounded_sum", "drastic_sum"};

template <typename Method, std::size_t N>
std::optional<Method> parse_method(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Method>(i);
  }
  return std::nullopt;
}
}  // namespace

std::string_view to_string(AndMethod method) {
  return kAndNames.at(static_cast<std::size_t>(method));
}
std::string_view to_string(OrMethod method) {
  return kOrNames.at(static_cast<std::size_t>(method));
}
std::optional<AndMethod> parse_and_method(std::string_view name) {
  return parse_method<AndMethod>(kAndNames, name);
}
std::optional<OrMethod> parse_or_method(std::string_view name) {
  return parse_method<OrMethod>(kOrNames, name);
}

double apply_antecedent_hedge(double degree, double exponent) {
  // x·x and sqrt are pow's correctly rounded values for 2 and 0.5, only cheaper.
  if (exponent == hedge::none) return degree;
  if (exponent == hedge::very) return degree * degree;
  if (exponent == hedge::somewhat) return std::sqrt(degree);
  return std::pow(degree, exponent);
}

double apply_consequent_hedge(double strength, double exponent) {
  if (exponent == hedge::none) return strength;
  if (exponent == hedge::very) return std::sqrt(strength);
  if (exponent == hedge::somewhat) return strength * strength;
  return std::pow(strength, 1.0 / exponent);
}

}  // namespace faultnav
