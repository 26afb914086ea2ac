#include "faultnav/route/route_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "back_off.hpp"
#include "guide_route.hpp"
#include "passages.hpp"
#include "pivot_lattice.hpp"
#include "pivot_tree.hpp"
#include "route_smoothing.hpp"

namespace faultnav {

namespace {

using detail::PivotMotion;

long scaled(double factor, long count) {
  return static_cast<long>(std::ceil(factor * static_cast<double>(count)));
}

// The any-heading route itself, driven vertex to vertex by a robot that turns on the spot
// (pivot at the centre): often drivable as it is, and then no tree is needed.
std::optional<std::vector<Pose2>> drive_as_is(const CollisionWorld& world, const DriveKinematics& k, const Pose2& start,
                                              const std::vector<Pose2>& free_route, double margin_m) {
  if (k.pivot_m.norm() > 0.0 || free_route.size() < 2) return std::nullopt;
  std::vector<Pose2> route{start};
  for (std::size_t i = 1; i < free_route.size(); ++i) {
    const Eigen::Vector2d from(route.back().x_m, route.back().y_m);
    const Eigen::Vector2d to(free_route[i].x_m, free_route[i].y_m);
    if ((to - from).norm() < 1e-6) continue;
    const auto heading = detail::drive_is_clear(world, k, from, route.back().theta_rad, to, margin_m);
    if (!heading) return std::nullopt;
    route.push_back({to.x(), to.y(), *heading});
  }
  return route;
}

// Open ground: straight to the goal, or to the near edge of its tolerance.
std::optional<std::vector<Pose2>> drive_straight(const CollisionWorld& world, const DriveKinematics& k,
                                                 const RouteRequest& request, double margin_m) {
  const Eigen::Vector2d start_xy(request.start.x_m, request.start.y_m);
  const Eigen::Vector2d& goal = request.goal;
  if ((goal - start_xy).norm() <= request.tolerance_m) return std::nullopt;
  for (const Eigen::Vector2d& end :
       {goal, Eigen::Vector2d(goal + (start_xy - goal).normalized() * 0.5 * request.tolerance_m)}) {
    if (auto route = drive_as_is(world, k, request.start, {request.start, {end.x(), end.y(), 0.0}}, margin_m)) {
      return route;
    }
  }
  return std::nullopt;
}

// The pivot tree at one margin, its path shortcut.
std::optional<std::vector<Pose2>> plan_with_tree(const PivotMotion& motion, const RouteRequest& request,
                                                 const std::vector<Eigen::Vector2d>& seeds, double budget_factor,
                                                 const RouteParameters& parameters, bool& timed_out) {
  detail::PivotTree tree(motion, parameters.tree, request.seed);
  const auto limit = detail::SearchLimit::after(parameters.tree.budget_fraction * budget_factor * request.time_s,
                                                request.stop_requested);
  const auto path = tree.grow(request.start, seeds, scaled(budget_factor, parameters.tree.samples), limit);
  timed_out = timed_out || limit.was_reached;
  if (!path) return std::nullopt;
  return detail::shortcut(motion, *path);
}

// The shuffle search at one margin within `time_s`, its path straightened and shortcut.
std::optional<std::vector<Pose2>> plan_shuffle(const PivotMotion& motion, const RouteRequest& request,
                                               const ShuffleParameters& parameters, double time_s, bool& timed_out,
                                               bool& exhausted) {
  const auto limit = detail::SearchLimit::after(time_s, request.stop_requested);  // building the lattice counts
  const detail::PivotLattice lattice(motion, parameters);
  detail::PivotLattice::Stats stats;
  const auto path = lattice.search(request.start, parameters.expansions, limit, &stats);
  exhausted = stats.exhausted;
  timed_out = timed_out || limit.was_reached;
  if (!path) return std::nullopt;
  // 40 steps (6.4 m at the default step): enough to straighten a corridor's zig-zag, and
  // cheap (tens of milliseconds).
  constexpr std::size_t kStraightenWindow = 40;
  const auto straight = detail::straighten(motion, *path, kStraightenWindow);
  return detail::shortcut(motion, straight ? *straight : *path);
}

// The guide route at `margin` where none is known yet (one found at a larger margin keeps any
// smaller one too, so it is planned once), and the passage finder along it.
void find_guide(const CollisionWorld& world, const DriveKinematics& k, const RouteRequest& request, double margin_m,
                const RouteParameters& parameters, std::optional<std::vector<Pose2>>& guide,
                std::optional<detail::PassageFinder>& passage_finder) {
  if (guide) return;
  guide = detail::guide_route(world, world.clearance_grid(), k, request.start, request.goal, 0.5 * request.tolerance_m,
                              margin_m, parameters.guide);
  if (guide) passage_finder.emplace(world, k, *guide, parameters.passages);
}

// The shuffle search at the last margin: at least its own smallest margin, where the start and
// goal leave room for that. Where it tried every pose on its lattice, it searches again on one
// twice as fine (half the turn, the step and the cell; shuffle.refinements times) until the
// request has taken shuffle.refinement_time_fraction of its time since `began`: a passage a
// coarse lattice cannot thread may take a finer one. `report` gets the finest lattice that ran
// out of poses and how the next one stopped.
std::optional<std::vector<Pose2>> last_shuffle(const CollisionWorld& world, const DriveKinematics& k,
                                               const RouteRequest& request, const RouteParameters& parameters,
                                               double margin_m, double room_m,
                                               std::chrono::steady_clock::time_point began, bool& timed_out,
                                               RouteReport& report) {
  const double shuffle_margin_m =
      std::max(margin_m, std::min(parameters.shuffle.smallest_margin_m, parameters.margins.room_fraction * room_m));
  const PivotMotion motion(world, k, request.goal, request.tolerance_m, shuffle_margin_m);
  ShuffleParameters lattice = parameters.shuffle;
  double time_s = lattice.budget_factor * request.time_s;
  for (int refinement = 0;; ++refinement) {
    bool exhausted = false;
    bool lattice_timed_out = false;
    auto route = plan_shuffle(motion, request, lattice, time_s, lattice_timed_out, exhausted);
    if (route) return route;
    const bool tried_every_pose = exhausted && !lattice_timed_out;
    if (refinement == 0) timed_out = timed_out || lattice_timed_out;
    if (tried_every_pose) {
      report.shuffle_exhausted = true;
      report.shuffle_turn_deg = 360.0 / lattice.heading_bins;
      report.shuffle_step_m = lattice.step_m;
      report.finer_shuffle_turn_deg = 0.0;
    } else if (refinement > 0) {
      report.finer_shuffle_timed_out = lattice_timed_out;
    }
    if (!tried_every_pose || refinement == parameters.shuffle.refinements) return std::nullopt;
    lattice.heading_bins *= 2;
    lattice.step_m *= 0.5;
    lattice.cell_m *= 0.5;
    report.finer_shuffle_turn_deg = 360.0 / lattice.heading_bins;
    report.finer_shuffle_step_m = lattice.step_m;
    time_s = parameters.shuffle.refinement_time_fraction * request.time_s -
             std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    if (time_s <= 0.0) {
      report.finer_shuffle_timed_out = true;
      return std::nullopt;
    }
  }
}

// Fills `report` for a request that found no route: the narrowest spot of the guide route at
// the smallest margin, or, where there was none, of the one at no margin.
void explain(const CollisionWorld& world, const DriveKinematics& k, const RouteRequest& request,
             const RouteParameters& parameters, std::optional<std::vector<Pose2>> guide, double smallest_margin_m,
             RouteReport& report) {
  report.guide_found = guide.has_value();
  report.needed_clearance_m = smallest_margin_m;
  const Footprint& footprint = world.footprint();
  report.swept_width_m =
      footprint.length_m * std::abs(k.drive_axis.y()) + footprint.width_m * std::abs(k.drive_axis.x());
  if (!guide) {
    guide = detail::guide_route(world, world.clearance_grid(), k, request.start, request.goal,
                                0.5 * request.tolerance_m, 0.0, parameters.guide);
  }
  report.centre_gets_through = guide.has_value();
  if (!guide) return;
  // Where the centre's way is closest to a wall: sampled along the guide every half cell.
  const ClearanceGrid& grid = world.clearance_grid();
  report.centre_room_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < guide->size(); ++i) {
    const Eigen::Vector2d a((*guide)[i - 1].x_m, (*guide)[i - 1].y_m);
    const Eigen::Vector2d b((*guide)[i].x_m, (*guide)[i].y_m);
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * grid.resolution_m()))));
    for (int s = 0; s <= samples; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / samples);
      const auto [column, row] = grid.cell(p);
      if (grid.clearance_m(column, row) < report.centre_room_m) {
        report.centre_room_m = grid.clearance_m(column, row);
        report.narrowest_point = p;
      }
    }
  }
  report.narrowest_clearance_m = detail::best_line_clearance(world, k, report.narrowest_point);
}

}  // namespace

