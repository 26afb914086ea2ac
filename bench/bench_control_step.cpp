// One full control step on the paper map: nearest-obstacle query + two fuzzy inferences +
// allocation + RK4 integration (two sub-steps) + the collision checks of the loop.

#include <benchmark/benchmark.h>

#include <ompl/util/Console.h>

#include <filesystem>
#include <random>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/ompl/fuzzy_planner.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/planner/safety_guard.hpp"

namespace {

using namespace faultnav;

// A shipped map with its robot, world and the rule bases.
struct LoadedScene {
  explicit LoadedScene(const std::string& map)
      : scenario(load_scenario(std::string(FAULTNAV_SOURCE_DIR) + "/maps/" + map)),
        robot(load_robot_parameters(scenario.robot_file)),
        model(robot),
        world(make_collision_world(scenario, robot)),
        rules(FuzzyRuleBases::load(std::string(FAULTNAV_SOURCE_DIR) + "/planner/rules")) {}
  Scenario scenario;
  RobotParameters robot;
  MecanumModel model;
  CollisionWorld world;
  FuzzyRuleBases rules;
};

struct Paper : LoadedScene {
  Paper() : LoadedScene("paper.yaml") {}
};

// Args: 0 no fault, 1 wheels 2+4 failed; then 0 without the safety layer, 1 with it (as the
// closed loop calls it: SafetyGuard::guard, the command and its halvings).
void BM_ControlStep(benchmark::State& state) {
  const Paper p;
  // Replay the states of a real run so the step sees free space, walls and turns.
  RunOptions options;
  const FaultSet faults = FaultSet::parse(state.range(0) ? "24" : "none");
  const RunResult run = run_closed_loop(p.model, p.world, p.rules, p.scenario.missions[0], faults, {}, options);
  FaultTolerantController controller(p.model, p.rules, options.controller, &p.world);
  controller.set_known_faults(faults);
  const SafetyGuard guard(p.model, p.world, options.safety);  // as the closed loop builds it
  const bool guarded = state.range(1) != 0;
  const Eigen::Vector2d goal = p.scenario.missions[0].goal;
  std::size_t i = 0;
  std::size_t withheld = 0;
  for (auto _ : state) {
    const RobotState& s = run.trajectory[i++ % run.trajectory.size()].state;
    const NearestObstacle nearest = p.world.nearest(s.pose);
    ControlCommand cmd = controller.compute(s, goal, nearest);
    if (guarded) {
      const GuardedCommand verdict = guard.guard(s, cmd.torques_Nm, faults, options.control_period_s, nearest.distance_m);
      cmd.torques_Nm = verdict.torques_Nm;
      withheld += verdict.withheld ? 1 : 0;
    }
    RobotState next = s;
    for (int k = 0; k < 2; ++k) {
      next = integrate_rk4(p.model, next, cmd.torques_Nm, 0.01);
      benchmark::DoNotOptimize(p.world.inside_bounds(next.pose) && !p.world.collides_with_obstacle(next.pose));
    }
    benchmark::DoNotOptimize(next);
  }
  state.counters["withheld"] = static_cast<double>(withheld) / static_cast<double>(std::max<std::size_t>(i, 1));
  state.SetLabel(std::string(state.range(0) ? "faults 24" : "no fault") + (guarded ? ", guard on" : ", guard off"));
}
BENCHMARK(BM_ControlStep)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The whole paper run (no fault), with and without the safety layer (arg 1 / 0); the layer is
// switched off here only, as a benchmark switch.
void BM_WholeRun(benchmark::State& state) {
  const Paper p;
  RunOptions options;
  options.record_trajectory = false;
  options.safety.enabled = state.range(0) != 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run_closed_loop(p.model, p.world, p.rules, p.scenario.missions[0], {}, {}, options));
  }
  state.SetLabel(state.range(0) ? "guard on" : "guard off");
}
BENCHMARK(BM_WholeRun)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_WholeRunRecorded(benchmark::State& state) {
  const Paper p;
  RunOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run_closed_loop(p.model, p.world, p.rules, p.scenario.missions[0], {}, {}, options));
  }
}
BENCHMARK(BM_WholeRunRecorded)->Unit(benchmark::kMillisecond);

// The OMPL planner as the benchmark times it: solve() on the kinodynamic problem, including
// the replay of the torques into a PathControl. Args: 0 no fault, 1 wheels 2+4 failed; then 0
// the clearance grid stands in for the exact obstacle query beyond d_o (the default), 1 exact.
void BM_FuzzyControlPlannerSolve(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Paper p;
  auto model = std::make_shared<const MecanumModel>(p.model);
  auto world = std::make_shared<const CollisionWorld>(make_collision_world(p.scenario, p.robot));
  auto rules = std::make_shared<const FuzzyRuleBases>(p.rules);
  auto setup =
      make_control_setup(model, world, p.scenario.missions[0], FaultSet::parse(state.range(0) ? "24" : "none"), 0.5);
  auto planner = std::make_shared<FuzzyControlPlanner>(setup->getSpaceInformation(), model, world, rules);
  planner->run_options().exact_obstacle_distance = state.range(1) != 0;
  setup->setPlanner(planner);
  setup->setup();
  for (auto _ : state) {
    setup->clear();
    benchmark::DoNotOptimize(planner->solve(ompl::base::timedPlannerTerminationCondition(10.0)));
  }
  state.SetLabel(std::string(state.range(0) ? "faults 24" : "no fault") +
                 (state.range(1) ? ", exact query" : ", grid"));
}
BENCHMARK(BM_FuzzyControlPlannerSolve)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

