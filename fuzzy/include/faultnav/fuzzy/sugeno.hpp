#pragma once
//! Zero- and first-order Sugeno fuzzy inference, as MATLAB's evalfis computes it.
//!
//! Rule firing: AND by min or product, OR by max or probabilistic OR (or the Octave toolkit's
//! T- and S-norms), negated antecedents (1 − μ), Octave's hedges and "don't care" (0), times
//! the rule weight; consequents may be hedged or negated as the Octave toolkit evaluates them. Output: weighted average
//! (wtaver) or weighted sum (wtsum) of the rule outputs (constant, or linear in the inputs). Inputs are saturated to
//! their ranges, as current MATLAB does. When no rule fires the output is the middle of its range, as MATLAB's evalfis
//! returns (with a warning there).
//!
//! Evaluation does not visit every rule: rules with AND, no negation, no antecedent hedge and
//! no rule-dependent structure are indexed by their term tuple, and only the tuples of terms whose μ > 0 are
//! looked up (with triangle/trapezoid terms, at most 2 per input fire). Other rules are
//! evaluated one by one.

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>
#include "faultnav/core/span.hpp"

#include "faultnav/fuzzy/membership.hpp"

namespace faultnav {

struct FuzzyInput {
  std::string name;
  double range_min = 0.0;
  double range_max = 1.0;
  std::vector<MembershipFunction> terms;
};

//! A Sugeno output term: constant (one coefficient) or linear (one per input, then constant).
struct SugenoTerm {
  std::string name;
  bool linear = false;
  std::vector<double> coefficients;
};

struct FuzzyOutput {
  std::string name;
  double range_min = 0.0;
  double range_max = 1.0;
  std::vector<SugenoTerm> terms;
};

//! Octave's hedges, as exponents: a term's degree μ becomes μ^e in an antecedent, a rule's
//! strength w becomes w^(1/e) in a Sugeno consequent, then NOT (1 − ·) where the index is
//! negative; 0 = no hedge. A .fis index carries e/10 as its fraction: 1.05 somewhat term 1
//! (e = 0.5), 1.2 very (2), 1.3 extremely (3), 1.4 very very (4); any two-digit fraction f
//! gives e = 10 f, so e is a multiple of 0.1 below 10.
namespace hedge {
inline constexpr double none = 0.0;
inline constexpr double somewhat = 0.5;
inline constexpr double very = 2.0;
inline constexpr double extremely = 3.0;
inline constexpr double very_very = 4.0;
}  // namespace hedge

struct FuzzyRule {
  std::vector<int> antecedents;  //!< per input: term index 1…n, 0 = don't care, −k = NOT term k
  std::vector<int> consequents;  //!< per output: term index 1…n, 0 = none, −k = NOT term k (1-based)
  double weight = 1.0;
  bool use_or = false;  //!< connection: false = AND (1), true = OR (2)
  //! Per input, the hedge exponent of its term (see faultnav::hedge); empty = no hedges.
  std::vector<double> antecedent_hedges;
  //! Per output, the hedge exponent of its term; empty = no hedges.
  std::vector<double> consequent_hedges;

