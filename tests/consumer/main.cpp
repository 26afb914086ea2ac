// Uses the installed library as a planning stack would, through the umbrella header: the
// shipped data is found with data_dir(), the fault model finds the paper's 11 controllable sets,
// non-finite poses are refused, and faultnav's planner solves the shipped paper map inside OMPL
// with wheels 2 and 4 failed, keeping the propagator's fault set. Exits 0 when all hold.
#include <ompl/util/Console.h>
#include <faultnav/faultnav.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
  std::cout << "faultnav consumer: " << (ok ? "ok   " : "FAIL ") << what << "\n";
  failures += ok ? 0 : 1;
}

}  // namespace

int main() {
  expect(std::string(faultnav::version_string) == FAULTNAV_PACKAGE_VERSION, "version header matches the package");
  // data_dir() finds the install it belongs to, not the source tree.
  expect(std::filesystem::equivalent(faultnav::data_dir(), FAULTNAV_DATA_DIR), "data_dir() is the installed share dir");
  const auto robot_parameters = faultnav::load_robot_parameters();
  expect(robot_parameters.max_wheel_torque_Nm == faultnav::RobotParameters{}.max_wheel_torque_Nm,
         "load_robot_parameters() reads the shipped robot");

  const faultnav::MecanumModel model{robot_parameters};
  int controllable = 0;
  for (const auto set : faultnav::all_fault_sets()) controllable += faultnav::analyze(model, set).controllable ? 1 : 0;
  expect(controllable == 11, "11 controllable fault sets");

  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto scenario = faultnav::load_scenario(faultnav::find_data_file("maps/paper.yaml"));
  const auto robot = std::make_shared<const faultnav::MecanumModel>(robot_parameters);
  const auto world =
      std::make_shared<const faultnav::CollisionWorld>(faultnav::make_collision_world(scenario, robot->parameters()));
  const double nan = std::nan("");
  expect(!world->is_valid({nan, 1.0, 0.0}) && world->nearest({nan, 1.0, 0.0}).in_collision &&
             !faultnav::check_motion(*world, scenario.missions[0].start, {nan, 30.0, 0.0}).free,
         "a NaN pose is invalid, in collision, and no motion to it is free");

  const auto rules = std::make_shared<const faultnav::FuzzyRuleBases>(faultnav::FuzzyRuleBases::load_shipped());
  auto setup = faultnav::make_control_setup(robot, world, scenario.missions[0], faultnav::FaultSet::parse("24"), 0.5);
  auto planner = std::make_shared<faultnav::FuzzyControlPlanner>(setup->getSpaceInformation(), robot, world, rules);
  expect(!planner->params().setParam("faults", "none") && !planner->params().setParam("faults", "5") &&
             planner->faults() == faultnav::FaultSet::parse("24"),
         "the planner keeps the propagator's fault set; setParam refuses others");
  setup->setPlanner(planner);
  const auto status = setup->solve(5.0);
  expect(status == ompl::base::PlannerStatus::EXACT_SOLUTION && setup->getSolutionPath().check(),
         "fuzzy planner solves the paper map with wheels 2+4 failed, and the path checks");
  std::cout << "faultnav consumer: " << planner->last_run().path_length_m << " m in "
            << setup->getSolutionPath().length() << " s\n";
  return failures == 0 ? 0 : 1;
}
