#include "faultnav/planner/fault_tolerant_controller.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "faultnav/core/data_dir.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/fuzzy/fis_io.hpp"

namespace faultnav {

ControllerParameters controller_parameters_for(const RobotParameters& robot) {
  return scaled(ControllerParameters{}, robot_scale(robot));
}

FuzzyRuleBases FuzzyRuleBases::load_shipped() {
  return load(find_data_file("planner/rules"));
}

FuzzyRuleBases FuzzyRuleBases::load(const std::filesystem::path& directory) {
  const auto rtg_path = directory / "run_to_goal.fis";
  const auto oa_path = directory / "obstacle_avoidance.fis";
  FuzzyRuleBases rules{SugenoEngine(load_fis(rtg_path)), SugenoEngine(load_fis(oa_path))};
  if (rules.run_to_goal.system().inputs.size() != 2 || rules.run_to_goal.system().outputs.size() != 1) {
    throw Error(
        fmt::format("{}: Run-To-Goal needs 2 inputs (angle, distance to goal) and 1 output", rtg_path.string()));
  }
  if (rules.obstacle_avoidance.system().inputs.size() != 3 || rules.obstacle_avoidance.system().outputs.size() != 1) {
    throw Error(
        fmt::format("{}: obstacle avoidance needs 3 inputs (angle to goal, distance and angle to obstacle) and "
                    "1 output",
                    oa_path.string()));
  }
  return rules;
}

FaultTolerantController::FaultTolerantController(const MecanumModel& model, const FuzzyRuleBases& rules,
                                                 ControllerParameters params, const CollisionWorld* world)
    : model_(&model), rules_(&rules), world_(world), params_(params) {
  validate(params_, "controller parameters");
  // Coasting, the yaw rate slows at (M⁻¹D)_θθ and the loop adds K. A robot with slippery wheels
  // gets from the loop what its friction does not give, so that it steers as promptly. (Not the
  // translations: an S3/S4 robot cannot correct its sideways drift, and the allocation turns a
  // stronger pull on it into yaw.)
  const double yaw_friction_rate = (model.body_mass_matrix().inverse() * model.body_damping_matrix())(2, 2);
  const double k = params_.twist_gain_per_s;
  twist_gain_per_s_ = {k, k, k + std::max(0.0, params_.least_yaw_damping_factor * k - yaw_friction_rate)};
  set_known_faults(FaultSet{});
}

namespace {
// Top speed along a unit body twist in steady state (F = D_b ξ): τ_max over the largest wheel
// torque the allocation needs for it.
double steady_top_speed(const MecanumModel& model, const Eigen::Matrix<double, 4, 3>& allocation,
                        const BodyVector& unit_twist) {
  const double peak = (allocation * (model.body_damping_matrix() * unit_twist)).cwiseAbs().maxCoeff();
  return peak > 0.0 ? model.parameters().max_wheel_torque_Nm / peak : 0.0;
}
}  // namespace

double drive_speed_cap_mps(const MecanumModel& model, const ControllerParameters& params, FaultSet faults) {
  const Eigen::Vector2d drive = drive_kinematics(model, faults).drive_axis;
  return std::min(params.max_speed_mps, params.speed_margin * steady_top_speed(model, allocation_matrix(model, faults),
                                                                               BodyVector(drive.x(), drive.y(), 0.0)));
}

void FaultTolerantController::set_known_faults(FaultSet faults) {
  faults_ = faults;
  allocation_ = allocation_matrix(*model_, faults);
  const Eigen::Vector2d previous = kinematics_.drive_axis;
  kinematics_ = drive_kinematics(*model_, faults);
  if (kinematics_.drive_axis != previous) direction_sign_ = 1.0;  // (the pivot rule below may reverse it)
  if (!kinematics_.reversible) direction_sign_ = kinematics_.preferred_sign;
  const Eigen::Vector2d& drive = kinematics_.drive_axis;
  const Eigen::Vector2d& lateral = kinematics_.turn_lateral_mps_per_radps;
  // Top speed along the drive direction and top yaw rate, from steady state: F = D_b ξ.
  speed_cap_mps_ =
      std::min(params_.max_speed_mps,
               params_.speed_margin * steady_top_speed(*model_, allocation_, BodyVector(drive.x(), drive.y(), 0.0)));
  yaw_cap_radps_ = std::min(
      params_.max_yaw_rate_radps,
      params_.speed_margin * steady_top_speed(*model_, allocation_, BodyVector(lateral.x(), lateral.y(), 1.0)));
}

// The robot does not follow a command at once, and an under-actuated one cannot follow it
// exactly: predict with the mean of the current twist and the steady twist the healthy wheels
// really produce for the candidate (e.g. an S4 robot skids sideways as it turns).
double FaultTolerantController::predicted_clearance(const RobotState& state, const BodyVector& candidate,
                                                    double clearance) const {
  const BodyVector twist = 0.5 * (to_vector(state.twist) + kinematics_.realizable * candidate);
  Pose2 p = state.pose;
  constexpr int kSteps = 5;
  const double dt = params_.look_ahead_time_s / kSteps;
  for (int k = 0; k < kSteps; ++k) {
    const Eigen::Vector3d w = body_to_world(p.theta_rad, twist);
    p = {p.x_m + dt * w.x(), p.y_m + dt * w.y(), p.theta_rad + dt * w.z()};
  }
  return world_ == nullptr ? clearance : world_->clearance(p);
}

// Escape: the realizable move that opens the most clearance: back or forth along the drive
// axis, turning, or — where the wheels allow — sideways.
BodyVector FaultTolerantController::escape_move(const RobotState& state, const Eigen::Vector2d& drive,
                                                double clearance) const {
  const double v = params_.escape_speed_fraction * speed_cap_mps_;
  const double w = params_.escape_speed_fraction * yaw_cap_radps_;
  const Eigen::Vector2d side(-drive.y(), drive.x());
  const Eigen::Vector2d& lateral = kinematics_.turn_lateral_mps_per_radps;
  std::vector<BodyVector> moves;
  for (const double sv : {-1.0, 1.0}) {
    for (const double sw : {-1.0, 0.0, 1.0}) {
      moves.emplace_back(sv * v * drive.x() + sw * w * lateral.x(), sv * v * drive.y() + sw * w * lateral.y(), sw * w);
    }
    const BodyVector sideways(sv * v * side.x(), sv * v * side.y(), 0.0);
    if ((kinematics_.realizable * sideways - sideways).norm() < 1e-6 * v) moves.push_back(sideways);
    moves.emplace_back(sv * w * lateral.x(), sv * w * lateral.y(), sv * w);
  }
  BodyVector best = BodyVector::Zero();
  double best_clearance = clearance;
  for (const auto& m : moves) {
    const double ahead = predicted_clearance(state, m, clearance);
    if (ahead > best_clearance) {
      best_clearance = ahead;
      best = m;
    }
  }
  return best;
}

BodyVector FaultTolerantController::safe_twist(const RobotState& state, const BodyVector& desired,
                                               const Eigen::Vector2d& drive, double clearance) {
  // Turning swings the footprint's corners by |ω| R, and an under-actuated robot skids; so
  // near an obstacle the command is simulated kinematically over a short horizon and checked.
  const double floor_m = std::min(clearance, params_.stop_margin_m);
  const auto safe = [&](const BodyVector& c) {
    const double ahead = predicted_clearance(state, c, clearance);
    return ahead >= floor_m && (ahead >= clearance || ahead >= params_.stop_margin_m);
  };
  // When neither the command, nor a slower one, nor turning in place is safe, escape for a
  // while, ignoring the fuzzy command.
  if (escape_steps_ > 0) {
    --escape_steps_;
    return escape_move(state, drive, clearance);
  }
  for (const BodyVector& c : {desired, BodyVector(0.5 * desired.x(), 0.5 * desired.y(), desired.z()),
                              BodyVector(desired.z() * kinematics_.turn_lateral_mps_per_radps.x(),
                                         desired.z() * kinematics_.turn_lateral_mps_per_radps.y(), desired.z())}) {
    if (safe(c)) return c;
  }
  escape_steps_ = params_.escape_steps;
  return escape_move(state, drive, clearance);
}

// The obstacle-avoidance rule base's repulsion and gain into `cmd`, with the deadlock breaker;
// the obstacle's angle from the drive direction (0 when out of range).
double FaultTolerantController::add_repulsion(const NearestObstacle& nearest, double drive_angle, ControlCommand& cmd) {
  if (nearest.distance_m > params_.influence_range_m) {
    avoid_side_ = 0.0;
    return 0.0;
  }
  const double obstacle_angle = wrap_angle(nearest.bearing_rad - drive_angle);
  const std::array<double, 3> oa_in{cmd.angle_to_goal_rad, nearest.distance_m / params_.rule_length_unit_m,
                                    obstacle_angle};
  cmd.repulsion = rules_->obstacle_avoidance.evaluate(oa_in);
  cmd.mu = params_.repulsion_gain;
  // Deadlock breaker: with an obstacle in front, the rules pass it on the goal's side, so
  // their output changes sign as the goal crosses the drive axis and can cancel the
  // attraction exactly. The side chosen first is kept until the obstacle is out of range.
  if (std::abs(obstacle_angle) < params_.frontal_angle_rad && nearest.distance_m < params_.frontal_range_m) {
    if (avoid_side_ == 0.0) avoid_side_ = cmd.repulsion < 0.0 ? -1.0 : 1.0;
    cmd.repulsion = avoid_side_ * std::max(std::abs(cmd.repulsion), params_.frontal_minimum);
  }
  return obstacle_angle;
}

// Speed: slower near the goal, when steering hard, and with an obstacle close ahead.
double FaultTolerantController::speed_for(const ControlCommand& cmd, double steering, double obstacle_angle,
                                          const NearestObstacle& nearest) const {
  const double goal_factor =
      std::clamp(cmd.distance_to_goal_m / params_.goal_slow_radius_m, params_.slowest_speed_fraction, 1.0);
  const double turn_factor = std::max(params_.slowest_speed_fraction, 1.0 - params_.turn_slowdown * std::abs(steering));
  // Approaching an obstacle, the closing speed v cos(φ_o) is limited to what can still stop
  // short of it, k (D_O − margin): the rule bases steer, this keeps a late turn from touching,
  // while driving along a wall beside the robot stays free. (Skids are left to the look-ahead.)
  double obstacle_factor = 1.0;
  if (cmd.mu > 0.0) {
    const double closing = std::cos(obstacle_angle);
    if (closing > params_.closing_cosine_threshold) {
      const double stop_speed = params_.approach_gain_per_s * (nearest.distance_m - params_.stop_margin_m) / closing;
      obstacle_factor = std::clamp(stop_speed / std::max(speed_cap_mps_, 1e-9), 0.0, 1.0);
    }
  }
  // As the paper's flow chart starts: face the goal first (turn on the spot, or about the
  // point the healthy wheels turn around) when it lies well off the drive direction and no
  // obstacle is near; after a fault switches the drive direction this re-aligns too.
  const double align_factor = (cmd.mu == 0.0 && std::abs(cmd.angle_to_goal_rad) > params_.align_angle_rad) ? 0.0 : 1.0;
  return speed_cap_mps_ * goal_factor * turn_factor * obstacle_factor * align_factor;
}

ControlCommand FaultTolerantController::compute(const RobotState& state, const Eigen::Vector2d& goal,
                                                const NearestObstacle& nearest) {
  ControlCommand cmd;
  const Eigen::Vector2d to_goal = goal - Eigen::Vector2d(state.pose.x_m, state.pose.y_m);
  cmd.distance_to_goal_m = to_goal.norm();
  const double goal_bearing_body = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - state.pose.theta_rad);
  // Drive forward or backward along the drive axis: reverse only when the goal lies well
  // behind and no obstacle is near (reversing while avoiding one makes the robot dither).
  const double axis_angle = std::atan2(kinematics_.drive_axis.y(), kinematics_.drive_axis.x());
  const double current_error =
      wrap_angle(goal_bearing_body - axis_angle - (direction_sign_ > 0 ? 0.0 : std::numbers::pi));
  if (kinematics_.reversible && std::abs(current_error) > params_.reverse_angle_rad &&
      nearest.distance_m > params_.influence_range_m) {
    direction_sign_ = -direction_sign_;
  }
  const Eigen::Vector2d d = direction_sign_ * kinematics_.drive_axis;
  const double drive_angle = std::atan2(d.y(), d.x());
  cmd.angle_to_goal_rad = wrap_angle(goal_bearing_body - drive_angle);

