#include "faultnav/collision/clearance_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "faultnav/core/error.hpp"

namespace faultnav {
namespace {

// Whether a convex polygon (1 to 4 vertices) touches the closed square [lo, hi]: separating
// axes are the square's two and the polygon's edge normals.
bool touches_square(span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  Eigen::Vector2d p_lo = polygon[0];
  Eigen::Vector2d p_hi = polygon[0];
  for (const auto& v : polygon) {
    p_lo = p_lo.cwiseMin(v);
    p_hi = p_hi.cwiseMax(v);
  }
  if (p_hi.x() < lo.x() || p_lo.x() > hi.x() || p_hi.y() < lo.y() || p_lo.y() > hi.y()) return false;
  const std::size_t n = polygon.size();
  if (n < 2) return true;
  const std::array<Eigen::Vector2d, 4> square{lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
  for (std::size_t i = 0; i < (n == 2 ? 1 : n); ++i) {
    const Eigen::Vector2d edge = polygon[(i + 1) % n] - polygon[i];
    const Eigen::Vector2d normal(-edge.y(), edge.x());
    double a_lo = std::numeric_limits<double>::infinity();
    double a_hi = -a_lo;
    for (const auto& v : polygon) {
      a_lo = std::min(a_lo, normal.dot(v));
      a_hi = std::max(a_hi, normal.dot(v));
    }
    double b_lo = std::numeric_limits<double>::infinity();
    double b_hi = -b_lo;
    for (const auto& v : square) {
      b_lo = std::min(b_lo, normal.dot(v));
      b_hi = std::max(b_hi, normal.dot(v));
    }
    if (a_hi < b_lo || b_hi < a_lo) return false;
  }
  return true;
}

// Felzenszwalb & Huttenlocher's 1-D squared distance transform (lower envelope of parabolas),
// in place over `count` values `stride` apart; `v`, `z` and `out` are scratch of size count(+1).
// The envelope is computed in double: q² exceeds float's exact integers on long grids.
void distance_transform_1d(float* f, std::size_t count, std::size_t stride, std::vector<int>& v, std::vector<double>& z,
                           std::vector<float>& out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto at = [&](int q) { return static_cast<double>(f[static_cast<std::size_t>(q) * stride]); };
  int k = -1;
  for (int q = 0; q < static_cast<int>(count); ++q) {
    const double fq = at(q);
    if (!std::isfinite(fq)) continue;
    double s = 0.0;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((fq + static_cast<double>(q) * q) - (at(p) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -kInf : s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) return;  // nothing finite in this line: it stays infinite
  int j = 0;
  for (int q = 0; q < static_cast<int>(count); ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    const double d = q - p;
    out[static_cast<std::size_t>(q)] = static_cast<float>(d * d + at(p));
  }
  for (std::size_t q = 0; q < count; ++q) f[q * stride] = out[q];
}

}  // namespace

ClearanceGrid::ClearanceGrid(const CollisionWorld& world, double resolution_m)
    : bounds_(world.bounds()), resolution_m_(resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw Error(fmt::format("clearance grid: resolution must be a finite positive number, got {}", resolution_m));
  }
  cover_footprint(world.footprint());
  const double columns = std::ceil(bounds_.width_m() / resolution_m);
  const double rows = std::ceil(bounds_.height_m() / resolution_m);
  if (!(columns * rows <= static_cast<double>(1 << 26))) {
    throw Error(fmt::format("clearance grid: {} x {} cells at {} m is too many", columns, rows, resolution_m));
  }
  columns_ = std::max(1, static_cast<int>(columns));
  rows_ = std::max(1, static_cast<int>(rows));
  clearance_m_.assign(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_),
                      std::numeric_limits<float>::infinity());
  mark_obstacle_cells(world);
  transform_distances();
}

// Discs about as wide as the footprint, along its longer side: a 1.2 m x 0.7 m footprint
// takes two of radius 0.46 m, where one would need its 0.69 m circumradius.
void ClearanceGrid::cover_footprint(const Footprint& footprint) {
  const double long_m = std::max(footprint.length_m, footprint.width_m);
  const double short_m = std::min(footprint.length_m, footprint.width_m);
  const int discs = std::max(1, static_cast<int>(std::ceil(long_m / short_m - 1e-9)));
  const double piece_m = long_m / discs;
  disc_radius_m_ = 0.5 * std::hypot(piece_m, short_m);
  disc_depth_m_ = 0.5 * std::min(piece_m, short_m);
  const Eigen::Vector2d along =
      footprint.length_m >= footprint.width_m ? Eigen::Vector2d::UnitX() : Eigen::Vector2d::UnitY();
  for (int i = 0; i < discs; ++i) disc_centres_m_.push_back((-0.5 * long_m + (i + 0.5) * piece_m) * along);
}

// Every cell an obstacle's ground polygon touches is an obstacle cell (distance 0).
void ClearanceGrid::mark_obstacle_cells(const CollisionWorld& world) {
  const auto clamp_column = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - bounds_.x_min_m) / resolution_m_)), 0, columns_ - 1);
  };
  const auto clamp_row = [&](double y) {
    return std::clamp(static_cast<int>(std::floor((y - bounds_.y_min_m) / resolution_m_)), 0, rows_ - 1);
  };
  for (const auto polygon : world.ground_polygons()) {
    if (polygon.empty()) continue;
    Eigen::Vector2d lo = polygon[0];
    Eigen::Vector2d hi = polygon[0];
    for (const auto& v : polygon) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    if (hi.x() < bounds_.x_min_m || lo.x() > bounds_.x_max_m || hi.y() < bounds_.y_min_m || lo.y() > bounds_.y_max_m)
      continue;
    for (int row = clamp_row(lo.y()); row <= clamp_row(hi.y()); ++row) {
      for (int column = clamp_column(lo.x()); column <= clamp_column(hi.x()); ++column) {
        const Eigen::Vector2d cell_lo(bounds_.x_min_m + column * resolution_m_, bounds_.y_min_m + row * resolution_m_);
        if (touches_square(polygon, cell_lo, cell_lo + Eigen::Vector2d::Constant(resolution_m_))) {
          clearance_m_[index(column, row)] = 0.0F;
        }
      }
    }
  }
}

