#include "pivot_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "grid_search.hpp"

namespace faultnav::detail {

PivotLattice::PivotLattice(const PivotMotion& motion, const ShuffleParameters& parameters)
    : motion_(motion),
      grid_(motion.world().clearance_grid()),
      parameters_(parameters),
      heading_step_rad_(2.0 * std::numbers::pi / parameters.heading_bins) {
  turn_radius_m_ = turn_radius_m(motion.world().footprint(), motion.kinematics().pivot_m);
  circumradius_m_ = motion.world().footprint().circumradius_m();
  // Turns of up to just under a quarter turn: beyond it segment_drive would drive the other
  // way round instead, which is another edge.
  const int widest = (parameters.heading_bins - 1) / 4;
  for (const int j : {0, 1, 2, 4, 8, 16}) {
    if (j > widest) continue;
    turns_.push_back(j);
    if (j != 0) turns_.push_back(-j);
  }
  distance_to_goal();
}

std::optional<std::vector<PivotNode>> PivotLattice::search(const Pose2& start, long max_expansions,
                                                           const SearchLimit& limit) const {
  std::vector<Node> nodes{
      {world_point(start, motion_.kinematics().pivot_m), start.theta_rad, bin_of(start.theta_rad), 0.0, -1, 0.0}};
  OpenList open;
  BestCosts best_cost;
  open.emplace(estimate(nodes[0]), 0);
  for (long expanded = 0; !open.empty() && expanded < max_expansions; ++expanded) {
    if (expanded % 64 == 0 && limit.reached()) return std::nullopt;
    const auto [f, index] = open.top();
    open.pop();
    const Node node = nodes[static_cast<std::size_t>(index)];
    if (node.cost > best_cost.try_emplace(key(node), node.cost).first->second) continue;  // stale
    if ((centre(node) - motion_.goal()).norm() <= motion_.tolerance_m()) {
      std::vector<PivotNode> path;
      for (int i = index; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
        const Node& n = nodes[static_cast<std::size_t>(i)];
        path.push_back({n.pivot, n.heading_rad, n.parent});
      }
      std::reverse(path.begin(), path.end());
      return path;
    }
    expand(node, index, nodes, best_cost, open);
  }
  return std::nullopt;
}

void PivotLattice::expand(const Node& node, int index, std::vector<Node>& nodes, BestCosts& best,
                          OpenList& open) const {
  const int widest = turns_.empty() ? 0 : *std::max_element(turns_.begin(), turns_.end());
  // Every turn and step from this node keeps the centre within a step and the pivot's offset.
  PlaceChecks checks(motion_.world(), node.pivot, motion_.kinematics().pivot_m.norm() + parameters_.step_m);
  const int left = clear_turn_steps(checks, node, 1, widest);
  const int right = clear_turn_steps(checks, node, -1, widest);
  const int bins = parameters_.heading_bins;
  for (const int j : turns_) {
    if (j > left || -j > right) continue;
    const int bin = ((node.bin + j) % bins + bins) % bins;
    const double heading = bin * heading_step_rad_;
    const double turn = std::abs(wrap_angle(heading - node.heading_rad));
    if (turn >= 0.5 * std::numbers::pi - 1e-6 && motion_.kinematics().reversible) continue;
    // The route's check (turn_is_clear) cuts a turn into chords: where those are the scan's
    // steps, the scan has checked it; other turns (and the start's, off the steps) are
    // checked as the route will be.
    const bool scanned = node.parent >= 0 && turn_chords(std::abs(j) * heading_step_rad_) == std::abs(j);
    if (turn > 1e-12 && !scanned && !turn_clear(checks, node.pivot, node.heading_rad, heading)) continue;
    for (const double sign : {1.0, -1.0}) {
      const auto next = drive_from(checks, node, index, bin, heading, turn, sign);
      if (!next) continue;
      const double h = estimate(*next);
      if (!std::isfinite(h)) continue;
      auto [it, inserted] = best.try_emplace(key(*next), next->cost);
      if (!inserted && it->second <= next->cost + 1e-12) continue;
      it->second = next->cost;
      nodes.push_back(*next);
      open.emplace(next->cost + h, static_cast<int>(nodes.size()) - 1);
    }
  }
}

// One step of drive with sign `sign` after turning to `heading_rad`: a whole step, or where that
// would come too close, a quarter step (a start a few centimetres from a wall has room for no
// more); nothing where neither is clear or the robot may not drive that way.
std::optional<PivotLattice::Node> PivotLattice::drive_from(PlaceChecks& checks, const Node& node, int index, int bin,
                                                           double heading_rad, double turn_rad, double sign) const {
  const DriveKinematics& k = motion_.kinematics();
  if (!k.reversible && sign != k.preferred_sign) return std::nullopt;
  const double direction = heading_rad + k.drive_angle_rad(sign);
  const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
  double drive_m = parameters_.step_m;
  Eigen::Vector2d to = node.pivot + drive_m * along;
  if (!drive_clear(checks, node.pivot, to, heading_rad)) {
    drive_m = 0.25 * parameters_.step_m;
    to = node.pivot + drive_m * along;
    if (!drive_clear(checks, node.pivot, to, heading_rad)) return std::nullopt;
  }
  const bool cusp = node.sign != 0.0 && sign != node.sign;
  const double cost =
      node.cost + drive_m + parameters_.turn_cost * turn_radius_m_ * turn_rad + (cusp ? parameters_.cusp_cost_m : 0.0);
  return Node{to, heading_rad, bin, cost, index, sign};
}

// How many heading steps the robot at `node` can turn towards `direction` (±1), up to `most`:
// step by step, so each arc is checked once for all the turns that pass over it.
int PivotLattice::clear_turn_steps(PlaceChecks& checks, const Node& node, int direction, int most) const {
  if (quickly_clear(pose_with_point_at(node.pivot, node.heading_rad, motion_.kinematics().pivot_m),
                    turn_sweep_m((most + 1) * heading_step_rad_))) {
    return most;
  }
  double from = node.heading_rad;
  for (int m = 1; m <= most; ++m) {
    const double to = (node.bin + direction * m) * heading_step_rad_;
    if (!turn_clear(checks, node.pivot, from, to)) return m - 1;
    from = to;
  }
  return most;
}

// A motion whose every footprint point moves at most `sweep_m` is clear where the grid's lower
// bound at its start leaves that much beyond the margin (most steps, away from walls);
// otherwise the exact check decides.
bool PivotLattice::quickly_clear(const Pose2& from, double sweep_m) const {
  return grid_.footprint_clearance_lower_bound_m(from) >= motion_.margin_m() + sweep_m;
}

// How far a turn's chords (interpolated in centre and heading) move a footprint point, plus
// the sagitta turn_is_clear adds to the margin.
double PivotLattice::turn_sweep_m(double turn_rad) const {
  const double pivot_offset_m = motion_.kinematics().pivot_m.norm();
  return (pivot_offset_m + circumradius_m_) * std::abs(turn_rad) +
         pivot_offset_m * kTurnChord_rad * kTurnChord_rad / 8.0;
}

bool PivotLattice::turn_clear(PlaceChecks& checks, const Eigen::Vector2d& pivot, double from_rad, double to_rad) const {
  const Eigen::Vector2d& pivot_body = motion_.kinematics().pivot_m;
  const double sweep = turn_sweep_m(wrap_angle(to_rad - from_rad));
  return quickly_clear(pose_with_point_at(pivot, from_rad, pivot_body), sweep) ||
         turn_is_clear(checks, pivot, pivot_body, from_rad, to_rad, motion_.margin_m());
}

bool PivotLattice::drive_clear(PlaceChecks& checks, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                               double heading_rad) const {
  const Eigen::Vector2d& pivot_body = motion_.kinematics().pivot_m;
  const Pose2 a = pose_with_point_at(from, heading_rad, pivot_body);
  return quickly_clear(a, (to - from).norm()) ||
         checks.check(a, pose_with_point_at(to, heading_rad, pivot_body), motion_.margin_m()).free;
}

Eigen::Vector2d PivotLattice::centre(const Node& n) const {
  const Pose2 p = pose_with_point_at(n.pivot, n.heading_rad, motion_.kinematics().pivot_m);
  return {p.x_m, p.y_m};
}

int PivotLattice::bin_of(double heading_rad) const {
  const int n = parameters_.heading_bins;
  return (static_cast<int>(std::lround(heading_rad / heading_step_rad_)) % n + n) % n;
}

std::uint64_t PivotLattice::key(const Node& n) const {
  const double cell = parameters_.cell_m;
  const auto column = static_cast<std::int64_t>(std::floor(n.pivot.x() / cell));
  const auto row = static_cast<std::int64_t>(std::floor(n.pivot.y() / cell));
  return (static_cast<std::uint64_t>(column & 0xFFFFFF) << 40) | (static_cast<std::uint64_t>(row & 0xFFFFFF) << 16) |
         static_cast<std::uint64_t>(n.bin);
}

double PivotLattice::grid_distance_m(const Eigen::Vector2d& centre) const {
  const auto [column, row] = grid_.cell(centre);
  return goal_distance_m_[grid_.index(column, row)];
}

double PivotLattice::estimate(const Node& n) const {
  return parameters_.heuristic_weight * std::max(0.0, grid_distance_m(centre(n)) - motion_.tolerance_m());
}

namespace {

// search_grid's policy for distance_to_goal: unit cost through the open cells, everywhere.
struct OpenCells {
  const ClearanceGrid& grid;
  double needed_m;
  double path_cost(std::size_t, float cost, std::size_t next, double step_m) const {
    if (grid.clearance_m(next) < needed_m) return std::numeric_limits<double>::infinity();
    return static_cast<double>(cost + static_cast<float>(step_m));
  }
  static double heuristic(std::size_t) { return 0.0; }
  static bool done(std::size_t) { return false; }
};

}  // namespace

// Dijkstra from the goal over the cells where the centre has room for the half width plus the
// margin (less the grid's error, so no valid pose is shut out).
void PivotLattice::distance_to_goal() {
  const Footprint& footprint = motion_.world().footprint();
  const double needed_m =
      0.5 * std::min(footprint.length_m, footprint.width_m) + motion_.margin_m() - 2.0 * grid_.error_bound_m();
  const auto [goal_column, goal_row] = grid_.cell(motion_.goal());
  goal_distance_m_ = search_grid(grid_, grid_.index(goal_column, goal_row), OpenCells{grid_, needed_m}).cost;
}

}  // namespace faultnav::detail
