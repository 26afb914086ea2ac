// When the hybrid planner gives up re-planning: only after the safety layer stopped a leg where
// it began (a route planned from there would be the same and be stopped the same way).

#include <gtest/gtest.h>

#include "replan_policy.hpp"

namespace faultnav {
namespace {

TEST(ReplanPolicy, ALegStoppedWhereItBeganIsNotReplanned) {
  const Pose2 start{1.0, 2.0, 0.5};
  EXPECT_TRUE(detail::stopped_where_it_began(LegEnd::guard_stopped, start, {1.03, 2.02, 0.52}));
  // Across the ±π seam the heading is still the same.
  EXPECT_TRUE(detail::stopped_where_it_began(LegEnd::guard_stopped, {0.0, 0.0, 3.13}, {0.0, 0.0, -3.13}));
}

TEST(ReplanPolicy, ALegThatMovedOrEndedOtherwiseIsReplanned) {
  const Pose2 start{1.0, 2.0, 0.5};
  EXPECT_FALSE(detail::stopped_where_it_began(LegEnd::guard_stopped, start, {1.06, 2.0, 0.5}));  // 6 cm on
  EXPECT_FALSE(detail::stopped_where_it_began(LegEnd::guard_stopped, start, {1.0, 2.0, 0.56}));  // turned
  for (const LegEnd end : {LegEnd::stuck, LegEnd::route_invalidated, LegEnd::mission_over}) {
    EXPECT_FALSE(detail::stopped_where_it_began(end, start, start));
  }
}

}  // namespace
}  // namespace faultnav
