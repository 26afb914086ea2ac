#include "faultnav/route/route_parameters.hpp"

#include <fmt/format.h>

#include <array>
#include <limits>
#include <string>

#include "faultnav/core/error.hpp"

namespace faultnav {

namespace {

using parameter_ranges::at_least_one;
using parameter_ranges::closed_fraction;
using parameter_ranges::non_negative;
using parameter_ranges::positive;
using parameter_ranges::unit_fraction;
constexpr double kMostCount = 2147483647.0;  // an OMPL int parameter's largest value

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(RouteParameters, path)

const std::array<Parameter<RouteParameters>, 26> kTable{{
    {"margins.smallest_m", "route_smallest_margin", UnitKind::length, positive, "0.01:0.01:0.1",
     "a tracked route's margin halves down to this", FAULTNAV_FIELD(margins.smallest_m)},
    {"margins.smallest_offset_pivot_m", "route_smallest_margin_offset_pivot", UnitKind::length, positive,
     "0.01:0.01:0.1", "the same for an offset pivot (S3/S4)", FAULTNAV_FIELD(margins.smallest_offset_pivot_m)},
    {"margins.room_fraction", "route_room_fraction", UnitKind::fraction, unit_fraction, "0.5:0.1:1.0",
     "the margin is at most this x the start's and goal's room", FAULTNAV_FIELD(margins.room_fraction)},
    {"margins.last_budget_factor", "route_last_budget_factor", UnitKind::factor, positive, "1:1:8",
     "the budgets at the smallest margin, x the others", FAULTNAV_FIELD(margins.last_budget_factor)},
    {"guide.preferred_extra_room_m", "route_preferred_extra_room", UnitKind::length, non_negative, "0.0:0.25:2.0",
     "guide cells with less than the turning room plus this cost more", FAULTNAV_FIELD(guide.preferred_extra_room_m)},
    {"guide.tight_cost_factor", "route_tight_cost_factor", UnitKind::factor, non_negative, "0:1:10",
     "a tight guide cell costs up to 1 + this per metre", FAULTNAV_FIELD(guide.tight_cost_factor)},
    {"passages.spacing_m", "route_passage_spacing", UnitKind::length, positive, "0.25:0.25:2.0",
     "the guide route is probed for passages this far apart", FAULTNAV_FIELD(passages.spacing_m)},
    {"passages.room_m", "route_passage_room", UnitKind::length, non_negative, "0.0:0.1:1.0",
     "a probe with less than the margin plus this is a passage", FAULTNAV_FIELD(passages.room_m)},
    {"tree.samples",
     "route_tree_samples",
     UnitKind::count,
     {1.0, kMostCount},
     "",
     "the pivot tree's samples per margin",
     FAULTNAV_FIELD(tree.samples)},
    {"tree.budget_fraction", "route_tree_budget_fraction", UnitKind::fraction, unit_fraction, "0.5:0.1:1.0",
     "of each try's time limit, for the pivot tree", FAULTNAV_FIELD(tree.budget_fraction)},
    {"tree.hop_fraction", "route_tree_hop_fraction", UnitKind::factor, positive, "0.05:0.05:0.3",
     "tree hops: this x the map's diagonal, within the hop bounds", FAULTNAV_FIELD(tree.hop_fraction)},
    {"tree.min_hop_m", "route_tree_min_hop", UnitKind::length, positive, "0.5:0.5:3", "the shortest tree hop",
     FAULTNAV_FIELD(tree.min_hop_m)},
    {"tree.max_hop_m", "route_tree_max_hop", UnitKind::length, positive, "2:1:10", "the longest tree hop",
     FAULTNAV_FIELD(tree.max_hop_m)},
    {"tree.goal_bias", "route_goal_bias", UnitKind::fraction, closed_fraction, "0.0:0.05:0.5",
     "fraction of tree samples aimed at the goal", FAULTNAV_FIELD(tree.goal_bias)},
    {"tree.seed_bias", "route_seed_bias", UnitKind::fraction, closed_fraction, "0.0:0.1:0.8",
     "fraction of tree samples on approach lines, escape lines and passages", FAULTNAV_FIELD(tree.seed_bias)},
    {"shuffle.heading_bins",
     "route_lattice_heading_bins",
     UnitKind::count,
     {8.0, 65536.0},
     "",
     "the shuffle search's heading steps per turn",
     FAULTNAV_FIELD(shuffle.heading_bins)},
    {"shuffle.step_m", "route_lattice_step", UnitKind::length, positive, "0.05:0.05:0.5",
     "the shuffle search's drive per edge", FAULTNAV_FIELD(shuffle.step_m)},
    {"shuffle.cell_m", "route_lattice_cell", UnitKind::length, positive, "0.05:0.05:0.5",
     "pivot positions closer than this are one shuffle state", FAULTNAV_FIELD(shuffle.cell_m)},
    {"shuffle.turn_cost", "route_lattice_turn_cost", UnitKind::factor, non_negative, "0:0.5:4",
     "cost per metre the farthest corner sweeps turning", FAULTNAV_FIELD(shuffle.turn_cost)},
    {"shuffle.cusp_cost_m", "route_lattice_cusp_cost", UnitKind::length, non_negative, "0:0.5:4",
     "cost of reversing the drive", FAULTNAV_FIELD(shuffle.cusp_cost_m)},
    {"shuffle.heuristic_weight", "route_lattice_heuristic_weight", UnitKind::factor, at_least_one, "1:1:10",
     "x the centre's grid distance to the goal", FAULTNAV_FIELD(shuffle.heuristic_weight)},
    {"shuffle.smallest_margin_m", "route_lattice_smallest_margin", UnitKind::length, positive, "0.01:0.01:0.1",
     "a shuffle keeps at least this where the start and goal leave room", FAULTNAV_FIELD(shuffle.smallest_margin_m)},
    {"shuffle.expansions",
     "route_lattice_expansions",
     UnitKind::count,
     {1.0, kMostCount},
     "",
     "the shuffle search's node expansions",
     FAULTNAV_FIELD(shuffle.expansions)},
    {"shuffle.budget_factor", "route_lattice_budget_factor", UnitKind::factor, positive, "1:1:8",
     "the shuffle search's time limit, x the time per margin", FAULTNAV_FIELD(shuffle.budget_factor)},
    {"shuffle.refinements",
     "route_lattice_refinements",
     UnitKind::count,
     {0.0, 8.0},
     "",
     "where the shuffle search tries every pose, it searches again this many times, each lattice twice as fine",
     FAULTNAV_FIELD(shuffle.refinements)},
    {"shuffle.refinement_time_fraction", "route_lattice_refinement_time", UnitKind::fraction, unit_fraction,
     "0.2:0.2:1.0", "the finer lattices search until the request has taken this x its time",
     FAULTNAV_FIELD(shuffle.refinement_time_fraction)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<RouteParameters>> route_parameter_table() {
  return kTable;
}

void validate(const RouteParameters& p, std::string_view source) {
  for (const Parameter<RouteParameters>& e : kTable) {
    check_parameter(e.kind, e.range, e.get(p), source, "route." + std::string(e.name));
  }
  // Relations between fields, which the table's ranges cannot say.
  if (p.tree.goal_bias + p.tree.seed_bias > 1.0 || p.tree.min_hop_m > p.tree.max_hop_m) {
    throw Error(fmt::format("{}: route.tree: need goal_bias + seed_bias <= 1 and min_hop_m <= max_hop_m", source));
  }
}

}  // namespace faultnav