// Squared distances in cells (columns, then rows), then metres, capped by the boundary.
void ClearanceGrid::transform_distances() {
  const std::size_t longest = static_cast<std::size_t>(std::max(columns_, rows_));
  std::vector<int> v(longest);
  std::vector<double> z(longest + 1);
  std::vector<float> out(longest);
  for (int column = 0; column < columns_; ++column) {
    distance_transform_1d(clearance_m_.data() + column, static_cast<std::size_t>(rows_),
                          static_cast<std::size_t>(columns_), v, z, out);
  }
  for (int row = 0; row < rows_; ++row) {
    distance_transform_1d(clearance_m_.data() + index(0, row), static_cast<std::size_t>(columns_), 1, v, z, out);
  }
  for (int row = 0; row < rows_; ++row) {
    for (int column = 0; column < columns_; ++column) {
      const Eigen::Vector2d c = centre(column, row);
      const double to_boundary = std::min(
          {c.x() - bounds_.x_min_m, bounds_.x_max_m - c.x(), c.y() - bounds_.y_min_m, bounds_.y_max_m - c.y()});
      float& value = clearance_m_[index(column, row)];
      value = static_cast<float>(
          std::max(0.0, std::min(std::sqrt(static_cast<double>(value)) * resolution_m_, to_boundary)));
    }
  }
}

double ClearanceGrid::point_clearance_lower_bound_m(const Eigen::Vector2d& point) const {
  const double column = std::floor((point.x() - bounds_.x_min_m) / resolution_m_);
  const double row = std::floor((point.y() - bounds_.y_min_m) / resolution_m_);
  if (!(column >= 0.0 && column < columns_ && row >= 0.0 && row < rows_)) return 0.0;
  const double value = clearance_m(static_cast<int>(column), static_cast<int>(row));
  // float storage: its rounding (2^-24 relative) is covered by the last term.
  return value - 2.0 * error_bound_m() - 1e-6 * (1.0 + value);
}

double ClearanceGrid::footprint_clearance_lower_bound_m(const Pose2& pose) const {
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  double bound = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& body : disc_centres_m_) {
    const Eigen::Vector2d centre(pose.x_m + c * body.x() - s * body.y(), pose.y_m + s * body.x() + c * body.y());
    bound = std::min(bound, point_clearance_lower_bound_m(centre) - disc_radius_m_);
  }
  return std::max(0.0, bound);
}

double ClearanceGrid::default_resolution_m(const Bounds2& bounds) {
  return std::max(0.05, std::sqrt(bounds.width_m() * bounds.height_m() / 1e5));
}

}  // namespace faultnav
