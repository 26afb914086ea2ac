#include "faultnav/ompl/ompl_problem.hpp"

#include <fmt/format.h>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace oc = ompl::control;

PositionGoal::PositionGoal(const ob::SpaceInformationPtr& si, Eigen::Vector2d position_m, double tolerance_m)
    : ob::GoalSampleableRegion(si), position_m_(std::move(position_m)) {
  if (!std::isfinite(position_m_.x()) || !std::isfinite(position_m_.y())) {
    throw Error(
        fmt::format("PositionGoal: field 'position_m' must be finite, got ({}, {})", position_m_.x(), position_m_.y()));
  }
  require_positive(tolerance_m, "PositionGoal", "tolerance_m");
  setThreshold(tolerance_m);
}

double PositionGoal::distanceGoal(const ob::State* state) const {
  const Pose2 p = pose_of(*si_->getStateSpace(), state);
  return std::hypot(p.x_m - position_m_.x(), p.y_m - position_m_.y());
}

void PositionGoal::sampleGoal(ob::State* state) const {
  // A heading the footprint fits at the goal (tried in random order), the robot at rest.
  const double offset = rng_.uniformReal(0.0, 2.0 * std::numbers::pi);
  for (int k = 0; k < CollisionWorld::kPointHeadings; ++k) {
    const double heading =
        std::remainder(offset + k * 2.0 * std::numbers::pi / CollisionWorld::kPointHeadings, 2.0 * std::numbers::pi);
    const Pose2 pose{position_m_.x(), position_m_.y(), heading};
    if (si_->getStateSpace()->getType() == ob::STATE_SPACE_SE2) {
      auto* se2 = state->as<ob::SE2StateSpace::StateType>();
      se2->setXY(pose.x_m, pose.y_m);
      se2->setYaw(pose.theta_rad);
    } else {
      set_robot_state(state, RobotState{pose, {}});
    }
    if (si_->isValid(state)) return;
  }
}

// Finite on purpose: planners such as BIT* add every goal sample they may ask for at setup,
// and CollisionWorld::kPointHeadings headings are plenty of goal states for a position goal.
unsigned int PositionGoal::maxSampleCount() const {
  return CollisionWorld::kPointHeadings;
}

PlanarProjection::PlanarProjection(const ob::StateSpace* space, const Bounds2& bounds, double cell_size_m)
    : ob::ProjectionEvaluator(space), cell_size_m_(cell_size_m) {
  require_positive(cell_size_m_, "PlanarProjection", "cell_size_m");
  ob::RealVectorBounds b(2);
  b.low = {bounds.x_min_m, bounds.y_min_m};
  b.high = {bounds.x_max_m, bounds.y_max_m};
  setBounds(b);
}

void PlanarProjection::defaultCellSizes() {
  cellSizes_ = {cell_size_m_, cell_size_m_};
}

void PlanarProjection::project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const {
  const Pose2 p = pose_of(*space_, state);
  projection[0] = p.x_m;
  projection[1] = p.y_m;
}

RobotState robot_state_of(const ob::State* state) {
  const auto* compound = state->as<ob::CompoundState>();
  const auto* se2 = compound->as<ob::SE2StateSpace::StateType>(0);
  const auto* twist = compound->as<ob::RealVectorStateSpace::StateType>(1);
  return {{se2->getX(), se2->getY(), se2->getYaw()}, {twist->values[0], twist->values[1], twist->values[2]}};
}

void set_robot_state(ob::State* state, const RobotState& robot) {
  auto* compound = state->as<ob::CompoundState>();
  auto* se2 = compound->as<ob::SE2StateSpace::StateType>(0);
  auto* twist = compound->as<ob::RealVectorStateSpace::StateType>(1);
  se2->setXY(robot.pose.x_m, robot.pose.y_m);
  se2->setYaw(robot.pose.theta_rad);
  twist->values[0] = robot.twist.vx_mps;
  twist->values[1] = robot.twist.vy_mps;
  twist->values[2] = robot.twist.omega_radps;
}

WheelTorquePropagator::WheelTorquePropagator(const oc::SpaceInformationPtr& si,
                                             std::shared_ptr<const MecanumModel> model, FaultSet faults,
                                             double max_integration_step_s)
    : oc::StatePropagator(si),
      model_(std::move(model)),
      faults_(faults),
      max_integration_step_s_(max_integration_step_s) {
  try {  // 0: follow the robot (the longest step it allows, at most 10 ms)
    max_integration_step_s_ = integration_step_s(*model_, kDefaultLongestIntegrationStep_s, max_integration_step_s);
  } catch (const Error& e) {
    throw Error(fmt::format("propagator: {}", e.what()));
  }
}

WheelVector WheelTorquePropagator::applied_torques(const RobotState& state, const oc::Control* control) const {
  const auto* u = control->as<oc::RealVectorControlSpace::ControlType>();
  const WheelVector commanded(u->values[0], u->values[1], u->values[2], u->values[3]);
  return faultnav::applied_torques(*model_, commanded, state.twist, faults_);
}

void WheelTorquePropagator::propagate(const ob::State* state, const oc::Control* control, double duration,
                                      ob::State* result) const {
  RobotState s = robot_state_of(state);
  // Torques held over the whole duration, as the closed loop holds them over a period.
  const WheelVector applied = applied_torques(s, control);
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / max_integration_step_s_ - 1e-9)));
  const double h = duration / steps;
  for (int k = 0; k < steps; ++k) s = integrate_rk4(*model_, s, applied, h);
  set_robot_state(result, s);
}

// OMPL's bounds test passes a NaN (every comparison with it is false), so the twist is
// checked for finiteness here.
bool KinodynamicValidityChecker::isValid(const ob::State* state) const {
  return is_finite(robot_state_of(state).twist) && si_->satisfiesBounds(state) && SE2ValidityChecker::isValid(state);
}

