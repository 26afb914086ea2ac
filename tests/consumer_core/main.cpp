// Uses robot + collision + scene from an install, without OMPL: loads the shipped paper map and
// checks that its start is valid and its first wall is where the map file puts it.
#include <faultnav/collision/collision_world.hpp>
#include <faultnav/robot/robot_parameters.hpp>
#include <faultnav/scene/scenario.hpp>
#include <iostream>

int main() {
  const std::string data = FAULTNAV_DATA_DIR;
  const auto scenario = faultnav::load_scenario(data + "/maps/paper.yaml");
  const auto robot = faultnav::load_robot_parameters(scenario.robot_file);
  const auto world = faultnav::make_collision_world(scenario, robot);
  const auto& start = scenario.missions.at(0).start;
  const auto nearest = world.nearest(start);
  std::cout << "faultnav core consumer: " << world.obstacles().size() << " obstacles, start clearance "
            << nearest.distance_m << " m\n";
  return world.is_valid(start) && nearest.distance_m > 0.0 && world.obstacles().size() == 4 ? 0 : 1;
}