  [[nodiscard]] double antecedent_hedge(std::size_t input) const {
    return antecedent_hedges.empty() ? hedge::none : antecedent_hedges[input];
  }
  [[nodiscard]] double consequent_hedge(std::size_t output) const {
    return consequent_hedges.empty() ? hedge::none : consequent_hedges[output];
  }
};

//! μ under the antecedent hedge `exponent` (μ^e; μ itself for 0).
[[nodiscard]] double apply_antecedent_hedge(double degree, double exponent);
//! A rule's strength under the consequent hedge `exponent` (w^(1/e); w itself for 0).
[[nodiscard]] double apply_consequent_hedge(double strength, double exponent);

//! MATLAB's AND methods (min, prod) and the Octave fuzzy-logic-toolkit's T-norms.
enum class AndMethod {
  min,
  prod,
  algebraic_product,
  einstein_product,
  hamacher_product,
  bounded_difference,
  drastic_product
};
//! MATLAB's OR methods (max, probor) and the Octave toolkit's S-norms.
enum class OrMethod { max, probor, algebraic_sum, einstein_sum, hamacher_sum, bounded_sum, drastic_sum };

//! The method's .fis name ("prod", "einstein_product", …).
[[nodiscard]] std::string_view to_string(AndMethod method);
[[nodiscard]] std::string_view to_string(OrMethod method);
//! The method of a .fis name; empty when it is none of them.
[[nodiscard]] std::optional<AndMethod> parse_and_method(std::string_view name);
[[nodiscard]] std::optional<OrMethod> parse_or_method(std::string_view name);

//! T(a, b) and S(a, b) of degrees in [0, 1], as the Octave toolkit (and fuzzylite) define them:
//! einstein ab / (2 − (a + b − ab)) and (a + b) / (1 + ab); hamacher ab / (a + b − ab) (0 at
//! a = b = 0) and (a + b − 2ab) / (1 − ab) (computed as 1 − T(1 − a, 1 − b), exact at 1); bounded max(0, a + b − 1) and
//! min(1, a + b); drastic min(a, b) when max(a, b) = 1 else 0, and max(a, b) when
//! min(a, b) = 0 else 1. Rules with more antecedents fold them from the left.
//! (Inline: the engine folds them per rule.)
[[nodiscard]] inline double conjunction(AndMethod method, double a, double b) {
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

[[nodiscard]] inline double disjunction(OrMethod method, double a, double b) {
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

enum class DefuzzMethod { wtaver, wtsum };

struct SugenoSystem {
  std::string name;
  AndMethod and_method = AndMethod::prod;
  OrMethod or_method = OrMethod::probor;
  DefuzzMethod defuzz_method = DefuzzMethod::wtaver;
  std::string imp_method = "prod";  //!< kept for round trips (Sugeno implication does not matter)
  std::string agg_method = "sum";   //!< kept for round trips
  std::vector<FuzzyInput> inputs;
  std::vector<FuzzyOutput> outputs;
  std::vector<FuzzyRule> rules;
};

//! Checks ranges, parameters and rule indices; throws faultnav::Error naming `source`.
void validate(const SugenoSystem& system, std::string_view source);

//! A compiled, immutable evaluator. Thread-safe: evaluate() keeps its scratch per call.
class SugenoEngine {
 public:
  explicit SugenoEngine(SugenoSystem system);
  [[nodiscard]] const SugenoSystem& system() const { return system_; }
  //! Evaluates all outputs; `inputs.size()` must equal the number of inputs.
  void evaluate(span<const double> inputs, span<double> outputs) const;
  //! Convenience for single-output systems.
  [[nodiscard]] double evaluate(span<const double> inputs) const;
  //! Rules indexed by term tuple (the rest are scanned every call).
  [[nodiscard]] std::size_t indexed_rule_count() const { return system_.rules.size() - scanned_rules_.size(); }
  //! evaluate(), also returning how many rules it weighed: the indexed rules whose every term
  //! has a non-zero degree, and every scanned rule.
  std::size_t evaluate_counting_rules(span<const double> inputs, span<double> outputs) const;

 private:
  struct Workspace;  // one evaluation's working memory (sugeno.cpp)
  [[nodiscard]] double membership(std::size_t term, double x) const;
  void fuzzify(span<const double> raw_inputs, Workspace& ws) const;
  void fire(std::size_t rule, double strength, Workspace& ws) const;
  void fire_constant_bucket(std::size_t key, double strength, Workspace& ws) const;
  void summarize_constant_buckets();
  [[nodiscard]] double consequent_height(std::size_t rule_output, double strength) const;
  void compile_terms();
  void sort_supports();
  void compile_consequents();
  void index_rules();
  bool collect_firing_terms(std::size_t input, std::size_t& used, Workspace& ws) const;
  void fire_indexed_rules(Workspace& ws) const;
  void fire_scanned_rules(Workspace& ws) const;
  void defuzzify(const Workspace& ws, span<double> outputs) const;

  SugenoSystem system_;
  std::vector<std::size_t> radix_;  // per input: number of terms + 1 (0 = don't care)
  std::vector<std::size_t> stride_;
  std::vector<std::size_t> bucket_start_;  // CSR over tuples
  std::vector<std::size_t> bucket_rules_;
  std::vector<std::size_t> scanned_rules_;
  std::vector<bool> dont_care_used_;  // per input: some indexed rule ignores it
  std::vector<char> single_constant_bucket_;  // per tuple: one plain constant rule (summarize_constant_buckets)
  std::vector<double> bucket_constant_;       // per tuple × output: that rule's constants
  // Flat copies for the hot path (no pointer chasing through nested vectors).
  struct CompiledTerm {
    MembershipKind kind;
    std::array<double, 4> p;
    bool piecewise_linear = false;  // trimf/trapmf: a, b, c, d with precomputed slopes
    double inverse_rise = 0.0;      // 1 / (b − a)
    double inverse_fall = 0.0;      // 1 / (d − c)
  };
  struct CompiledOutputTerm {
    bool linear = false;
    double constant = 0.0;
    std::size_t coefficients = 0;  // offset into linear_coefficients_
  };
  std::vector<CompiledTerm> terms_;
  std::vector<std::size_t> term_offset_;  // per input, into terms_ (n + 1)
  std::vector<CompiledOutputTerm> output_terms_;
  std::vector<double> linear_coefficients_;
  std::vector<int> consequent_;  // rule × output → index into output_terms_, −1 = none
  std::vector<double> rule_weight_;
  // Hedged or negated consequents (Octave): per rule whether any, per rule × output how.
  std::vector<char> rule_modifies_consequent_;
  std::vector<double> consequent_hedge_;
  std::vector<char> consequent_negated_;
  // Inputs whose terms are all trimf/trapmf with supports ordered alike at both ends: the
  // firing terms are a contiguous run found by binary search, so others are not evaluated.
  struct SortedSupports {
    bool usable = false;
    std::vector<std::size_t> order;  // term indices by support start
    std::vector<double> starts;      // a, in that order
    std::vector<double> ends;        // d, in that order (also sorted when usable)
  };
  std::vector<SortedSupports> sorted_supports_;
};

}  // namespace faultnav