  const std::array<double, 2> rtg_in{cmd.angle_to_goal_rad, cmd.distance_to_goal_m / params_.rule_length_unit_m};
  cmd.attraction = rules_->run_to_goal.evaluate(rtg_in);
  const double obstacle_angle = add_repulsion(nearest, drive_angle, cmd);
  const double steering = std::clamp(cmd.attraction + cmd.mu * cmd.repulsion, -1.0, 1.0);
  const double speed = speed_for(cmd, steering, obstacle_angle, nearest);
  const double yaw_rate = steering * yaw_cap_radps_;
  cmd.desired_twist = BodyVector(speed * d.x() + yaw_rate * kinematics_.turn_lateral_mps_per_radps.x(),
                                 speed * d.y() + yaw_rate * kinematics_.turn_lateral_mps_per_radps.y(), yaw_rate);
  if (cmd.mu > 0.0 && nearest.distance_m < params_.look_ahead_range_m) {
    cmd.desired_twist = safe_twist(state, cmd.desired_twist, d, nearest.distance_m);
  }

  apply_twist_loop(state, cmd);
  return cmd;
}

void FaultTolerantController::apply_twist_loop(const RobotState& state, ControlCommand& cmd) const {
  // Friction and rotating-frame feed-forward plus a proportional term.
  const BodyVector twist = to_vector(state.twist);
  const double m = model_->parameters().mass_kg;
  const BodyVector coriolis(-m * twist.z() * twist.y(), m * twist.z() * twist.x(), 0.0);
  const BodyVector force = model_->body_damping_matrix() * cmd.desired_twist + coriolis +
                           model_->body_mass_matrix() * twist_gain_per_s_.cwiseProduct(cmd.desired_twist - twist);
  cmd.torques_Nm = saturate_uniformly(allocation_ * force, model_->parameters().max_wheel_torque_Nm);
}

