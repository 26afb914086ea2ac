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

double conjunction(AndMethod method, double a, double b) {
  switch (method) {
    case AndMethod::min: return std::min(a, b);
    case AndMethod::prod:
    case AndMethod::algebraic_product: return a * b;
    case AndMethod::einstein_product: return (a * b) / (2.0 - (a + b - a * b));
    case AndMethod::hamacher_product: return a + b == 0.0 ? 0.0 : (a * b) / (a + b - a * b);
    case AndMethod::bounded_difference: return std::max(0.0, a + b - 1.0);
    case AndMethod::drastic_product: return std::max(a, b) == 1.0 ? std::min(a, b) : 0.0;
  }
  return 0.0;
}

double disjunction(OrMethod method, double a, double b) {
  switch (method) {
    case OrMethod::max: return std::max(a, b);
    case OrMethod::probor:
    case OrMethod::algebraic_sum: return a + b - a * b;
    case OrMethod::einstein_sum: return (a + b) / (1.0 + a * b);
    case OrMethod::hamacher_sum: {
      // As the dual of the product, 1 − T(1 − a, 1 − b): the textbook (a + b − 2ab) / (1 − ab)
      // cancels catastrophically near a or b = 1 (S(1 − ε, 1) comes out 2 or 0.5, not 1).
      const double x = 1.0 - a, y = 1.0 - b;
      return x + y == 0.0 ? 1.0 : 1.0 - (x * y) / (x + y - x * y);
    }
    case OrMethod::bounded_sum: return std::min(1.0, a + b);
    case OrMethod::drastic_sum: return std::min(a, b) == 0.0 ? std::max(a, b) : 1.0;
  }
  return 1.0;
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
