#include "faultnav/fuzzy/sugeno.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "faultnav/core/error.hpp"

// The per-term and per-rule helpers of the hot path: GCC does not inline them on its own.
#define FAULTNAV_ALWAYS_INLINE [[gnu::always_inline]] inline

namespace faultnav {

SugenoEngine::SugenoEngine(SugenoSystem system) : system_(std::move(system)) {
  validate(system_, system_.name.empty() ? "fuzzy system" : system_.name);
  compile_terms();
  sort_supports();
  compile_consequents();
  index_rules();
  summarize_constant_buckets();
}

void SugenoEngine::compile_terms() {
  term_offset_.push_back(0);
  for (const auto& in : system_.inputs) {
    for (const auto& mf : in.terms) {
      CompiledTerm t{mf.kind, {}};
      std::copy(mf.params.begin(), mf.params.end(), t.p.begin());
      if (mf.kind == MembershipKind::trimf) t.p = {mf.params[0], mf.params[1], mf.params[1], mf.params[2]};
      if (mf.kind == MembershipKind::trimf || mf.kind == MembershipKind::trapmf) {
        t.piecewise_linear = true;
        t.inverse_rise = 1.0 / (t.p[1] - t.p[0]);  // may be +inf: only used where x < b = a
        t.inverse_fall = 1.0 / (t.p[3] - t.p[2]);
      }
      terms_.push_back(t);
    }
    term_offset_.push_back(terms_.size());
  }
}

// Per input, its terms by where their supports start, where that also orders their ends (then
// the terms a value falls in are found by bisection).
void SugenoEngine::sort_supports() {
  const std::size_t n = system_.inputs.size();
  for (std::size_t i = 0; i < n; ++i) {
    SortedSupports ss;
    ss.usable = true;
    for (std::size_t t = term_offset_[i]; t < term_offset_[i + 1]; ++t)
      ss.usable = ss.usable && terms_[t].piecewise_linear;
    if (ss.usable) {
      for (std::size_t t = 0; t < term_offset_[i + 1] - term_offset_[i]; ++t) ss.order.push_back(t);
      const auto* base = &terms_[term_offset_[i]];
      std::sort(ss.order.begin(), ss.order.end(),
                [base](std::size_t a, std::size_t b) { return base[a].p[0] < base[b].p[0]; });
      for (const std::size_t t : ss.order) {
        ss.starts.push_back(base[t].p[0]);
        ss.ends.push_back(base[t].p[3]);
      }
      ss.usable = std::is_sorted(ss.ends.begin(), ss.ends.end());
    }
    sorted_supports_.push_back(std::move(ss));
  }
}

void SugenoEngine::index_rules() {
  const std::size_t n = system_.inputs.size();
  radix_.resize(n);
  stride_.resize(n);
  dont_care_used_.assign(n, false);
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
    const bool indexable =
        !buckets.empty() && !rule.use_or &&
        std::all_of(rule.antecedents.begin(), rule.antecedents.end(), [](int a) { return a >= 0; }) &&
        std::all_of(rule.antecedent_hedges.begin(), rule.antecedent_hedges.end(), [](double h) { return h == 0.0; });
    if (!indexable) {
      scanned_rules_.push_back(r);
      continue;
    }
    std::size_t key = 0;
    for (std::size_t i = 0; i < n; ++i) {
      key += static_cast<std::size_t>(rule.antecedents[i]) * stride_[i];
      if (rule.antecedents[i] == 0) dont_care_used_[i] = true;
    }
    buckets[key].push_back(r);
  }
  bucket_start_.assign(buckets.size() + 1, 0);
  for (std::size_t k = 0; k < buckets.size(); ++k) bucket_start_[k + 1] = bucket_start_[k] + buckets[k].size();
  for (const auto& b : buckets) bucket_rules_.insert(bucket_rules_.end(), b.begin(), b.end());
}