namespace {

// From a start too close to the walls for the smallest margin: a move away from them (which
// never comes closer), then the route from there. Nothing where the start has the room or no
// such move exists; the result of the planning from there otherwise, found or not.
std::optional<std::optional<std::vector<Pose2>>> plan_after_back_off(const CollisionWorld& world,
                                                                     const DriveKinematics& k,
                                                                     const RouteRequest& request,
                                                                     const RouteParameters& parameters,
                                                                     double smallest_margin_m, RouteReport* report) {
  const double room_m = smallest_margin_m / parameters.margins.room_fraction;
  if (world.clearance(request.start) >= room_m) return std::nullopt;
  const double reach_m = detail::turn_radius_m(world.footprint(), k.pivot_m);
  const auto off = detail::back_off(world, k, request.start, room_m, reach_m);
  if (!off) return std::nullopt;
  RouteRequest from_off = request;
  from_off.start = *off;
  auto route = plan_drivable_route(world, k, from_off, parameters, report);
  if (route) route->insert(route->begin(), request.start);
  return route;
}

}  // namespace

std::string RouteReport::explanation() const {
  if (!centre_gets_through) {
    return "the goal is walled off for this footprint: even its narrow side finds no way through";
  }
  std::string searched;
  if (shuffle_exhausted) {
    searched = fmt::format(
        "; the shuffle search tried every pose it reaches from here by turns of {:g}° and drives of {:g} m, and none "
        "gets through",
        shuffle_turn_deg, shuffle_step_m);
    if (finer_shuffle_turn_deg > 0.0) {
      searched +=
          fmt::format("; by turns of {:g}° and drives of {:g} m it stopped at its {}, so a route may exist",
                      finer_shuffle_turn_deg, finer_shuffle_step_m, finer_shuffle_timed_out ? "time limit" : "budget");
    }
  } else {
    searched = timed_out ? "; the searches stopped at their time limit, so a slower route may exist"
                         : "; no turn sequence through it was found within the search budgets";
  }
  return fmt::format(
      "the narrowest passage on the way is at ({:.2f}, {:.2f}), {:.2f} m from its middle to the nearest wall; "
      "driving straight through along its drive axis the robot sweeps {:.2f} m, keeps at most {:.3f} m and needs "
      "{:.3f} m{}",
      narrowest_point.x(), narrowest_point.y(), centre_room_m, swept_width_m, std::max(0.0, narrowest_clearance_m),
      needed_clearance_m, searched);
}