ControlCommand FaultTolerantController::follow_segment(const RobotState& state, const Eigen::Vector2d& from,
                                                       const Eigen::Vector2d& to, double sign, double look_ahead_m,
                                                       double max_speed_mps) {
  ControlCommand cmd;
  const Eigen::Vector2d pivot = world_point(state.pose, kinematics_.pivot_m);
  const Eigen::Vector2d segment = to - from;
  const double length = segment.norm();
  const Eigen::Vector2d along = length > 1e-9 ? Eigen::Vector2d(segment / length) : Eigen::Vector2d::UnitX();
  const double s = std::clamp((pivot - from).dot(along), 0.0, length);
  const double left = length - s;
  // Aim at a point ahead on the segment's line (pure pursuit), also past its end: aiming at the
  // end itself, the bearing would swing as the pivot closes in, and with it the heading.
  const Eigen::Vector2d aim = from + along * (s + look_ahead_m);
  const Eigen::Vector2d to_aim = aim - pivot;
  const double drive_angle = kinematics_.drive_angle_rad(sign);
  cmd.distance_to_goal_m = (to - pivot).norm();
  const double bearing = to_aim.norm() > 1e-6 ? std::atan2(to_aim.y(), to_aim.x()) : std::atan2(along.y(), along.x());
  cmd.angle_to_goal_rad = wrap_angle(bearing - state.pose.theta_rad - drive_angle);
  // The Run-To-Goal rule base steers; "distance" is the look-ahead, so it steers as it does far
  // from the goal.
  const std::array<double, 2> rtg_in{cmd.angle_to_goal_rad,
                                     std::max(cmd.distance_to_goal_m, look_ahead_m) / params_.rule_length_unit_m};
  cmd.attraction = rules_->run_to_goal.evaluate(rtg_in);
  const double steering = std::clamp(cmd.attraction, -1.0, 1.0);
  // Speed: stop at the segment's end (v² = 2 a d with a gentle a), and slow while steering.
  const double stop_speed = std::sqrt(2.0 * params_.segment_stop_deceleration_mps2 * std::max(0.0, left));
  const double turn_factor = std::max(params_.segment_slowest_speed_fraction,
                                      1.0 - params_.segment_turn_slowdown_per_rad * std::abs(cmd.angle_to_goal_rad));
  const double speed = std::min({speed_cap_mps_, stop_speed, max_speed_mps}) * turn_factor;
  const double yaw_rate = steering * yaw_cap_radps_;
  const Eigen::Vector2d d = sign * kinematics_.drive_axis;
  const Eigen::Vector2d& lateral = kinematics_.turn_lateral_mps_per_radps;
  cmd.desired_twist =
      BodyVector(speed * d.x() + yaw_rate * lateral.x(), speed * d.y() + yaw_rate * lateral.y(), yaw_rate);
  apply_twist_loop(state, cmd);
  return cmd;
}