// A tuple filed with exactly one rule of weight 1 whose consequents are unmodified constants,
// one per output (the usual table of a Sugeno controller): firing it adds strength × constant,
// the same arithmetic fire() does, without looking the rule up.
void SugenoEngine::summarize_constant_buckets() {
  const std::size_t m = system_.outputs.size();
  const std::size_t tuples = bucket_start_.empty() ? 0 : bucket_start_.size() - 1;
  single_constant_bucket_.assign(tuples, 0);
  bucket_constant_.assign(tuples * m, 0.0);
  for (std::size_t k = 0; k < tuples; ++k) {
    if (bucket_start_[k + 1] - bucket_start_[k] != 1) continue;
    const std::size_t r = bucket_rules_[bucket_start_[k]];
    bool simple = rule_weight_[r] == 1.0 && rule_modifies_consequent_[r] == 0;
    for (std::size_t o = 0; o < m && simple; ++o) {
      const int c = consequent_[r * m + o];
      simple = c >= 0 && !output_terms_[static_cast<std::size_t>(c)].linear;
      if (simple) bucket_constant_[k * m + o] = output_terms_[static_cast<std::size_t>(c)].constant;
    }
    single_constant_bucket_[k] = simple ? 1 : 0;
  }
}

void SugenoEngine::compile_consequents() {
  std::vector<std::size_t> first_output_term;
  for (const auto& out : system_.outputs) {
    first_output_term.push_back(output_terms_.size());
    for (const auto& t : out.terms) {
      output_terms_.push_back({t.linear, t.coefficients.back(), linear_coefficients_.size()});
      if (t.linear)
        linear_coefficients_.insert(linear_coefficients_.end(), t.coefficients.begin(), t.coefficients.end());
    }
  }
  for (const auto& rule : system_.rules) {
    rule_weight_.push_back(rule.weight);
    bool modifies = false;
    for (std::size_t o = 0; o < system_.outputs.size(); ++o) {
      const int c = std::abs(rule.consequents[o]);
      consequent_.push_back(c == 0 ? -1 : static_cast<int>(first_output_term[o]) + c - 1);
      consequent_hedge_.push_back(rule.consequent_hedge(o));
      consequent_negated_.push_back(rule.consequents[o] < 0 ? 1 : 0);
      modifies = modifies || consequent_hedge_.back() != hedge::none || consequent_negated_.back() != 0;
    }
    rule_modifies_consequent_.push_back(modifies ? 1 : 0);
  }
}

// The Octave toolkit's singleton height of a hedged or negated consequent.
double SugenoEngine::consequent_height(std::size_t rule_output, double strength) const {
  const double height = apply_consequent_hedge(strength, consequent_hedge_[rule_output]);
  return consequent_negated_[rule_output] != 0 ? 1.0 - height : height;
}

double SugenoEngine::evaluate(span<const double> inputs) const {
  double out = 0.0;
  evaluate(inputs, span<double>(&out, 1));
  return out;
}

namespace {
// Per-thread scratch, grown once: evaluate() allocates nothing in steady state and stays
// safe to call from several threads on one engine.
struct Scratch {
  std::vector<double> x, mu, numerator, denominator;
  std::vector<std::size_t> active, begin, choice;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}
template <typename T>
T* sized(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}
}  // namespace

// Stack scratch for systems of ordinary size; the per-thread heap scratch beyond.
constexpr std::size_t kStackInputs = 16;
constexpr std::size_t kStackTerms = 160;
constexpr std::size_t kStackOutputs = 8;

struct SugenoEngine::Workspace {
  double* x;   // the inputs, clamped to their ranges
  double* mu;  // membership degree per term (only where needed)
  double* numerator;
  double* denominator;
  std::size_t* active;     // per input, the firing terms (1-based, 0 = don't care)
  std::size_t* begin;      // where each input's run in `active` starts (n + 1)
  std::size_t* choice;     // the tuple being enumerated
  bool every_term_needed;  // scanned rules, or no index: every degree is computed
  std::size_t rules_weighed = 0;
};

namespace {
struct StackScratch {  // not initialised on purpose
  std::array<double, kStackInputs> x;
  std::array<double, kStackTerms> mu;
  std::array<double, kStackOutputs> numerator, denominator;
  std::array<std::size_t, kStackTerms + kStackInputs> active;
  std::array<std::size_t, kStackInputs + 1> begin;
  std::array<std::size_t, kStackInputs> choice;
};
}  // namespace

FAULTNAV_ALWAYS_INLINE double SugenoEngine::membership(std::size_t t, double xi) const {
  const CompiledTerm& term = terms_[t];
  if (term.piecewise_linear) {
    // Branch-free trimf/trapmf: the textbook values to an ulp.
    const double rise = xi >= term.p[1] ? 1.0 : (xi - term.p[0]) * term.inverse_rise;
    const double fall = xi <= term.p[2] ? 1.0 : (term.p[3] - xi) * term.inverse_fall;
    return std::max(0.0, std::min(rise, fall));
  }
  return evaluate_membership(term.kind, term.p.data(), xi);
}

