#pragma once
// PNG/SVG figures with cairo: line charts and the path over the map (the paper's Figures 8–18).

#include <filesystem>
#include <string>
#include <vector>

#include "faultnav/collision/collision_world.hpp"

namespace faultnav::cli {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
};

//! Writes charts stacked vertically into one figure; the format follows the extension
//! (.png or .svg). Written to a temporary file and renamed.
void write_charts(const std::filesystem::path& path, const std::vector<Chart>& charts, double width_px = 900,
                  double chart_height_px = 260);

//! Grouped bars: one group per category (e.g. fault set), one bar per series (e.g. planner).
//! NaN values draw no bar (and are marked "n/a"); log_y plots log10 of positive values.
struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<Series> series;  //!< y[i] belongs to categories[i]; x unused
  bool log_y = false;
};

//! Bar charts stacked vertically into one PNG or SVG (temporary file, then renamed).
void write_bar_charts(const std::filesystem::path& path, const std::vector<BarChart>& charts, double width_px = 1000,
                      double chart_height_px = 300);

//! Paths (x, y series) over the map: bounds, obstacles, start and goal markers.
void write_map_plot(const std::filesystem::path& path, const std::string& title, const CollisionWorld& world,
                    const std::vector<Series>& paths, const Pose2& start, const Eigen::Vector2d& goal);

//! An occupancy grid (row 0 at the bottom) over the world's bounds, with the world's slices
//! outlined on top.
void write_occupancy_plot(const std::filesystem::path& path, const std::string& title, const CollisionWorld& world,
                          const std::vector<bool>& occupied, int width_cells, int height_cells);

}  // namespace faultnav::cli
