#include "faultnav/route/route_parameters.hpp"

#include <fmt/format.h>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"

namespace faultnav {

namespace {

void validate_margins(const MarginParameters& p, std::string_view source) {
  require_positive(p.smallest_m, source, "route.margins.smallest_m");
  require_positive(p.smallest_offset_pivot_m, source, "route.margins.smallest_offset_pivot_m");
  require_positive(p.room_fraction, source, "route.margins.room_fraction");
  require_positive(p.last_budget_factor, source, "route.margins.last_budget_factor");
  if (p.room_fraction > 1.0) throw Error(fmt::format("{}: field 'route.margins.room_fraction' must be <= 1", source));
}

void validate_tree(const TreeParameters& p, std::string_view source) {
  if (p.samples < 1) throw Error(fmt::format("{}: field 'route.tree.samples' must be >= 1", source));
  require_positive(p.budget_fraction, source, "route.tree.budget_fraction");
  require_positive(p.hop_fraction, source, "route.tree.hop_fraction");
  require_positive(p.min_hop_m, source, "route.tree.min_hop_m");
  require_positive(p.max_hop_m, source, "route.tree.max_hop_m");
  require_non_negative(p.goal_bias, source, "route.tree.goal_bias");
  require_non_negative(p.seed_bias, source, "route.tree.seed_bias");
  if (p.budget_fraction > 1.0 || p.goal_bias + p.seed_bias > 1.0 || p.min_hop_m > p.max_hop_m) {
    throw Error(fmt::format(
        "{}: route.tree: need budget_fraction <= 1, goal_bias + seed_bias <= 1 and min_hop_m <= max_hop_m", source));
  }
}

void validate_shuffle(const ShuffleParameters& p, std::string_view source) {
  if (p.expansions < 1) throw Error(fmt::format("{}: field 'route.shuffle.expansions' must be >= 1", source));
  require_positive(p.step_m, source, "route.shuffle.step_m");
  require_positive(p.cell_m, source, "route.shuffle.cell_m");
  require_non_negative(p.turn_cost, source, "route.shuffle.turn_cost");
  require_non_negative(p.cusp_cost_m, source, "route.shuffle.cusp_cost_m");
  require_positive(p.budget_factor, source, "route.shuffle.budget_factor");
  require_positive(p.smallest_margin_m, source, "route.shuffle.smallest_margin_m");
  if (p.heading_bins < 8 || p.heading_bins > 65536) {
    throw Error(fmt::format("{}: field 'route.shuffle.heading_bins' must be in 8..65536", source));
  }
  if (!(p.heuristic_weight >= 1.0)) {
    throw Error(fmt::format("{}: field 'route.shuffle.heuristic_weight' must be >= 1", source));
  }
}

}  // namespace

void validate(const RouteParameters& p, std::string_view source) {
  validate_margins(p.margins, source);
  require_non_negative(p.guide.preferred_extra_room_m, source, "route.guide.preferred_extra_room_m");
  require_non_negative(p.guide.tight_cost_factor, source, "route.guide.tight_cost_factor");
  require_positive(p.passages.spacing_m, source, "route.passages.spacing_m");
  require_non_negative(p.passages.room_m, source, "route.passages.room_m");
  validate_tree(p.tree, source);
  validate_shuffle(p.shuffle, source);
}

}  // namespace faultnav
