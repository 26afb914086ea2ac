// Uses the installed library as a planning stack would, through the umbrella header: the
// shipped data is found with data_dir(), the fault model finds the paper's 11 controllable sets,
// bad missions and non-finite poses and parameters are refused, queries agree across threads,
// and faultnav's planner solves the shipped paper map inside OMPL with wheels 2 and 4 failed,
// keeping the propagator's fault set. Exits 0 when all hold.
#include <ompl/util/Console.h>
#include <faultnav/faultnav.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <thread>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
  std::cout << "faultnav consumer: " << (ok ? "ok   " : "FAIL ") << what << "\n";
  failures += ok ? 0 : 1;
}

// The message of the faultnav::Error `call` throws ("" when it throws none).
std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const faultnav::Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

// A scene whose second mission starts inside a box: load_scenario must refuse it.
std::filesystem::path write_bad_scene() {
  const auto path = std::filesystem::temp_directory_path() / "faultnav_consumer_bad_scene.yaml";
  std::ofstream(path) << "bounds: [0, 0, 20, 20]\nstart: [3, 3, 0]\ngoal: [15, 15]\n"
                         "obstacles:\n  - box: {center: [10, 10], size: [3, 3]}\n"
                         "missions:\n  - {name: boxed, start: [10, 10, 0], goal: [15, 3]}\n";
  return path;
}

// Nearest-obstacle queries from two threads give what one thread gives.
bool queries_agree_across_threads(const faultnav::CollisionWorld& world) {
  std::vector<faultnav::Pose2> poses;
  for (int i = 0; i < 2000; ++i) poses.push_back({1.0 + 0.02 * i, 2.0 + 0.015 * i, 0.001 * i});
  std::vector<double> expected;
  for (const auto& p : poses) expected.push_back(world.nearest(p).distance_m);
  std::vector<int> mismatches(2, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < poses.size(); ++i) mismatches[t] += world.nearest(poses[i]).distance_m != expected[i];
    });
  }
  for (auto& thread : threads) thread.join();
  return mismatches[0] + mismatches[1] == 0;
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

  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // the refusals below are expected
  const auto bad_scene = write_bad_scene();
  expect(contains(error_of([&] { (void)faultnav::load_scenario(bad_scene); }), "field 'missions[0].start'"),
         "load_scenario refuses a start inside an obstacle, naming the field");
  faultnav::ScenarioOverrides unchecked;
  unchecked.validate_missions = false;
  expect(faultnav::load_scenario(bad_scene, unchecked).missions.size() == 2, "... unless asked not to check");

  auto scene = faultnav::load_scene(faultnav::find_data_file("maps/paper.yaml"));
  const auto& scenario = scene.scenario;
  const auto robot = std::make_shared<const faultnav::MecanumModel>(scene.robot);
  const auto world = std::make_shared<const faultnav::CollisionWorld>(std::move(scene.world));
  const double nan = std::nan("");
  expect(!world->is_valid({nan, 1.0, 0.0}) && world->nearest({nan, 1.0, 0.0}).in_collision &&
             world->clearance({10.0, 10.0, nan}) == 0.0 &&
             !faultnav::check_motion(*world, scenario.missions[0].start, {nan, 30.0, 0.0}).free &&
             !faultnav::check_motion(*world, scenario.missions[0].start, {11.0, 10.0, 0.0}, nan).free,
         "a NaN pose is invalid, in collision, at clearance 0, no motion to it is free, nor with a NaN clearance");
  expect(queries_agree_across_threads(*world), "nearest() from two threads agrees with one thread");
  const faultnav::Pose2 start = scenario.missions[0].start;
  expect(start == faultnav::Pose2{start.x_m, start.y_m, start.theta_rad} && !(start == faultnav::Pose2{nan, 0, 0}) &&
             faultnav::FaultSet::parse("42") == faultnav::FaultSet::parse("24"),
         "value types compare with ==, NaN unequal to everything");

  const auto rules_for_loop = faultnav::FuzzyRuleBases::load_shipped();
  faultnav::Mission nan_start = scenario.missions[0];
  nan_start.start.y_m = nan;
  expect(contains(error_of([&] {
                    (void)faultnav::run_closed_loop(*robot, *world, rules_for_loop, nan_start, {}, {},
                                                    faultnav::run_options_for(scenario));
                  }),
                  "field 'start' must be finite"),
         "run_closed_loop refuses a NaN start, naming the field");
  faultnav::RunOptions nan_options = faultnav::run_options_for(scenario);
  nan_options.max_sim_time_s = nan;
  expect(contains(error_of([&] { faultnav::validate(nan_options, "options"); }), "max_sim_time_s"),
         "a NaN time limit is refused, naming the field");
  expect(contains(error_of([&] { (void)faultnav::make_control_setup(robot, world, scenario.missions[0], {}, nan); }),
                  "tolerance_m"),
         "make_control_setup refuses a NaN goal tolerance");

  const auto rules = std::make_shared<const faultnav::FuzzyRuleBases>(faultnav::FuzzyRuleBases::load_shipped());
  auto setup = faultnav::make_control_setup(robot, world, scenario.missions[0], faultnav::FaultSet::parse("24"), 0.5);
  auto planner = std::make_shared<faultnav::FuzzyControlPlanner>(setup->getSpaceInformation(), robot, world, rules);
  expect(!planner->params().setParam("faults", "none") && !planner->params().setParam("faults", "5") &&
             planner->faults() == faultnav::FaultSet::parse("24"),
         "the planner keeps the propagator's fault set; setParam refuses others");
  expect(!planner->params().setParam("max_sim_time", "nan") && !planner->params().setParam("influence_range", "-1") &&
             planner->run_options().max_sim_time_s > 0.0,
         "setParam returns false on a NaN or negative value and keeps the old one");
  setup->setPlanner(planner);
  const auto status = setup->solve(5.0);
  expect(status == ompl::base::PlannerStatus::EXACT_SOLUTION && setup->getSolutionPath().check(),
         "fuzzy planner solves the paper map with wheels 2+4 failed, and the path checks");
  const faultnav::RunResult* run = faultnav::last_fuzzy_run(setup->getPlanner());
  expect(run != nullptr && run->reached &&
             std::abs(run->path_length_m - faultnav::planar_path_length_m(setup->getSolutionPath())) < 0.05,
         "the setup's run is reachable, its length in metres that of the solution path");
  std::cout << "faultnav consumer: " << planner->last_run().path_length_m << " m in "
            << setup->getSolutionPath().length() << " s\n";
  return failures == 0 ? 0 : 1;
}
