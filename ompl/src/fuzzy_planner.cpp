#include "faultnav/ompl/fuzzy_planner.hpp"

#include <fmt/format.h>

#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <type_traits>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

void set_pose(const ob::StateSpace& space, ob::State* state, const Pose2& pose) {
  ob::State* se2 = state;
  if (space.getType() != ob::STATE_SPACE_SE2) se2 = state->as<ob::CompoundState>()->components[0];
  se2->as<ob::SE2StateSpace::StateType>()->setXY(pose.x_m, pose.y_m);
  se2->as<ob::SE2StateSpace::StateType>()->setYaw(pose.theta_rad);
}

}  // namespace

FuzzyPlanner::FuzzyPlanner(const ob::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
                           std::shared_ptr<const CollisionWorld> world, std::shared_ptr<const FuzzyRuleBases> rules,
                           const std::string& name)
    : ob::Planner(si, name),
      model_(std::move(model)),
      world_(std::move(world)),
      rules_(std::move(rules)),
      options_(default_run_options(model_->parameters())),
      hybrid_options_(hybrid_options_for(model_->parameters())) {
  specs_.approximateSolutions = true;
  specs_.directed = true;
  declare_parameters();
}

void FuzzyPlanner::clear() {
  ob::Planner::clear();
  last_run_ = {};
  free_data_states();
}

// The goal's position and tolerance, for the goal types the closed loop can drive to.
std::optional<std::pair<Eigen::Vector2d, double>> FuzzyPlanner::goal_target() const {
  const ob::GoalPtr& goal = pdef_->getGoal();
  if (const auto* position_goal = dynamic_cast<const PositionGoal*>(goal.get())) {
    return std::make_pair(position_goal->position_m(), position_goal->getThreshold());
  }
  if (const auto* state_goal = dynamic_cast<const ob::GoalState*>(goal.get())) {
    const Pose2 p = pose_of(*si_->getStateSpace(), state_goal->getState());
    return std::make_pair(Eigen::Vector2d(p.x_m, p.y_m), state_goal->getThreshold());
  }
  if (auto* region = dynamic_cast<ob::GoalSampleableRegion*>(goal.get())) {
    ob::State* sample = si_->allocState();
    region->sampleGoal(sample);
    const Pose2 p = pose_of(*si_->getStateSpace(), sample);
    si_->freeState(sample);
    return std::make_pair(Eigen::Vector2d(p.x_m, p.y_m), region->getThreshold());
  }
  return std::nullopt;
}

