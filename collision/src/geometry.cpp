#include "faultnav/collision/geometry.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "faultnav/core/error.hpp"

namespace faultnav {

void validate(const HeightBand& band, std::string_view source) {
  const double lo = band.min_obstacle_height_m;
  const double hi = band.max_obstacle_height_m;
  if (!std::isfinite(lo) || lo < 0.0) {
    throw Error(fmt::format("{}: field 'min_obstacle_height_m' must be a finite number >= 0, got {}", source, lo));
  }
  if (!std::isfinite(hi) || hi <= lo) {
    throw Error(
        fmt::format("{}: field 'max_obstacle_height_m' must be finite and above min_obstacle_height_m ({}), got {}",
                    source, lo, hi));
  }
}

std::array<Eigen::Vector2d, 4> corners(const BoxObstacle& box) {
  const double c = std::cos(box.yaw_rad);
  const double s = std::sin(box.yaw_rad);
  const double hl = 0.5 * box.length_m;
  const double hw = 0.5 * box.width_m;
  std::array<Eigen::Vector2d, 4> out;
  const std::array<std::pair<double, double>, 4> local{{{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}}};
  for (int i = 0; i < 4; ++i) {
    const auto [lx, ly] = local[i];
    out[i] = Eigen::Vector2d(box.center_x_m + c * lx - s * ly, box.center_y_m + s * lx + c * ly);
  }
  return out;
}

Bounds2 planar_extent(const Obstacle& obstacle) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Bounds2 e{inf, inf, -inf, -inf};
  const auto grow = [&e](double x, double y) {
    e.x_min_m = std::min(e.x_min_m, x);
    e.y_min_m = std::min(e.y_min_m, y);
    e.x_max_m = std::max(e.x_max_m, x);
    e.y_max_m = std::max(e.y_max_m, y);
  };
  if (const auto* box = std::get_if<BoxObstacle>(&obstacle.shape)) {
    for (const auto& p : corners(*box)) grow(p.x(), p.y());
  } else {
    for (const auto& v : std::get<TriangleMesh>(obstacle.shape).vertices) grow(v.x(), v.y());
  }
  return e;
}

}  // namespace faultnav
