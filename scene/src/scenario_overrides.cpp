// What a caller may put over a scenario's own start, goal, bounds and height band, checked
// before it is used: the text of a file is checked where it is read, these where they are given.

#include <fmt/format.h>

#include <cmath>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/scene/scenario.hpp"

namespace faultnav {

void validate(const ScenarioOverrides& o, std::string_view source) {
  if (o.start) require_finite(*o.start, source, "start");
  if (o.goal && !(std::isfinite(o.goal->x()) && std::isfinite(o.goal->y()))) {
    throw Error(fmt::format("{}: goal must be finite, got ({}, {})", source, o.goal->x(), o.goal->y()));
  }
  if (o.bounds) {
    const Bounds2& b = *o.bounds;
    const bool finite =
        std::isfinite(b.x_min_m) && std::isfinite(b.y_min_m) && std::isfinite(b.x_max_m) && std::isfinite(b.y_max_m);
    if (!finite || !(b.x_max_m > b.x_min_m && b.y_max_m > b.y_min_m)) {
      throw Error(fmt::format("{}: bounds need finite x_min < x_max and y_min < y_max, got ({}, {}, {}, {})", source,
                              b.x_min_m, b.y_min_m, b.x_max_m, b.y_max_m));
    }
  }
  if (o.min_obstacle_height_m) require_non_negative(*o.min_obstacle_height_m, source, "min_obstacle_height");
  if (o.max_obstacle_height_m) require_positive(*o.max_obstacle_height_m, source, "max_obstacle_height");
  for (const auto& dir : o.sdf.model_paths) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
      throw Error(fmt::format("{}: model path '{}' is not a directory", source, dir.string()));
    }
  }
}

}  // namespace faultnav
