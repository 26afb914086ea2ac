#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "faultnav/collision/geometry.hpp"

namespace faultnav::detail {

// Nearest of a growing set of planar points, by buckets on a uniform grid over the map.
// It returns exactly what a linear scan returns, ties going to the lowest index: the route tree
// asks it once per sample, and a scan over 20 000 nodes made a sample cost 20 µs instead of
// about 1 µs; and because the answer is the scan's, the routes do not change. OMPL's GNAT is
// exact too, but breaks ties by its own (randomly pivoted) structure.
class NearestPointGrid {
 public:
  // `cells_per_side` buckets along the longer side of `bounds`; points outside the bounds are
  // kept aside and always scanned (the goal's pivot may lie a little outside).
  explicit NearestPointGrid(const Bounds2& bounds, int cells_per_side = 64) : x0_(bounds.x_min_m), y0_(bounds.y_min_m) {
    const double extent = std::max(bounds.x_max_m - bounds.x_min_m, bounds.y_max_m - bounds.y_min_m);
    cell_m_ = std::max(extent, 1e-6) / cells_per_side;
    nx_ = std::max(1, static_cast<int>(std::ceil((bounds.x_max_m - bounds.x_min_m) / cell_m_)));
    ny_ = std::max(1, static_cast<int>(std::ceil((bounds.y_max_m - bounds.y_min_m) / cell_m_)));
    buckets_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  }

  std::size_t size() const { return points_.size(); }

  void clear() {
    points_.clear();
    outside_.clear();
    for (auto& b : buckets_) b.clear();
    occupied_ = {};
  }

  void add(const Eigen::Vector2d& p) {
    const std::size_t index = points_.size();
    points_.push_back(p);
    if (const auto c = cell_of(p)) {
      buckets_[bucket(c->first, c->second)].push_back(index);
      occupied_.add(c->first, c->second);
    } else {
      outside_.push_back(index);
    }
  }

  // The index of the point nearest `q` (the lowest among equally near ones); 0 when empty.
  std::size_t nearest(const Eigen::Vector2d& q) const {
    Best best;
    // A few hundred points are scanned faster than the empty rings around them.
    if (points_.size() <= kScanAtMost) {
      for (std::size_t i = 0; i < points_.size(); ++i) best.offer(i, (points_[i] - q).squaredNorm());
      return best.index;
    }
    for (const std::size_t i : outside_) best.offer(i, (points_[i] - q).squaredNorm());
    const auto c = cell_of(q);
    if (!c) {
      for (std::size_t i = 0; i < points_.size(); ++i) best.offer(i, (points_[i] - q).squaredNorm());
      return best.index;
    }
    // Rings that miss the occupied cells' box are empty: a sample far from the tree starts at
    // the box, and every ring is scanned only where it crosses the box.
    const auto [cx, cy] = *c;
    const int first = std::max({0, occupied_.x_lo - cx, cx - occupied_.x_hi, occupied_.y_lo - cy, cy - occupied_.y_hi});
    const int last = std::max({cx - occupied_.x_lo, occupied_.x_hi - cx, cy - occupied_.y_lo, occupied_.y_hi - cy});
    for (int r = first; r <= last; ++r) {
      scan_ring(cx, cy, r, q, best);
      // Every point not yet scanned lies in a ring beyond r, at least r cells from q's cell.
      const double unscanned_m = r * cell_m_ * (1.0 - 1e-9);
      if (best.distance_sq < unscanned_m * unscanned_m) break;
    }
    return best.index;
  }

 private:
  static constexpr std::size_t kScanAtMost = 256;

  struct Best {
    std::size_t index = 0;
    double distance_sq = std::numeric_limits<double>::infinity();
    void offer(std::size_t i, double d) {
      if (d < distance_sq || (d == distance_sq && i < index)) {
        distance_sq = d;
        index = i;
      }
    }
  };

  std::optional<std::pair<int, int>> cell_of(const Eigen::Vector2d& p) const {
    const double fx = std::floor((p.x() - x0_) / cell_m_);
    const double fy = std::floor((p.y() - y0_) / cell_m_);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return std::nullopt;
    return std::make_pair(static_cast<int>(fx), static_cast<int>(fy));
  }

  std::size_t bucket(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
  }

  void scan_cell(int ix, int iy, const Eigen::Vector2d& q, Best& best) const {
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;
    for (const std::size_t i : buckets_[bucket(ix, iy)]) best.offer(i, (points_[i] - q).squaredNorm());
  }

  // The cells at Chebyshev distance r from (cx, cy), within the occupied box.
  void scan_ring(int cx, int cy, int r, const Eigen::Vector2d& q, Best& best) const {
    if (r == 0) {
      scan_cell(cx, cy, q, best);
      return;
    }
    const Box& o = occupied_;
    const int x_from = std::max(cx - r, o.x_lo);
    const int x_to = std::min(cx + r, o.x_hi);
    for (const int iy : {cy - r, cy + r}) {
      if (iy < o.y_lo || iy > o.y_hi) continue;
      for (int ix = x_from; ix <= x_to; ++ix) scan_cell(ix, iy, q, best);
    }
    const int y_from = std::max(cy - r + 1, o.y_lo);
    const int y_to = std::min(cy + r - 1, o.y_hi);
    for (const int ix : {cx - r, cx + r}) {
      if (ix < o.x_lo || ix > o.x_hi) continue;
      for (int iy = y_from; iy <= y_to; ++iy) scan_cell(ix, iy, q, best);
    }
  }

  // The box of the cells that hold points (empty: lo > hi).
  struct Box {
    int x_lo = std::numeric_limits<int>::max();
    int x_hi = std::numeric_limits<int>::min() / 2;
    int y_lo = std::numeric_limits<int>::max();
    int y_hi = std::numeric_limits<int>::min() / 2;
    void add(int ix, int iy) {
      x_lo = std::min(x_lo, ix);
      x_hi = std::max(x_hi, ix);
      y_lo = std::min(y_lo, iy);
      y_hi = std::max(y_hi, iy);
    }
  };

  double x0_;
  double y0_;
  double cell_m_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  std::vector<Eigen::Vector2d> points_;
  std::vector<std::size_t> outside_;
  std::vector<std::vector<std::size_t>> buckets_;
  Box occupied_;
};

}  // namespace faultnav::detail
