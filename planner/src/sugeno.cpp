#include "faultnav/planner/sugeno.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "faultnav/robot/error.hpp"

namespace faultnav {
namespace {

void validate_terms(const FuzzyInput& input, std::string_view source) {
  for (const auto& mf : input.terms) {
    const auto where = fmt::format("{}: input '{}' term '{}'", source, input.name, mf.name);
    if (mf.params.size() != parameter_count(mf.kind)) {
      throw Error(fmt::format("{}: {} needs {} parameters, got {}", where, to_string(mf.kind),
                              parameter_count(mf.kind), mf.params.size()));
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
      default: break;
    }
    if (!ok) throw Error(fmt::format("{}: parameters {} are not ordered/valid for {}", where, fmt::join(p, " "), to_string(mf.kind)));
  }
}

}  // namespace

void validate(const SugenoSystem& s, std::string_view source) {
  if (s.inputs.empty()) throw Error(fmt::format("{}: the system has no inputs", source));
  if (s.outputs.empty()) throw Error(fmt::format("{}: the system has no outputs", source));
  for (const auto& in : s.inputs) {
    if (!(std::isfinite(in.range_min) && std::isfinite(in.range_max) && in.range_min < in.range_max)) {
      throw Error(fmt::format("{}: input '{}' Range must be finite with min < max", source, in.name));
    }
    if (in.terms.empty()) throw Error(fmt::format("{}: input '{}' has no membership functions", source, in.name));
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
        if (!std::isfinite(v)) throw Error(fmt::format("{}: output '{}' term '{}' has a non-finite parameter", source, out.name, t.name));
      }
    }
  }
  for (std::size_t r = 0; r < s.rules.size(); ++r) {
    const auto& rule = s.rules[r];
    const auto where = fmt::format("{}: rule {}", source, r + 1);
    if (rule.antecedents.size() != s.inputs.size() || rule.consequents.size() != s.outputs.size()) {
      throw Error(fmt::format("{}: needs {} input and {} output indices", where, s.inputs.size(), s.outputs.size()));
    }
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      if (std::abs(rule.antecedents[i]) > static_cast<int>(s.inputs[i].terms.size())) {
        throw Error(fmt::format("{}: input {} names term {}, but '{}' has {}", where, i + 1, rule.antecedents[i],
                                s.inputs[i].name, s.inputs[i].terms.size()));
      }
    }
    for (std::size_t o = 0; o < s.outputs.size(); ++o) {
      if (rule.consequents[o] < 0 || rule.consequents[o] > static_cast<int>(s.outputs[o].terms.size())) {
        throw Error(fmt::format("{}: output {} names term {}, but '{}' has {}", where, o + 1, rule.consequents[o],
                                s.outputs[o].name, s.outputs[o].terms.size()));
      }
    }
    if (!(rule.weight >= 0.0 && rule.weight <= 1.0)) throw Error(fmt::format("{}: weight must be in [0, 1]", where));
  }
}

SugenoEngine::SugenoEngine(SugenoSystem system) : system_(std::move(system)) {
  validate(system_, system_.name.empty() ? "fuzzy system" : system_.name);
  const std::size_t n = system_.inputs.size();
  radix_.resize(n);
  stride_.resize(n);
  std::size_t tuples = 1;
  for (std::size_t i = n; i-- > 0;) {
    radix_[i] = system_.inputs[i].terms.size() + 1;
    stride_[i] = tuples;
    tuples *= radix_[i];
  }
  // Index AND rules without negation by their term tuple (don't care = 0) when the table stays
  // small; everything else is scanned.
  constexpr std::size_t kMaxTuples = 1U << 20;
  std::vector<std::vector<std::size_t>> buckets(tuples <= kMaxTuples ? tuples : 0);
  for (std::size_t r = 0; r < system_.rules.size(); ++r) {
    const auto& rule = system_.rules[r];
    const bool indexable = !buckets.empty() && !rule.use_or &&
                           std::all_of(rule.antecedents.begin(), rule.antecedents.end(), [](int a) { return a >= 0; });
    if (!indexable) {
      scanned_rules_.push_back(r);
      continue;
    }
    std::size_t key = 0;
    for (std::size_t i = 0; i < n; ++i) key += static_cast<std::size_t>(rule.antecedents[i]) * stride_[i];
    buckets[key].push_back(r);
  }
  bucket_start_.assign(buckets.size() + 1, 0);
  for (std::size_t k = 0; k < buckets.size(); ++k) bucket_start_[k + 1] = bucket_start_[k] + buckets[k].size();
  for (const auto& b : buckets) bucket_rules_.insert(bucket_rules_.end(), b.begin(), b.end());
}

double SugenoEngine::evaluate(std::span<const double> inputs) const {
  double out = 0.0;
  evaluate(inputs, std::span<double>(&out, 1));
  return out;
}

