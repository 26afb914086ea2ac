#include "faultnav/robot/fault_set.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>

#include "faultnav/core/error.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"

namespace faultnav {

FaultSet FaultSet::parse(std::string_view text, std::string_view field) {
  if (text.empty() || text == "none" || text == "0") return {};
  std::vector<int> wheels;
  for (const char c : text) {
    if (c == ',' || c == '+' || c == ' ') continue;
    if (c < '0' || c > '9') {
      throw Error(fmt::format("{}: '{}' is not a fault set: use wheel digits 1-4 such as 24, or none", field, text));
    }
    wheels.push_back(c - '0');
  }
  return from_wheels(wheels, field);
}

FaultSet FaultSet::from_wheels(const std::vector<int>& wheels, std::string_view field) {
  std::uint8_t mask = 0;
  for (const int wheel : wheels) {
    if (wheel < 1 || wheel > 4) {
      throw Error(fmt::format("{}: wheel {} does not exist (wheels are 1 front-left, 2 front-right, 3 rear-right, "
                              "4 rear-left)",
                              field, wheel));
    }
    const auto bit = static_cast<std::uint8_t>(1U << (wheel - 1));
    if (mask & bit) throw Error(fmt::format("{}: wheel {} is named twice", field, wheel));
    mask |= bit;
  }
  return from_mask(mask);
}

std::vector<int> FaultSet::wheels() const {
  std::vector<int> out;
  for (int w = 1; w <= 4; ++w) {
    if (failed(w)) out.push_back(w);
  }
  return out;
}

std::string FaultSet::to_string() const {
  if (empty()) return "none";
  std::string out;
  for (const int w : wheels()) out += static_cast<char>('0' + w);
  return out;
}

std::array<FaultSet, 16> all_fault_sets() {
  std::array<FaultSet, 16> sets;
  for (std::uint8_t m = 0; m < 16; ++m) sets[m] = FaultSet::from_mask(m);
  return sets;
}

std::string_view to_string(PaperState state) {
  switch (state) {
    case PaperState::S1: return "S1";
    case PaperState::S2: return "S2";
    case PaperState::S3: return "S3";
    case PaperState::S4: return "S4";
    case PaperState::S5: return "S5";
    case PaperState::S6: return "S6";
  }
  return "?";
}

std::string_view describe(PaperState state) {
  switch (state) {
    case PaperState::S1: return "no fault";
    case PaperState::S2: return "one wheel";
    case PaperState::S3: return "front/rear pair";
    case PaperState::S4: return "right/left pair";
    case PaperState::S5: return "diagonal pair";
    case PaperState::S6: return "three or four wheels";
  }
  return "?";
}

namespace {
// Where each wheel sits: +1 front / left, −1 rear / right (wheel 1 front-left, then clockwise).
constexpr std::array<int, 4> kWheelFront{+1, +1, -1, -1};
constexpr std::array<int, 4> kWheelLeft{+1, -1, -1, +1};

constexpr double kRankTolerance = 1e-9;

int rank_of(const Eigen::MatrixXd& columns) {
  if (columns.cols() == 0) return 0;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(columns);
  lu.setThreshold(kRankTolerance);
  return static_cast<int>(lu.rank());
}

// Reduced row echelon basis of the span of the columns, returned as columns.
Eigen::Matrix3Xd rref_basis(const Eigen::Matrix3Xd& columns) {
  if (columns.cols() == 0) return columns;
  Eigen::MatrixXd rows = columns.transpose();
  const double scale = std::max(1.0, rows.cwiseAbs().maxCoeff());
  int pivot_row = 0;
  for (int col = 0; col < 3 && pivot_row < rows.rows(); ++col) {
    Eigen::Index best = pivot_row;
    rows.col(col).segment(pivot_row, rows.rows() - pivot_row).cwiseAbs().maxCoeff(&best);
    best += pivot_row;
    if (std::abs(rows(best, col)) <= kRankTolerance * scale) continue;
    rows.row(pivot_row).swap(rows.row(best));
    rows.row(pivot_row) /= rows(pivot_row, col);
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      if (r != pivot_row) rows.row(r) -= rows(r, col) * rows.row(pivot_row);
    }
    ++pivot_row;
  }
  Eigen::Matrix3Xd basis = rows.topRows(pivot_row).transpose();
  basis = basis.unaryExpr([](double v) { return std::abs(v) < 1e-12 ? 0.0 : v; });
  return basis;
}

// se(2) bracket of body twists (v, w): [(v1,w1),(v2,w2)] = (w1 Ĵ v2 − w2 Ĵ v1, 0), Ĵ = rot(90°).
Eigen::Vector3d se2_bracket(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d jb(-b.y(), b.x());
  const Eigen::Vector2d ja(-a.y(), a.x());
  const Eigen::Vector2d v = a.z() * jb - b.z() * ja;
  return {v.x(), v.y(), 0.0};
}

bool in_span(const Eigen::Matrix3Xd& basis, const Eigen::Vector3d& direction) {
  Eigen::MatrixXd augmented(3, basis.cols() + 1);
  augmented << basis, direction;
  return rank_of(augmented) == rank_of(basis);
}
}  // namespace

