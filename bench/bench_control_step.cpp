// One full control step on the paper map: nearest-obstacle query + two fuzzy inferences +
// allocation + RK4 integration (two sub-steps) + the collision checks of the loop.

#include <benchmark/benchmark.h>

#include <ompl/util/Console.h>

#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/planner/fuzzy_planner.hpp"
#include "faultnav/planner/ompl_problem.hpp"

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

void BM_WholeRunRecorded(benchmark::State& state) {
  const Paper p;
  RunOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run_closed_loop(p.model, p.world, p.rules, p.scenario.missions[0], {}, {}, options));
  }
}
BENCHMARK(BM_WholeRunRecorded)->Unit(benchmark::kMillisecond);

// The OMPL planner as the benchmark times it: solve() on the kinodynamic problem, including
// the replay of the torques into a PathControl. Arg: 0 no fault, 1 wheels 2+4 failed.
void BM_FuzzyControlPlannerSolve(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Paper p;
  auto model = std::make_shared<const MecanumModel>(p.model);
  auto world = std::make_shared<const CollisionWorld>(make_collision_world(p.scenario, p.robot));
  auto rules = std::make_shared<const FuzzyRuleBases>(p.rules);
  auto setup = make_control_setup(model, world, p.scenario.missions[0], FaultSet::parse(state.range(0) ? "24" : "none"), 0.5);
  auto planner = std::make_shared<FuzzyControlPlanner>(setup->getSpaceInformation(), model, world, rules);
  setup->setPlanner(planner);
  setup->setup();
  for (auto _ : state) {
    setup->clear();
    benchmark::DoNotOptimize(planner->solve(ompl::base::timedPlannerTerminationCondition(10.0)));
  }
  state.SetLabel(state.range(0) ? "faults 24" : "no fault");
}
BENCHMARK(BM_FuzzyControlPlannerSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
