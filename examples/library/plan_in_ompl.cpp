#include <faultnav/faultnav.hpp>
#include <iostream>

// faultnav's planner on an ompl::control problem: wheels 2 and 4 failed, the paper map.
int main() {
  const auto scenario = faultnav::load_scenario(faultnav::find_data_file("maps/paper.yaml"));
  const auto robot = faultnav::load_robot_parameters();
  const auto model = std::make_shared<const faultnav::MecanumModel>(robot);
  const auto world = std::make_shared<const faultnav::CollisionWorld>(faultnav::make_collision_world(scenario, robot));
  const auto rules = std::make_shared<const faultnav::FuzzyRuleBases>(faultnav::FuzzyRuleBases::load_shipped());

  auto setup = faultnav::make_control_setup(model, world, scenario.missions[0], faultnav::FaultSet::parse("24"), 0.5);
  auto planner = std::make_shared<faultnav::FuzzyControlPlanner>(setup->getSpaceInformation(), model, world, rules);
  planner->params().setParam("influence_range", "2.5");  // false (and a warning) on a bad value
  setup->setPlanner(planner);
  if (setup->solve(5.0) != ompl::base::PlannerStatus::EXACT_SOLUTION || !setup->getSolutionPath().check()) return 1;
  std::cout << setup->getSolutionPath().getStateCount() << " states, " << setup->getSolutionPath().length()
            << " s of driving, " << planner->last_run().path_length_m << " m\n";
  return 0;
}
