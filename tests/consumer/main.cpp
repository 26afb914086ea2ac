// Uses the installed library as a planning stack would: the fault model finds the paper's 11
// controllable sets, and faultnav's planner solves the shipped paper map inside OMPL with
// wheels 2 and 4 failed. Exits 0 when both hold.
#include <ompl/util/Console.h>
#include <faultnav/ompl/fuzzy_planner.hpp>
#include <faultnav/ompl/ompl_problem.hpp>
#include <faultnav/robot/fault_set.hpp>
#include <faultnav/robot/mecanum_dynamics.hpp>
#include <iostream>

int main() {
  const faultnav::MecanumModel model{faultnav::RobotParameters{}};
  int controllable = 0;
  for (const auto set : faultnav::all_fault_sets()) controllable += faultnav::analyze(model, set).controllable ? 1 : 0;
  std::cout << "faultnav consumer: " << controllable << " controllable fault sets\n";

  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string data = FAULTNAV_DATA_DIR;
  const auto scenario = faultnav::load_scenario(data + "/maps/paper.yaml");
  const auto robot =
      std::make_shared<const faultnav::MecanumModel>(faultnav::load_robot_parameters(scenario.robot_file));
  const auto world =
      std::make_shared<const faultnav::CollisionWorld>(faultnav::make_collision_world(scenario, robot->parameters()));
  const auto rules =
      std::make_shared<const faultnav::FuzzyRuleBases>(faultnav::FuzzyRuleBases::load(data + "/planner/rules"));
  auto setup = faultnav::make_control_setup(robot, world, scenario.missions[0], faultnav::FaultSet::parse("24"), 0.5);
  setup->setPlanner(std::make_shared<faultnav::FuzzyControlPlanner>(setup->getSpaceInformation(), robot, world, rules));
  const auto status = setup->solve(5.0);
  const bool solved = status == ompl::base::PlannerStatus::EXACT_SOLUTION && setup->getSolutionPath().check();
  std::cout << "faultnav consumer: fuzzy planner on the paper map, wheels 2+4 failed: " << status.asString() << ", "
            << setup->getSolutionPath().length() << " s\n";
  return controllable == 11 && solved ? 0 : 1;
}
