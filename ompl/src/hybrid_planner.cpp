#include "faultnav/ompl/hybrid_planner.hpp"

#include "replan_policy.hpp"

#include <fmt/format.h>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/planner/mission_runner.hpp"
#include "faultnav/robot/robot_scale.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

namespace ranges = parameter_ranges;

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(HybridOptions, path)

const std::array<Parameter<HybridOptions>, 8> kTable{{
    {"route_time_s", "route_time", UnitKind::compute_time, ranges::positive, "1:1:30",
     "wall-clock limit per margin tried; the searches stop at their budgets first", FAULTNAV_FIELD(route_time_s)},
    {"max_replans",
     "max_replans",
     UnitKind::count,
     {0.0, 1000.0},
     "",
     "re-plans after the first route",
     FAULTNAV_FIELD(max_replans)},
    {"full_mobility_clearance_m", "full_mobility_clearance", UnitKind::length, ranges::non_negative, "0.0:0.1:1.0",
     "route margin for S1/S2", FAULTNAV_FIELD(full_mobility_clearance_m)},
    {"reduced_mobility_clearance_m", "reduced_mobility_clearance", UnitKind::length, ranges::non_negative,
     "0.0:0.1:1.5", "route margin for S3/S4/S5", FAULTNAV_FIELD(reduced_mobility_clearance_m)},
    {"stuck_time_s", "hybrid_stuck_time", UnitKind::time, ranges::positive, "5:5:60",
     "re-plan after this long without progress", FAULTNAV_FIELD(stuck_time_s)},
    {"via_spacing_m", "hybrid_via_spacing", UnitKind::length, ranges::positive, "0.5:0.5:3.0",
     "(track_route false) via points this far apart on the route", FAULTNAV_FIELD(via_spacing_m)},
    {"via_radius_m", "hybrid_via_radius", UnitKind::length, ranges::positive, "0.2:0.2:2.0",
     "(track_route false) a via point counts as passed within this", FAULTNAV_FIELD(via_radius_m)},
    {"influence_range_m", "hybrid_influence_range", UnitKind::length, ranges::positive, "0.5:0.1:3.0",
     "d_o while following a route that already keeps clearance", FAULTNAV_FIELD(influence_range_m)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<HybridOptions>> hybrid_parameter_table() {
  return kTable;
}

HybridOptions hybrid_options_for(const RobotParameters& robot) {
  const RobotScale scale = robot_scale(robot);
  HybridOptions o = scaled_by_table(hybrid_parameter_table(), HybridOptions{}, scale);
  for (const Parameter<RouteParameters>& e : route_parameter_table()) {
    if (e.kind == UnitKind::length) e.set(o.route, scale.distance_m(e.get(o.route)));
  }
  o.tracking = scaled(o.tracking, scale);
  return o;
}

void validate(const HybridOptions& o, std::string_view source) {
  check_parameters(hybrid_parameter_table(), o, source);
  validate(o.route, source);
  validate(o.tracking, source);
}

double route_clearance_m(FaultSet faults, const HybridOptions& options) {
  return faults.count() >= 2 ? options.reduced_mobility_clearance_m : options.full_mobility_clearance_m;
}

namespace {

// Valid and at least `margin` away from every obstacle and the boundary.
class MarginValidityChecker : public ob::StateValidityChecker {
 public:
  MarginValidityChecker(const ob::SpaceInformationPtr& si, const CollisionWorld& world, double margin_m)
      : ob::StateValidityChecker(si), world_(world), margin_m_(margin_m) {}
  bool isValid(const ob::State* state) const override {
    const NearestObstacle n = world_.nearest(pose_of(*si_->getStateSpace(), state));
    return !n.in_collision && n.distance_m >= margin_m_;
  }

 private:
  const CollisionWorld& world_;
  double margin_m_;
};

std::optional<std::vector<Pose2>> plan_with_margin(const CollisionWorld& world, const Pose2& start,
                                                   const Eigen::Vector2d& goal, double tolerance_m, double margin_m,
                                                   double time_s, const std::function<bool()>& stop_requested) {
  const auto space = planar_space(world.bounds());
  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<MarginValidityChecker>(si, world, margin_m));
  // The world outlives the setup (both live in this call), so a non-owning pointer is enough.
  const std::shared_ptr<const CollisionWorld> borrowed(&world, [](const CollisionWorld*) {});
  si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(si, borrowed, std::max(margin_m, 1e-4)));
  ob::ScopedState<ob::SE2StateSpace> s(space);
  s->setXY(start.x_m, start.y_m);
  s->setYaw(start.theta_rad);
  setup.setStartState(s);
  setup.setGoal(std::make_shared<PositionGoal>(si, goal, tolerance_m));
  setup.setPlanner(std::make_shared<og::RRTConnect>(si));
  const ob::PlannerTerminationCondition stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(time_s),
      ob::PlannerTerminationCondition([&stop_requested] { return stop_requested && stop_requested(); }));
  if (setup.solve(stop) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  setup.simplifySolution(std::min(0.5, time_s));
  std::vector<Pose2> route;
  for (const ob::State* state : setup.getSolutionPath().getStates()) route.push_back(pose_of(*space, state));
  return route;
}

}  // namespace

std::optional<std::vector<Pose2>> plan_route(const CollisionWorld& world, const Pose2& start,
                                             const Eigen::Vector2d& goal, double tolerance_m, double clearance_m,
                                             double time_s, const DriveKinematics* kinematics,
                                             const RouteParameters& parameters,
                                             const std::function<bool()>& stop_requested) {
  if (kinematics != nullptr) {
    return plan_drivable_route(world, *kinematics,
                               {start, goal, tolerance_m, clearance_m, time_s, ompl::RNG::getSeed(), stop_requested},
                               parameters);
  }
  validate(parameters, "route parameters");
  // No margin beyond what the start and the roomiest goal heading have: they must be valid.
  const double room = std::min(world.clearance(start), world.best_clearance_at(goal));
  double margin = std::min(clearance_m, parameters.margins.room_fraction * room);
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (auto route = plan_with_margin(world, start, goal, tolerance_m, margin, time_s, stop_requested)) return route;
    margin = attempt == 0 ? 0.5 * margin : 0.0;
  }
  return std::nullopt;
}