bool KinodynamicValidityChecker::isValid(const ob::State* state, double& dist) const {
  const bool valid = SE2ValidityChecker::isValid(state, dist);
  return valid && is_finite(robot_state_of(state).twist) && si_->satisfiesBounds(state);
}

std::shared_ptr<ob::SE2StateSpace> planar_space(const Bounds2& bounds) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.low = {bounds.x_min_m, bounds.y_min_m};
  b.high = {bounds.x_max_m, bounds.y_max_m};
  space->setBounds(b);
  return space;
}

namespace {

ob::OptimizationObjectivePtr first_solution_objective(const ob::SpaceInformationPtr& si) {
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  return objective;
}

}  // namespace

namespace {

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(KinodynamicSettings, path)

// Set up once per problem, not by a planner: no OMPL parameter names.
const std::array<Parameter<KinodynamicSettings>, 5> kKinodynamicTable{{
    {"propagation_step_s", "", UnitKind::time, parameter_ranges::positive, "",
     "the control planners' propagation step (the closed loop's control period)", FAULTNAV_FIELD(propagation_step_s),
     false},
    {"min_control_steps",
     "",
     UnitKind::count,
     {1.0, 1e6},
     "",
     "fewest propagation steps a control is held",
     FAULTNAV_FIELD(min_control_steps)},
    {"max_control_steps",
     "",
     UnitKind::count,
     {1.0, 1e6},
     "",
     "most propagation steps a control is held",
     FAULTNAV_FIELD(max_control_steps)},
    {"max_integration_step_s", "", UnitKind::time, parameter_ranges::non_negative, "",
     "RK4 sub-step of the propagator; 0: follow the robot", FAULTNAV_FIELD(max_integration_step_s), false},
    {"projection_cell_m", "", UnitKind::length, parameter_ranges::positive, "",
     "cell of the planar projection KPIECE, EST and PDST grid by", FAULTNAV_FIELD(projection_cell_m)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<KinodynamicSettings>> kinodynamic_settings_table() {
  return kKinodynamicTable;
}

void validate(const KinodynamicSettings& settings, std::string_view source) {
  check_parameters(kinodynamic_settings_table(), settings, source);
  if (settings.max_control_steps < settings.min_control_steps) {
    throw Error(fmt::format("{}: fields 'min_control_steps' ({}) and 'max_control_steps' ({}) need min <= max", source,
                            settings.min_control_steps, settings.max_control_steps));
  }
}

std::shared_ptr<ompl::geometric::SimpleSetup> make_geometric_setup(std::shared_ptr<const CollisionWorld> world,
                                                                   const Mission& mission, double goal_tolerance_m) {
  require_finite(mission.start, "make_geometric_setup", mission.field("start"));
  auto space = planar_space(world->bounds());
  auto setup = std::make_shared<ompl::geometric::SimpleSetup>(space);
  const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
  use_faultnav_checkers(si, world);
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(mission.start.x_m, mission.start.y_m);
  start->setYaw(mission.start.theta_rad);
  setup->setStartState(start);
  setup->setGoal(std::make_shared<PositionGoal>(si, mission.goal, goal_tolerance_m));
  setup->getProblemDefinition()->setOptimizationObjective(first_solution_objective(si));
  return setup;
}

std::shared_ptr<ompl::control::SimpleSetup> make_control_setup(std::shared_ptr<const MecanumModel> model,
                                                               std::shared_ptr<const CollisionWorld> world,
                                                               const Mission& mission, FaultSet faults,
                                                               double goal_tolerance_m,
                                                               const KinodynamicSettings& settings) {
  require_finite(mission.start, "make_control_setup", mission.field("start"));
  validate(settings, "make_control_setup");
  const RobotParameters& p = model->parameters();
  const double top_speed_mps = p.max_wheel_torque_Nm * p.wheel_radius_m / p.wheel_friction_Nms;
  auto pose_space = planar_space(world->bounds());
  auto twist_space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds twist_bounds(3);
  twist_bounds.low = {-1.5 * top_speed_mps, -1.5 * top_speed_mps, -1.5 * model->max_yaw_rate_radps()};
  twist_bounds.high = {1.5 * top_speed_mps, 1.5 * top_speed_mps, 1.5 * model->max_yaw_rate_radps()};
  twist_space->setBounds(twist_bounds);
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(pose_space, 1.0);
  space->addSubspace(twist_space, 0.3);
  space->lock();
  space->registerDefaultProjection(
      std::make_shared<PlanarProjection>(space.get(), world->bounds(), settings.projection_cell_m));

  auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 4);
  ob::RealVectorBounds torque_bounds(4);
  torque_bounds.setLow(-p.max_wheel_torque_Nm);
  torque_bounds.setHigh(p.max_wheel_torque_Nm);
  controls->setBounds(torque_bounds);

  auto setup = std::make_shared<oc::SimpleSetup>(controls);
  const oc::SpaceInformationPtr& si = setup->getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<KinodynamicValidityChecker>(si, world));
  si->setStatePropagator(std::make_shared<WheelTorquePropagator>(si, model, faults, settings.max_integration_step_s));
  si->setPropagationStepSize(settings.propagation_step_s);
  si->setMinMaxControlDuration(settings.min_control_steps, settings.max_control_steps);
  ob::ScopedState<> start(space);
  set_robot_state(start.get(), RobotState{mission.start, {}});
  setup->setStartState(start);
  setup->setGoal(std::make_shared<PositionGoal>(si, mission.goal, goal_tolerance_m));
  setup->getProblemDefinition()->setOptimizationObjective(first_solution_objective(si));
  return setup;
}

}  // namespace faultnav
