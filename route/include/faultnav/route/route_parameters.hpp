#pragma once
//! The route planner's tuning (plan_drivable_route and the searches behind it), one struct per
//! stage: the margin schedule, the guide route on the clearance grid, the passages probed along
//! it, the pivot tree, and the shuffle search.

#include <string_view>

#include "faultnav/core/parameter_table.hpp"
#include "faultnav/core/span.hpp"

namespace faultnav {

//! The margin schedule: the margin starts at the fault set's clearance and halves (or jumps to
//! what the tightest passage leaves) down to the smallest margin.
struct MarginParameters {
  //! A tracked route's margin halves down to this: a 1.5 m door leaves a diagonally driving
  //! omniRob 8 cm a side. S3/S4 track their offset pivot less tightly (it drifts a little in
  //! every turn), so theirs is larger.
  double smallest_m = 0.03;
  double smallest_offset_pivot_m = 0.05;
  double room_fraction = 0.9;       //!< the margin is at most this × the start's and goal's room
  double last_budget_factor = 4.0;  //!< the budgets at the smallest margin, × the others
};

//! The guide route: cells with less than the turning room plus preferred_extra_room_m cost up
//! to 1 + tight_cost_factor per metre.
struct GuideParameters {
  double preferred_extra_room_m = 0.5;
  double tight_cost_factor = 3.0;
};

//! Passages: the guide route is probed every spacing_m; a spot with less than the margin plus
//! room_m is searched for its best line.
struct PassageParameters {
  double spacing_m = 0.5;
  double room_m = 0.3;
};

//! The pivot tree.
struct TreeParameters {
  //! Its budget per margin tried, in samples: a count, not a time, so that a case plans the
  //! same route on any machine (the time limit is only a guard). On the reference VM a sample
  //! takes 1–20 µs; the largest tree that found a route on the shipped maps needed 110 000
  //! samples above the smallest margin, 335 000 at it.
  long samples = 150000;
  double budget_fraction = 0.9;  //!< of each try's time limit
  //! Hops: this fraction of the map's diagonal, within [min_hop_m, max_hop_m].
  double hop_fraction = 0.1;
  double min_hop_m = 1.0;
  double max_hop_m = 5.0;
  double goal_bias = 0.1;  //!< fraction of samples aimed at the goal
  double seed_bias = 0.3;  //!< fraction drawn from approach lines, escape lines and passages
};

//! The shuffle search (the last resort, where the pivot tree finds nothing at the smallest
//! margin): a hybrid A* over the pivot's cell and heading whose edges turn about the pivot by
//! 0, 1, 2, 4, 8 or 16 heading steps (under a quarter turn) and drive one step either way.
struct ShuffleParameters {
  int heading_bins = 72;     //!< heading steps per full turn (5°)
  double step_m = 0.16;      //!< drive per edge
  double cell_m = 0.12;      //!< pivot positions closer than this count as one state
  double turn_cost = 1.0;    //!< cost per metre the farthest corner sweeps turning
  double cusp_cost_m = 0.5;  //!< cost of reversing the drive
  //! × the centre's grid distance to the goal (≥ 1): greedy, since it is the last resort and
  //! must answer within its time (at 2 the office's S5 doors took the AGV 58 s, at 8 under 1 s)
  double heuristic_weight = 8.0;
  //! A shuffle is tracked less tightly than a straight drive (each of its many turns leaves a
  //! little drift): its margin is at least this where the start and goal leave room for it
  //! (with 3 cm the AGV stopped in the office's doors).
  double smallest_margin_m = 0.05;
  //! Its budget in node expansions (deterministic, as TreeParameters::samples); about 50 000 a
  //! second.
  long expansions = 400000;
  double budget_factor = 4.0;  //!< its time limit, × the time per margin
  //! Where it tries every pose on its lattice, it searches again on one twice as fine (half the
  //! turn, step and cell), this many times, until the request has taken
  //! refinement_time_fraction × its time (a no-route answer stays within the request's time,
  //! with room for a route planned before it in the same run).
  int refinements = 1;
  double refinement_time_fraction = 0.8;
};

struct RouteParameters {
  MarginParameters margins;
  GuideParameters guide;
  PassageParameters passages;
  TreeParameters tree;
  ShuffleParameters shuffle;
};

//! Every field of RouteParameters, once: its path, OMPL name, unit kind, range and doc line.
//! validate(), the robot scaling of its lengths (hybrid_options_for) and the fuzzy planner's
//! OMPL parameters read it.
[[nodiscard]] span<const Parameter<RouteParameters>> route_parameter_table();

//! Throws faultnav::Error naming the field (`route.tree.samples`, ...): each field in its
//! table range, and goal_bias + seed_bias <= 1, min_hop_m <= max_hop_m.
void validate(const RouteParameters& parameters, std::string_view source);

}  // namespace faultnav
