#include "faultnav/ompl/hybrid_planner.hpp"

#include <fmt/format.h>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/robot/robot_scale.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace og = ompl::geometric;

HybridOptions hybrid_options_for(const RobotParameters& robot) {
  HybridOptions o;
  const RobotScale scale = robot_scale(robot);
  for (double* distance : {&o.full_mobility_clearance_m, &o.reduced_mobility_clearance_m, &o.via_spacing_m,
                           &o.via_radius_m, &o.influence_range_m}) {
    *distance = scale.distance_m(*distance);
  }
  for (const Parameter<RouteParameters>& e : route_parameter_table()) {
    if (e.kind == UnitKind::length) e.set(o.route, scale.distance_m(e.get(o.route)));
  }
  o.stuck_time_s = scale.time_s(o.stuck_time_s);
  return o;
}

void validate(const HybridOptions& o, std::string_view source) {
  require_positive(o.route_time_s, source, "route_time_s");
  require_positive(o.stuck_time_s, source, "stuck_time_s");
  require_positive(o.via_spacing_m, source, "via_spacing_m");
  require_positive(o.via_radius_m, source, "via_radius_m");
  require_positive(o.influence_range_m, source, "influence_range_m");
  require_non_negative(o.full_mobility_clearance_m, source, "full_mobility_clearance_m");
  require_non_negative(o.reduced_mobility_clearance_m, source, "reduced_mobility_clearance_m");
  validate(o.route, source);
  if (o.max_replans < 0 || o.max_replans > 1000)
    throw Error(fmt::format("{}: field 'max_replans' must be in 0..1000", source));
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
    return plan_drivable_route(
        world, *kinematics,
        {start, goal, tolerance_m, clearance_m, time_s, ompl::RNG::getSeed(), stop_requested}, parameters);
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

double planar_length_m(const std::vector<Pose2>& route) {
  double length = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    length += std::hypot(route[i].x_m - route[i - 1].x_m, route[i].y_m - route[i - 1].y_m);
  }
  return length;
}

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

void append_leg(RunResult& total, const RunResult& leg, double offset_s) {
  for (TrajectorySample s : leg.trajectory) {
    s.time_s += offset_s;
    total.trajectory.push_back(s);
  }
  total.path_length_m += leg.path_length_m;
  total.collisions += leg.collisions;
  total.boundary_violations += leg.boundary_violations;
  total.safety_stops += leg.safety_stops;
  total.control_effort_N2m2s += leg.control_effort_N2m2s;
  total.steps += leg.steps;
  total.wall_time_s += leg.wall_time_s;
  if (leg.min_clearance_m) {
    total.min_clearance_m =
        std::min(total.min_clearance_m.value_or(std::numeric_limits<double>::infinity()), *leg.min_clearance_m);
  }
  total.fdi.false_alarms += leg.fdi.false_alarms;
  for (FdiReport::Detection d : leg.fdi.detections) {
    d.fault_time_s += offset_s;
    if (d.detection_time_s) *d.detection_time_s += offset_s;
    const auto earlier = std::find_if(total.fdi.detections.begin(), total.fdi.detections.end(),
                                      [&](const FdiReport::Detection& e) { return e.wheel == d.wheel; });
    if (earlier == total.fdi.detections.end()) {
      total.fdi.detections.push_back(d);
    } else if (!earlier->detection_time_s && d.detection_time_s) {
      // A wheel that failed before this leg and was not reported in the earlier ones: its
      // latency counts from when it failed.
      earlier->detection_time_s = d.detection_time_s;
    }
  }
}

// A leg's run options: from where the robot stands at `elapsed`, until the mission's limit.
RunOptions leg_options(const RunOptions& options, const HybridOptions& hybrid, const RobotState& current,
                       double elapsed, double limit_s) {
  RunOptions o = options;
  o.via_radius_m = hybrid.via_radius_m;
  o.controller.influence_range_m = std::min(o.controller.influence_range_m, hybrid.influence_range_m);
  o.start_twist = current.twist;
  o.clock_start_s = options.clock_start_s + elapsed;
  o.stuck_time_s = hybrid.stuck_time_s;
  o.max_sim_time_s = std::max(limit_s - elapsed, o.control_period_s);
  o.time_limit_fits_mission = false;  // fitted to the route
  return o;
}

// The fault events after `elapsed`, on a clock that starts there.
std::vector<FaultEvent> events_after(const std::vector<FaultEvent>& schedule, double elapsed) {
  std::vector<FaultEvent> later;
  for (const auto& e : schedule) {
    if (e.time_s > elapsed) later.push_back({e.time_s - elapsed, e.wheels});
  }
  return later;
}