PaperState classify(FaultSet faults) {
  switch (faults.count()) {
    case 0: return PaperState::S1;
    case 1: return PaperState::S2;
    case 2: {
      const auto w = faults.wheels();
      const int i = w[0] - 1;
      const int j = w[1] - 1;
      if (kWheelFront[i] == kWheelFront[j]) return PaperState::S3;
      if (kWheelLeft[i] == kWheelLeft[j]) return PaperState::S4;
      return PaperState::S5;
    }
    default: return PaperState::S6;
  }
}

FaultAnalysis analyze(const MecanumModel& model, FaultSet faults) {
  FaultAnalysis out;
  out.faults = faults;
  out.state = classify(faults);
  Eigen::Matrix3Xd healthy_forces(3, 4 - faults.count());
  int k = 0;
  for (int w = 1; w <= 4; ++w) {
    if (!faults.failed(w)) healthy_forces.col(k++) = model.force_map().col(w - 1);
  }
  out.force_rank = rank_of(healthy_forces);
  out.fully_actuated = out.force_rank == 3;
  // Twists the healthy wheels can accelerate into from rest (M_b maps force to acceleration).
  const Eigen::Matrix3Xd twists = model.body_mass_matrix().inverse() * healthy_forces;
  out.commandable_twists = rref_basis(twists);

  // Lie closure on SE(2): left-invariant fields bracket like their twists.
  Eigen::Matrix3Xd closure = out.commandable_twists;
  for (int depth = 0; depth < 3; ++depth) {
    Eigen::Matrix3Xd grown = closure;
    for (Eigen::Index i = 0; i < closure.cols(); ++i) {
      for (Eigen::Index j = i + 1; j < closure.cols(); ++j) {
        grown.conservativeResize(Eigen::NoChange, grown.cols() + 1);
        grown.col(grown.cols() - 1) = se2_bracket(closure.col(i), closure.col(j));
      }
    }
    grown = rref_basis(grown);
    if (grown.cols() == closure.cols()) break;
    closure = grown;
  }
  out.lie_closure_rank = static_cast<int>(closure.cols());
  // One input field brackets to nothing, so a single healthy wheel stays at rank 1.
  out.controllable = out.lie_closure_rank == 3;

  const Eigen::Matrix3Xd& basis = out.commandable_twists;
  out.can_translate_x = in_span(basis, {1, 0, 0});
  out.can_translate_y = in_span(basis, {0, 1, 0});
  out.can_translate_diagonal_pos = in_span(basis, {1, 1, 0});
  out.can_translate_diagonal_neg = in_span(basis, {1, -1, 0});
  out.can_rotate_in_place = in_span(basis, {0, 0, 1});
  return out;
}

std::string FaultAnalysis::motions_text() const {
  if (commandable_twists.cols() == 0) return "none";
  static constexpr std::array<const char*, 3> names{"vx", "vy", "wz"};
  std::string text;
  for (Eigen::Index c = 0; c < commandable_twists.cols(); ++c) {
    if (!text.empty()) text += "; ";
    std::string term;
    for (int r = 0; r < 3; ++r) {
      const double v = commandable_twists(r, c);
      if (v == 0.0) continue;
      if (std::abs(std::abs(v) - 1.0) < 1e-12) {
        term += fmt::format("{}{}", v < 0 ? "-" : (term.empty() ? "" : "+"), names[r]);
      } else {
        term += fmt::format("{}{:.3g}{}", (v > 0 && !term.empty()) ? "+" : "", v, names[r]);
      }
    }
    text += term;
  }
  return text;
}

}  // namespace faultnav
