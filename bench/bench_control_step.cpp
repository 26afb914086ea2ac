// One full control step on the paper map: nearest-obstacle query + two fuzzy inferences +
// allocation + RK4 integration (two sub-steps) + the collision checks of the loop.

#include <benchmark/benchmark.h>

#include "faultnav/planner/closed_loop.hpp"

namespace {

using namespace faultnav;

struct Paper {
  Scenario scenario = load_scenario(std::string(FAULTNAV_SOURCE_DIR) + "/maps/paper.yaml");
  RobotParameters robot = load_robot_parameters(scenario.robot_file);
  MecanumModel model{robot};
  CollisionWorld world = make_collision_world(scenario, robot);
  FuzzyRuleBases rules = FuzzyRuleBases::load(std::string(FAULTNAV_SOURCE_DIR) + "/planner/rules");
};

void BM_ControlStep(benchmark::State& state) {
  const Paper p;
  // Replay the states of a real run so the step sees free space, walls and turns.
  RunOptions options;
  const RunResult run = run_closed_loop(p.model, p.world, p.rules, p.scenario.missions[0], FaultSet::parse(state.range(0) ? "24" : "none"), {}, options);
  FaultTolerantController controller(p.model, p.rules, options.controller, &p.world);
  controller.set_known_faults(FaultSet::parse(state.range(0) ? "24" : "none"));
  const Eigen::Vector2d goal = p.scenario.missions[0].goal;
  std::size_t i = 0;
  for (auto _ : state) {
    const RobotState& s = run.trajectory[i++ % run.trajectory.size()].state;
    const NearestObstacle nearest = p.world.nearest(s.pose);
    const ControlCommand cmd = controller.compute(s, goal, nearest);
    RobotState next = s;
    for (int k = 0; k < 2; ++k) {
      next = integrate_rk4(p.model, next, cmd.torques_Nm, 0.01);
      benchmark::DoNotOptimize(p.world.inside_bounds(next.pose) && !p.world.collides_with_obstacle(next.pose));
    }
    benchmark::DoNotOptimize(next);
  }
  state.SetLabel(state.range(0) ? "faults 24" : "no fault");
}
BENCHMARK(BM_ControlStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_WholeRun(benchmark::State& state) {
  const Paper p;
  RunOptions options;
  options.record_trajectory = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run_closed_loop(p.model, p.world, p.rules, p.scenario.missions[0], {}, {}, options));
  }
}
BENCHMARK(BM_WholeRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
