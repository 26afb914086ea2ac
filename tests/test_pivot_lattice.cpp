// The shuffle search on hand-drawn corridors: a robot whose offset pivot sweeps a circle wider
// than the corridor still turns in it by shuffling, every step clear by an independent check;
// where its body cannot turn across the corridor at all, there is no path; and its grid
// distance is the corridor's length around a wall.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "pivot_lattice.hpp"
#include "route_test_support.hpp"

namespace faultnav {
namespace {

// A 1.5 × 0.9 m body driving along body y about a pivot 0.88 m off centre: a turn in place
// sweeps a 3.4 m circle.
DriveKinematics offset_pivot() {
  return test::drive_along_y_about(0.88);
}

// A corridor along x, `width_m` wide, 8 m long.
test::BoxWorld corridor(double width_m) {
  return {Bounds2{0.0, 0.0, 8.0, width_m}, {}, Footprint{1.5, 0.9}};
}

std::optional<std::vector<detail::PivotNode>> search(const detail::PivotMotion& motion, const Pose2& start,
                                                     long expansions) {
  const detail::PivotLattice lattice(motion, ShuffleParameters{});
  return lattice.search(start, expansions, detail::SearchLimit::after(120.0));
}

// Facing along the corridor (body y across it) it must turn a quarter turn to drive along it.
TEST(PivotLattice, ShufflesRoundInACorridorNarrowerThanItsTurn) {
  const test::BoxWorld w = corridor(2.0);
  const CollisionWorld world = w.world();
  const DriveKinematics k = offset_pivot();
  const Pose2 start{1.5, 1.0, 0.0};
  ASSERT_GT(world.clearance(start), 0.1);
  const detail::PivotMotion motion(world, k, {6.0, 1.0}, 0.3, 0.05);
  const auto path = search(motion, start, ShuffleParameters{}.expansions);
  ASSERT_TRUE(path.has_value());
  const std::vector<Pose2> poses = motion.poses(*path);
  EXPECT_GT(poses.size(), 5U);  // not one turn and a drive: it has no room for that
  for (std::size_t i = 1; i < poses.size(); ++i) {
    EXPECT_GE(w.route_step_clearance(k, poses[i - 1], poses[i]), motion.margin_m() - 1e-3) << i;
  }
  EXPECT_TRUE(motion.at_goal((*path).back().pivot, (*path).back().heading_rad));
}

// 1.2 m: the body is 1.5 m long, so it can never stand across the corridor and drive along it.
TEST(PivotLattice, NoPathWhereTheBodyCannotTurnAcross) {
  const test::BoxWorld w = corridor(1.2);
  const CollisionWorld world = w.world();
  const DriveKinematics k = offset_pivot();
  const detail::PivotMotion motion(world, k, {6.0, 0.6}, 0.3, 0.05);
  EXPECT_FALSE(search(motion, {1.5, 0.6, 0.0}, ShuffleParameters{}.expansions).has_value());
  // It says so because it ran out of poses to try, not out of budget.
  const detail::PivotLattice lattice(motion, ShuffleParameters{});
  detail::PivotLattice::Stats stats;
  EXPECT_FALSE(
      lattice.search({1.5, 0.6, 0.0}, ShuffleParameters{}.expansions, detail::SearchLimit::after(120.0), &stats));
  EXPECT_TRUE(stats.exhausted);
}

// A 2 × 2 m room whose only way out is a 0.78 m gap: the centre's grid route passes it, the
// 0.7 m wide robot at a 5 cm margin does not. The search tries each state of the room once and
// then says that no path exists; within a budget of fewer expansions than the room's states it
// cannot say that.
TEST(PivotLattice, RunsOutOfPosesInAClosedRoomAfterEachStateOnce) {
  const double gap_m = 0.78;
  const test::BoxWorld w{Bounds2{0.0, 0.0, 5.0, 2.0},
                         {{2.0, 0.0, 2.1, 1.0 - 0.5 * gap_m}, {2.0, 1.0 + 0.5 * gap_m, 2.1, 2.0}},
                         Footprint{1.2, 0.7}};
  const CollisionWorld world = w.world();
  const detail::PivotMotion motion(world, test::drive_along_x(), {4.0, 1.0}, 0.3, 0.05);
  const ShuffleParameters parameters;
  const detail::PivotLattice lattice(motion, parameters);
  ASSERT_TRUE(std::isfinite(lattice.grid_distance_m({1.0, 1.0})));  // the centre alone gets out
  const double cells_across = std::ceil(2.0 / parameters.cell_m);
  const auto room_states = static_cast<long>(cells_across * cells_across * parameters.heading_bins);
  const Pose2 start{1.0, 1.0, 0.0};
  detail::PivotLattice::Stats stats;
  EXPECT_FALSE(lattice.search(start, room_states, detail::SearchLimit::after(120.0), &stats));
  EXPECT_TRUE(stats.exhausted);
  EXPECT_EQ(stats.expanded, stats.states_expanded);
  EXPECT_GT(stats.expanded, 1000);  // it did search the room
  EXPECT_FALSE(lattice.search(start, 100, detail::SearchLimit::after(120.0), &stats));
  EXPECT_FALSE(stats.exhausted);
}

// Around a wall: the grid distance is at least the way round its end, and not much more.
TEST(PivotLattice, GridDistanceGoesRoundWalls) {
  const test::BoxWorld w{Bounds2{0.0, 0.0, 10.0, 8.0}, {{4.9, 0.0, 5.1, 5.0}}, Footprint{1.2, 0.7}};
  const CollisionWorld world = w.world();
  const DriveKinematics k = test::drive_along_x();
  const detail::PivotMotion motion(world, k, {8.0, 1.0}, 0.3, 0.05);
  const detail::PivotLattice lattice(motion, ShuffleParameters{});
  const double round_the_end = 2.0 * std::hypot(3.0, 4.0);  // via the wall's end at (5, 5)
  const double d = lattice.grid_distance_m({2.0, 1.0});
  EXPECT_GE(d, round_the_end);
  EXPECT_LE(d, round_the_end + 1.5);
  EXPECT_NEAR(lattice.grid_distance_m({8.0, 3.0}), 2.0, 0.1);
  // Inside the wall: no way.
  EXPECT_TRUE(std::isinf(lattice.grid_distance_m({5.0, 2.0})));
}

// In a world of many parts the lattice checks a node's turns and steps through the parts near it
// (PlaceChecks): the same verdicts as each motion checked on the world alone.
TEST(PivotLattice, ChecksNearANodeKeepTheWorldsVerdicts) {
  test::BoxWorld w{Bounds2{0.0, 0.0, 30.0, 20.0}, {}, Footprint{1.2, 0.7}};
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> x(1.0, 29.0), y(1.0, 19.0), size(0.1, 0.5), unit(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const double cx = x(rng), cy = y(rng), hx = 0.5 * size(rng), hy = 0.5 * size(rng);
    w.boxes.push_back({cx - hx, cy - hy, cx + hx, cy + hy});
  }
  const CollisionWorld world = w.world();
  ASSERT_GE(world.ground_polygon_count(), kLocalClearanceParts);
  const Eigen::Vector2d pivot_body(0.0, 0.4);
  int clear_turns = 0;
  int blocked_turns = 0;
  for (int c = 0; c < 200; ++c) {
    const Eigen::Vector2d pivot(x(rng), y(rng));
    const double from = 3.0 * unit(rng);
    const double to = from + 1.5 * unit(rng);
    const double margin = 0.05 * (1.0 + unit(rng));
    detail::PlaceChecks near(world, pivot, pivot_body.norm() + 0.5);
    detail::PlaceChecks alone(world, pivot, pivot_body.norm() + 0.5, /*worth_gathering=*/false);
    const bool turn = detail::turn_is_clear(alone, pivot, pivot_body, from, to, margin);
    ASSERT_EQ(detail::turn_is_clear(near, pivot, pivot_body, from, to, margin), turn) << c;
    (turn ? clear_turns : blocked_turns) += 1;
    const Pose2 a = pose_with_point_at(pivot, from, pivot_body);
    const Pose2 b = pose_with_point_at(pivot + 0.5 * Eigen::Vector2d(unit(rng), unit(rng)), from, pivot_body);
    const MotionCheck expected = check_motion(world, a, b, margin);
    const MotionCheck got = near.check(a, b, margin);
    ASSERT_EQ(got.free, expected.free) << c;
    ASSERT_EQ(got.last_free_fraction, expected.last_free_fraction) << c;
  }
  EXPECT_GT(clear_turns, 10);
  EXPECT_GT(blocked_turns, 10);
}

}  // namespace
}  // namespace faultnav
