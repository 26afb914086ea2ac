// The radix heap against std::priority_queue: the same keys come out in the same order under
// any monotone sequence of pushes and pops (keys never below the last popped), as A* and
// Dijkstra make them.

#include <gtest/gtest.h>

#include <functional>
#include <queue>

#include "radix_heap.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

TEST(RadixHeap, PopsKeysInTheOrderOfAPriorityQueue) {
  test::Random random;
  for (int trial = 0; trial < test::case_count(50); ++trial) {
    detail::RadixHeap heap;
    std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> reference;
    std::vector<std::uint64_t> key_of;  // a value is the index of its key
    std::uint64_t last = 0;
    // Small spreads make ties and equal keys common; wide ones use every bucket.
    const int spread_bits = random.integer(1, 40);  // 4000 steps stay far below 2^64
    for (int op = 0; op < 4000; ++op) {
      if (reference.empty() || random.uniform(0.0, 1.0) < 0.55) {
        const auto step = static_cast<std::uint64_t>(random.uniform(0.0, std::ldexp(1.0, spread_bits)));
        const std::uint64_t key = last + step;
        key_of.push_back(key);
        heap.push(key, static_cast<std::uint32_t>(key_of.size() - 1));
        reference.push(key);
      } else {
        ASSERT_FALSE(heap.empty());
        const std::uint64_t popped = key_of[heap.pop()];
        ASSERT_EQ(popped, reference.top()) << "trial " << trial << ", op " << op;
        reference.pop();
        last = popped;
        EXPECT_EQ(heap.last_key(), popped);
      }
      ASSERT_EQ(heap.size(), reference.size());
    }
    while (!reference.empty()) {
      ASSERT_EQ(key_of[heap.pop()], reference.top());
      reference.pop();
    }
    EXPECT_TRUE(heap.empty());
  }
}

// Quantised keys may round below the last popped key; such a key comes out next, at that key.
TEST(RadixHeap, AKeyBelowTheLastPoppedComesOutAtIt) {
  detail::RadixHeap heap;
  heap.push(100, 1);
  heap.push(200, 2);
  EXPECT_EQ(heap.pop(), 1U);
  heap.push(99, 3);
  EXPECT_EQ(heap.pop(), 3U);
  EXPECT_EQ(heap.last_key(), 100U);
  EXPECT_EQ(heap.pop(), 2U);
  EXPECT_TRUE(heap.empty());
}

}  // namespace
}  // namespace faultnav
