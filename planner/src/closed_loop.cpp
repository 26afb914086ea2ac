#include "faultnav/planner/closed_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/planner/route_tracker.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"

namespace faultnav {

std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::reached: return "reached";
    case Outcome::collision: return "collision";
    case Outcome::out_of_bounds: return "out_of_bounds";
    case Outcome::stuck: return "stuck";
    case Outcome::timeout: return "timeout";
    case Outcome::uncontrollable: return "uncontrollable";
    case Outcome::cancelled: return "cancelled";
    case Outcome::no_route: return "no_route";
  }
  return "?";
}

RunOptions run_options_for(const Scenario& scenario, RunOptions options) {
  options.goal_tolerance_m = scenario.goal_tolerance_m;
  if (scenario.time_limit_s > 0.0) {
    options.max_sim_time_s = scenario.time_limit_s;
    options.time_limit_fits_mission = false;  // the scene says how long
  }
  return options;
}

RunOptions default_run_options(const RobotParameters& robot) {
  RunOptions o;
  const RobotScale scale = robot_scale(robot);
  o.controller = scaled(o.controller, scale);
  o.fdi = fdi_parameters_for(robot);
  o.safety = scaled(o.safety, scale);
  o.stuck_time_s = scale.time_s(o.stuck_time_s);
  o.stuck_progress_m = scale.distance_m(o.stuck_progress_m);
  o.via_radius_m = scale.distance_m(o.via_radius_m);
  return o;
}

double time_limit_s(const MecanumModel& model, const RunOptions& options, FaultSet faults, double route_length_m) {
  if (!options.time_limit_fits_mission) return options.max_sim_time_s;
  const double speed_mps = drive_speed_cap_mps(model, options.controller, faults);
  if (!(speed_mps > 0.0)) return options.max_sim_time_s;
  return std::max(options.max_sim_time_s, options.time_limit_margin * route_length_m / speed_mps);
}

void validate(const RunOptions& o, std::string_view source) {
  validate(o.controller, source);
  validate(o.fdi, source);
  validate(o.safety, source);
  require_positive(o.control_period_s, source, "control_period_s");
  require_non_negative(o.integration_step_s, source, "integration_step_s");
  require_positive(o.max_sim_time_s, source, "max_sim_time_s");
  require_positive(o.time_limit_margin, source, "time_limit_margin");
  require_positive(o.stuck_time_s, source, "stuck_time_s");
  require_positive(o.stuck_progress_m, source, "stuck_progress_m");
  require_positive(o.goal_tolerance_m, source, "goal_tolerance_m");
  require_positive(o.via_radius_m, source, "via_radius_m");
  require_non_negative(o.clock_start_s, source, "clock_start_s");
  require_finite(o.start_twist, source, "start_twist");
  if (o.tracked_route) {
    const TrackedRoute& r = *o.tracked_route;
    require_positive(r.look_ahead_m, source, "tracked_route.look_ahead_m");
    require_positive(r.heading_tolerance_rad, source, "tracked_route.heading_tolerance_rad");
    require_positive(r.arrival_tolerance_m, source, "tracked_route.arrival_tolerance_m");
    require_positive(r.rest_speed_mps, source, "tracked_route.rest_speed_mps");
    require_positive(r.rest_yaw_rate_radps, source, "tracked_route.rest_yaw_rate_radps");
    require_positive(r.longest_brake_s, source, "tracked_route.longest_brake_s");
    for (std::size_t i = 0; i < r.poses.size(); ++i) {
      require_finite(r.poses[i], source, fmt::format("tracked_route.poses[{}]", i));
    }
  }
  if (o.integration_step_s > o.control_period_s) {
    throw Error(fmt::format("{}: integration_step_s ({}) must not exceed control_period_s ({})", source,
                            o.integration_step_s, o.control_period_s));
  }
  if (o.max_sim_time_s / o.control_period_s > 1e8)
    throw Error(fmt::format("{}: max_sim_time_s / control_period_s is over 1e8 steps", source));
}

namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

// A non-finite start, goal, via point or fault time is refused before the loop starts: the
// controller would otherwise steer by NaN.
void validate_inputs(const Mission& mission, const std::vector<FaultEvent>& schedule) {
  const auto finite = [](double v) { return std::isfinite(v); };
  const std::string source = fmt::format("mission '{}'", mission.name);
  require_finite(mission.start, source, mission.field("start"));
  if (!finite(mission.goal.x()) || !finite(mission.goal.y())) {
    throw Error(fmt::format("{}: field '{}' must be finite, got ({}, {})", source, mission.field("goal"),
                            mission.goal.x(), mission.goal.y()));
  }
  for (std::size_t i = 0; i < mission.via_m.size(); ++i) {
    if (!finite(mission.via_m[i].x()) || !finite(mission.via_m[i].y())) {
      throw Error(fmt::format("mission '{}': via point {} must be finite", mission.name, i));
    }
  }
  for (const auto& e : schedule) {
    if (!finite(e.time_s) || e.time_s < 0.0) {
      throw Error(fmt::format("fault schedule: time_s must be finite and >= 0, got {}", e.time_s));
    }
  }
}

// One run: the plant, the sensors, the FDI, the controller and the route tracker, stepped one
// control period at a time until an outcome.
class ClosedLoop {
 public:
  ClosedLoop(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
             const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
             const RunOptions& options)
      : model_(model),
        plant_(options.plant_model ? *options.plant_model : model),
        world_(world),
        mission_(mission),
        initial_(initial),
        schedule_(schedule),
        options_(options),
        controller_(model, rules, options.controller, &world),
        // One torque constant: the robot's, for the simulated motors and the residual alike
        // (the plant's motors when it differs: a wrong K shows up as a residual bias).
        sensors_(options.fdi, (options.plant_model ? *options.plant_model : model).parameters().torque_constant_NmA,
                 options.seed),
        detector_(options.fdi, model.parameters().torque_constant_NmA),
        tracker_(model, mission, options.tracked_route ? &*options.tracked_route : nullptr, options.via_radius_m),
        guard_(model, world, options.safety),
        substeps_(
            std::max(1, static_cast<int>(std::ceil(options.control_period_s / options.integration_step_s - 1e-9)))),
        footprint_radius_m_(world.footprint().circumradius_m()),
        // Far from every obstacle the exact query is skipped (see RunOptions::exact_obstacle_distance).
        grid_(options.exact_obstacle_distance ? nullptr : &world.clearance_grid()),
        state_{mission.start, options.start_twist},
        time_limit_s_(
            faultnav::time_limit_s(model, options, faults_at(initial, schedule, kForever), route_length_m())) {}

  // `result` carries what was known before the start (the fault sets); the run fills the rest.
  RunResult run(RunResult result) && {
    result_ = std::move(result);
    reserve_trajectory();
    while (step()) {
      t_ += options_.control_period_s;
      ++result_.steps;
    }
    result_.time_s = t_;
    result_.final_state = state_;
    result_.fdi = make_fdi_report(detector_, initial_, schedule_);
    return std::move(result_);
  }

 private:
  // Room for every period the run may take, reserved (not touched) up front: growing by
  // doubling would write each sample up to twice over fresh pages, and a first-touch page
  // fault costs ~13 µs on a VM: page faults are most of a cold solve's time (see the README).
  void reserve_trajectory() {
    if (!options_.record_trajectory) return;
    constexpr double kMostReserved = 1e6;  // samples; a longer run grows as usual
    const double periods = std::ceil(time_limit_s_ / options_.control_period_s) + 1.0;
    result_.trajectory.reserve(static_cast<std::size_t>(std::min(periods, kMostReserved)));
  }