ob::PlannerStatus FuzzyPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const ob::State* start = pis_.nextStart();
  if (start == nullptr) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  const auto target = goal_target();
  if (!target) {
    OMPL_ERROR("%s: the goal must be a PositionGoal, a GoalState or a sampleable region", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  const auto [goal_position, tolerance_m] = *target;
  if (!world_->fits_at_some_heading(goal_position) || !std::isfinite(tolerance_m) || tolerance_m <= 0.0) {
    OMPL_ERROR("%s: the goal (%g, %g) fits no footprint, or its tolerance %g is not positive", getName().c_str(),
               goal_position.x(), goal_position.y(), tolerance_m);
    return ob::PlannerStatus::INVALID_GOAL;
  }

  Mission mission;
  mission.start = pose_of(*si_->getStateSpace(), start);
  mission.goal = goal_position;
  RunOptions options = options_;
  options.goal_tolerance_m = tolerance_m;
  options.record_trajectory = true;
  options.stop_requested = [&ptc] { return ptc(); };
  if (si_->getStateSpace()->getType() != ob::STATE_SPACE_SE2 && dynamic_cast<const oc::SpaceInformation*>(si_.get())) {
    options.start_twist = robot_state_of(start).twist;
  }
  try {
    last_run_ = hybrid_ ? run_hybrid(*model_, *world_, *rules_, mission, faults_, {}, options, hybrid_options_).run
                        : run_closed_loop(*model_, *world_, *rules_, mission, faults_, {}, options);
  } catch (const Error& e) {
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    return ob::PlannerStatus::ABORT;
  }
  switch (last_run_.outcome) {
    case Outcome::uncontrollable:
      OMPL_ERROR("%s: %s", getName().c_str(), last_run_.message.c_str());
      return ob::PlannerStatus::ABORT;
    case Outcome::cancelled: return ob::PlannerStatus::TIMEOUT;
    case Outcome::reached: return add_solution(last_run_, true, 0.0);
    default: {
      const auto& last = last_run_.trajectory.empty() ? Pose2{} : last_run_.trajectory.back().state.pose;
      OMPL_INFORM("%s: %s", getName().c_str(), last_run_.message.c_str());
      return add_solution(last_run_, false, std::hypot(last.x_m - goal_position.x(), last.y_m - goal_position.y()));
    }
  }
}

void FuzzyPlanner::setup() {
  ob::Planner::setup();
  // Built once per map, as the FCL trees are: the closed loop reads it every period and the
  // hybrid's guide route searches it.
  (void)world_->clearance_grid();
}

ob::PlannerStatus FuzzyPlanner::add_solution(const RunResult& run, bool exact, double distance_to_goal) {
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  ob::State* state = si_->allocState();
  const bool compound = si_->getStateSpace()->getType() != ob::STATE_SPACE_SE2;
  const auto append = [&](const RobotState& robot) {
    if (compound) {
      set_robot_state(state, robot);
    } else {
      set_pose(*si_->getStateSpace(), state, robot.pose);
    }
    path->append(state);
  };
  for (const auto& sample : run.trajectory) append(sample.state);
  // The state the run ended in, unless the run ended by touching something.
  if (run.outcome != Outcome::collision && run.outcome != Outcome::out_of_bounds) append(run.final_state);
  si_->freeState(state);
  if (path->getStateCount() == 0) return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  ob::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  if (!exact) solution.setApproximate(distance_to_goal);
  pdef_->addSolutionPath(solution);
  return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

FuzzyControlPlanner::FuzzyControlPlanner(const ob::SpaceInformationPtr& si, std::shared_ptr<const MecanumModel> model,
                                         std::shared_ptr<const CollisionWorld> world,
                                         std::shared_ptr<const FuzzyRuleBases> rules, const std::string& name)
    : FuzzyPlanner(si, std::move(model), std::move(world), std::move(rules), name) {
  const auto* csi = dynamic_cast<const oc::SpaceInformation*>(si.get());
  if (csi == nullptr) throw Error("FuzzyControlPlanner needs an ompl::control::SpaceInformation");
  // The fault set is the propagator's: the planner drives the robot the problem describes.
  if (const auto* propagator = dynamic_cast<const WheelTorquePropagator*>(csi->getStatePropagator().get())) {
    propagator_faults_ = propagator->faults();
    FuzzyPlanner::set_faults(*propagator_faults_);
  }
}

bool FuzzyControlPlanner::set_faults(FaultSet faults) {
  if (propagator_faults_ && faults != *propagator_faults_) {
    OMPL_WARN("%s: the fault set is the propagator's (%s); %s refused", getName().c_str(),
              propagator_faults_->to_string().c_str(), faults.to_string().c_str());
    return false;
  }
  return FuzzyPlanner::set_faults(faults);
}

ob::PlannerStatus FuzzyControlPlanner::add_solution(const RunResult& run, bool exact, double distance_to_goal) {
  const auto* csi = static_cast<const oc::SpaceInformation*>(si_.get());
  const double step_s = csi->getPropagationStepSize();
  const double steps_exact = run_options().control_period_s / step_s;
  const auto steps = static_cast<unsigned int>(std::lround(steps_exact));
  if (steps == 0 || std::abs(steps_exact - steps) > 1e-9) {
    OMPL_ERROR("%s: control period %g s is not a whole number of propagation steps (%g s)", getName().c_str(),
               run_options().control_period_s, step_s);
    return ob::PlannerStatus::ABORT;
  }
  if (run.trajectory.empty()) return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  // The states the closed loop recorded at every control period are exactly what the
  // problem's propagator computes from the previous state and the applied torques: the same
  // RK4 steps of the same size on the same model, with the torques already limited and the
  // failed wheels at zero (PathControl::check() recomputes them; tested). So the path is
  // built from them directly instead of integrating the whole drive a second time.
  auto path = std::make_shared<oc::PathControl>(si_);
  // A run that ended by touching something keeps only the motions before the contact.
  const bool touched = run.outcome == Outcome::collision || run.outcome == Outcome::out_of_bounds;
  const std::size_t controls = touched ? run.trajectory.size() - 1 : run.trajectory.size();
  path->getStates().reserve(controls + 1);
  path->getControls().reserve(controls);
  path->getControlDurations().reserve(controls);
  ob::State* state = si_->allocState();
  set_robot_state(state, run.trajectory.front().state);
  path->getStates().push_back(state);
  for (std::size_t i = 0; i < controls; ++i) {
    oc::Control* control = csi->allocControl();
    auto* u = control->as<oc::RealVectorControlSpace::ControlType>();
    for (int w = 0; w < 4; ++w) u->values[w] = run.trajectory[i].applied_Nm[w];
    path->getControls().push_back(control);
    path->getControlDurations().push_back(steps * step_s);
    state = si_->allocState();
    set_robot_state(state, i + 1 < run.trajectory.size() ? run.trajectory[i + 1].state : run.final_state);
    path->getStates().push_back(state);
  }
  // The path owns every state and control now; `state` is its last.
  const double final_distance = pdef_->getGoal()->isSatisfied(state) ? 0.0 : distance_to_goal;
  if (exact && final_distance > 0.0) exact = false;
  ob::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  if (!exact) solution.setApproximate(std::max(final_distance, 1e-9));
  pdef_->addSolutionPath(solution);
  return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

void FuzzyPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  // The planner builds no graph: report the start and where the drive ended, joined.
  if (last_run_.trajectory.empty()) return;
  free_data_states();
  const bool compound = si_->getStateSpace()->getType() != ob::STATE_SPACE_SE2;
  for (const RobotState& robot : {last_run_.trajectory.front().state, last_run_.final_state}) {
    ob::State* state = si_->allocState();
    if (compound) {
      set_robot_state(state, robot);
    } else {
      set_pose(*si_->getStateSpace(), state, robot.pose);
    }
    data_states_.push_back(state);  // PlannerData keeps pointers: they live until clear()
  }
  const unsigned int start = data.addStartVertex(ob::PlannerDataVertex(data_states_[0]));
  const unsigned int end = data.addGoalVertex(ob::PlannerDataVertex(data_states_[1]));
  data.addEdge(start, end);
  data.properties["closed loop steps INTEGER"] = std::to_string(last_run_.steps);
}

void FuzzyPlanner::free_data_states() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

FuzzyPlanner::~FuzzyPlanner() {
  free_data_states();
}

const RunResult* last_fuzzy_run(const ob::PlannerPtr& planner) {
  const auto* fuzzy = dynamic_cast<const FuzzyPlanner*>(planner.get());
  return fuzzy == nullptr ? nullptr : &fuzzy->last_run();
}

double planar_path_length_m(const ob::Path& path) {
  std::vector<const ob::State*> states;
  if (const auto* geometric = dynamic_cast<const ompl::geometric::PathGeometric*>(&path)) {
    for (std::size_t i = 0; i < geometric->getStateCount(); ++i) states.push_back(geometric->getState(i));
  } else if (const auto* control = dynamic_cast<const oc::PathControl*>(&path)) {
    for (std::size_t i = 0; i < control->getStateCount(); ++i) states.push_back(control->getState(i));
  } else {
    throw Error("planar_path_length_m: not a PathGeometric or PathControl");
  }
  const ob::StateSpace& space = *path.getSpaceInformation()->getStateSpace();
  double length_m = 0.0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    const Pose2 a = pose_of(space, states[i - 1]);
    const Pose2 b = pose_of(space, states[i]);
    length_m += std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  }
  return length_m;
}

}  // namespace faultnav