void SugenoEngine::evaluate(span<const double> raw_inputs, span<double> outputs) const {
  (void)evaluate_counting_rules(raw_inputs, outputs);
}

std::size_t SugenoEngine::evaluate_counting_rules(span<const double> raw_inputs, span<double> outputs) const {
  const std::size_t n = system_.inputs.size();
  const std::size_t m = system_.outputs.size();
  if (raw_inputs.size() != n || outputs.size() != m) {
    throw Error(fmt::format("{}: expected {} inputs and {} outputs, got {} and {}", system_.name, n, m,
                            raw_inputs.size(), outputs.size()));
  }
  const bool small = n <= kStackInputs && terms_.size() <= kStackTerms && m <= kStackOutputs;
  StackScratch stack;
  Scratch* heap = small ? nullptr : &scratch();
  Workspace ws{small ? stack.x.data() : sized(heap->x, n),
               small ? stack.mu.data() : sized(heap->mu, terms_.size()),
               small ? stack.numerator.data() : sized(heap->numerator, m),
               small ? stack.denominator.data() : sized(heap->denominator, m),
               small ? stack.active.data() : sized(heap->active, terms_.size() + n),
               small ? stack.begin.data() : sized(heap->begin, n + 1),
               small ? stack.choice.data() : sized(heap->choice, n),
               !scanned_rules_.empty() || bucket_start_.empty()};
  std::fill_n(ws.numerator, m, 0.0);
  std::fill_n(ws.denominator, m, 0.0);
  fuzzify(raw_inputs, ws);
  if (!bucket_start_.empty()) fire_indexed_rules(ws);
  fire_scanned_rules(ws);
  defuzzify(ws, outputs);
  return ws.rules_weighed;
}

void SugenoEngine::fuzzify(span<const double> raw_inputs, Workspace& ws) const {
  for (std::size_t i = 0; i < system_.inputs.size(); ++i) {
    const auto& in = system_.inputs[i];
    const double v = raw_inputs[i];
    ws.x[i] = std::isnan(v) ? v : std::clamp(v, in.range_min, in.range_max);
    if (ws.every_term_needed || !sorted_supports_[i].usable) {
      for (std::size_t t = term_offset_[i]; t < term_offset_[i + 1]; ++t) ws.mu[t] = membership(t, ws.x[i]);
    }
  }
}

FAULTNAV_ALWAYS_INLINE void SugenoEngine::fire(std::size_t rule, double strength, Workspace& ws) const {
  ++ws.rules_weighed;
  const double w = strength * rule_weight_[rule];
  if (w == 0.0) return;
  const std::size_t n = system_.inputs.size();
  const std::size_t m = system_.outputs.size();
  const bool modified = rule_modifies_consequent_[rule] != 0;
  for (std::size_t o = 0; o < m; ++o) {
    const int c = consequent_[rule * m + o];
    if (c < 0) continue;
    const double height = modified ? consequent_height(rule * m + o, w) : w;
    const CompiledOutputTerm& term = output_terms_[static_cast<std::size_t>(c)];
    double z = term.constant;
    if (term.linear) {
      const double* k = &linear_coefficients_[term.coefficients];
      z = 0.0;
      for (std::size_t i = 0; i < n; ++i) z += k[i] * ws.x[i];
      z += k[n];
    }
    ws.numerator[o] += height * z;
    ws.denominator[o] += height;
  }
}

FAULTNAV_ALWAYS_INLINE void SugenoEngine::fire_constant_bucket(std::size_t key, double strength, Workspace& ws) const {
  ++ws.rules_weighed;
  if (strength == 0.0) return;
  const std::size_t m = system_.outputs.size();
  for (std::size_t o = 0; o < m; ++o) {
    ws.numerator[o] += strength * bucket_constant_[key * m + o];
    ws.denominator[o] += strength;
  }
}

