#include "faultnav/planner/mission_runner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/planner/fault_monitor.hpp"
#include "faultnav/planner/progress_monitor.hpp"

namespace faultnav {

namespace {

const MecanumModel& simulated(const MecanumModel& model, const RunOptions& options) {
  return options.plant_model ? *options.plant_model : model;
}

// The options with the integration step resolved for the simulated robot, after the checks.
RunOptions checked(const MecanumModel& model, const Mission& mission, const std::vector<FaultEvent>& schedule,
                   RunOptions options) {
  validate(options, "run options");
  validate_mission(mission, schedule);
  const MecanumModel& plant = simulated(model, options);
  validate_plant(model.parameters(), plant.parameters(), "run options: plant_model");
  try {
    options.integration_step_s = integration_step_s(plant, options.control_period_s, options.integration_step_s);
  } catch (const Error& e) {
    throw Error(fmt::format("run options: integration_step_s: {}", e.what()));
  }
  return options;
}

}  // namespace

// The plant, the monitors, and the current leg's controller and tracker, stepped one control
// period at a time.
class MissionRunner::Simulation {
 public:
  Simulation(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
             const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
             const RunOptions& options)
      : model_(model),
        plant_(simulated(model, options)),
        world_(world),
        mission_(mission),
        rules_(rules),
        options_(options),
        // One torque constant: the robot's, for the simulated motors and the residual alike
        // (the plant's motors when it differs: a wrong K shows up as a residual bias).
        monitor_(options.fdi, model.parameters().torque_constant_NmA, plant_.parameters().torque_constant_NmA,
                 options.seed, options.use_fdi, initial, schedule),
        progress_(options.stuck_time_s, options.stuck_progress_m, options.max_sim_time_s),
        guard_(model, world, options.safety),
        substeps_(
            std::max(1, static_cast<int>(std::ceil(options.control_period_s / options.integration_step_s - 1e-9)))),
        footprint_radius_m_(world.footprint().circumradius_m()),
        // Far from every obstacle the exact query is skipped (see RunOptions::exact_obstacle_distance).
        grid_(options.exact_obstacle_distance ? nullptr : &world.clearance_grid()),
        state_{mission.start, options.start_twist},
        wall_start_(std::chrono::steady_clock::now()) {
    result_.faults = monitor_.final_faults();
    result_.paper_state = classify(result_.faults);
  }

  LegEnd drive(const LegGuidance& guidance) {
    if (over_) return LegEnd::mission_over;
    start_leg(guidance);
    end_ = LegEnd::mission_over;
    while (step()) {
      t_ += options_.control_period_s;
      ++result_.steps;
    }
    over_ = end_ == LegEnd::mission_over;
    return end_;
  }

  void end(Outcome outcome, std::string message) {
    finish(outcome, std::move(message));
    over_ = true;
  }

  RunResult take_result() {
    result_.time_s = t_;
    result_.final_state = state_;
    result_.fdi = monitor_.report();
    result_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    return std::move(result_);
  }

  const RobotState& state() const { return state_; }
  FaultSet known_faults() const { return monitor_.known(); }
  double time_s() const { return t_; }
  double time_left_s() const { return progress_.time_limit_s() - t_; }
  bool over() const { return over_; }
  const RunResult& result() const { return result_; }

 private:
  void start_leg(const LegGuidance& guidance) {
    leg_mission_ = mission_;
    leg_mission_.start = state_.pose;
    leg_mission_.via_m = guidance.via_m;
    route_ = guidance.route;
    via_planned_for_ = guidance.via_planned_for;
    // A controller per leg, told what the monitor knows: the avoidance side and escape
    // manoeuvre it kept for the last leg's targets do not carry over to new guidance.
    controller_.emplace(model_, rules_, options_.controller, &world_);
    controller_->set_known_faults(monitor_.known());
    tracker_.emplace(model_, leg_mission_, route_ ? &*route_ : nullptr, options_.via_radius_m, &guard_);
    progress_.start_leg(t_);
    const FaultSet planned_for = route_ ? route_->faults : monitor_.final_faults();
    progress_.extend_limit(t_ + faultnav::time_limit_s(model_, options_, planned_for, distance_to_goal_m()));
    reserve_trajectory();
  }

