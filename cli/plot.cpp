#include "plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "faultnav/core/error.hpp"

namespace faultnav::cli {
namespace {

constexpr std::array<std::array<double, 3>, 12> kPalette{{{0.12, 0.47, 0.71},
                                                          {0.84, 0.15, 0.16},
                                                          {0.17, 0.63, 0.17},
                                                          {1.00, 0.50, 0.05},
                                                          {0.58, 0.40, 0.74},
                                                          {0.55, 0.34, 0.29},
                                                          {0.89, 0.47, 0.76},
                                                          {0.50, 0.50, 0.50},
                                                          {0.74, 0.74, 0.13},
                                                          {0.09, 0.75, 0.81},
                                                          {0.00, 0.00, 0.00},
                                                          {0.60, 0.80, 0.20}}};

// Renders with `draw` into a PNG or SVG surface at a temporary path, then renames.
void render(const std::filesystem::path& path, double width, double height, const std::function<void(cairo_t*)>& draw) {
  const std::string ext = path.extension().string();
  if (ext != ".png" && ext != ".svg") throw Error(fmt::format("{}: plots are written as .png or .svg", path.string()));
  const std::string temporary = path.string() + fmt::format(".tmp{}", ::getpid()) + ext;
  cairo_surface_t* surface = ext == ".svg" ? cairo_svg_surface_create(temporary.c_str(), width, height)
                                           : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width),
                                                                        static_cast<int>(height));
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr);
  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (ext == ".png") status = cairo_surface_write_to_png(surface, temporary.c_str());
  cairo_surface_finish(surface);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  std::error_code ec;
  if (status != CAIRO_STATUS_SUCCESS) {
    std::filesystem::remove(temporary, ec);
    throw Error(fmt::format("{}: cannot write plot: {}", path.string(), cairo_status_to_string(status)));
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) throw Error(fmt::format("{}: cannot rename plot into place: {}", path.string(), ec.message()));
}

struct Frame {
  double left, top, width, height;  // pixel box of the plot area
  double x0, x1, y0, y1;            // data range
  [[nodiscard]] double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  [[nodiscard]] double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

double nice_step(double span) {
  const double raw = span / 6.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * magnitude) return m * magnitude;
  }
  return 10.0 * magnitude;
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double align_x = 0.0,
          bool vertical = false) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_save(cr);
  cairo_move_to(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_rel_move_to(cr, -align_x * e.width, 0);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

void axes(cairo_t* cr, const Frame& f, const std::string& title, const std::string& xl, const std::string& yl,
          bool x_ticks = true) {
  cairo_set_source_rgb(cr, 0.92, 0.92, 0.92);
  cairo_set_line_width(cr, 1.0);
  const double xs = nice_step(f.x1 - f.x0);
  const double ys = nice_step(f.y1 - f.y0);
  for (double x = std::ceil(f.x0 / xs) * xs; x_ticks && x <= f.x1 + 1e-9; x += xs) {
    cairo_move_to(cr, f.px(x), f.top);
    cairo_line_to(cr, f.px(x), f.top + f.height);
  }
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9; y += ys) {
    cairo_move_to(cr, f.left, f.py(y));
    cairo_line_to(cr, f.left + f.width, f.py(y));
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_stroke(cr);
  for (double x = std::ceil(f.x0 / xs) * xs; x_ticks && x <= f.x1 + 1e-9; x += xs)
    text(cr, f.px(x), f.top + f.height + 14, fmt::format("{:g}", x), 10, 0.5);
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9; y += ys)
    text(cr, f.left - 6, f.py(y) + 3, fmt::format("{:g}", y), 10, 1.0);
  text(cr, f.left + f.width / 2, f.top - 8, title, 13, 0.5);
  text(cr, f.left + f.width / 2, f.top + f.height + 30, xl, 11, 0.5);
  text(cr, f.left - 42, f.top + f.height / 2, yl, 11, 0.5, true);
}

void polyline(cairo_t* cr, const Frame& f, const Series& s, std::size_t color, double width) {
  const auto& c = kPalette[color % kPalette.size()];
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_set_line_width(cr, width);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (i == 0) {
      cairo_move_to(cr, f.px(s.x[i]), f.py(s.y[i]));
    } else {
      cairo_line_to(cr, f.px(s.x[i]), f.py(s.y[i]));
    }
  }
  cairo_stroke(cr);
}

