#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace faultnav::detail {

// A monotone priority queue (a radix heap): with a consistent heuristic, A* never pushes a key
// below the last one popped, and then pushing and popping cost O(1) amortised (bucket by the
// highest bit in which a key differs from the last popped) instead of a binary heap's
// O(log n) with cache misses; the guide search on the office took 8.6 ms with std::priority_queue.
// A key below the last popped is raised to it (the rounding of quantised keys only).
class RadixHeap {
 public:
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  void push(std::uint64_t key, std::uint32_t value) {
    key = std::max(key, last_);
    buckets_[bucket(key)].emplace_back(key, value);
    ++size_;
  }
  // The value of a smallest key (of equal keys, the one pushed last). Not on an empty heap.
  std::uint32_t pop() {
    if (buckets_[0].empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty()) ++i;
      last_ = std::min_element(buckets_[i].begin(), buckets_[i].end())->first;
      for (const auto& entry : buckets_[i]) buckets_[bucket(entry.first)].push_back(entry);
      buckets_[i].clear();
    }
    const std::uint32_t value = buckets_[0].back().second;
    buckets_[0].pop_back();
    --size_;
    return value;
  }
  // The key the last pop() returned a value of.
  [[nodiscard]] std::uint64_t last_key() const { return last_; }

 private:
  [[nodiscard]] std::size_t bucket(std::uint64_t key) const {
    return key == last_ ? 0 : static_cast<std::size_t>(64 - std::countl_zero(key ^ last_));
  }
  std::array<std::vector<std::pair<std::uint64_t, std::uint32_t>>, 65> buckets_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

}  // namespace faultnav::detail