// The next leg's route from where the robot stands, for the faults `now`; the time it takes
// goes to out.planning_time_s. Without one, the run's outcome and message say why.
std::optional<std::vector<Pose2>> plan_leg(const MecanumModel& model, const CollisionWorld& world,
                                           const Mission& mission, const RobotState& current, FaultSet now,
                                           const RunOptions& options, const HybridOptions& hybrid,
                                           HybridRunResult& out) {
  const auto planning_start = std::chrono::steady_clock::now();
  const DriveKinematics kinematics = route_drive_kinematics(model, now);
  const double clearance_m = route_clearance_m(now, hybrid);
  RouteReport report;
  std::optional<std::vector<Pose2>> route;
  if (hybrid.track_route) {
    const RouteRequest request{current.pose,        mission.goal,         options.goal_tolerance_m, clearance_m,
                               hybrid.route_time_s, ompl::RNG::getSeed(), options.stop_requested};
    route = plan_drivable_route(world, kinematics, request, hybrid.route, &report);
  } else {
    route = plan_route(world, current.pose, mission.goal, options.goal_tolerance_m, clearance_m, hybrid.route_time_s,
                       nullptr, hybrid.route, options.stop_requested);
  }
  out.planning_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count();
  if (!route && options.stop_requested && options.stop_requested()) {
    out.run.outcome = Outcome::cancelled;
    out.run.message = "cancelled while planning a route";
    return std::nullopt;
  }
  if (!route) {
    out.run.outcome = Outcome::no_route;
    out.run.message = fmt::format("no route to the goal from ({:.2f}, {:.2f}) with faults {}: {}", current.pose.x_m,
                                  current.pose.y_m, now.to_string(),
                                  hybrid.track_route ? report.explanation() : "RRTConnect found none in its time");
  }
  return route;
}

// The whole drive's totals, once the last leg has ended.
void finish(HybridRunResult& out, double elapsed, const RobotState& current) {
  RunResult& total = out.run;
  if (out.replans > 0) total.message += fmt::format(" (after {} re-plan{})", out.replans, out.replans == 1 ? "" : "s");
  total.time_s = elapsed;
  total.final_state = current;
  total.wall_time_s += out.planning_time_s;
}

}  // namespace

HybridRunResult run_hybrid(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                           const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                           const RunOptions& options, const HybridOptions& hybrid) {
  validate(options, "run options");
  validate(hybrid, "hybrid options");
  HybridRunResult out;
  RunResult& total = out.run;
  const FaultSet final_faults = faults_at(initial, schedule, std::numeric_limits<double>::infinity());
  total.faults = final_faults;
  total.paper_state = classify(final_faults);
  if (!analyze(model, final_faults).controllable) {
    // The closed loop refuses it with its message; nothing to plan for.
    total = run_closed_loop(model, world, rules, mission, initial, schedule, options);
    return out;
  }
  RobotState current{mission.start, options.start_twist};
  double elapsed = 0.0;
  double limit_s = options.max_sim_time_s;  // grows with each route when it fits the mission
  for (int attempt = 0;; ++attempt) {
    const FaultSet now = faults_at(initial, schedule, elapsed);
    const auto route = plan_leg(model, world, mission, current, now, options, hybrid, out);
    if (!route) break;
    out.routes.push_back(*route);
    limit_s = std::max(limit_s, elapsed + time_limit_s(model, options, now, planar_length_m(*route)));
    Mission leg = mission;
    leg.start = current.pose;
    leg.via_m = via_points(*route, hybrid.via_spacing_m);
    RunOptions o = leg_options(options, hybrid, current, elapsed, limit_s);
    o.seed = options.seed + static_cast<std::uint64_t>(attempt);
    if (hybrid.track_route) o.tracked_route = TrackedRoute{*route, now};
    const RunResult r = run_closed_loop(model, world, rules, leg, now, events_after(schedule, elapsed), o);
    append_leg(total, r, elapsed);
    if (r.reached) total.time_to_goal_s = elapsed + r.time_to_goal_s;
    elapsed += r.time_s;
    current = r.final_state;
    total.outcome = r.outcome;
    total.reached = r.reached;
    total.message = r.reached ? fmt::format("reached the goal at t = {:.2f} s", total.time_to_goal_s) : r.message;
    if (r.outcome != Outcome::stuck || o.max_sim_time_s <= o.control_period_s) break;
    // A new fault re-plans for the wheels left (at most 4 times); being stuck uses up a re-plan.
    if (!r.route_invalidated) {
      if (out.replans >= hybrid.max_replans) break;
      ++out.replans;
    } else {
      ++out.fault_replans;
    }
  }
  finish(out, elapsed, current);
  return out;
}

}  // namespace faultnav
