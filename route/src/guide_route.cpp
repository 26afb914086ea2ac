#include "guide_route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "grid_search.hpp"

namespace faultnav::detail {

namespace {

// The search behind guide_route: A* over the clearance grid's cells (its policy for
// search_grid), then the cell path simplified to lines.
class GuideSearch {
 public:
  GuideSearch(const CollisionWorld& world, const ClearanceGrid& grid, const DriveKinematics& k, const Pose2& start,
              const Eigen::Vector2d& goal, double arrive_within_m, double margin_m, const GuideParameters& parameters)
      : world_(world),
        grid_(grid),
        k_(k),
        start_(start),
        goal_(goal),
        arrive_within_m_(arrive_within_m),
        margin_m_(margin_m),
        h_(grid.resolution_m()),
        tight_cost_factor_(parameters.tight_cost_factor) {
    const Footprint& footprint = world.footprint();
    needed_m_ = 0.5 * std::min(footprint.length_m, footprint.width_m) + margin_m - 2.0 * grid.error_bound_m();
    turn_room_m_ = footprint.circumradius_m() + margin_m + grid.error_bound_m();
    preferred_m_ = turn_room_m_ + parameters.preferred_extra_room_m;
    // Driving along a line, the footprint sweeps a band this wide either side of it (the half
    // extent across the drive axis); the line's sampled clearance errs by up to the grid's
    // error plus a quarter cell between samples.
    band_error_m_ = grid.error_bound_m() + 0.25 * grid.resolution_m();
    band_m_ = 0.5 * (footprint.length_m * std::abs(k.drive_axis.y()) + footprint.width_m * std::abs(k.drive_axis.x())) +
              margin_m + band_error_m_;
    const auto [goal_column, goal_row] = grid.cell(goal);
    goal_column_ = goal_column;
    goal_row_ = goal_row;
    const auto [start_column, start_row] = grid.cell({start.x_m, start.y_m});
    source_ = grid.index(start_column, start_row);
    target_ = grid.index(goal_column, goal_row);
  }

  // A* from the start's cell to any cell near enough the goal (next to a wall, the goal itself
  // may leave less room than the tolerance allows); the cells in order.
  std::optional<std::vector<std::size_t>> cell_path() const {
    const GridPaths paths = search_grid(grid_, source_, *this);
    if (!paths.reached) return std::nullopt;
    return path_to(paths, source_, *paths.reached);
  }

  // From each kept point, the farthest cell in sight, but where the robot must turn there, the
  // farthest one with room to turn on the spot (a turn at a door's edge would sweep the
  // footprint into it).
  std::vector<Eigen::Vector2d> lines(const std::vector<std::size_t>& path) const {
    std::vector<Eigen::Vector2d> kept{point_of(path, 0)};
    for (std::size_t i = 0; i + 1 < path.size();) {
      std::size_t farthest = i + 1;
      std::size_t turnable = grid_.clearance_m(path[i + 1]) >= turn_room_m_ ? i + 1 : 0;
      double kept_clearance = grid_.clearance_m(path[i + 1]);
      for (std::size_t j = i + 2; j < path.size(); ++j) {
        kept_clearance = std::min(kept_clearance, static_cast<double>(grid_.clearance_m(path[j])));
        const double wanted = std::max(band_m_, std::min(preferred_m_, kept_clearance - h_));
        const double line_m = line_clearance(kept.back(), point_of(path, j));
        // Within the grid's error of the band (a door with centimetres to spare): the
        // footprint itself decides.
        if (line_m < wanted &&
            !(line_m >= band_m_ - 2.0 * band_error_m_ && line_is_clear(kept.back(), point_of(path, j)))) {
          break;
        }
        farthest = j;
        if (grid_.clearance_m(path[j]) >= turn_room_m_) turnable = j;
      }
      const std::size_t next = farthest + 1 == path.size() || turnable == 0 ? farthest : turnable;
      kept.push_back(point_of(path, next));
      i = next;
    }
    return kept;
  }

  // search_grid's policy.
  // Octile distance, admissible (the cost factor is at least 1).
  double heuristic(std::size_t cell) const {
    const double dx = std::abs(column_of(cell) - goal_column_);
    const double dy = std::abs(row_of(cell) - goal_row_);
    return std::max(0.0,
                    h_ * (std::max(dx, dy) + (std::numbers::sqrt2 - 1.0) * std::min(dx, dy) - 1.0) - arrive_within_m_);
  }
  double path_cost(std::size_t cell, float cost, std::size_t next, double step_m) const {
    const double next_factor = factor(next);
    if (next_factor < 0.0) return std::numeric_limits<double>::infinity();
    return cost + step_m * 0.5 * (factor(cell) + next_factor);
  }
  bool done(std::size_t cell) const { return cell == target_ || (centre(cell) - goal_).norm() <= arrive_within_m_; }