  // One control period; false once the run has an outcome.
  bool step() {
    const FaultSet actual = faults_at(initial_, schedule_, t_);
    if (!options_.use_fdi) controller_.set_known_faults(actual);
    const NearestObstacle nearest = sense();
    result_.min_clearance_m = std::min(result_.min_clearance_m.value_or(kForever), nearest.distance_m);
    const double goal_distance = (mission_.goal - Eigen::Vector2d(state_.pose.x_m, state_.pose.y_m)).norm();
    if (ended(goal_distance)) return false;
    // A wheel the route was not planned for: brake with the wheels left, then hand back for a
    // new route from where the robot stands (planned from rest, it is tracked from rest).
    tracker_.brake_on_unplanned_faults(controller_.known_faults(), t_);
    if (tracker_.phase() == RouteTracker::Phase::brake && brake_finished()) return false;
    tracker_.advance_phase(state_.pose);
    ControlCommand cmd = tracker_.command(controller_, state_, nearest);
    if (!guarded(cmd, nearest)) return false;
    const WheelVector applied = applied_torques(plant_, cmd.torques_Nm, state_.twist, actual);
    if (options_.use_fdi) {
      const FaultSet reported = detector_.update(sensors_.measure(cmd.torques_Nm, actual), t_);
      if (reported != controller_.known_faults()) controller_.set_known_faults(reported);
    }
    if (options_.record_trajectory) {
      result_.trajectory.push_back({t_, state_, cmd.torques_Nm, applied, nearest.distance_m, nearest.bearing_rad,
                                    goal_distance, cmd.attraction, cmd.repulsion, actual, controller_.known_faults()});
    }
    return integrate_period(applied, nearest);
  }

  // The nearest obstacle or boundary, or the clearance grid's lower bound when that is beyond
  // the obstacle controller's range (bearing NaN: no obstacle in range).
  NearestObstacle sense() const {
    const double clearance_bound_m = grid_ != nullptr ? grid_->footprint_clearance_lower_bound_m(state_.pose) : 0.0;
    if (clearance_bound_m <= options_.controller.influence_range_m) return world_.nearest(state_.pose);
    NearestObstacle far;
    far.distance_m = clearance_bound_m;
    far.bearing_rad = std::numeric_limits<double>::quiet_NaN();
    return far;
  }

  void finish(Outcome outcome, std::string message) {
    result_.outcome = outcome;
    result_.message = std::move(message);
  }

  // From the start along the route's points to the goal.
  double route_length_m() const {
    const auto& points = tracker_.points();
    double length = (points.front() - Eigen::Vector2d(mission_.start.x_m, mission_.start.y_m)).norm();
    for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
    return length;
  }

  // Reached, cancelled, stuck (no progress along the route) or timed out before this period.
  bool ended(double goal_distance) {
    const double t0 = options_.clock_start_s;  // messages only: result times stay the run's own
    if (goal_distance <= options_.goal_tolerance_m) {
      result_.reached = true;
      result_.time_to_goal_s = t_;
      finish(Outcome::reached, fmt::format("reached the goal at t = {:.2f} s", t0 + t_));
      return true;
    }
    const double route_distance = tracker_.advance_target(state_.pose);
    if (route_distance < best_route_distance_m_ - options_.stuck_progress_m) {
      best_route_distance_m_ = route_distance;
      best_time_s_ = t_;
    }
    if (options_.stop_requested && options_.stop_requested()) {
      finish(Outcome::cancelled, fmt::format("stopped by the caller at t = {:.2f} s at ({:.2f}, {:.2f})", t0 + t_,
                                             state_.pose.x_m, state_.pose.y_m));
      return true;
    }
    if (t_ - best_time_s_ > options_.stuck_time_s) {
      finish(Outcome::stuck,
             fmt::format("no progress toward the goal for {:.0f} s, at ({:.2f}, {:.2f}), {:.2f} m from it",
                         options_.stuck_time_s, state_.pose.x_m, state_.pose.y_m, goal_distance));
      return true;
    }
    if (t_ >= time_limit_s_) {
      finish(Outcome::timeout,
             fmt::format("time-out after {:.0f} s at ({:.2f}, {:.2f})", t0 + t_, state_.pose.x_m, state_.pose.y_m));
      return true;
    }
    return false;
  }

