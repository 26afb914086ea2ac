#pragma once
// maps/paper.yaml with its robot, collision world and the shipped rule bases, loaded once per
// test process (the planner tests share it).

#include "faultnav/planner/closed_loop.hpp"
#include "test_support.hpp"

namespace faultnav::test {

struct PaperMap {
  Scenario scenario = load_scenario(source_path("maps/paper.yaml"));
  RobotParameters robot = load_robot_parameters(scenario.robot_file);
  MecanumModel model{robot};
  CollisionWorld world = make_collision_world(scenario, robot);
  FuzzyRuleBases rules = FuzzyRuleBases::load(source_path("planner/rules"));
  [[nodiscard]] const Mission& mission() const { return scenario.missions[0]; }
  //! The mission with the scene's goal tolerance, faults `initial` and `schedule`, noise `seed`.
  [[nodiscard]] RunResult run(FaultSet initial, const std::vector<FaultEvent>& schedule = {},
                              std::uint64_t seed = 1) const {
    RunOptions o;
    o.seed = seed;
    o.goal_tolerance_m = scenario.goal_tolerance_m;
    return run_closed_loop(model, world, rules, mission(), initial, schedule, o);
  }
};

inline const PaperMap& paper() {
  static const PaperMap map;
  return map;
}

}  // namespace faultnav::test