void SugenoEngine::evaluate(std::span<const double> raw_inputs, std::span<double> outputs) const {
  const std::size_t n = system_.inputs.size();
  const std::size_t m = system_.outputs.size();
  if (raw_inputs.size() != n || outputs.size() != m) {
    throw Error(fmt::format("{}: expected {} inputs and {} outputs, got {} and {}", system_.name, n, m, raw_inputs.size(),
                            outputs.size()));
  }
  constexpr std::size_t kSmall = 16;
  std::array<double, kSmall> x_small{};
  std::vector<double> x_large;
  double* x = n <= kSmall ? x_small.data() : (x_large.resize(n), x_large.data());
  for (std::size_t i = 0; i < n; ++i) {
    const auto& in = system_.inputs[i];
    const double v = raw_inputs[i];
    x[i] = std::isnan(v) ? v : std::clamp(v, in.range_min, in.range_max);
  }
  // μ of every term of every input (small: a few dozen evaluations).
  std::array<double, 128> mu_small{};
  std::vector<double> mu_large;
  std::size_t total_terms = 0;
  for (const auto& in : system_.inputs) total_terms += in.terms.size();
  double* mu = total_terms <= mu_small.size() ? mu_small.data() : (mu_large.resize(total_terms), mu_large.data());
  std::array<std::size_t, kSmall + 1> offset_small{};
  std::vector<std::size_t> offset_large;
  std::size_t* offset = n + 1 <= offset_small.size() ? offset_small.data() : (offset_large.resize(n + 1), offset_large.data());
  offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& terms = system_.inputs[i].terms;
    for (std::size_t t = 0; t < terms.size(); ++t) mu[offset[i] + t] = terms[t](x[i]);
    offset[i + 1] = offset[i] + terms.size();
  }

  std::array<double, 8> num_small{};
  std::array<double, 8> den_small{};
  std::vector<double> num_large;
  std::vector<double> den_large;
  double* numerator = m <= 8 ? num_small.data() : (num_large.assign(m, 0.0), num_large.data());  // zeroed
  double* denominator = m <= 8 ? den_small.data() : (den_large.assign(m, 0.0), den_large.data());
  const bool product = system_.and_method == AndMethod::prod;

  const auto fire = [&](std::size_t r, double strength) {
    const auto& rule = system_.rules[r];
    const double w = strength * rule.weight;
    if (w == 0.0) return;
    for (std::size_t o = 0; o < m; ++o) {
      const int c = rule.consequents[o];
      if (c == 0) continue;
      const auto& term = system_.outputs[o].terms[static_cast<std::size_t>(c - 1)];
      double z = term.coefficients.back();
      if (term.linear) {
        z = 0.0;
        for (std::size_t i = 0; i < n; ++i) z += term.coefficients[i] * x[i];
        z += term.coefficients[n];
      }
      numerator[o] += w * z;
      denominator[o] += w;
    }
  };

  // Indexed rules: enumerate tuples of firing terms (plus "don't care") per input.
  if (!bucket_start_.empty()) {
    std::array<std::size_t, 160> active_small{};
    std::vector<std::size_t> active_large;
    std::size_t* active = total_terms + n <= active_small.size() ? active_small.data()
                                                                 : (active_large.resize(total_terms + n), active_large.data());
    std::array<std::size_t, kSmall + 1> begin_small{};
    std::array<std::size_t, kSmall> choice_small{};
    std::vector<std::size_t> begin_large;
    std::vector<std::size_t> choice_large;
    std::size_t* begin = n + 1 <= begin_small.size() ? begin_small.data() : (begin_large.resize(n + 1), begin_large.data());
    std::size_t* choice = n <= kSmall ? choice_small.data() : (choice_large.assign(n, 0), choice_large.data());
    std::size_t used = 0;
    for (std::size_t i = 0; i < n; ++i) {
      begin[i] = used;
      active[used++] = 0;  // don't care
      for (std::size_t t = 0; t < system_.inputs[i].terms.size(); ++t) {
        if (mu[offset[i] + t] > 0.0) active[used++] = t + 1;
      }
      choice[i] = begin[i];
    }
    begin[n] = used;
    while (true) {
      std::size_t key = 0;
      double strength = product ? 1.0 : std::numeric_limits<double>::infinity();
      bool any_term = false;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t term = active[choice[i]];
        key += term * stride_[i];
        if (term == 0) continue;
        any_term = true;
        const double v = mu[offset[i] + term - 1];
        strength = product ? strength * v : std::min(strength, v);
      }
      if (any_term) {  // a rule of only "don't care" never fires (as in MATLAB)
        for (std::size_t k = bucket_start_[key]; k < bucket_start_[key + 1]; ++k) fire(bucket_rules_[k], strength);
      }
      std::size_t i = n;
      while (i-- > 0) {
        if (++choice[i] < begin[i + 1]) break;
        choice[i] = begin[i];
      }
      if (i == static_cast<std::size_t>(-1)) break;
    }
  }
  // Scanned rules: OR, negations, or tables too large to index.
  for (const std::size_t r : scanned_rules_) {
    const auto& rule = system_.rules[r];
    double strength = rule.use_or ? 0.0 : (product ? 1.0 : std::numeric_limits<double>::infinity());
    bool any_term = false;
    for (std::size_t i = 0; i < n; ++i) {
      const int a = rule.antecedents[i];
      if (a == 0) continue;
      any_term = true;
      double v = mu[offset[i] + static_cast<std::size_t>(std::abs(a)) - 1];
      if (a < 0) v = 1.0 - v;
      if (rule.use_or) {
        strength = system_.or_method == OrMethod::max ? std::max(strength, v) : strength + v - strength * v;
      } else {
        strength = product ? strength * v : std::min(strength, v);
      }
    }
    fire(r, any_term ? strength : 0.0);
  }
  for (std::size_t o = 0; o < m; ++o) {
    const auto& out = system_.outputs[o];
    if (!(denominator[o] > 0.0)) {
      outputs[o] = 0.5 * (out.range_min + out.range_max);  // MATLAB evalfis: no rule fired
    } else if (system_.defuzz_method == DefuzzMethod::wtsum) {
      outputs[o] = numerator[o];
    } else {
      outputs[o] = numerator[o] / denominator[o];
    }
  }
}

}  // namespace faultnav