  // Room for every period the mission may take, reserved (not touched) up front: growing by
  // doubling would write each sample up to twice over fresh pages, and a first-touch page
  // fault costs ~13 µs on a VM: page faults are most of a cold solve's time (docs/benchmarks.md).
  void reserve_trajectory() {
    if (!options_.record_trajectory) return;
    constexpr double kMostReserved = 1e6;  // samples; a longer run grows as usual
    const double periods = std::ceil(progress_.time_limit_s() / options_.control_period_s) + 1.0;
    result_.trajectory.reserve(static_cast<std::size_t>(std::min(periods, kMostReserved)));
  }

  // From where the robot stands along the leg's points to the goal.
  double distance_to_goal_m() const {
    const auto& points = tracker_->points();
    double length = (points.front() - Eigen::Vector2d(state_.pose.x_m, state_.pose.y_m)).norm();
    for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
    return length;
  }

  // One control period; false once the leg has ended.
  bool step() {
    monitor_.begin_period(t_);
    if (!monitor_.uses_fdi()) controller_->set_known_faults(monitor_.known());
    const FaultSet actual = monitor_.actual(t_);
    const NearestObstacle nearest = sense();
    result_.min_clearance_m = std::min(result_.min_clearance_m.value_or(kForever), nearest.distance_m);
    const double goal_distance = (mission_.goal - Eigen::Vector2d(state_.pose.x_m, state_.pose.y_m)).norm();
    if (ended(goal_distance)) return false;
    // A wheel the route was not planned for: brake with the wheels left, then hand back for a
    // new route from where the robot stands (planned from rest, it is tracked from rest).
    tracker_->brake_on_unplanned_faults(controller_->known_faults(), t_);
    if ((tracker_->phase() == RouteTracker::Phase::brake && tracker_->brake_finished(state_.twist, t_)) ||
        via_points_outdated()) {
      hand_back_invalidated_guidance();
      return false;
    }
    tracker_->advance_phase(state_.pose);
    ControlCommand cmd = tracker_->command(*controller_, state_, nearest);
    if (!guarded(cmd, nearest)) return false;
    const WheelVector applied = applied_torques(plant_, cmd.torques_Nm, state_.twist, actual);
    monitor_.observe(cmd.torques_Nm, t_);
    if (monitor_.uses_fdi() && monitor_.known() != controller_->known_faults()) {
      controller_->set_known_faults(monitor_.known());
    }
    if (options_.record_trajectory) {
      result_.trajectory.push_back({t_, state_, cmd.torques_Nm, applied, nearest.distance_m, nearest.bearing_rad,
                                    goal_distance, cmd.attraction, cmd.repulsion, actual, controller_->known_faults()});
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
    result_.reached = outcome == Outcome::reached;
    result_.message = std::move(message);
  }

  // Reached, cancelled, stuck (no progress along the guidance) or timed out before this period.
  bool ended(double goal_distance) {
    if (goal_distance <= options_.goal_tolerance_m) {
      result_.time_to_goal_s = t_;
      finish(Outcome::reached, fmt::format("reached the goal at t = {:.2f} s", t_));
      return true;
    }
    progress_.record(t_, tracker_->advance_target(state_.pose));
    if (options_.stop_requested && options_.stop_requested()) {
      finish(Outcome::cancelled, fmt::format("stopped by the caller at t = {:.2f} s at ({:.2f}, {:.2f})", t_,
                                             state_.pose.x_m, state_.pose.y_m));
      return true;
    }
    if (progress_.stuck(t_)) {
      end_ = LegEnd::stuck;
      finish(Outcome::stuck,
             fmt::format("no progress toward the goal for {:.0f} s, at ({:.2f}, {:.2f}), {:.2f} m from it",
                         progress_.stuck_time_s(), state_.pose.x_m, state_.pose.y_m, goal_distance));
      return true;
    }
    if (progress_.timed_out(t_)) {
      finish(Outcome::timeout,
             fmt::format("time-out after {:.0f} s at ({:.2f}, {:.2f})", t_, state_.pose.x_m, state_.pose.y_m));
      return true;
    }
    return false;
  }

  // The safety layer's verdict on the command. A withheld command on a tracked route, with the
  // robot come to rest, ends the leg: the robot does not move as the route assumed. False: the
  // leg ended.
  bool guarded(ControlCommand& cmd, const NearestObstacle& nearest) {
    const GuardedCommand verdict =
        guard_.guard(state_, cmd.torques_Nm, controller_->known_faults(), options_.control_period_s, nearest.distance_m);
    cmd.torques_Nm = verdict.torques_Nm;
    if (verdict.cut) ++result_.safety_stops;
    if (verdict.withheld) ++result_.safety_withheld;
    if (!verdict.withheld || !tracker_->tracking() || !guard_.coast_is_safe(state_, 0.0) ||
        guard_.coast_reach_m(state_.twist) > options_.safety.margin_m) {
      return true;
    }
    end_ = LegEnd::guard_stopped;
    finish(Outcome::stuck, fmt::format("the safety layer stopped the robot at t = {:.2f} s at ({:.2f}, {:.2f}): it "
                                       "did not follow the route as commanded",
                                       t_, state_.pose.x_m, state_.pose.y_m));
    return false;
  }

  // Via points planned for fewer faults than the FDI now reports.
  bool via_points_outdated() const {
    return !route_ && via_planned_for_ && (controller_->known_faults().mask() & ~via_planned_for_->mask()) != 0;
  }

  void hand_back_invalidated_guidance() {
    end_ = LegEnd::route_invalidated;
    const FaultSet planned_for = route_ ? route_->faults : *via_planned_for_;
    finish(Outcome::stuck, fmt::format("the FDI reported faults {} at t = {:.2f} s: the route for {} no longer fits",
                                       controller_->known_faults().to_string(), route_ ? tracker_->brake_start_s() : t_,
                                       planned_for.to_string()));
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
      const double time_s = t_ + (k + 1) * h;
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

  static constexpr double kForever = std::numeric_limits<double>::infinity();

  const MecanumModel& model_;  // what the controller believes
  const MecanumModel& plant_;  // what is simulated
  const CollisionWorld& world_;
  const Mission& mission_;
  const FuzzyRuleBases& rules_;
  RunOptions options_;
  std::optional<FaultTolerantController> controller_;
  FaultMonitor monitor_;
  ProgressMonitor progress_;
  SafetyGuard guard_;
  int substeps_;
  double footprint_radius_m_;
  const ClearanceGrid* grid_;
  Mission leg_mission_;
  std::optional<TrackedRoute> route_;
  std::optional<FaultSet> via_planned_for_;
  std::optional<RouteTracker> tracker_;
  RobotState state_;
  RunResult result_;
  std::chrono::steady_clock::time_point wall_start_;
  double t_ = 0.0;
  LegEnd end_ = LegEnd::mission_over;
  bool over_ = false;
};

MissionRunner::MissionRunner(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                             const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                             const RunOptions& options)
    : sim_(std::make_unique<Simulation>(model, world, rules, mission, initial, schedule,
                                        checked(model, mission, schedule, options))) {}

MissionRunner::~MissionRunner() = default;

LegEnd MissionRunner::drive_leg(const LegGuidance& guidance) { return sim_->drive(guidance); }
void MissionRunner::end(Outcome outcome, std::string message) { sim_->end(outcome, std::move(message)); }
const RobotState& MissionRunner::state() const { return sim_->state(); }
FaultSet MissionRunner::known_faults() const { return sim_->known_faults(); }
double MissionRunner::time_s() const { return sim_->time_s(); }
double MissionRunner::time_left_s() const { return sim_->time_left_s(); }
bool MissionRunner::over() const { return sim_->over(); }
const RunResult& MissionRunner::result() const { return sim_->result(); }
RunResult MissionRunner::finish() && { return sim_->take_result(); }

}  // namespace faultnav
