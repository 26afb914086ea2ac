#pragma once
//! Membership functions with MATLAB's names, parameter orders and formulas.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace faultnav {

//! MATLAB's kinds, then rampmf: fuzzylite's Ramp as its .fis exports write it, [start end],
//! 0 at start rising (or falling, when end < start) linearly to 1 at end.
enum class MembershipKind { trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, rampmf };

[[nodiscard]] std::string_view to_string(MembershipKind kind);
//! Parses a MATLAB name ("trimf" …); throws faultnav::Error naming `where` when unknown.
[[nodiscard]] MembershipKind parse_membership_kind(std::string_view name, std::string_view where);
//! How many parameters MATLAB gives each kind.
[[nodiscard]] std::size_t parameter_count(MembershipKind kind);

//! μ(x) of a kind with MATLAB-ordered parameters `p` (parameter_count(kind) of them).
[[nodiscard]] double evaluate_membership(MembershipKind kind, const double* p, double x);

//! One fuzzy term: a name, a kind and MATLAB-ordered parameters.
struct MembershipFunction {
  std::string name;
  MembershipKind kind = MembershipKind::trimf;
  std::vector<double> params;

  //! μ(x) ∈ [0, 1].
  [[nodiscard]] double operator()(double x) const;
  //! The closed interval outside which μ is exactly 0 (±∞ for functions with full support).
  [[nodiscard]] std::array<double, 2> support() const;
};

}  // namespace faultnav