// Scale: the 220 m x 220 m warehouse with 5 000 obstacles. Loading (YAML + the FCL world),
// one nearest-obstacle query, one route (RRTConnect + shortcut, as the hybrid planner plans
// it), and a whole hybrid drive.
const std::string kWarehouse = std::string(FAULTNAV_SOURCE_DIR) + "/maps/warehouse.yaml";

void BM_WarehouseLoad(benchmark::State& state) {
  for (auto _ : state) {
    const Scenario scenario = load_scenario(kWarehouse);
    benchmark::DoNotOptimize(make_collision_world(scenario, RobotParameters{}));
  }
}
BENCHMARK(BM_WarehouseLoad)->Unit(benchmark::kMillisecond);

struct Warehouse : LoadedScene {
  Warehouse() : LoadedScene("warehouse.yaml") {}
};

void BM_WarehouseNearest(benchmark::State& state) {
  const Warehouse w;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(2.0, 218.0);
  for (auto _ : state) benchmark::DoNotOptimize(w.world.nearest({u(rng), u(rng), 0.3}));
}
BENCHMARK(BM_WarehouseNearest)->Unit(benchmark::kMicrosecond);

void BM_WarehouseRoute(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Warehouse w;
  const Mission& m = w.scenario.missions[0];
  for (auto _ : state) benchmark::DoNotOptimize(plan_route(w.world, m.start, m.goal, 0.5, 0.3, 10.0));
}
BENCHMARK(BM_WarehouseRoute)->Unit(benchmark::kMillisecond);

// The route the hybrid planner tracks: planned for the drive kinematics of the fault set
// (argument: the FaultSet mask; 0 none, 10 = wheels 2+4). The world's clearance grid is built
// in the first iteration and reused, as on any map planned on more than once.
void drivable_route(benchmark::State& state, const LoadedScene& scene, double route_time_s) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Mission& m = scene.scenario.missions[0];
  const FaultSet faults = FaultSet::from_mask(static_cast<std::uint8_t>(state.range(0)));
  const DriveKinematics k = route_drive_kinematics(scene.model, faults);
  const HybridOptions h;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        plan_route(scene.world, m.start, m.goal, 0.5, route_clearance_m(faults, h), route_time_s, &k));
  }
}

void BM_WarehouseDrivableRoute(benchmark::State& state) {
  drivable_route(state, Warehouse(), 10.0);
}
BENCHMARK(BM_WarehouseDrivableRoute)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond);

// The clearance grid the drivable route starts from (built once per world, on first use).
void BM_WarehouseClearanceGrid(benchmark::State& state) {
  const Warehouse w;
  const double resolution_m = ClearanceGrid::default_resolution_m(w.world.bounds());
  for (auto _ : state) benchmark::DoNotOptimize(ClearanceGrid(w.world, resolution_m));
  state.counters["resolution_m"] = resolution_m;
}
BENCHMARK(BM_WarehouseClearanceGrid)->Unit(benchmark::kMillisecond);

// The office (three rooms joined by 1.5 m doors): where a route keeps the doors' few
// centimetres, the margin search is most of the planning time.
struct Office : LoadedScene {
  Office() : LoadedScene("office.yaml") {}
};

void BM_OfficeDrivableRoute(benchmark::State& state) {
  drivable_route(state, Office(), 2.0);
}
BENCHMARK(BM_OfficeDrivableRoute)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond);

// The omniRob in the AWS RoboMaker bookstore as its authors ship it (../shared/corpus, skipped
// where absent), entrance to info desk, no fault: 3 657 planar parts from 6 282 collision
// triangles, where the exact footprint queries are most of the planning time.
void BM_BookstoreDrivableRoute(benchmark::State& state) {
  const std::filesystem::path world =
      std::filesystem::path(FAULTNAV_SOURCE_DIR) / ".." / "shared" / "corpus" / "aws-robomaker-bookstore-world";
  if (!std::filesystem::exists(world)) {
    state.SkipWithError(("no world corpus at " + world.string()).c_str());
    return;
  }
  drivable_route(state, LoadedScene("../tests/corpus/bookstore.yaml"), 10.0);
}
BENCHMARK(BM_BookstoreDrivableRoute)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

// A small map where the kinodynamic planners are quick (50–100 ms): the goal 0.2 m from a wall.
struct GoalNearWall : LoadedScene {
  GoalNearWall() : LoadedScene("goal_near_wall.yaml") {}
};

void BM_GoalNearWallHybridDrive(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const GoalNearWall g;
  RunOptions options;
  options.record_trajectory = false;
  const FaultSet faults = FaultSet::from_mask(static_cast<std::uint8_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(run_hybrid(g.model, g.world, g.rules, g.scenario.missions[0], faults, {}, options));
}
BENCHMARK(BM_GoalNearWallHybridDrive)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_WarehouseHybridDrive(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Warehouse w;
  RunOptions options;
  options.max_sim_time_s = 3000;
  options.record_trajectory = false;
  const FaultSet faults = FaultSet::from_mask(static_cast<std::uint8_t>(state.range(0)));
  double simulated_s = 0.0;
  for (auto _ : state) {
    const HybridRunResult r = run_hybrid(w.model, w.world, w.rules, w.scenario.missions[0], faults, {}, options);
    simulated_s = r.run.time_s;
    benchmark::DoNotOptimize(r);
  }
  state.counters["simulated_s"] = simulated_s;
}
BENCHMARK(BM_WarehouseHybridDrive)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
