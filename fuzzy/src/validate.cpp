// Checks a Sugeno system before it is compiled: ranges, term parameters, rule indices, hedges.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "faultnav/fuzzy/sugeno.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav {
namespace {

void validate_terms(const FuzzyInput& input, std::string_view source) {
  for (const auto& mf : input.terms) {
    const auto where = fmt::format("{}: input '{}' term '{}'", source, input.name, mf.name);
    if (mf.params.size() != parameter_count(mf.kind)) {
      throw Error(fmt::format("{}: {} needs {} parameters, got {}", where, to_string(mf.kind), parameter_count(mf.kind),
                              mf.params.size()));
    }
    for (const double v : mf.params) {
      if (!std::isfinite(v)) throw Error(fmt::format("{}: parameters must be finite", where));
    }
    const auto& p = mf.params;
    bool ok = true;
    switch (mf.kind) {
      case MembershipKind::trimf: ok = p[0] <= p[1] && p[1] <= p[2] && p[0] < p[2]; break;
      case MembershipKind::trapmf: ok = p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3] && p[0] < p[3]; break;
      case MembershipKind::gaussmf: ok = p[0] != 0.0; break;
      case MembershipKind::gauss2mf: ok = p[0] != 0.0 && p[2] != 0.0; break;
      case MembershipKind::gbellmf: ok = p[0] != 0.0; break;
      case MembershipKind::smf:
      case MembershipKind::zmf: ok = p[0] < p[1]; break;
      case MembershipKind::pimf: ok = p[0] < p[1] && p[2] < p[3]; break;
      case MembershipKind::rampmf: ok = p[0] != p[1]; break;
      default: break;
    }
    if (!ok)
      throw Error(
          fmt::format("{}: parameters {} are not ordered/valid for {}", where, fmt::join(p, " "), to_string(mf.kind)));
  }
}

// An index names one of the variable's terms, 0, or (negated) −k.
template <typename Variable>
void check_index(int index, const Variable& variable, std::string_view where, const char* side, std::size_t k) {
  if (std::abs(static_cast<long long>(index)) > static_cast<long long>(variable.terms.size())) {
    throw Error(fmt::format("{}: {} {} names term {}, but '{}' has {}", where, side, k + 1, index, variable.name,
                            variable.terms.size()));
  }
}

// Octave's encoding holds exponents 0.1, 0.2, …, 9.9 (ten times a two-digit fraction).
void check_hedges(const std::vector<double>& hedges, std::size_t count, std::string_view where, const char* side) {
  if (hedges.empty()) return;
  if (hedges.size() != count) {
    throw Error(fmt::format("{}: {} hedges: needs {} (or none), got {}", where, side, count, hedges.size()));
  }
  for (std::size_t k = 0; k < count; ++k) {
    const double tenths = hedges[k] * 10.0;
    if (!(hedges[k] >= 0.0 && hedges[k] < 10.0) || std::abs(tenths - std::round(tenths)) > 1e-9) {
      throw Error(fmt::format("{}: {} {} hedge {} is not a multiple of 0.1 in [0, 10)", where, side, k + 1, hedges[k]));
    }
  }
}

void validate_rule(const SugenoSystem& s, const FuzzyRule& rule, std::string_view where) {
  if (rule.antecedents.size() != s.inputs.size() || rule.consequents.size() != s.outputs.size()) {
    throw Error(fmt::format("{}: needs {} input and {} output indices", where, s.inputs.size(), s.outputs.size()));
  }
  for (std::size_t i = 0; i < s.inputs.size(); ++i) check_index(rule.antecedents[i], s.inputs[i], where, "input", i);
  for (std::size_t o = 0; o < s.outputs.size(); ++o) check_index(rule.consequents[o], s.outputs[o], where, "output", o);
  check_hedges(rule.antecedent_hedges, s.inputs.size(), where, "input");
  check_hedges(rule.consequent_hedges, s.outputs.size(), where, "output");
  if (!(rule.weight >= 0.0 && rule.weight <= 1.0)) throw Error(fmt::format("{}: weight must be in [0, 1]", where));
}

}  // namespace

void validate(const SugenoSystem& s, std::string_view source) {
  if (s.inputs.empty()) throw Error(fmt::format("{}: the system has no inputs", source));
  if (s.outputs.empty()) throw Error(fmt::format("{}: the system has no outputs", source));
  for (const auto& in : s.inputs) {
    if (!(std::isfinite(in.range_min) && std::isfinite(in.range_max) && in.range_min < in.range_max)) {
      throw Error(fmt::format("{}: input '{}' Range must be finite with min < max", source, in.name));
    }
    // An input without terms (MATLAB's NumMFs=0) only feeds linear outputs; rules name it 0.
    validate_terms(in, source);
  }
  for (const auto& out : s.outputs) {
    if (!(std::isfinite(out.range_min) && std::isfinite(out.range_max) && out.range_min <= out.range_max)) {
      throw Error(fmt::format("{}: output '{}' Range must be finite with min <= max", source, out.name));
    }
    for (const auto& t : out.terms) {
      const std::size_t want = t.linear ? s.inputs.size() + 1 : 1;
      if (t.coefficients.size() != want) {
        throw Error(fmt::format("{}: output '{}' term '{}' ({}) needs {} parameters, got {}", source, out.name, t.name,
                                t.linear ? "linear" : "constant", want, t.coefficients.size()));
      }
      for (const double v : t.coefficients) {
        if (!std::isfinite(v))
          throw Error(fmt::format("{}: output '{}' term '{}' has a non-finite parameter", source, out.name, t.name));
      }
    }
  }
  for (std::size_t r = 0; r < s.rules.size(); ++r)
    validate_rule(s, s.rules[r], fmt::format("{}: rule {}", source, r + 1));
}

}  // namespace faultnav