 private:
  int column_of(std::size_t cell) const { return static_cast<int>(cell % static_cast<std::size_t>(grid_.columns())); }
  int row_of(std::size_t cell) const { return static_cast<int>(cell / static_cast<std::size_t>(grid_.columns())); }
  Eigen::Vector2d centre(std::size_t cell) const { return grid_.centre(column_of(cell), row_of(cell)); }

  // The cost of a metre in a cell (< 0: closed to the centre). The start and goal poses are
  // valid at this margin (the route planner sees to it), so their cells are open whatever the
  // grid's rounding says.
  double factor(std::size_t cell) const {
    const double c =
        cell == source_ || cell == target_ ? std::max(needed_m_, grid_.clearance_m(cell)) : grid_.clearance_m(cell);
    return c < needed_m_ ? -1.0 : 1.0 + tight_cost_factor_ * std::max(0.0, preferred_m_ - c) / preferred_m_;
  }

  Eigen::Vector2d point_of(const std::vector<std::size_t>& path, std::size_t i) const {
    if (i == 0) return {start_.x_m, start_.y_m};
    if (i + 1 == path.size() && path[i] == target_) return goal_;
    return centre(path[i]);
  }

  // The least clearance along the straight line from a to b, sampled at half a cell.
  double line_clearance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * h_))));
    double least = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= samples; ++s) {
      const auto [c, r] = grid_.cell(a + (b - a) * (static_cast<double>(s) / samples));
      least = std::min(least, grid_.clearance_m(c, r));
    }
    return least;
  }

  // The footprint driven along a line with its drive axis (for a pivot off centre, the
  // centre's line stands in for the pivot's: this is a guide).
  bool line_is_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const double heading = wrap_angle(std::atan2(b.y() - a.y(), b.x() - a.x()) - k_.drive_angle_rad(1.0));
    return check_motion(world_, {a.x(), a.y(), heading}, {b.x(), b.y(), heading}, margin_m_).free;
  }

  const CollisionWorld& world_;
  const ClearanceGrid& grid_;
  const DriveKinematics& k_;
  Pose2 start_;
  Eigen::Vector2d goal_;
  double arrive_within_m_;
  double margin_m_;
  double h_;
  double tight_cost_factor_;
  double needed_m_ = 0.0;
  double turn_room_m_ = 0.0;
  double preferred_m_ = 0.0;
  double band_error_m_ = 0.0;
  double band_m_ = 0.0;
  int goal_column_ = 0;
  int goal_row_ = 0;
  std::size_t source_ = 0;
  std::size_t target_ = 0;
};

}  // namespace

std::vector<Eigen::Vector2d> merge_collinear(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2d> merged{points.front()};
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (merged.size() >= 2 && i + 1 < points.size()) {
      const Eigen::Vector2d u = points[i] - merged.back();
      const Eigen::Vector2d w = points[i + 1] - points[i];
      if (std::abs(u.x() * w.y() - u.y() * w.x()) < 1e-9 * u.norm() * w.norm() && u.dot(w) > 0.0) continue;
    }
    merged.push_back(points[i]);
  }
  return merged;
}

std::optional<std::vector<Pose2>> guide_route(const CollisionWorld& world, const ClearanceGrid& grid,
                                              const DriveKinematics& k, const Pose2& start, const Eigen::Vector2d& goal,
                                              double arrive_within_m, double margin_m,
                                              const GuideParameters& parameters) {
  const GuideSearch search(world, grid, k, start, goal, arrive_within_m, margin_m, parameters);
  const auto path = search.cell_path();
  if (!path) return std::nullopt;
  const std::vector<Eigen::Vector2d> kept = merge_collinear(search.lines(*path));
  std::vector<Pose2> route;
  route.reserve(kept.size());
  route.push_back({kept[0].x(), kept[0].y(), start.theta_rad});
  for (std::size_t i = 1; i < kept.size(); ++i) {
    const Eigen::Vector2d towards =
        i + 1 < kept.size() ? Eigen::Vector2d(kept[i + 1] - kept[i]) : Eigen::Vector2d(kept[i] - kept[i - 1]);
    route.push_back({kept[i].x(), kept[i].y(), std::atan2(towards.y(), towards.x())});
  }
  return route;
}

}  // namespace faultnav::detail
