// Reference for path quality: the shortest collision-free path for the footprint on a map,
// from OMPL's RRT* run long (translational length as the cost, faultnav's validity and
// motion checkers), then shortcut. Prints the length; the fuzzy paths are compared with it.
//   shortest_path MAP [seconds]

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <cstdio>
#include <iostream>

#include "faultnav/ompl/ompl_validity.hpp"
#include "faultnav/scene/scenario.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
// Cost = distance travelled by the robot centre (rotation is free), the quantity compared.
class TranslationLength : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    const auto* s = a->as<ob::SE2StateSpace::StateType>();
    const auto* t = b->as<ob::SE2StateSpace::StateType>();
    return ob::Cost(std::hypot(s->getX() - t->getX(), s->getY() - t->getY()));
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: shortest_path MAP [seconds]\n";
    return 2;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const double seconds = argc > 2 ? std::atof(argv[2]) : 20.0;
  const auto scenario = faultnav::load_scenario(argv[1]);
  const auto robot = faultnav::load_robot_parameters(scenario.robot_file);
  auto world = std::make_shared<faultnav::CollisionWorld>(faultnav::make_collision_world(scenario, robot));
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, scenario.bounds.x_min_m);
  bounds.setLow(1, scenario.bounds.y_min_m);
  bounds.setHigh(0, scenario.bounds.x_max_m);
  bounds.setHigh(1, scenario.bounds.y_max_m);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  faultnav::use_faultnav_checkers(ss.getSpaceInformation(), world);
  const auto& m = scenario.missions.at(0);
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(m.start.x_m, m.start.y_m);
  start->setYaw(m.start.theta_rad);
  goal->setXY(m.goal.x(), m.goal.y());
  goal->setYaw(m.start.theta_rad);
  ss.setStartAndGoalStates(start, goal, scenario.goal_tolerance_m);
  ss.setOptimizationObjective(std::make_shared<TranslationLength>(ss.getSpaceInformation()));
  ss.setPlanner(std::make_shared<og::RRTstar>(ss.getSpaceInformation()));
  if (!ss.solve(seconds) || !ss.haveExactSolutionPath()) {
    std::cerr << "no exact solution\n";
    return 1;
  }
  og::PathGeometric path = ss.getSolutionPath();
  og::PathSimplifier(ss.getSpaceInformation()).shortcutPath(path, 200);
  double length = 0.0;
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const auto* a = path.getState(i - 1)->as<ob::SE2StateSpace::StateType>();
    const auto* b = path.getState(i)->as<ob::SE2StateSpace::StateType>();
    length += std::hypot(a->getX() - b->getX(), a->getY() - b->getY());
  }
  std::printf("%.3f\n", length);
  return 0;
}
