#pragma once
//! The paper's controller: two Sugeno inferences combined like a potential field,
//! τ = Γ(F_att + μ F_rep), μ = α when D_O ≤ d_o, else 0 (eqs. 14–15).
//!
//! How the fuzzy outputs become torques (the paper leaves it open): both rule bases output a
//! normalised steering command in [−1, 1]. Their sum s = u_att + μ u_rep sets the yaw rate
//! ω = s ω_max, and the robot drives at speed v along its *drive direction* d: body x when the
//! healthy wheels can translate along x (S1, S2, S4), body y for S3, the commandable body
//! diagonal for S5 — "the direction it can still drive". Angles to goal and obstacle are
//! measured from d. A twist loop turns (v d, ω) into a generalized force
//! F = D_b ξ* + C(ξ)ξ + M_b K (ξ* − ξ), and Γ, the least-squares allocation on the wheels the
//! FDI reports healthy, turns F into wheel torques within τ_max.
//!
//! Not in the paper (see the README): S3/S4 turns carry the sideways velocity their healthy
//! wheels make and the robot drives with its turning pivot trailing; it faces the goal before
//! driving when no obstacle is near; near obstacles the closing speed is limited, commands are
//! checked by a short look-ahead (with an escape manoeuvre), and the avoidance side for an
//! obstacle in front is kept.

#include <filesystem>
#include <limits>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/core/parameter_table.hpp"
#include "faultnav/core/span.hpp"
#include "faultnav/fuzzy/sugeno.hpp"
#include "faultnav/robot/allocation.hpp"
#include "faultnav/robot/drive_kinematics.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/robot_scale.hpp"