std::optional<std::vector<Pose2>> plan_drivable_route(const CollisionWorld& world, const DriveKinematics& kinematics,
                                                      const RouteRequest& request, const RouteParameters& parameters,
                                                      RouteReport* report) {
  validate(parameters, "route parameters");
  const auto began = std::chrono::steady_clock::now();
  const MarginParameters& margins = parameters.margins;
  // A tracked route is followed to a few centimetres, so the margin halves down to a few
  // centimetres but never to contact.
  const double smallest_margin_m =
      kinematics.pivot_m.norm() > 1e-3 ? margins.smallest_offset_pivot_m : margins.smallest_m;
  if (auto after = plan_after_back_off(world, kinematics, request, parameters, smallest_margin_m, report))
    return *after;
  // No margin beyond what the start and the roomiest goal heading have: they must be valid.
  const double room = std::min(world.clearance(request.start), world.best_clearance_at(request.goal));
  double margin = std::min(request.clearance_m, margins.room_fraction * room);
  if (auto route = drive_straight(world, kinematics, request, margin)) return route;
  // A guide route on the clearance grid comes first: it is a relaxation (where there is none at
  // a margin, there is no drivable one either, and the margin shrinks at once), it takes
  // milliseconds, and its tight spots say where the drivable route must thread through and
  // which margin they leave room for. One found at a larger margin keeps any smaller one too,
  // so it is planned once.
  std::optional<std::vector<Pose2>> guide;
  std::optional<detail::PassageFinder> passage_finder;  // along the guide route
  bool timed_out = false;
  for (;;) {
    if (request.stop_requested && request.stop_requested()) return std::nullopt;  // no report: not searched
    // The last try gets longer: where only a tight route exists, finding it is slower.
    const double budget_factor = margin <= smallest_margin_m ? margins.last_budget_factor : 1.0;
    const PivotMotion motion(world, kinematics, request.goal, request.tolerance_m, margin);
    find_guide(world, kinematics, request, margin, parameters, guide, passage_finder);
    if (guide) {
      if (auto route = drive_as_is(world, kinematics, request.start, *guide, margin)) return route;
      const detail::Passages passages = passage_finder->at(margin);
      if (passages.bottleneck_m < margin && margin > smallest_margin_m) {
        // Too tight somewhere on the way: skip straight to a margin the bottleneck leaves room
        // for (with room to hit the line: the search is on a grid).
        margin = std::max(smallest_margin_m, std::min(0.5 * margin, 0.6 * passages.bottleneck_m));
        continue;
      }
      // At the last margin the bottleneck is an estimate on a grid: the tree tries anyway.
      if (auto route = plan_with_tree(motion, request, passages.seeds, budget_factor, parameters, timed_out)) {
        return route;
      }
    }
    if (margin <= smallest_margin_m) {
      RouteReport shuffle_report;
      // Without a guide route not even the centre gets through.
      auto route =
          guide ? last_shuffle(world, kinematics, request, parameters, margin, room, began, timed_out, shuffle_report)
                : std::nullopt;
      if (!route && report != nullptr) {
        *report = shuffle_report;
        report->timed_out = timed_out;
        explain(world, kinematics, request, parameters, guide, margin, *report);
      }
      return route;
    }
    margin = std::max(smallest_margin_m, 0.5 * margin);
  }
}

}  // namespace faultnav
