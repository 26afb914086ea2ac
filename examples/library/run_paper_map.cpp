#include <faultnav/faultnav.hpp>
#include <iostream>

int main() try {
  // The shipped paper map, its robot and rules, found wherever faultnav is installed
  // (data_dir()); load_scene refuses a start or goal in an obstacle or out of bounds.
  const auto [scenario, robot, world] = faultnav::load_scene(faultnav::find_data_file("maps/paper.yaml"));
  const faultnav::MecanumModel model(robot);
  const auto rules = faultnav::FuzzyRuleBases::load_shipped();
  // Wheel 2 fails from the start, wheel 4 at 12.5 s (S5: the robot drives along a diagonal).
  const auto result =
      faultnav::run_closed_loop(model, world, rules, scenario.missions[0], faultnav::FaultSet::parse("2"),
                                {{12.5, faultnav::FaultSet::parse("4")}}, faultnav::run_options_for(scenario));
  std::cout << "faultnav " << faultnav::version_string << ": " << faultnav::to_string(result.outcome) << " after "
            << result.path_length_m << " m, wheels " << result.faults.to_string() << " failed\n";
  return result.reached ? 0 : 1;
} catch (const faultnav::Error& e) {  // bad input: the message names the file and field
  std::cerr << "error: " << e.what() << "\n";
  return 2;
}
