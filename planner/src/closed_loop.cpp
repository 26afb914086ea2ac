#include "faultnav/planner/closed_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/robot/error.hpp"
#include "faultnav/robot/field_checks.hpp"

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
  }
  return "?";
}

RunOptions run_options_for(const Scenario& scenario, RunOptions options) {
  options.goal_tolerance_m = scenario.goal_tolerance_m;
  if (scenario.time_limit_s > 0.0) options.max_sim_time_s = scenario.time_limit_s;
  return options;
}

void validate(const RunOptions& o, std::string_view source) {
  validate(o.controller, source);
  validate(o.fdi, source);
  require_positive(o.control_period_s, source, "control_period_s");
  require_positive(o.integration_step_s, source, "integration_step_s");
  require_positive(o.max_sim_time_s, source, "max_sim_time_s");
  require_positive(o.stuck_time_s, source, "stuck_time_s");
  require_positive(o.stuck_progress_m, source, "stuck_progress_m");
  require_positive(o.goal_tolerance_m, source, "goal_tolerance_m");
  require_positive(o.via_radius_m, source, "via_radius_m");
  require_non_negative(o.clock_start_s, source, "clock_start_s");
  require_finite(o.start_twist, source, "start_twist");
  if (o.integration_step_s > o.control_period_s) {
    throw Error(fmt::format("{}: integration_step_s ({}) must not exceed control_period_s ({})", source,
                            o.integration_step_s, o.control_period_s));
  }
  if (o.max_sim_time_s / o.control_period_s > 1e8)
    throw Error(fmt::format("{}: max_sim_time_s / control_period_s is over 1e8 steps", source));
}

namespace {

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

}  // namespace

