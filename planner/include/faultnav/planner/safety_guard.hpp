#pragma once
//! The safety layer under every planner and tracker: a command is let through only when,
//! after one control period of it, the robot can still coast to rest without coming closer
//! than a margin to any obstacle or the boundary. Otherwise the wheels get no torque.
//!
//! Why coasting: with no torque on any wheel the robot moves the same whichever wheels have
//! failed (a failed wheel gives no torque anyway) and the viscous wheel friction brings every
//! twist to rest. So the check holds when the FDI has not reported a fault, or when the
//! controller's model of the fault set is wrong; an active brake through the believed
//! allocation would not. A wrong mass or friction lengthens the coast, which
//! SafetyParameters::coast_stretch allows for (see `--plant-robot`).

#include <cstdint>
#include <string_view>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/local_clearance.hpp"
#include "faultnav/core/parameter_table.hpp"
#include "faultnav/core/span.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"
#include "faultnav/robot/robot_scale.hpp"

namespace faultnav {

struct SafetyParameters {
  bool enabled = true;
  double margin_m = 0.02;         //!< clearance a coast to rest must keep
  double coast_step_s = 0.05;     //!< step of the coast's prediction where it has no closed form
  double longest_coast_s = 10.0;  //!< a coast still moving after this is unsafe
  double rest_speed_mps = 0.005;  //!< below this (and its yaw rate over the footprint radius) the robot is at rest
  //! A coast is taken to go this much farther than the model predicts: a plant heavier or with
  //! less wheel friction than believed coasts longer (1.7: 70 % more mass, or 41 % less friction).
  double coast_stretch = 1.7;
  //! A withheld command is tried at half its torques, then half again, this many times before
  //! the wheels get none: a gentler command keeps the robot moving where the full one is unsafe.
  int halvings = 2;
};

//! Every number of SafetyParameters, once: name, OMPL name, unit kind, range and doc line.
//! validate(), scaled() and the fuzzy planner's OMPL parameters read it.
[[nodiscard]] span<const Parameter<SafetyParameters>> safety_parameter_table();

//! Throws faultnav::Error naming the field.
void validate(const SafetyParameters& params, std::string_view source);

//! The distances, times and speeds of `params` scaled to a robot by their kinds in
//! safety_parameter_table() (see robot_scale.hpp).
[[nodiscard]] SafetyParameters scaled(SafetyParameters params, const RobotScale& scale);

//! What the guard let through of a command.
struct GuardedCommand {
  WheelVector torques_Nm = WheelVector::Zero();
  bool cut = false;       //!< halved or withheld
  bool withheld = false;  //!< no torque at all: the wheels coast
};

class SafetyGuard {
 public:
  SafetyGuard(const MecanumModel& model, const CollisionWorld& world, SafetyParameters params);

  //! Coasting from `state` keeps `floor_m` to every obstacle and the boundary until rest.
  [[nodiscard]] bool coast_is_safe(RobotState state, double floor_m) const;

  //! `commanded` torques for `period_s`, then a coast, keep the margin, or (already inside it)
  //! do not come closer than `clearance_m`, the clearance now: with the wheels the controller
  //! believes failed given none, and with any other wheels failed too (unreported faults;
  //! within twice the margin these need keep only half the margin).
  //! `clearance_m` must not exceed the true clearance (exact, or a lower bound such as the
  //! clearance grid's): the check starts from it.
  [[nodiscard]] bool command_is_safe(const RobotState& state, const WheelVector& commanded, FaultSet believed_failed,
                                     double period_s, double clearance_m) const;

  //! `commanded`, or the first of its halvings (SafetyParameters::halvings) that
  //! command_is_safe passes, or no torque; `commanded` unchanged when the guard is off.
  [[nodiscard]] GuardedCommand guard(const RobotState& state, const WheelVector& commanded, FaultSet believed_failed,
                                     double period_s, double clearance_m) const;

  //! How far any footprint point can still move while coasting from `twist`: an upper bound for
  //! the believed model, × coast_stretch.
  [[nodiscard]] double coast_reach_m(const Twist2& twist) const;

