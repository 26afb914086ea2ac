#pragma once
//! Point clearance on a grid (a Euclidean distance field): for each cell centre, the distance to
//! the nearest obstacle or the workspace boundary. Built in time linear in the cell count (the
//! obstacles' ground polygons are rasterised, then the exact distance transform of Felzenszwalb
//! and Huttenlocher runs over the cells) and read in O(1), so a planner can search it for
//! corridors and doors before it checks any footprint. The footprint contains the disc of its
//! half width, so a pose keeping `m` from every obstacle needs a centre clearance of at least
//! half width + m: a grid search is a cheap relaxation of the footprint's.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "faultnav/collision/collision_world.hpp"

namespace faultnav {

class ClearanceGrid {
 public:
  //! Cells of `resolution_m` over the world's bounds; throws faultnav::Error unless it is finite
  //! and positive and the grid has at most 2^26 cells.
  ClearanceGrid(const CollisionWorld& world, double resolution_m);
  //! About 100 000 cells over the bounds (milliseconds to build and to search), never finer
  //! than 5 cm: CollisionWorld::clearance_grid() uses it.
  [[nodiscard]] static double default_resolution_m(const Bounds2& bounds);

  [[nodiscard]] double resolution_m() const { return resolution_m_; }
  [[nodiscard]] int columns() const { return columns_; }
  [[nodiscard]] int rows() const { return rows_; }
  //! |clearance_m(cell) − exact clearance of its centre| ≤ this: resolution / √2 (an obstacle
  //! marks every cell it touches, and a cell's centre is that far from its corners).
  [[nodiscard]] double error_bound_m() const { return 0.7071067811865476 * resolution_m_; }
  //! Distance from the centre of cell (column, row) to the nearest obstacle or the boundary
  //! (0 on cells an obstacle touches).
  [[nodiscard]] double clearance_m(int column, int row) const {
    return clearance_m_[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) +
                        static_cast<std::size_t>(column)];
  }
  [[nodiscard]] double clearance_m(std::size_t index) const { return clearance_m_[index]; }
  [[nodiscard]] Eigen::Vector2d centre(int column, int row) const {
    return {bounds_.x_min_m + (column + 0.5) * resolution_m_, bounds_.y_min_m + (row + 0.5) * resolution_m_};
  }
  //! The cell holding a point, clamped to the grid (inline: searches call it per sample).
  [[nodiscard]] std::array<int, 2> cell(const Eigen::Vector2d& point) const {
    return {std::clamp(static_cast<int>(std::floor((point.x() - bounds_.x_min_m) / resolution_m_)), 0, columns_ - 1),
            std::clamp(static_cast<int>(std::floor((point.y() - bounds_.y_min_m) / resolution_m_)), 0, rows_ - 1)};
  }
  [[nodiscard]] std::size_t index(int column, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(column);
  }
  //! A lower bound on the exact clearance of any point in the cell holding `point`, i.e. its
  //! grid value less twice error_bound_m() (the value's error, then the point's offset from the
  //! centre); 0 outside the grid.
  [[nodiscard]] double point_clearance_lower_bound_m(const Eigen::Vector2d& point) const;
  //! A lower bound on CollisionWorld::nearest(pose).distance_m, the world's footprint to every
  //! obstacle and the boundary, in O(1): the footprint is covered by a row of discs along its
  //! longer side, and a point's clearance less a disc's radius bounds the disc's. 0 where the
  //! footprint may touch an obstacle or leave the bounds. It is at most
  //! footprint_bound_slack_m() below the exact value.
  [[nodiscard]] double footprint_clearance_lower_bound_m(const Pose2& pose) const;

  //! How far footprint_clearance_lower_bound_m() may fall below the exact clearance: a disc's
  //! radius less the depth of its centre inside the footprint, plus 4·error_bound_m() (the
  //! value's error, the cell centre's offset, twice). 0.16 m + 4·error for the omniRob.
  [[nodiscard]] double footprint_bound_slack_m() const {
    return disc_radius_m_ - disc_depth_m_ + 4.0 * error_bound_m();
  }

 private:
  void cover_footprint(const Footprint& footprint);
  void mark_obstacle_cells(const CollisionWorld& world);
  void transform_distances();

  Bounds2 bounds_;
  double resolution_m_ = 0.0;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<float> clearance_m_;
  std::vector<Eigen::Vector2d> disc_centres_m_;  //!< body frame: the footprint's covering discs
  double disc_radius_m_ = 0.0;
  double disc_depth_m_ = 0.0;  //!< distance from each disc centre to the footprint's outline
};

}  // namespace faultnav
