#include "part_grid.hpp"

#include <numeric>

namespace faultnav::detail {

namespace {
// A part spanning more buckets than this is tested on every query instead (a floor slab, a
// room-long wall): it would otherwise fill the buckets with one entry each.
constexpr std::size_t kLargePartBuckets = 1024;
// At most this many buckets a side: the grid stays small next to the parts themselves.
constexpr double kMostBucketsPerSide = 1024.0;
}  // namespace

PartGrid::PartGrid(std::vector<Box2> boxes) : boxes_(std::move(boxes)) {
  if (boxes_.empty()) return;
  Box2 extent = boxes_.front();
  std::vector<double> sizes;
  sizes.reserve(boxes_.size());
  for (const Box2& b : boxes_) {
    extent.lo = extent.lo.cwiseMin(b.lo);
    extent.hi = extent.hi.cwiseMax(b.hi);
    sizes.push_back((b.hi - b.lo).maxCoeff());
  }
  // Buckets of the median part's size, and no more of them than parts.
  std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
  const Eigen::Vector2d span = extent.hi - extent.lo;
  const double per_part_m = std::sqrt(span.x() * span.y() / static_cast<double>(boxes_.size()));
  cell_m_ = std::max({sizes[sizes.size() / 2], per_part_m, span.maxCoeff() / kMostBucketsPerSide, 1e-9});
  origin_ = extent.lo;
  columns_ = static_cast<int>(std::floor(span.x() / cell_m_)) + 1;
  rows_ = static_cast<int>(std::floor(span.y() / cell_m_)) + 1;
  const std::size_t buckets = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
  start_.assign(buckets + 1, 0);
  // Two passes: count each bucket's parts, then place them.
  const auto each_bucket = [&](std::uint32_t i, auto&& use) {
    const auto [c0, r0] = cell(boxes_[i].lo);
    const auto [c1, r1] = cell(boxes_[i].hi);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) use(static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_) + c);
    }
  };
  std::vector<std::uint32_t> bucketed;
  for (std::uint32_t i = 0; i < boxes_.size(); ++i) {
    const auto [c0, r0] = cell(boxes_[i].lo);
    const auto [c1, r1] = cell(boxes_[i].hi);
    if (static_cast<std::size_t>(c1 - c0 + 1) * static_cast<std::size_t>(r1 - r0 + 1) > kLargePartBuckets) {
      large_.push_back(i);
      continue;
    }
    bucketed.push_back(i);
    each_bucket(i, [&](std::size_t b) { ++start_[b + 1]; });
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  entries_.resize(start_.back());
  std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
  for (const std::uint32_t i : bucketed) {
    const auto [c0, r0] = cell(boxes_[i].lo);
    const Entry entry{i, static_cast<std::uint16_t>(c0), static_cast<std::uint16_t>(r0)};
    each_bucket(i, [&](std::size_t b) { entries_[next[b]++] = entry; });
  }
}

}  // namespace faultnav::detail
