#include "route_smoothing.hpp"

#include <cmath>
#include <tuple>
#include <utility>

namespace faultnav::detail {

namespace {

// The farthest vertex after i+1 that `from` reaches straight, keeping the rest of the path
// drivable; with the heading it arrives with.
std::optional<std::pair<std::size_t, double>> farthest_reachable(const PivotMotion& motion, const PivotNode& from,
                                                                 const std::vector<PivotNode>& path, std::size_t i) {
  for (std::size_t j = path.size() - 1; j > i + 1; --j) {
    const auto heading = motion.clear(from, path[j].pivot);
    if (!heading) continue;
    if (j + 1 < path.size()) {
      const auto after = motion.clear({path[j].pivot, *heading, -1}, path[j + 1].pivot);
      if (!after || std::abs(wrap_angle(*after - path[j + 1].heading_rad)) > 1e-9) continue;
    }
    if (j + 1 == path.size() && !motion.at_goal(path[j].pivot, *heading)) continue;
    return std::make_pair(j, *heading);
  }
  return std::nullopt;
}

// Whether the robot, at `there` as vertex j of the path, can go on: reach vertex j + 1 (the
// last: and arrive at the goal), or, being at the last vertex, is at the goal.
bool goes_on(const PivotMotion& motion, const PivotNode& there, const std::vector<PivotNode>& path, std::size_t j) {
  const std::size_t last = path.size() - 1;
  if (j == last) return motion.at_goal(there.pivot, there.heading_rad);
  const auto after = motion.clear(there, path[j + 1].pivot);
  return after && (j + 1 < last || motion.at_goal(path[j + 1].pivot, *after));
}

}  // namespace

std::optional<std::vector<Pose2>> shortcut(const PivotMotion& motion, const std::vector<PivotNode>& path) {
  std::vector<PivotNode> kept{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t next = i + 1;
    double next_heading = path[i + 1].heading_rad;
    if (const auto jump = farthest_reachable(motion, kept.back(), path, i)) {
      std::tie(next, next_heading) = *jump;
    } else {
      // The path's own edge, but from the heading the robot now arrives with. By the rule
      // above the robot arrives at i as the path did, so this is the path's edge.
      const auto heading = motion.clear(kept.back(), path[next].pivot);
      if (!heading) return std::nullopt;
      next_heading = *heading;
    }
    kept.push_back({path[next].pivot, next_heading, -1});
    i = next;
  }
  return motion.poses(kept);
}

std::optional<std::vector<PivotNode>> straighten(const PivotMotion& motion, const std::vector<PivotNode>& path,
                                                 std::size_t window) {
  std::vector<PivotNode> kept{path.front()};
  std::size_t i = 0;
  const std::size_t last = path.size() - 1;
  while (i < last) {
    std::optional<std::pair<std::size_t, double>> jump;
    for (std::size_t j = std::min(last, i + window); j > i && !jump; --j) {
      const auto heading = motion.clear(kept.back(), path[j].pivot);
      if (heading && goes_on(motion, {path[j].pivot, *heading, -1}, path, j)) jump.emplace(j, *heading);
    }
    if (!jump) return std::nullopt;
    kept.push_back({path[jump->first].pivot, jump->second, -1});
    i = jump->first;
  }
  return kept;
}

}  // namespace faultnav::detail