namespace {

// Points every `spacing` along the route after its start, without the goal (the mission's).
std::vector<Eigen::Vector2d> via_points(const std::vector<Pose2>& route, double spacing) {
  std::vector<Eigen::Vector2d> via;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d a(route[i - 1].x_m, route[i - 1].y_m);
    const Eigen::Vector2d b(route[i].x_m, route[i].y_m);
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 1; k <= pieces; ++k) via.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  if (!via.empty()) via.pop_back();
  return via;
}

// The whole mission's run options: route legs see obstacles within the hybrid's d_o, pass its
// via points within its radius and re-plan after its stuck time.
RunOptions mission_options(const RunOptions& options, const HybridOptions& hybrid) {
  RunOptions o = options;
  o.via_radius_m = hybrid.via_radius_m;
  o.controller.influence_range_m = std::min(o.controller.influence_range_m, hybrid.influence_range_m);
  o.stuck_time_s = hybrid.stuck_time_s;
  return o;
}

// What the next leg steers by: the route itself, or via points along it.
LegGuidance guidance_for(const std::vector<Pose2>& route, FaultSet planned_for, const HybridOptions& hybrid) {
  LegGuidance guidance;
  if (hybrid.track_route) {
    guidance.route = TrackedRoute{route, planned_for, hybrid.tracking};
  } else {
    guidance.via_m = via_points(route, hybrid.via_spacing_m);
    guidance.via_planned_for = planned_for;
  }
  return guidance;
}

// The next leg's route from where the robot stands, for the faults reported by now; the time
// it takes goes to out.planning_time_s. Without one, the mission ends and says why.
std::optional<std::vector<Pose2>> plan_leg(const MecanumModel& model, const CollisionWorld& world,
                                           const Mission& mission, MissionRunner& runner, const RunOptions& options,
                                           const HybridOptions& hybrid, HybridRunResult& out) {
  const auto planning_start = std::chrono::steady_clock::now();
  const FaultSet known = runner.known_faults();
  const Pose2 from = runner.state().pose;
  const double clearance_m = route_clearance_m(known, hybrid);
  RouteReport report;
  std::optional<std::vector<Pose2>> route;
  if (hybrid.track_route) {
    const RouteRequest request{from,
                               mission.goal,
                               options.goal_tolerance_m,
                               clearance_m,
                               hybrid.route_time_s,
                               ompl::RNG::getSeed(),
                               options.stop_requested};
    route = plan_drivable_route(world, route_drive_kinematics(model, known), request, hybrid.route, &report);
  } else {
    route = plan_route(world, from, mission.goal, options.goal_tolerance_m, clearance_m, hybrid.route_time_s, nullptr,
                       hybrid.route, options.stop_requested);
  }
  out.planning_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count();
  if (!route && options.stop_requested && options.stop_requested()) {
    runner.end(Outcome::cancelled, "cancelled while planning a route");
  } else if (!route) {
    runner.end(Outcome::no_route,
               fmt::format("no route to the goal from ({:.2f}, {:.2f}) with faults {}: {}", from.x_m, from.y_m,
                           known.to_string(),
                           hybrid.track_route ? report.explanation() : "RRTConnect found none in its time"));
  }
  return route;
}

// Whether a leg that ended `end` gets another route; counts the re-plan.
bool replan_after(LegEnd end, const MissionRunner& runner, const RunOptions& options, const HybridOptions& hybrid,
                  HybridRunResult& out) {
  if (end == LegEnd::mission_over || runner.time_left_s() <= options.control_period_s) return false;
  // A detection re-plans for the wheels left (at most 4 times); being stuck uses up a re-plan.
  if (end == LegEnd::route_invalidated) {
    ++out.fault_replans;
    return true;
  }
  if (out.replans >= hybrid.max_replans) return false;
  ++out.replans;
  return true;
}

}  // namespace

HybridRunResult run_hybrid(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                           const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                           const RunOptions& options, const HybridOptions& hybrid) {
  validate(options, "run options");
  validate(hybrid, "hybrid options");
  validate_mission(mission, schedule);
  HybridRunResult out;
  if (auto refused = refuse_uncontrollable(model, initial, schedule)) {
    out.run = *std::move(refused);
    return out;
  }
  MissionRunner runner(model, world, rules, mission, initial, schedule, mission_options(options, hybrid));
  for (;;) {
    const FaultSet known = runner.known_faults();
    const auto route = plan_leg(model, world, mission, runner, options, hybrid, out);
    if (!route) break;
    out.routes.push_back(*route);
    const Pose2 leg_start = runner.state().pose;
    const LegEnd end = runner.drive_leg(guidance_for(*route, known, hybrid));
    if (detail::stopped_where_it_began(end, leg_start, runner.state().pose)) {
      runner.end(Outcome::stuck, runner.result().message + "; the route planned from there was stopped at its start");
      break;
    }
    if (!replan_after(end, runner, options, hybrid, out)) break;
  }
  out.run = std::move(runner).finish();
  if (out.replans > 0) {
    out.run.message += fmt::format(" (after {} re-plan{})", out.replans, out.replans == 1 ? "" : "s");
  }
  return out;
}

}  // namespace faultnav