ControlCommand FaultTolerantController::hold(const RobotState& state) const {
  ControlCommand cmd;
  apply_twist_loop(state, cmd);
  return cmd;
}

ControlCommand FaultTolerantController::turn_to(const RobotState& state, double heading_rad) {
  ControlCommand cmd;
  const double error = wrap_angle(heading_rad - state.pose.theta_rad);
  cmd.angle_to_goal_rad = error;
  // Proportional with the rate capped; the gain brakes the turn before the heading is reached.
  // S3/S4 turn about their pivot only in steady state: while the yaw rate changes, their healthy
  // wheels turn them about another point and the pivot drifts (~5 cm per quarter turn at full
  // rate). A slower turn keeps that drift to a centimetre or two.
  const double cap = kinematics_.pivot_m.norm() > 1e-3 ? std::min(yaw_cap_radps_, params_.offset_pivot_yaw_rate_radps)
                                                       : yaw_cap_radps_;
  const double yaw_rate = std::clamp(params_.heading_gain_per_s * error, -cap, cap);
  const Eigen::Vector2d& lateral = kinematics_.turn_lateral_mps_per_radps;
  cmd.desired_twist = BodyVector(yaw_rate * lateral.x(), yaw_rate * lateral.y(), yaw_rate);
  apply_twist_loop(state, cmd);
  return cmd;
}

}  // namespace faultnav
