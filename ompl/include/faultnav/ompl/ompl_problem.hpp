#pragma once
//! A faultnav mission as an OMPL problem, geometric (SE(2)) or kinodynamic (SE(2) × body
//! twist, controls = the four wheel torques), so that faultnav's planner and OMPL's planners
//! solve the same problem with the same geometry and the same robot model.

#include <memory>
#include <string_view>

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/geometric/SimpleSetup.h>

#include "faultnav/core/parameter_table.hpp"
#include "faultnav/ompl/ompl_validity.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"
#include "faultnav/scene/scenario.hpp"

namespace faultnav {

//! Reached when the robot centre is within `tolerance_m` of a point; any heading, any
//! velocity. Samples valid goal states (random heading, robot at rest), at most 36 of them.
//! Throws faultnav::Error for a non-finite position or a tolerance not finite and positive.
class PositionGoal : public ompl::base::GoalSampleableRegion {
 public:
  PositionGoal(const ompl::base::SpaceInformationPtr& si, Eigen::Vector2d position_m, double tolerance_m);
  double distanceGoal(const ompl::base::State* state) const override;
  void sampleGoal(ompl::base::State* state) const override;
  unsigned int maxSampleCount() const override;
  [[nodiscard]] const Eigen::Vector2d& position_m() const { return position_m_; }

 private:
  Eigen::Vector2d position_m_;
  mutable ompl::RNG rng_;
};

//! Projects any faultnav state (SE(2), or compound with SE(2) first) on its planar position:
//! the projection KPIECE, EST and PDST discretize.
class PlanarProjection : public ompl::base::ProjectionEvaluator {
 public:
  PlanarProjection(const ompl::base::StateSpace* space, const Bounds2& bounds, double cell_size_m);
  unsigned int getDimension() const override { return 2; }
  void defaultCellSizes() override;
  void project(const ompl::base::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override;

 private:
  double cell_size_m_;
};

//! The robot state in a kinodynamic state: (SE(2) pose, RealVector(3) body twist).
[[nodiscard]] RobotState robot_state_of(const ompl::base::State* state);
void set_robot_state(ompl::base::State* state, const RobotState& robot);

//! Integrates faultnav's dynamics under constant wheel torques: RK4 steps of at most
//! `max_integration_step_s` (0: 10 ms or the robot's stable step, whichever is shorter; a
//! longer step than the stable one is refused), torques limited as the closed loop limits them (|τ| ≤ τ_max,
//! wheel speed limit) and the failed wheels unactuated.
class WheelTorquePropagator : public ompl::control::StatePropagator {
 public:
  WheelTorquePropagator(const ompl::control::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
                        FaultSet faults, double max_integration_step_s = 0.0);
  void propagate(const ompl::base::State* state, const ompl::control::Control* control, double duration,
                 ompl::base::State* result) const override;
  [[nodiscard]] FaultSet faults() const { return faults_; }
  //! The torques a control really applies in `state` (limits, failed wheels).
  [[nodiscard]] WheelVector applied_torques(const RobotState& state, const ompl::control::Control* control) const;

 private:
  std::shared_ptr<const MecanumModel> model_;
  FaultSet faults_;
  double max_integration_step_s_;
};

//! Footprint valid (SE2ValidityChecker) and the twist within the state space's bounds.
class KinodynamicValidityChecker : public SE2ValidityChecker {
 public:
  using SE2ValidityChecker::SE2ValidityChecker;
  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const ompl::base::State* state, double& dist) const override;
};

struct KinodynamicSettings {
  double propagation_step_s = 0.02;  //!< = the closed loop's control period
  unsigned int min_control_steps = 5;
  unsigned int max_control_steps = 50;
  double max_integration_step_s = 0.0;  //!< 0: follow the robot (faultnav::integration_step_s)
  double projection_cell_m = 1.0;
};

//! SE(2) with its position bounded by `bounds` (the space of every faultnav setup).
[[nodiscard]] std::shared_ptr<ompl::base::SE2StateSpace> planar_space(const Bounds2& bounds);

//! KinodynamicSettings described once: what validate() reads.
[[nodiscard]] span<const Parameter<KinodynamicSettings>> kinodynamic_settings_table();

//! Throws faultnav::Error naming the field: one outside its table range, or min_control_steps
//! above max_control_steps.
void validate(const KinodynamicSettings& settings, std::string_view source);

//! SE(2) over the world's bounds with faultnav's validity and motion checkers, start and a
//! PositionGoal from the mission. Optimizing planners stop at their first solution (cost
//! threshold ∞), so "time" is time to first solution for every planner. Throws faultnav::Error
//! naming the field for a non-finite start or goal, or a goal tolerance that is not finite and
//! positive (a start in collision is OMPL's to report: solve() gives INVALID_START).
[[nodiscard]] std::shared_ptr<ompl::geometric::SimpleSetup> make_geometric_setup(
    std::shared_ptr<const CollisionWorld> world, const Mission& mission, double goal_tolerance_m);

//! SE(2) × twist (|v| within 1.5 × the top speed, |ω| within 1.5 × the top yaw rate),
//! controls = 4 wheel torques in ±τ_max, WheelTorquePropagator for the fault set. Throws
//! faultnav::Error naming the field as make_geometric_setup does, and for bad settings.
[[nodiscard]] std::shared_ptr<ompl::control::SimpleSetup> make_control_setup(
    std::shared_ptr<const MecanumModel> model, std::shared_ptr<const CollisionWorld> world, const Mission& mission,
    FaultSet faults, double goal_tolerance_m, const KinodynamicSettings& settings = {});

}  // namespace faultnav
