#pragma once
// Straightening a pivot path (from the tree or the shuffle search) into fewer, longer drives,
// every one of them checked as the follower drives it: the smoothed route never leaves what
// the motion checks call clear.

#include <cstddef>
#include <optional>
#include <vector>

#include "pivot_motion.hpp"

namespace faultnav::detail {

// Shortcut: from each kept vertex, drive straight to the farthest later vertex that can be
// reached, provided the robot, arriving with the new heading, can still drive the path's next
// edge and arrives at its end as the path did (so every later edge stays valid, and the last
// vertex still puts the centre at the goal). The path's own headings must be those its edges
// drive with (a tree's are). Nothing where an edge of the path itself is not clear.
[[nodiscard]] std::optional<std::vector<Pose2>> shortcut(const PivotMotion& motion,
                                                         const std::vector<PivotNode>& path);

// For paths whose headings may change (the shuffle search's): from each kept vertex, the
// farthest of the next `window` vertices it reaches straight from which the robot, arriving
// with whatever heading that gives, still reaches the vertex after (at the goal: arrives
// there). Each step is checked from the heading the robot really has; nothing when that leaves
// no way on.
[[nodiscard]] std::optional<std::vector<PivotNode>> straighten(const PivotMotion& motion,
                                                               const std::vector<PivotNode>& path,
                                                               std::size_t window);

}  // namespace faultnav::detail
