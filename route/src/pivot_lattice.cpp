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
                                                           const SearchLimit& limit, Stats* stats) const {
  Stats ignored;
  Stats& out = stats != nullptr ? *stats : ignored;
  out = {};
  std::vector<Node> nodes{{world_point(start, motion_.kinematics().pivot_m), start.theta_rad, 0.0,
                           bin_of(start.theta_rad), -1, 0, 0, true}};
  OpenList open;
  BestCosts best_cost;
  PlaceGathers gathers(motion_.world(), reach_m(), kGatherCell_m);
  open.emplace(estimate(nodes[0]), 0);
  // The budget counts expansions of checked nodes; the limit is polled per pop.
  for (long popped = 0; !open.empty() && out.expanded < max_expansions; ++popped) {
    if (popped % 64 == 0 && limit.reached()) return std::nullopt;
    const auto [f, index] = open.top();
    open.pop();
    Node node = nodes[static_cast<std::size_t>(index)];
    // A state is claimed by the cheapest checked node that reaches it: a node costing more is
    // stale. A state is expanded once: with the weighted heuristic a cheaper way found later would
    // make the route only a little shorter, and expanding it again costs a search most of its
    // budget (in the bookstore four in five expansions were of states already expanded).
    const std::uint64_t state = key(node);
    const auto claim = best_cost.find(state);
    if (claim != best_cost.end() && (claim->second.expanded || node.cost > claim->second.cost ||
                                     (!node.checked && node.cost >= claim->second.cost))) {
      continue;
    }
    if (!node.checked) {
      if (!check_popped(node, nodes, best_cost, open, gathers)) continue;
      nodes[static_cast<std::size_t>(index)].checked = true;
    }
    Claim& claimed = best_cost[state];
    if (!claimed.expanded) ++out.states_expanded;
    claimed = {node.cost, true};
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
    ++out.expanded;
  }
  out.exhausted = open.empty();
  return std::nullopt;
}

void PivotLattice::push(Node node, double estimate, std::vector<Node>& nodes, BestCosts& best, OpenList& open,
                        std::uint64_t state) {
  // An unchecked node claims nothing (it may be blocked), so it does not keep out the others;
  // only a cheaper checked claim does.
  const auto it = best.find(state);
  if (it != best.end() && (it->second.expanded || it->second.cost <= node.cost + 1e-12)) return;
  if (node.checked) best[state] = {node.cost, false};
  nodes.push_back(node);
  open.emplace(node.cost + estimate, static_cast<int>(nodes.size()) - 1);
}

// Every turn and one step either way, unchecked: a whole step, which check_popped shortens to a
// quarter step where the whole one comes too close (a start a few centimetres from a wall has
// room for no more).
void PivotLattice::expand(const Node& node, int index, std::vector<Node>& nodes, BestCosts& best,
                          OpenList& open) const {
  const DriveKinematics& k = motion_.kinematics();
  const int bins = parameters_.heading_bins;
  for (const int j : turns_) {
    const int bin = ((node.bin + j) % bins + bins) % bins;
    const double heading = bin * heading_step_rad_;
    const double turn = std::abs(wrap_angle(heading - node.heading_rad));
    if (turn >= 0.5 * std::numbers::pi - 1e-6 && k.reversible) continue;
    for (const double sign : {1.0, -1.0}) {
      if (!k.reversible && sign != k.preferred_sign) continue;
      const double direction = heading + k.drive_angle_rad(sign);
      const auto drive_sign = static_cast<std::int8_t>(sign > 0.0 ? 1 : -1);
      const bool cusp = node.sign != 0 && drive_sign != node.sign;
      const Node next{node.pivot + parameters_.step_m * Eigen::Vector2d(std::cos(direction), std::sin(direction)),
                      heading,
                      node.cost + parameters_.step_m + parameters_.turn_cost * turn_radius_m_ * turn +
                          (cusp ? parameters_.cusp_cost_m : 0.0),
                      bin,
                      index,
                      drive_sign,
                      static_cast<std::int8_t>(j),
                      false};
      const double h = estimate(next);
      if (std::isfinite(h)) push(next, h, nodes, best, open, key(next));
    }
  }
}

bool PivotLattice::check_popped(Node& node, std::vector<Node>& nodes, BestCosts& best, OpenList& open,
                                PlaceGathers& gathers) const {
  Node& parent = nodes[static_cast<std::size_t>(node.parent)];
  const LocalClearance* gathered = gathers.near(parent.pivot);
  PlaceChecks checks = gathered != nullptr ? PlaceChecks(motion_.world(), *gathered)
                                           : PlaceChecks(motion_.world(), parent.pivot, reach_m());
  if (!turn_steps_clear(checks, parent, node.turn_steps)) return false;
  // The route's check (turn_is_clear) cuts a turn into chords: where those are the scan's steps,
  // the scan has checked it; other turns (and the start's, off the steps) are checked as the
  // route will be.
  const int steps = std::abs(node.turn_steps);
  const bool scanned = parent.parent >= 0 && turn_chords(steps * heading_step_rad_) == steps;
  const double turn = std::abs(wrap_angle(node.heading_rad - parent.heading_rad));
  if (turn > 1e-12 && !scanned && !turn_clear(checks, parent.pivot, parent.heading_rad, node.heading_rad)) {
    return false;
  }
  if (drive_clear(checks, parent.pivot, node.pivot, node.heading_rad)) return true;
  const Eigen::Vector2d quarter = parent.pivot + 0.25 * (node.pivot - parent.pivot);
  if (drive_clear(checks, parent.pivot, quarter, node.heading_rad)) {
    Node shorter = node;
    shorter.pivot = quarter;
    shorter.cost -= 0.75 * parameters_.step_m;
    shorter.checked = true;
    const double h = estimate(shorter);
    if (std::isfinite(h)) push(shorter, h, nodes, best, open, key(shorter));
  }
  return false;
}

// Every turn and step from a node keeps the centre within a step and the pivot's offset of it.
double PivotLattice::reach_m() const {
  return motion_.kinematics().pivot_m.norm() + parameters_.step_m;
}

// Step by step, so each arc is checked once for all the turns that pass over it.
bool PivotLattice::turn_steps_clear(PlaceChecks& checks, Node& parent, int steps) const {
  if (steps == 0) return true;
  const int direction = steps > 0 ? 1 : -1;
  const std::size_t side = steps > 0 ? 0 : 1;
  const int widest = turns_.empty() ? 0 : *std::max_element(turns_.begin(), turns_.end());
  if (parent.clear_steps[side] == 0 && !parent.blocked[side] &&
      quickly_clear(pose_with_point_at(parent.pivot, parent.heading_rad, motion_.kinematics().pivot_m),
                    turn_sweep_m((widest + 1) * heading_step_rad_))) {
    parent.clear_steps[side] = static_cast<std::int8_t>(widest);
  }
  while (parent.clear_steps[side] < std::abs(steps) && !parent.blocked[side]) {
    const int m = parent.clear_steps[side] + 1;
    const double from = m == 1 ? parent.heading_rad : (parent.bin + direction * (m - 1)) * heading_step_rad_;
    const double to = (parent.bin + direction * m) * heading_step_rad_;
    if (turn_clear(checks, parent.pivot, from, to)) {
      parent.clear_steps[side] = static_cast<std::int8_t>(m);
    } else {
      parent.blocked[side] = true;
    }
  }
  return parent.clear_steps[side] >= std::abs(steps);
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