  // The safety layer: a command after which the robot could not coast to rest clear of every
  // obstacle is withheld (no wheel torque). On a tracked route the robot does not move as the
  // route assumed: once at rest the route is handed back for a new one. False: the run ended.
  bool guarded(ControlCommand& cmd, const NearestObstacle& nearest) {
    if (!options_.safety.enabled) return true;
    WheelVector torques = cmd.torques_Nm;
    for (int halving = 0; halving <= options_.safety.halvings; ++halving, torques *= 0.5) {
      if (guard_.command_is_safe(state_, torques, controller_.known_faults(), options_.control_period_s,
                                 nearest.distance_m)) {
        cmd.torques_Nm = torques;
        if (halving > 0) ++result_.safety_stops;
        return true;
      }
    }
    cmd.torques_Nm.setZero();
    ++result_.safety_stops;
    if (!options_.tracked_route || !guard_.coast_is_safe(state_, 0.0) ||
        guard_.coast_reach_m(state_.twist) > options_.safety.margin_m) {
      return true;
    }
    // Not route_invalidated: a re-plan for this counts against the hybrid planner's max_replans,
    // as being stuck does, so a robot that cannot follow any route ends.
    finish(Outcome::stuck, fmt::format("the safety layer stopped the robot at t = {:.2f} s at ({:.2f}, {:.2f}): it "
                                       "did not follow the route as commanded",
                                       options_.clock_start_s + t_, state_.pose.x_m, state_.pose.y_m));
    return false;
  }

  // Braking for an unplanned fault ends at rest (or after the longest brake): the route is handed back.
  bool brake_finished() {
    const TrackedRoute& route = *options_.tracked_route;
    const bool at_rest = std::hypot(state_.twist.vx_mps, state_.twist.vy_mps) < route.rest_speed_mps &&
                         std::abs(state_.twist.omega_radps) < route.rest_yaw_rate_radps;
    if (!at_rest && t_ - tracker_.brake_start_s() <= route.longest_brake_s) return false;
    result_.route_invalidated = true;
    finish(Outcome::stuck,
           fmt::format("the FDI reported faults {} at t = {:.2f} s: the route for {} no longer fits",
                       controller_.known_faults().to_string(), options_.clock_start_s + tracker_.brake_start_s(),
                       options_.tracked_route->faults.to_string()));
    return true;
  }

  // RK4 over the period's substeps; false when the robot left the bounds, hit an obstacle or
  // the state became non-finite.
  bool integrate_period(const WheelVector& applied, const NearestObstacle& nearest) {
    const double h = options_.control_period_s / substeps_;
    const Pose2 period_start = state_.pose;
    for (int k = 0; k < substeps_; ++k) {
      const RobotState next = integrate_rk4(plant_, state_, applied, h);
      result_.path_length_m += std::hypot(next.pose.x_m - state_.pose.x_m, next.pose.y_m - state_.pose.y_m);
      result_.control_effort_N2m2s += applied.squaredNorm() * h;
      state_ = next;
      const double time_s = options_.clock_start_s + t_ + (k + 1) * h;
      if (!is_finite(state_.pose)) {
        finish(Outcome::collision, "the state became non-finite");
        return false;
      }
      if (!world_.inside_bounds(state_.pose)) {
        ++result_.boundary_violations;
        finish(Outcome::out_of_bounds, fmt::format("left the bounds at t = {:.2f} s at ({:.2f}, {:.2f})", time_s,
                                                   state_.pose.x_m, state_.pose.y_m));
        return false;
      }
      if (may_touch(period_start, nearest) && world_.collides_with_obstacle(state_.pose)) {
        ++result_.collisions;
        finish(Outcome::collision, fmt::format("hit {} at t = {:.2f} s at ({:.2f}, {:.2f})", hit_name(), time_s,
                                               state_.pose.x_m, state_.pose.y_m));
        return false;
      }
    }
    return true;
  }