void legend(cairo_t* cr, const Frame& f, const std::vector<Series>& series, bool at_left) {
  const double x = at_left ? f.left + 12 : f.left + f.width - 150;
  double y = f.top + 14;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (series[i].label.empty()) continue;
    const auto& c = kPalette[i % kPalette.size()];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x, y - 8, 12, 8);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x + 17, y, series[i].label, 10);
    y += 14;
  }
}

}  // namespace

void write_charts(const std::filesystem::path& path, const std::vector<Chart>& charts, double width_px,
                  double chart_height_px) {
  const double height = chart_height_px * static_cast<double>(charts.size());
  render(path, width_px, height, [&](cairo_t* cr) {
    for (std::size_t k = 0; k < charts.size(); ++k) {
      const Chart& chart = charts[k];
      double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
      for (const auto& s : chart.series) {
        for (const double v : s.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
        for (const double v : s.y) y0 = std::min(y0, v), y1 = std::max(y1, v);
      }
      if (!std::isfinite(x0) || !std::isfinite(x1)) x0 = 0, x1 = 1;
      if (!std::isfinite(y0) || !std::isfinite(y1)) y0 = 0, y1 = 1;
      if (!(x1 > x0)) x0 -= 1, x1 += 1;
      // A flat series (or one flat up to rounding, 59.999… and 60) gets a readable range.
      if (y1 - y0 < 1e-6 * std::max({1.0, std::abs(y0), std::abs(y1)})) {
        const double centre = 0.5 * (y0 + y1);
        const double half = std::max(1.0, 0.1 * std::abs(centre));
        y0 = centre - half;
        y1 = centre + half;
      }
      const double pad = 0.05 * (y1 - y0);
      const Frame f{70, k * chart_height_px + 30, width_px - 100, chart_height_px - 75, x0, x1, y0 - pad, y1 + pad};
      axes(cr, f, chart.title, chart.x_label, chart.y_label);
      for (std::size_t i = 0; i < chart.series.size(); ++i) polyline(cr, f, chart.series[i], i, 1.4);
      legend(cr, f, chart.series, false);
    }
  });
}

void write_bar_charts(const std::filesystem::path& path, const std::vector<BarChart>& charts, double width_px,
                      double chart_height_px) {
  const double height = chart_height_px * static_cast<double>(charts.size());
  render(path, width_px, height, [&](cairo_t* cr) {
    for (std::size_t k = 0; k < charts.size(); ++k) {
      const BarChart& chart = charts[k];
      const auto value = [&](double v) { return chart.log_y ? (v > 0 ? std::log10(v) : std::nan("")) : v; };
      double y0 = chart.log_y ? std::numeric_limits<double>::infinity() : 0.0;
      double y1 = -std::numeric_limits<double>::infinity();
      for (const auto& s : chart.series) {
        for (const double v : s.y) {
          if (std::isfinite(value(v))) y0 = std::min(y0, value(v)), y1 = std::max(y1, value(v));
        }
      }
      if (!std::isfinite(y0) || !std::isfinite(y1)) y0 = 0, y1 = 1;
      if (chart.log_y) y0 = std::floor(y0), y1 = std::ceil(y1);
      if (!(y1 > y0)) y1 = y0 + 1;
      const std::size_t groups = std::max<std::size_t>(1, chart.categories.size());
      const Frame f{
          70, k * chart_height_px + 30, width_px - 250, chart_height_px - 80, 0.0, static_cast<double>(groups),
          y0, y1 + 0.05 * (y1 - y0)};
      // Axes without x ticks: the categories label the groups.
      axes(cr, f, chart.title, "", chart.log_y ? "log10 " + chart.y_label : chart.y_label, false);
      const double group_px = f.width / static_cast<double>(groups);
      const double bar_px = 0.8 * group_px / static_cast<double>(std::max<std::size_t>(1, chart.series.size()));
      for (std::size_t g = 0; g < chart.categories.size(); ++g) {
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        // Two staggered rows, so long labels of neighbouring groups do not overlap.
        text(cr, f.left + (g + 0.5) * group_px, f.top + f.height + (g % 2 == 0 ? 14 : 27), chart.categories[g], 10,
             0.5);
        for (std::size_t i = 0; i < chart.series.size(); ++i) {
          const double x = f.left + g * group_px + 0.1 * group_px + i * bar_px;
          const double v = g < chart.series[i].y.size() ? value(chart.series[i].y[g]) : std::nan("");
          if (!std::isfinite(v)) {
            cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
            text(cr, x + bar_px / 2, f.top + f.height - 3, "x", 8, 0.5);
            continue;
          }
          const auto& c = kPalette[i % kPalette.size()];
          cairo_set_source_rgb(cr, c[0], c[1], c[2]);
          const double base = f.py(std::max(f.y0, chart.log_y ? f.y0 : 0.0));
          cairo_rectangle(cr, x, f.py(v), 0.9 * bar_px, base - f.py(v));
          cairo_fill(cr);
        }
      }
      Frame legend_frame = f;
      legend_frame.width += 150 + 20;
      legend(cr, legend_frame, chart.series, false);
    }
  });
}

namespace {
// The world's slices through the height band, each piece on its own (a vertical sheet is a
// segment and shows as a line), filled or outlined, in the current colour.
void draw_slices(cairo_t* cr, const Frame& f, const CollisionWorld& world, bool fill) {
  for (const auto& piece : world.ground_polygons()) {
    cairo_move_to(cr, f.px(piece[0].x()), f.py(piece[0].y()));
    for (std::size_t i = 1; i < piece.size(); ++i) cairo_line_to(cr, f.px(piece[i].x()), f.py(piece[i].y()));
    cairo_close_path(cr);
    if (fill) cairo_fill_preserve(cr);
    cairo_stroke(cr);
  }
}
}  // namespace

void write_map_plot(const std::filesystem::path& path, const std::string& title, const CollisionWorld& world,
                    const std::vector<Series>& paths, const Pose2& start, const Eigen::Vector2d& goal) {
  const Bounds2& b = world.bounds();
  const double side = 720;
  const double aspect = b.height_m() / b.width_m();
  const double width = side + 110;
  const double height = side * aspect + 90;
  render(path, width, height, [&](cairo_t* cr) {
    const Frame f{70, 40, side, side * aspect, b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m};
    axes(cr, f, title, "x [m]", "y [m]");
    // Obstacles as the robot meets them: their slices through the height band, each piece filled
    // on its own (a vertical sheet is a segment and shows as a line).
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
    cairo_set_line_width(cr, 0.8);
    draw_slices(cr, f, world, true);
    for (std::size_t i = 0; i < paths.size(); ++i) polyline(cr, f, paths[i], i, 1.8);
    // Start (with its footprint) and goal.
    cairo_set_source_rgb(cr, 0.1, 0.6, 0.1);
    const auto fp = world.footprint_corners(start);
    cairo_move_to(cr, f.px(fp[0].x()), f.py(fp[0].y()));
    for (int i = 1; i < 4; ++i) cairo_line_to(cr, f.px(fp[i].x()), f.py(fp[i].y()));
    cairo_close_path(cr);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    cairo_arc(cr, f.px(goal.x()), f.py(goal.y()), 6, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, f.px(start.x_m) + 8, f.py(start.y_m) + 14, "start", 11);
    text(cr, f.px(goal.x()) + 8, f.py(goal.y()) - 8, "goal", 11);
    legend(cr, f, paths, true);
  });
}

void write_occupancy_plot(const std::filesystem::path& path, const std::string& title, const CollisionWorld& world,
                          const std::vector<bool>& occupied, int width_cells, int height_cells) {
  const Bounds2& b = world.bounds();
  const double side = 720;
  const double aspect = b.height_m() / b.width_m();
  render(path, side + 110, side * aspect + 90, [&](cairo_t* cr) {
    const Frame f{70, 40, side, side * aspect, b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m};
    axes(cr, f, title, "x [m]", "y [m]");
    const double cell_w = b.width_m() / width_cells;
    const double cell_h = b.height_m() / height_cells;
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.6);
    for (int r = 0; r < height_cells; ++r) {
      for (int c = 0; c < width_cells; ++c) {
        if (!occupied[static_cast<std::size_t>(r) * width_cells + c]) continue;
        const double x = b.x_min_m + c * cell_w;
        const double y = b.y_min_m + r * cell_h;
        cairo_rectangle(cr, f.px(x), f.py(y + cell_h), f.px(x + cell_w) - f.px(x), f.py(y) - f.py(y + cell_h));
      }
    }
    cairo_fill(cr);
    // The exact slices over the cells: every piece must lie inside occupied cells.
    cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
    cairo_set_line_width(cr, 1.0);
    draw_slices(cr, f, world, false);
  });
}

}  // namespace faultnav::cli
