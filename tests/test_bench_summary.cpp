// The statistics of `faultnav bench`'s summary, against values worked out by hand (and equal to
// numpy.quantile's default, linear interpolation between order statistics).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bench_statistics.hpp"

namespace faultnav::cli {
namespace {

TEST(BenchSummary, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> four{3, 1, 2, 4};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(quantile(four, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(four, 0.25), 1.75);  // at index 0.75: 1 + 0.75 × (2 − 1)
  EXPECT_DOUBLE_EQ(quantile(four, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(four, 0.75), 3.25);  // at index 2.25
  EXPECT_DOUBLE_EQ(quantile(four, 1.0), 4.0);
  const std::vector<double> two{10, 20};
  EXPECT_DOUBLE_EQ(quantile(two, 0.25), 12.5);
  EXPECT_DOUBLE_EQ(quantile(two, 0.75), 17.5);
  const std::vector<double> odd{7, 1, 4, 9, 2};  // sorted: 1 2 4 7 9
  EXPECT_DOUBLE_EQ(quantile(odd, 0.5), 4.0);
  EXPECT_DOUBLE_EQ(quantile(odd, 0.1), 1.4);  // at index 0.4
  EXPECT_DOUBLE_EQ(quantile({5}, 0.25), 5.0);
}

TEST(BenchSummary, QuantilesSkipWhatIsNotFinite) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(quantile({1, std::nan(""), 3, inf}, 0.5), 2.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
  EXPECT_TRUE(std::isnan(quantile({std::nan(""), -inf}, 0.5)));
}

}  // namespace
}  // namespace faultnav::cli
