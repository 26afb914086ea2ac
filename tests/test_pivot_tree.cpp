// The pivot tree: its paths are drives the follower can make (each edge checked by an
// independent footprint check), end at the goal, and depend only on the request and the seed.

#include <gtest/gtest.h>

#include <chrono>

#include "pivot_tree.hpp"
#include "route_test_support.hpp"

namespace faultnav {
namespace {

// An L of walls between start and goal.
test::BoxWorld l_world() {
  return {Bounds2{0.0, 0.0, 12.0, 8.0}, {{5.0, 0.0, 5.4, 5.5}, {5.0, 5.1, 9.0, 5.5}}, Footprint{1.2, 0.7}};
}

std::optional<std::vector<detail::PivotNode>> grow(const detail::PivotMotion& motion, const Pose2& start,
                                                   std::uint64_t seed) {
  detail::PivotTree tree(motion, TreeParameters{}, seed);
  return tree.grow(start, {}, TreeParameters{}.samples, detail::SearchLimit::after(60.0));
}

void expect_drivable(const test::BoxWorld& w, const detail::PivotMotion& motion,
                     const std::vector<detail::PivotNode>& path) {
  const std::vector<Pose2> poses = motion.poses(path);
  for (std::size_t i = 1; i < path.size(); ++i) {
    // The heading a node records is the one its edge drives with.
    const auto heading = motion.clear(path[i - 1], path[i].pivot);
    ASSERT_TRUE(heading.has_value()) << i;
    EXPECT_NEAR(wrap_angle(*heading - path[i].heading_rad), 0.0, 1e-9) << i;
    EXPECT_GE(w.route_step_clearance(motion.kinematics(), poses[i - 1], poses[i]), motion.margin_m() - 1e-3) << i;
  }
}

TEST(PivotTree, GrowsADrivablePathToTheGoal) {
  const test::BoxWorld w = l_world();
  const CollisionWorld world = w.world();
  for (const DriveKinematics& k : {test::drive_along_x(), test::drive_along_y_about(0.4)}) {
    const detail::PivotMotion motion(world, k, {8.0, 3.0}, 0.3, 0.1);
    const Pose2 start{2.0, 3.0, 0.0};
    const auto path = grow(motion, start, 1);
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->front().pivot, world_point(start, k.pivot_m));
    EXPECT_TRUE(motion.at_goal(path->back().pivot, path->back().heading_rad));
    expect_drivable(w, motion, *path);
  }
}

TEST(PivotTree, TheSameRequestAndSeedGrowTheSamePath) {
  const CollisionWorld world = l_world().world();
  const DriveKinematics k = test::drive_along_x();
  const detail::PivotMotion motion(world, k, {8.0, 3.0}, 0.3, 0.1);
  const auto a = grow(motion, {2.0, 3.0, 0.0}, 7);
  const auto b = grow(motion, {2.0, 3.0, 0.0}, 7);
  const auto c = grow(motion, {2.0, 3.0, 0.0}, 8);
  ASSERT_TRUE(a && b && c);
  const auto same = [](const std::vector<detail::PivotNode>& x, const std::vector<detail::PivotNode>& y) {
    return x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin(), [](const auto& p, const auto& q) {
             return p.pivot == q.pivot && p.heading_rad == q.heading_rad;
           });
  };
  EXPECT_TRUE(same(*a, *b));
  EXPECT_FALSE(same(*a, *c));
}

// A box of walls around (9, 3).
test::BoxWorld walled_in_goal() {
  return {Bounds2{0.0, 0.0, 12.0, 8.0},
          {{7.0, 1.0, 11.0, 1.4}, {7.0, 4.6, 11.0, 5.0}, {7.0, 1.0, 7.4, 5.0}, {10.6, 1.0, 11.0, 5.0}},
          Footprint{1.2, 0.7}};
}

// A goal walled in: the tree gives up at its budget.
TEST(PivotTree, NoPathToAWalledInGoal) {
  const CollisionWorld world = walled_in_goal().world();
  const DriveKinematics k = test::drive_along_x();
  const detail::PivotMotion motion(world, k, {9.0, 3.0}, 0.3, 0.1);
  detail::PivotTree tree(motion, TreeParameters{}, 1);
  EXPECT_FALSE(tree.grow({2.0, 3.0, 0.0}, {}, 5000, detail::SearchLimit::after(60.0)));
}

// The caller's stop request ends the search at once, whatever budget is left.
TEST(PivotTree, StopsWhenAsked) {
  const CollisionWorld world = walled_in_goal().world();
  const DriveKinematics k = test::drive_along_x();
  const detail::PivotMotion motion(world, k, {9.0, 3.0}, 0.3, 0.1);
  detail::PivotTree tree(motion, TreeParameters{}, 1);
  int polls = 0;
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_FALSE(tree.grow({2.0, 3.0, 0.0}, {}, 1000000000L, detail::SearchLimit::after(600.0, [&] { return ++polls > 3; })));
  EXPECT_EQ(polls, 4);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count(), 5.0);
}

}  // namespace
}  // namespace faultnav