namespace faultnav {

struct ControllerParameters {
  double influence_range_m = 1.5;   //!< d_o: the obstacle controller acts within it
  double repulsion_gain = 1.0;      //!< α
  double max_speed_mps = 0.8;       //!< capped further by what the healthy wheels allow
  double max_yaw_rate_radps = 0.8;  //!< ω at steering command ±1
  double goal_slow_radius_m = 2.0;  //!< speed falls linearly inside it
  //! Speed shaping while driving to the goal: the goal and steering factors never fall below
  //! slowest_speed_fraction; steering |s| takes turn_slowdown × |s| off the speed.
  double slowest_speed_fraction = 0.15;
  double turn_slowdown = 0.8;
  //! Following a route segment: |heading error| [rad] takes segment_turn_slowdown_per_rad ×
  //! it off the speed, never below segment_slowest_speed_fraction.
  double segment_turn_slowdown_per_rad = 1.5;
  double segment_slowest_speed_fraction = 0.1;
  //! The closing-speed limit acts when the obstacle's bearing has a cosine above this (it is
  //! ahead rather than beside the robot).
  double closing_cosine_threshold = 0.05;
  double twist_gain_per_s = 4.0;  //!< K of the twist loop
  //! The twist loop settles the yaw rate at K plus the rate the wheel friction slows it by
  //! ((M⁻¹D)_θθ); where the friction gives less than this × K, the yaw's K is raised by the
  //! difference (every robot in robot/ has at least 1.57 K: slippery wheels steered too late).
  double least_yaw_damping_factor = 0.5;
  double speed_margin = 0.8;  //!< fraction of the fault set's top speed used
  //! Drive backwards (where the fault set may) when the goal lies this far off the drive axis.
  double reverse_angle_rad = 2.6;  // ~150°
  //! Toward an obstacle ahead, the closing speed is at most this × (D_O − stop_margin_m).
  double approach_gain_per_s = 0.6;
  double stop_margin_m = 0.08;
  //! Within this clearance each command is checked by a look-ahead of look_ahead_time_s.
  double look_ahead_range_m = 0.6;
  double look_ahead_time_s = 0.5;
  //! An obstacle within ±frontal_angle_rad of the drive direction and frontal_range_m is "in
  //! front": the obstacle controller's output is at least frontal_minimum in size.
  double frontal_angle_rad = 1.2;  // ±70°
  double frontal_range_m = 1.0;
  double frontal_minimum = 0.7;
  int escape_steps = 60;               //!< control periods an escape manoeuvre lasts
  double escape_speed_fraction = 0.4;  //!< of the top speed and yaw rate, while escaping
  double align_angle_rad = 0.6;        //!< turn before driving when the goal is this far off
  //! Following a route segment: stop at its end with this deceleration. A vertex may be a few
  //! centimetres from a wall; braking for it harder than the robot coasts makes the safety layer
  //! withhold the drive (at 0.3, 1.2 % of the omniRob's periods from the bookstore's entrance).
  double segment_stop_deceleration_mps2 = 0.2;
  //! Turning to a heading: yaw rate per radian of error, and the cap for a pivot off centre
  //! (S3/S4 turn about their pivot only in steady state; a slow turn keeps its drift small).
  double heading_gain_per_s = 2.0;
  double offset_pivot_yaw_rate_radps = 0.25;
  //! The rule bases' metre: distances go into them divided by this, so that rules written for
  //! the omniRob (1.0) read "near" and "far" relative to a smaller or larger robot.
  double rule_length_unit_m = 1.0;
};

//! Every field of ControllerParameters, once: its name, OMPL name, unit kind, range and doc line.
//! validate(), scaled() and the fuzzy planner's OMPL parameters read it.
[[nodiscard]] span<const Parameter<ControllerParameters>> controller_parameter_table();

//! `reference` (a value tuned on the omniRob) scaled to a robot of `scale` as its kind says
//! (UnitKind).
[[nodiscard]] double scaled_value(UnitKind kind, double reference, const RobotScale& scale);

//! Each field of `value` that `table` describes and that scales with the robot, scaled by its kind.
template <typename Struct>
[[nodiscard]] Struct scaled_by_table(span<const Parameter<Struct>> table, Struct value, const RobotScale& scale) {
  for (const Parameter<Struct>& e : table) {
    if (e.scales_with_robot) e.set(value, scaled_value(e.kind, e.get(value), scale));
  }
  return value;
}

//! Every dimensional field of `params` scaled to a robot of `scale` by its kind in
//! controller_parameter_table(); angles, fractions and factors stay.
[[nodiscard]] ControllerParameters scaled(ControllerParameters params, const RobotScale& scale);

//! The defaults for `robot`: ControllerParameters{} (tuned on the omniRob) scaled to it.
[[nodiscard]] ControllerParameters controller_parameters_for(const RobotParameters& robot);

//! Throws faultnav::Error naming the field when a parameter is outside its table range.
void validate(const ControllerParameters& params, std::string_view source);

//! The controller's speed cap along the drive direction with `faults` failed: max_speed_mps,
//! or speed_margin × the steady top speed the healthy wheels allow there, whichever is lower.
[[nodiscard]] double drive_speed_cap_mps(const MecanumModel& model, const ControllerParameters& params,
                                         FaultSet faults);

//! The two rule bases (MATLAB .fis files).
struct FuzzyRuleBases {
  SugenoEngine run_to_goal;         //!< (angle to goal, distance to goal) → steering
  SugenoEngine obstacle_avoidance;  //!< (angle to goal, distance to obstacle, angle to obstacle) → steering
  //! Loads run_to_goal.fis and obstacle_avoidance.fis from a directory and checks their shape.
  static FuzzyRuleBases load(const std::filesystem::path& directory);
  //! The shipped rule bases (planner/rules under data_dir()).
  static FuzzyRuleBases load_shipped();
};

//! What one control step decided, for logs and plots.
struct ControlCommand {
  WheelVector torques_Nm = WheelVector::Zero();
  BodyVector desired_twist = BodyVector::Zero();
  double angle_to_goal_rad = 0.0;  //!< from the drive direction
  double distance_to_goal_m = 0.0;
  double attraction = 0.0;  //!< u_att
  double repulsion = 0.0;   //!< u_rep (0 outside d_o)
  double mu = 0.0;          //!< α or 0
};

class FaultTolerantController {
 public:
  //! With a world, each command is checked by looking ahead: a twist whose predicted footprint
  //! would come closer than the stop margin to an obstacle is replaced by a safer one (turn in
  //! place, back off, or stop).
  //! Lifetimes: the controller keeps references to `model`, `rules` and `world` (not copies, so
  //! that many controllers share one world); they must outlive it. `params` is copied.
  //! Rvalue arguments are refused at compile time for that reason.
  FaultTolerantController(MecanumModel&&, const FuzzyRuleBases&, ControllerParameters,
                          const CollisionWorld* = nullptr) = delete;
  FaultTolerantController(const MecanumModel&, FuzzyRuleBases&&, ControllerParameters,
                          const CollisionWorld* = nullptr) = delete;
  FaultTolerantController(const MecanumModel& model, const FuzzyRuleBases& rules, ControllerParameters params,
                          const CollisionWorld* world = nullptr);
  //! Switches Γ and the drive direction to what the wheels `faults` leave (FDI's report).
  void set_known_faults(FaultSet faults);
  [[nodiscard]] FaultSet known_faults() const { return faults_; }
  //! Body-frame drive direction currently in use.
  [[nodiscard]] Eigen::Vector2d drive_direction() const { return direction_sign_ * kinematics_.drive_axis; }
  //! One period of the paper's controller. Of an obstacle farther than influence_range_m (d_o)
  //! only that it is farther is read, not its distance or bearing: the closed loop passes a
  //! lower bound there instead of an exact query.
  [[nodiscard]] ControlCommand compute(const RobotState& state, const Eigen::Vector2d& goal,
                                       const NearestObstacle& nearest);
  [[nodiscard]] const DriveKinematics& kinematics() const { return kinematics_; }