  // No footprint point moved farther than |Δp| + |Δθ| r since the period began, when the
  // clearance to every obstacle was nearest.distance_m (a lower bound: nearest() includes the
  // boundary): closer than that, no contact is possible and the exact (FCL) test is skipped.
  bool may_touch(const Pose2& period_start, const NearestObstacle& nearest) const {
    const double moved = std::hypot(state_.pose.x_m - period_start.x_m, state_.pose.y_m - period_start.y_m) +
                         std::abs(wrap_angle(state_.pose.theta_rad - period_start.theta_rad)) * footprint_radius_m_;
    return nearest.in_collision || moved >= nearest.distance_m;
  }

  std::string hit_name() const {
    const auto hit = world_.nearest_obstacle(state_.pose);
    return hit.obstacle_index >= 0 ? world_.obstacles()[static_cast<std::size_t>(hit.obstacle_index)].name
                                   : "an obstacle";
  }

  const MecanumModel& model_;  // what the controller believes
  const MecanumModel& plant_;  // what is simulated
  const CollisionWorld& world_;
  const Mission& mission_;
  FaultSet initial_;
  const std::vector<FaultEvent>& schedule_;
  const RunOptions& options_;
  FaultTolerantController controller_;
  MotorSensorSimulator sensors_;
  FaultDetector detector_;
  RouteTracker tracker_;
  SafetyGuard guard_;
  int substeps_;
  double footprint_radius_m_;
  const ClearanceGrid* grid_;
  RobotState state_;
  RunResult result_;
  double time_limit_s_;
  double t_ = 0.0;
  double best_route_distance_m_ = std::numeric_limits<double>::infinity();
  double best_time_s_ = 0.0;
};

}  // namespace

RunResult run_closed_loop(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                          const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                          const RunOptions& options) {
  validate(options, "run options");
  validate_inputs(mission, schedule);
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  const FaultSet final_faults = faults_at(initial, schedule, std::numeric_limits<double>::infinity());
  result.faults = final_faults;
  result.paper_state = classify(final_faults);
  if (!analyze(model, final_faults).controllable) {
    result.outcome = Outcome::uncontrollable;
    result.message = fmt::format(
        "fault set {} ({}, {}) leaves {} healthy wheel(s): the robot is not controllable, so "
        "the run is refused",
        final_faults.to_string(), to_string(result.paper_state), describe(result.paper_state),
        4 - final_faults.count());
    return result;
  }
  const MecanumModel& plant = options.plant_model ? *options.plant_model : model;
  validate_plant(model.parameters(), plant.parameters(), "run options: plant_model");
  RunOptions resolved = options;
  try {
    resolved.integration_step_s = integration_step_s(plant, options.control_period_s, options.integration_step_s);
  } catch (const Error& e) {
    throw Error(fmt::format("run options: integration_step_s: {}", e.what()));
  }
  result = ClosedLoop(model, world, rules, mission, initial, schedule, resolved).run(std::move(result));
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

void validate_plant(const RobotParameters& believed, const RobotParameters& simulated, std::string_view source) {
  // The world's collision shape is the believed footprint; another one would be judged wrongly.
  if (simulated.footprint_length_m != believed.footprint_length_m ||
      simulated.footprint_width_m != believed.footprint_width_m) {
    throw Error(
        fmt::format("{}: the simulated robot's footprint {} x {} m differs from the controller's {} x {} m "
                    "(model error covers mass, inertia, friction, torque and wheels, not the footprint)",
                    source, simulated.footprint_length_m, simulated.footprint_width_m, believed.footprint_length_m,
                    believed.footprint_width_m));
  }
}

}  // namespace faultnav
