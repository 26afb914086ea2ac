#pragma once
//! Wheel fault sets: which wheels have lost their command, the paper's states S1–S6, and
//! the controllability derived from the model.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace faultnav {

class MecanumModel;

//! A subset of the wheels {1, 2, 3, 4} whose motors no longer receive commands.
class FaultSet {
 public:
  constexpr FaultSet() = default;
  //! Bits 0–3 = wheels 1–4.
  static constexpr FaultSet from_mask(std::uint8_t mask) { return FaultSet(static_cast<std::uint8_t>(mask & 0xF)); }
  //! Parses "none", "" or digits such as "24" (wheels 2 and 4); throws faultnav::Error
  //! naming `field` on a wheel outside 1–4 or a repeated wheel.
  static FaultSet parse(std::string_view text, std::string_view field = "faults");
  static FaultSet from_wheels(const std::vector<int>& wheels, std::string_view field = "faults");

  [[nodiscard]] constexpr std::uint8_t mask() const { return mask_; }
  [[nodiscard]] constexpr bool failed(int wheel) const { return (mask_ >> (wheel - 1)) & 1U; }
  [[nodiscard]] constexpr int count() const {
    return ((mask_ >> 0) & 1) + ((mask_ >> 1) & 1) + ((mask_ >> 2) & 1) + ((mask_ >> 3) & 1);
  }
  [[nodiscard]] constexpr bool empty() const { return mask_ == 0; }
  [[nodiscard]] std::vector<int> wheels() const;
  //! "none" or the digits, e.g. "24".
  [[nodiscard]] std::string to_string() const;
  [[nodiscard]] constexpr FaultSet operator|(FaultSet other) const { return from_mask(mask_ | other.mask_); }
  constexpr bool operator==(const FaultSet& other) const { return mask_ == other.mask_; }
  constexpr bool operator!=(const FaultSet& other) const { return mask_ != other.mask_; }

 private:
  constexpr explicit FaultSet(std::uint8_t mask) : mask_(mask) {}
  std::uint8_t mask_ = 0;
};

//! All 16 subsets in mask order (none first).
[[nodiscard]] std::array<FaultSet, 16> all_fault_sets();

//! The paper's fault states (Section 4).
enum class PaperState { S1, S2, S3, S4, S5, S6 };
[[nodiscard]] std::string_view to_string(PaperState state);
//! Human words for the state ("front/rear pair", …).
[[nodiscard]] std::string_view describe(PaperState state);

//! Classifies by where the failed wheels sit (front = {1,2}, left = {1,4}): S3 a pair on one
//! axle, S4 a pair on one side, S5 a diagonal pair (the paper's eq. (13) repeats eq. (12);
//! the diagonals {1,3}, {2,4} are meant).
[[nodiscard]] PaperState classify(FaultSet faults);

//! What the healthy wheels can still do, derived from the model.
struct FaultAnalysis {
  FaultSet faults;
  PaperState state = PaperState::S1;
  int force_rank = 0;           //!< rank of the healthy columns of J⁺ᵀ
  int lie_closure_rank = 0;     //!< rank after closing the commandable twists under se(2) brackets
  bool controllable = false;    //!< lie_closure_rank == 3 (small-time controllable from rest)
  bool fully_actuated = false;  //!< force_rank == 3
  //! Basis (columns, reduced row echelon form) of the body twists the healthy wheels can
  //! accelerate into from rest: span(M_b⁻¹ J⁺ᵀ_healthy).
  Eigen::Matrix3Xd commandable_twists;
  bool can_translate_x = false;             //!< pure v_x
  bool can_translate_y = false;             //!< pure v_y
  bool can_translate_diagonal_pos = false;  //!< pure v_x = v_y
  bool can_translate_diagonal_neg = false;  //!< pure v_x = −v_y
  bool can_rotate_in_place = false;         //!< pure ω_z
  //! Readable basis, e.g. "vy; vx+0.29·wz".
  [[nodiscard]] std::string motions_text() const;
};

//! Derives rank, Lie closure and motions of one fault set for a model.
[[nodiscard]] FaultAnalysis analyze(const MecanumModel& model, FaultSet faults);

}  // namespace faultnav