  //! Route following (hybrid planner), for a route checked for these kinematics: the pivot
  //! moves along the segment `from`→`to` with the drive axis signed by `sign`, steered by the
  //! Run-To-Goal rule base toward a point `look_ahead_m` ahead on the segment. It slows to
  //! stop at `to`, and drives no faster than `max_speed_mps`. The obstacle controller stays off:
  //! the route already keeps the clearance, and its repulsion would push the robot off it where
  //! the margin is a few centimetres.
  [[nodiscard]] ControlCommand follow_segment(const RobotState& state, const Eigen::Vector2d& from,
                                              const Eigen::Vector2d& to, double sign, double look_ahead_m,
                                              double max_speed_mps = std::numeric_limits<double>::infinity());
  //! Turns about the pivot to `heading_rad` (the shorter way).
  [[nodiscard]] ControlCommand turn_to(const RobotState& state, double heading_rad);
  //! Brakes toward rest with the wheels it knows to be healthy.
  [[nodiscard]] ControlCommand hold(const RobotState& state) const;

 private:
  const MecanumModel* model_;
  const FuzzyRuleBases* rules_;
  const CollisionWorld* world_;
  [[nodiscard]] double predicted_clearance(const RobotState& state, const BodyVector& candidate,
                                           double clearance) const;
  [[nodiscard]] BodyVector escape_move(const RobotState& state, const Eigen::Vector2d& drive, double clearance) const;
  double add_repulsion(const NearestObstacle& nearest, double drive_angle, ControlCommand& cmd);
  [[nodiscard]] double speed_for(const ControlCommand& cmd, double steering, double obstacle_angle,
                                 const NearestObstacle& nearest) const;
  [[nodiscard]] BodyVector safe_twist(const RobotState& state, const BodyVector& desired, const Eigen::Vector2d& drive,
                                      double clearance);
  // The twist loop: desired twist → allocated, saturated wheel torques.
  void apply_twist_loop(const RobotState& state, ControlCommand& cmd) const;
  ControllerParameters params_;
  FaultSet faults_;
  Eigen::Matrix<double, 4, 3> allocation_ = Eigen::Matrix<double, 4, 3>::Zero();
  DriveKinematics kinematics_;
  double direction_sign_ = 1.0;
  double speed_cap_mps_ = 0.0;
  double yaw_cap_radps_ = 0.0;
  // The twist loop's gain per body axis: K, the yaw's raised where the wheel friction is low.
  Eigen::Vector3d twist_gain_per_s_ = Eigen::Vector3d::Zero();
  double avoid_side_ = 0.0;  // −1 right, +1 left, 0 none: kept while an obstacle is ahead
  int escape_steps_ = 0;     // control periods left in an escape manoeuvre
};

}  // namespace faultnav
