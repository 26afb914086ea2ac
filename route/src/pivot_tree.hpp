#pragma once
// A rapidly-exploring random tree for the pivot, whose steering is the follower's own motion
// (turn about the pivot, then drive straight): each node keeps the heading the robot arrives
// with, so every edge is checked from the heading it really starts at. OMPL's geometric
// planners join states by interpolation and check pairs of states, which cannot express that
// the turn at a vertex depends on the way the robot came in. A first version (RRTConnect on
// SE(2) with a turn-drive-turn motion validator, random headings at every state) found an S3
// robot's route through the 2 m maze only after several 5 s attempts; this tree finds one in
// seconds.

#include <cstdint>
#include <optional>
#include <vector>

#include "faultnav/route/route_parameters.hpp"
#include "nearest_point_grid.hpp"
#include "pivot_motion.hpp"
#include "search_limit.hpp"

namespace faultnav::detail {

class PivotTree {
 public:
  // `seed` (with the problem) seeds the samples: a case grows the same tree whatever ran before.
  // `motion` must outlive the tree.
  PivotTree(const PivotMotion& motion, const TreeParameters& parameters, std::uint64_t seed);

  // Grows the tree from `start` until a node puts the centre at the goal, or `max_samples`
  // are drawn, or the limit is reached; the pivot path to that node. `seeds` are points worth
  // sampling (passages); approach lines to the goal and escape lines from the start are added.
  [[nodiscard]] std::optional<std::vector<PivotNode>> grow(const Pose2& start,
                                                           const std::vector<Eigen::Vector2d>& seeds, long max_samples,
                                                           const SearchLimit& limit);

  [[nodiscard]] double hop_m() const { return hop_m_; }

 private:
  [[nodiscard]] std::uint_fast32_t sample_seed(const Pose2& start) const;
  [[nodiscard]] std::vector<Eigen::Vector2d> guide_samples(const Pose2& start,
                                                           const std::vector<Eigen::Vector2d>& seeds) const;
  void add_node(const PivotNode& node);
  int extend(std::size_t nearest, const Eigen::Vector2d& sample);

  const PivotMotion& motion_;
  TreeParameters parameters_;
  std::uint64_t seed_;
  double hop_m_ = 1.0;
  std::vector<PivotNode> tree_;
  std::vector<TurnMemo> turns_;  // tree_'s nodes' turns
  NearestPointGrid pivots_;      // tree_'s pivots
};

}  // namespace faultnav::detail
