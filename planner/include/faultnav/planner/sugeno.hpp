#pragma once
//! Zero- and first-order Sugeno fuzzy inference, as MATLAB's evalfis computes it.
//!
//! Rule firing: AND by min or product, OR by max or probabilistic OR, negated antecedents
//! (1 − μ) and "don't care" (0), times the rule weight. Output: weighted average (wtaver) or
//! weighted sum (wtsum) of the rule outputs (constant, or linear in the inputs). Inputs are
//! saturated to their ranges, as current MATLAB does. When no rule fires the output is the
//! middle of its range, as MATLAB's evalfis returns (with a warning there).
//!
//! Evaluation does not visit every rule: rules with AND, no negation and no rule-dependent
//! structure are indexed by their term tuple, and only the tuples of terms whose μ > 0 are
//! looked up (with triangle/trapezoid terms, at most 2 per input fire). Other rules are
//! evaluated one by one.

#include <span>
#include <string>
#include <vector>

#include "faultnav/planner/membership.hpp"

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

struct FuzzyRule {
  std::vector<int> antecedents;  //!< per input: term index 1…n, 0 = don't care, −k = NOT term k
  std::vector<int> consequents;  //!< per output: term index 1…n, 0 = none (MATLAB's 1-based)
  double weight = 1.0;
  bool use_or = false;           //!< connection: false = AND (1), true = OR (2)
};

enum class AndMethod { min, prod };
enum class OrMethod { max, probor };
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
  void evaluate(std::span<const double> inputs, std::span<double> outputs) const;
  //! Convenience for single-output systems.
  [[nodiscard]] double evaluate(std::span<const double> inputs) const;
  //! Rules indexed by term tuple (the rest are scanned every call).
  [[nodiscard]] std::size_t indexed_rule_count() const { return system_.rules.size() - scanned_rules_.size(); }

 private:
  SugenoSystem system_;
  std::vector<std::size_t> radix_;            // per input: number of terms + 1 (0 = don't care)
  std::vector<std::size_t> stride_;
  std::vector<std::size_t> bucket_start_;     // CSR over tuples
  std::vector<std::size_t> bucket_rules_;
  std::vector<std::size_t> scanned_rules_;
};

}  // namespace faultnav