  //! The fastest drive along `body_direction` (a unit vector in the body frame, no turn) whose
  //! coast, stretched by coast_stretch, moves the robot no more than `room_m`: a tracker that
  //! closes on an obstacle no faster than this for the clearance less the margin leaves the
  //! guard nothing to withhold.
  [[nodiscard]] double stoppable_speed_mps(const Eigen::Vector2d& body_direction, double room_m) const;

  [[nodiscard]] const SafetyParameters& parameters() const { return params_; }

 private:
  [[nodiscard]] bool at_rest(const Twist2& twist) const;
  [[nodiscard]] double coast_floor_m(double clearance_m) const;
  //! The same for a fault set with more failed wheels than the believed one.
  [[nodiscard]] double unreported_floor_m(double clearance_m) const;
  //! How far any footprint point can move during `commanded` for a period and the coast after.
  [[nodiscard]] double command_reach_m(const RobotState& state, const WheelVector& commanded, double period_s) const;
  //! The clearance (the caller's, else the grid's bound) leaves `floor_m` after moving `reach_m`.
  [[nodiscard]] bool clear_for_reach(const RobotState& state, double reach_m, double floor_m, double clearance_m) const;
  //! The clearance near `state` for motions that reach at most `reach_m`.
  [[nodiscard]] LocalClearance near(const RobotState& state, double reach_m) const;
  //! command_is_safe past its first bound, with the clearance near the state.
  [[nodiscard]] bool command_is_safe_near(const RobotState& state, const WheelVector& commanded,
                                          FaultSet believed_failed, double period_s, double clearance_m,
                                          const LocalClearance& local) const;
  //! command_is_safe for every fault set at once, by a bound (separable models); false is no verdict.
  [[nodiscard]] bool middle_coast_is_safe(const RobotState& state, const WheelVector& commanded,
                                          FaultSet believed_failed, std::uint8_t may_fail, double period_s,
                                          double floor_m, double clearance_m, const LocalClearance& local) const;
  //! coast_is_safe, knowing the clearance at `state` is at least `clearance_bound_m`.
  [[nodiscard]] bool coast_is_safe(RobotState state, double floor_m, double clearance_bound_m,
                                   const LocalClearance& local) const;
  //! coast_is_safe for a separable model, in closed form and sampled where the clearance last
  //! measured runs out (no prediction steps).
  [[nodiscard]] bool closed_form_coast_is_safe(const RobotState& start, double floor_m, double clearance_bound_m,
                                               const LocalClearance& local) const;
  //! coast_is_safe for a separable model, checked along the line of the coast's velocity to the
  //! stretched distance with the allowance for its turn (sufficient, false is no verdict).
  [[nodiscard]] bool line_coast_is_safe(const RobotState& start, double floor_m, double clearance_bound_m,
                                        const LocalClearance& local) const;
  //! The clearance at the closed-form coast's last pose.
  [[nodiscard]] double end_clearance(const RobotState& start, const Eigen::Vector2d& velocity,
                                     const LocalClearance& local) const;
  [[nodiscard]] double footprint_displacement_m(const Pose2& from, const Pose2& to) const;

  const MecanumModel* model_;
  const CollisionWorld* world_;
  SafetyParameters params_;
  double step_s_;
  double footprint_radius_m_;
  double decay_rate_per_s_;  // kinetic energy decays at least as e^{-2 μ t} while coasting
  Eigen::Matrix<double, 3, 4> twist_change_per_torque_ = Eigen::Matrix<double, 3, 4>::Zero();  // |M⁻¹ J⁻ᵀ|
  double coriolis_mass_share_ = 0.0;  // m / min(M_xx, M_yy): the Coriolis force's share of the mass
  double reach_weight_ = 0.0;         // wᵀ M⁻¹ w, w = (1, 1, R)
  bool separable_ = false;            // M_b, D_b diagonal, equal in x and y: |v| and ω decay apart
  double linear_decay_per_s_ = 0.0;
  double yaw_decay_per_s_ = 0.0;
  double linear_coast_s_ = 0.0;      // 1 / linear_decay_per_s_: multiplied on the hot path
  double yaw_coast_s_ = 0.0;         // 1 / yaw_decay_per_s_
  double chassis_mass_share_ = 1.0;  // κ = m / M_l
  static constexpr int kMostCoastSamples = 32;
};

}  // namespace faultnav