RunResult run_closed_loop(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                          const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                          const RunOptions& options) {
  validate(options, "run options");
  validate_inputs(mission, schedule);
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  FaultSet final_faults = initial;
  for (const auto& e : schedule) final_faults = final_faults | e.wheels;
  result.faults = final_faults;
  result.paper_state = classify(final_faults);
  const FaultAnalysis analysis = analyze(model, final_faults);
  if (!analysis.controllable) {
    result.outcome = Outcome::uncontrollable;
    result.message = fmt::format(
        "fault set {} ({}, {}) leaves {} healthy wheel(s): the robot is not controllable, so "
        "the run is refused",
        final_faults.to_string(), to_string(result.paper_state), describe(result.paper_state), 4 - final_faults.count());
    return result;
  }
  if (model.max_stable_step_s() < options.integration_step_s) {
    throw Error(fmt::format("run options: integration_step_s {} exceeds the stable step {:.4g} s of this robot",
                            options.integration_step_s, model.max_stable_step_s()));
  }

  FaultTolerantController controller(model, rules, options.controller, &world);
  // One torque constant: the robot's, for the simulated motors and the residual alike.
  const double torque_constant_NmA = model.parameters().torque_constant_NmA;
  MotorSensorSimulator sensors(options.fdi, torque_constant_NmA, options.seed);
  FaultDetector detector(options.fdi, torque_constant_NmA);
  const int substeps =
      std::max(1, static_cast<int>(std::ceil(options.control_period_s / options.integration_step_s - 1e-9)));
  const double h = options.control_period_s / substeps;

  RobotState state{mission.start, options.start_twist};
  const double t0 = options.clock_start_s;  // messages only: result times stay the run's own
  const double footprint_radius_m = 0.5 * std::hypot(world.footprint().length_m, world.footprint().width_m);
  // Far from every obstacle the exact query is skipped (see RunOptions::exact_obstacle_distance).
  const ClearanceGrid* grid = options.exact_obstacle_distance ? nullptr : &world.clearance_grid();
  double best_goal_distance = std::numeric_limits<double>::infinity();
  double best_time = 0.0;
  result.min_clearance_m = std::numeric_limits<double>::infinity();
  const auto finish = [&](Outcome outcome, std::string message) {
    result.outcome = outcome;
    result.message = std::move(message);
  };
  // The route: via points, then the goal. Progress is the distance left along it, so
  // following a detour away from the goal is not mistaken for being stuck.
  std::vector<Eigen::Vector2d> route = mission.via_m;
  // A tracked route: its pivot points replace the via points, and a small state machine turns
  // at each vertex, then drives the segment (see TrackedRoute).
  const TrackedRoute* tracked = options.tracked_route ? &*options.tracked_route : nullptr;
  DriveKinematics route_kinematics;
  std::vector<SegmentDrive> segment_drives;
  if (tracked != nullptr) {
    route_kinematics = route_drive_kinematics(model, tracked->faults);
    route.clear();
    for (std::size_t i = 1; i < tracked->poses.size(); ++i) {
      const Eigen::Vector2d from = world_point(tracked->poses[i - 1], route_kinematics.pivot_m);
      const Eigen::Vector2d to = world_point(tracked->poses[i], route_kinematics.pivot_m);
      segment_drives.push_back(segment_drive(route_kinematics, tracked->poses[i - 1].theta_rad, from, to));
      route.push_back(to);
    }
  }
  enum class Phase { turn_to_segment, drive, turn_at_vertex, brake, done };
  double brake_start_s = 0.0;
  Phase phase = tracked != nullptr && !segment_drives.empty() ? Phase::turn_to_segment : Phase::done;
  std::size_t segment = 0;
  // Where segment i starts: the route's first pivot point, then the previous segment's end.
  const auto segment_start = [&](std::size_t i) {
    return i == 0 ? world_point(tracked->poses[0], route_kinematics.pivot_m) : route[i - 1];
  };
  route.push_back(mission.goal);
  std::vector<double> remaining_after(route.size(), 0.0);
  for (std::size_t i = route.size() - 1; i-- > 0;)
    remaining_after[i] = remaining_after[i + 1] + (route[i + 1] - route[i]).norm();
  std::size_t target = 0;
  double t = 0.0;
  bool done = false;
  while (!done) {
    const FaultSet actual = faults_at(initial, schedule, t);
    if (!options.use_fdi) controller.set_known_faults(actual);
    NearestObstacle nearest;
    const double clearance_bound_m = grid != nullptr ? grid->footprint_clearance_lower_bound_m(state.pose) : 0.0;
    if (clearance_bound_m > options.controller.influence_range_m) {
      nearest.distance_m = clearance_bound_m;
      nearest.bearing_rad = std::numeric_limits<double>::quiet_NaN();
    } else {
      nearest = world.nearest(state.pose);
    }
    result.min_clearance_m = std::min(result.min_clearance_m, nearest.distance_m);
    const Eigen::Vector2d position(state.pose.x_m, state.pose.y_m);
    const double goal_distance = (mission.goal - position).norm();
    if (goal_distance <= options.goal_tolerance_m) {
      result.reached = true;
      result.time_to_goal_s = t;
      finish(Outcome::reached, fmt::format("reached the goal at t = {:.2f} s", t0 + t));
      break;
    }
    const Eigen::Vector2d reference = tracked != nullptr ? world_point(state.pose, route_kinematics.pivot_m) : position;
    if (tracked == nullptr) {
      while (target + 1 < route.size() && (route[target] - position).norm() <= options.via_radius_m) ++target;
    } else {
      target = phase == Phase::done ? route.size() - 1 : segment;
    }
    const double route_distance = (route[target] - reference).norm() + remaining_after[target];
    if (route_distance < best_goal_distance - options.stuck_progress_m) {
      best_goal_distance = route_distance;
      best_time = t;
    }
    if (options.stop_requested && options.stop_requested()) {
      finish(Outcome::cancelled, fmt::format("stopped by the caller at t = {:.2f} s at ({:.2f}, {:.2f})", t0 + t,
                                             state.pose.x_m, state.pose.y_m));
      break;
    }
    if (t - best_time > options.stuck_time_s) {
      finish(Outcome::stuck,
             fmt::format("no progress toward the goal for {:.0f} s, at ({:.2f}, {:.2f}), {:.2f} m from it",
                         options.stuck_time_s, state.pose.x_m, state.pose.y_m, goal_distance));
      break;
    }
    if (t >= options.max_sim_time_s) {
      finish(Outcome::timeout,
             fmt::format("time-out after {:.0f} s at ({:.2f}, {:.2f})", t0 + t, state.pose.x_m, state.pose.y_m));
      break;
    }

    // A wheel the route was not planned for: brake with the wheels left, then hand back for a new
    // route from where the robot stands (planned from rest, it is tracked from rest).
    if (tracked != nullptr && phase != Phase::done && phase != Phase::brake &&
        (controller.known_faults().mask() & ~tracked->faults.mask()) != 0) {
      phase = Phase::brake;
      brake_start_s = t;
    }
    if (phase == Phase::brake) {
      constexpr double kRestSpeed_mps = 0.01;
      constexpr double kRestYawRate_radps = 0.01;
      constexpr double kLongestBrake_s = 10.0;
      const bool at_rest = std::hypot(state.twist.vx_mps, state.twist.vy_mps) < kRestSpeed_mps &&
                           std::abs(state.twist.omega_radps) < kRestYawRate_radps;
      if (at_rest || t - brake_start_s > kLongestBrake_s) {
        result.route_invalidated = true;
        finish(Outcome::stuck,
               fmt::format("the FDI reported faults {} at t = {:.2f} s: the route for {} no longer fits",
                           controller.known_faults().to_string(), t0 + brake_start_s, tracked->faults.to_string()));
        break;
      }
    }
    ControlCommand cmd;
    // Advance the tracking state machine as far as the robot already is.
    for (bool advanced = true; advanced && tracked != nullptr && phase != Phase::done && phase != Phase::brake;) {
      advanced = false;
      const SegmentDrive& drive = segment_drives[segment];
      if (phase == Phase::turn_to_segment &&
          std::abs(wrap_angle(drive.heading_rad - state.pose.theta_rad)) <= tracked->heading_tolerance_rad) {
        phase = Phase::drive;
        advanced = true;
      } else if (phase == Phase::drive) {
        const Eigen::Vector2d from = segment_start(segment);
        const Eigen::Vector2d along = route[segment] - from;
        const double length = along.norm();
        const double left = length > 1e-9 ? length - (reference - from).dot(along / length) : 0.0;
        if (left <= tracked->arrival_tolerance_m) {
          phase = Phase::turn_at_vertex;
          advanced = true;
        }
      } else if (phase == Phase::turn_at_vertex &&
                 std::abs(wrap_angle(tracked->poses[segment + 1].theta_rad - state.pose.theta_rad)) <=
                     tracked->heading_tolerance_rad) {
        ++segment;
        phase = segment < segment_drives.size() ? Phase::turn_to_segment : Phase::done;
        advanced = true;
      }
    }
    switch (phase) {
      case Phase::turn_to_segment: cmd = controller.turn_to(state, segment_drives[segment].heading_rad); break;
      case Phase::drive:
        cmd = controller.follow_segment(state, segment_start(segment), route[segment], segment_drives[segment].sign,
                                        tracked->look_ahead_m);
        break;
      case Phase::turn_at_vertex: cmd = controller.turn_to(state, tracked->poses[segment + 1].theta_rad); break;
      case Phase::brake: cmd = controller.hold(state); break;
      case Phase::done: cmd = controller.compute(state, route[target], nearest); break;
    }
    const WheelVector wheel_speeds = model.inverse_jacobian() * to_vector(state.twist);
    WheelVector applied = limit_torques(cmd.torques_Nm, wheel_speeds, model.parameters());
    for (int w = 1; w <= 4; ++w) {
      if (actual.failed(w)) applied[w - 1] = 0.0;  // a failed wheel gets no torque
    }
    if (options.use_fdi) {
      const FaultSet reported = detector.update(sensors.measure(cmd.torques_Nm, actual), t);
      if (reported != controller.known_faults()) controller.set_known_faults(reported);
    }
    if (options.record_trajectory) {
      result.trajectory.push_back({t, state, cmd.torques_Nm, applied, nearest.distance_m, nearest.bearing_rad,
                                   goal_distance, cmd.attraction, cmd.repulsion, actual,
                                   controller.known_faults()});
    }
    const Pose2 period_start = state.pose;
    // nearest() includes the boundary, so this is a lower bound on the obstacle clearance.
    const double obstacle_clearance = nearest.distance_m;
    for (int k = 0; k < substeps; ++k) {
      const RobotState next = integrate_rk4(model, state, applied, h);
      result.path_length_m += std::hypot(next.pose.x_m - state.pose.x_m, next.pose.y_m - state.pose.y_m);
      result.control_effort_N2m2s += applied.squaredNorm() * h;
      state = next;
      if (!std::isfinite(state.pose.x_m) || !std::isfinite(state.pose.y_m)) {
        finish(Outcome::collision, "the state became non-finite");
        done = true;
        break;
      }
      if (!world.inside_bounds(state.pose)) {
        ++result.boundary_violations;
        finish(Outcome::out_of_bounds, fmt::format("left the bounds at t = {:.2f} s at ({:.2f}, {:.2f})",
                                                   t0 + t + (k + 1) * h, state.pose.x_m, state.pose.y_m));
        done = true;
        break;
      }
      // No footprint point moved farther than |Δp| + |Δθ| r since the period began, when the
      // clearance to every obstacle was nearest.distance_m: closer than that, no contact is
      // possible and the exact (FCL) test is skipped.
      const double moved = std::hypot(state.pose.x_m - period_start.x_m, state.pose.y_m - period_start.y_m) +
                           std::abs(wrap_angle(state.pose.theta_rad - period_start.theta_rad)) * footprint_radius_m;
      if ((nearest.in_collision || moved >= obstacle_clearance) && world.collides_with_obstacle(state.pose)) {
        ++result.collisions;
        const auto hit = world.nearest_obstacle(state.pose);
        const std::string name = hit.obstacle_index >= 0
                                     ? world.obstacles()[static_cast<std::size_t>(hit.obstacle_index)].name
                                     : "an obstacle";
        finish(Outcome::collision, fmt::format("hit {} at t = {:.2f} s at ({:.2f}, {:.2f})", name, t0 + t + (k + 1) * h,
                                               state.pose.x_m, state.pose.y_m));
        done = true;
        break;
      }
    }
    t += options.control_period_s;
    ++result.steps;
  }
  result.time_s = t;
  result.final_state = state;
  result.fdi = make_fdi_report(detector, initial, schedule);
  if (!std::isfinite(result.min_clearance_m)) result.min_clearance_m = 0.0;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace faultnav