// Lists input i's firing terms in ws.active (after "don't care" where a rule uses it); false
// when none fires, so no indexed rule can.
FAULTNAV_ALWAYS_INLINE bool SugenoEngine::collect_firing_terms(std::size_t i, std::size_t& used, Workspace& ws) const {
  const std::size_t* offset = term_offset_.data();
  ws.begin[i] = used;
  if (dont_care_used_[i]) ws.active[used++] = 0;
  const SortedSupports& ss = sorted_supports_[i];
  if (!ws.every_term_needed && ss.usable) {
    // Terms whose support [a, d] holds x: from the first with d ≥ x to the last with a ≤ x.
    // Counting instead of binary search: branch-free over a handful of terms.
    std::size_t first = 0;
    std::size_t last = 0;
    for (std::size_t k = 0; k < ss.ends.size(); ++k) {
      first += ss.ends[k] < ws.x[i] ? 1 : 0;
      last += ss.starts[k] <= ws.x[i] ? 1 : 0;
    }
    for (std::size_t k = first; k < last; ++k) {
      const std::size_t t = offset[i] + ss.order[k];
      ws.mu[t] = membership(t, ws.x[i]);
      ws.active[used] = ss.order[k] + 1;
      used += ws.mu[t] > 0.0 ? 1 : 0;
    }
  } else {
    for (std::size_t t = offset[i]; t < offset[i + 1]; ++t) {
      ws.active[used] = t - offset[i] + 1;  // branch-free append: which terms fire is data-dependent
      used += ws.mu[t] > 0.0 ? 1 : 0;
    }
  }
  ws.choice[i] = ws.begin[i];
  return used > ws.begin[i];
}

// Indexed rules: enumerate tuples of firing terms (plus "don't care") per input and fire the
// rules filed under each tuple.
void SugenoEngine::fire_indexed_rules(Workspace& ws) const {
  const std::size_t n = system_.inputs.size();
  std::size_t used = 0;
  bool possible = true;
  for (std::size_t i = 0; i < n; ++i) possible = collect_firing_terms(i, used, ws) && possible;
  ws.begin[n] = used;
  const AndMethod conjoin = system_.and_method;
  while (possible) {
    std::size_t key = 0;
    double strength = 1.0;  // every T-norm's identity
    bool any_term = false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t term = ws.active[ws.choice[i]];
      key += term * stride_[i];
      if (term == 0) continue;
      any_term = true;
      const double v = ws.mu[term_offset_[i] + term - 1];
      strength = conjunction(conjoin, strength, v);
    }
    if (any_term && single_constant_bucket_[key] != 0) {
      fire_constant_bucket(key, strength, ws);
    } else if (any_term) {  // a rule of only "don't care" never fires (as in MATLAB)
      for (std::size_t k = bucket_start_[key]; k < bucket_start_[key + 1]; ++k) fire(bucket_rules_[k], strength, ws);
    }
    std::size_t i = n;
    while (i-- > 0) {
      if (++ws.choice[i] < ws.begin[i + 1]) break;
      ws.choice[i] = ws.begin[i];
    }
    if (i == static_cast<std::size_t>(-1)) break;
  }
}

// Scanned rules: OR, negations, hedges, or tables too large to index.
void SugenoEngine::fire_scanned_rules(Workspace& ws) const {
  for (const std::size_t r : scanned_rules_) {
    const auto& rule = system_.rules[r];
    double strength = rule.use_or ? 0.0 : 1.0;  // the S-norm's and the T-norm's identity
    bool any_term = false;
    for (std::size_t i = 0; i < system_.inputs.size(); ++i) {
      const int a = rule.antecedents[i];
      if (a == 0) continue;
      any_term = true;
      double v = apply_antecedent_hedge(ws.mu[term_offset_[i] + static_cast<std::size_t>(std::abs(a)) - 1],
                                        rule.antecedent_hedge(i));
      if (a < 0) v = 1.0 - v;  // after the hedge, as Octave's evalmf
      strength =
          rule.use_or ? disjunction(system_.or_method, strength, v) : conjunction(system_.and_method, strength, v);
    }
    fire(r, any_term ? strength : 0.0, ws);
  }
}

void SugenoEngine::defuzzify(const Workspace& ws, span<double> outputs) const {
  for (std::size_t o = 0; o < system_.outputs.size(); ++o) {
    const auto& out = system_.outputs[o];
    if (!(ws.denominator[o] > 0.0)) {
      outputs[o] = 0.5 * (out.range_min + out.range_max);  // MATLAB evalfis: no rule fired
    } else if (system_.defuzz_method == DefuzzMethod::wtsum) {
      outputs[o] = ws.numerator[o];
    } else {
      outputs[o] = ws.numerator[o] / ws.denominator[o];
    }
  }
}

}  // namespace faultnav
