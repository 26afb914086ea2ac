#pragma once
// Buckets over the planar parts' boxes: which parts a query box overlaps, without FCL's
// broadphase. LocalClearance gathers the parts near the robot once per command, per drive
// window and per lattice node, and the tree walk was most of that gather's cost.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace faultnav::detail {

struct Box2 {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();
  // Closed boxes, as FCL's AABB overlap: touching counts.
  [[nodiscard]] bool overlaps(const Box2& other) const {
    return (lo.array() <= other.hi.array()).all() && (other.lo.array() <= hi.array()).all();
  }
};

class PartGrid {
 public:
  PartGrid() = default;
  //! Buckets of about the parts' typical size; a part covering a large share of them is kept
  //! apart and tested on every query.
  explicit PartGrid(std::vector<Box2> boxes);

  //! Calls visit(index) once for every part whose box overlaps `query`, in no particular order.
  template <class Visit>
  void for_each_overlapping(const Box2& query, Visit&& visit) const {
    for (const std::uint32_t i : large_) {
      if (boxes_[i].overlaps(query)) visit(i);
    }
    if (columns_ == 0) return;
    const auto [c0, r0] = cell(query.lo);
    const auto [c1, r1] = cell(query.hi);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        const std::size_t bucket = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_) + c;
        // A bucket inside the query holds only parts that overlap it.
        const bool inside = c0 < c && c < c1 && r0 < r && r < r1;
        for (std::uint32_t k = start_[bucket]; k < start_[bucket + 1]; ++k) {
          const Entry& e = entries_[k];
          // A part in several buckets is reported from the first bucket the query shares with it.
          if (c != std::max(c0, static_cast<int>(e.first_column)) || r != std::max(r0, static_cast<int>(e.first_row))) {
            continue;
          }
          if (inside || boxes_[e.part].overlaps(query)) visit(e.part);
        }
      }
    }
  }

 private:
  [[nodiscard]] std::array<int, 2> cell(const Eigen::Vector2d& p) const {
    const auto clamp_to = [](double v, int n) {
      return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1)));
    };
    return {clamp_to((p.x() - origin_.x()) / cell_m_, columns_), clamp_to((p.y() - origin_.y()) / cell_m_, rows_)};
  }

  // A part in a bucket, with the first bucket it is in (at most 1025 a side: 16 bits each).
  struct Entry {
    std::uint32_t part;
    std::uint16_t first_column;
    std::uint16_t first_row;
  };

  std::vector<Box2> boxes_;
  std::vector<std::uint32_t> large_;  // parts tested on every query
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double cell_m_ = 1.0;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<std::uint32_t> start_;  // bucket b holds entries_[start_[b], start_[b + 1])
  std::vector<Entry> entries_;
};

}  // namespace faultnav::detail
