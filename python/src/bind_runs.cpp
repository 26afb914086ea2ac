// Runs, verify and bench: the CLI's code paths, returning what its --json prints.

#include <fmt/format.h>

#include <optional>

#include "bench.hpp"
#include "bindings.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "run_support.hpp"
#include "verify.hpp"

namespace faultnav::python {
namespace {

// The trajectory as columns named like trajectory.csv's (obstacle_distance_m is NaN where the
// CSV writes -1: no obstacle within reach).
py::dict trajectory_columns(const RunResult& r) {
  const auto n = static_cast<py::ssize_t>(r.trajectory.size());
  const std::vector<std::string> names = {"time_s",
                                          "x_m",
                                          "y_m",
                                          "theta_rad",
                                          "vx_mps",
                                          "vy_mps",
                                          "omega_radps",
                                          "tau1_Nm",
                                          "tau2_Nm",
                                          "tau3_Nm",
                                          "tau4_Nm",
                                          "cmd1_Nm",
                                          "cmd2_Nm",
                                          "cmd3_Nm",
                                          "cmd4_Nm",
                                          "goal_distance_m",
                                          "obstacle_distance_m",
                                          "obstacle_bearing_rad",
                                          "attraction",
                                          "repulsion"};
  std::vector<py::array_t<double>> columns;
  for (std::size_t c = 0; c < names.size(); ++c) columns.emplace_back(n);
  std::vector<std::string> actual, known;
  for (py::ssize_t i = 0; i < n; ++i) {
    const TrajectorySample& s = r.trajectory[static_cast<std::size_t>(i)];
    const double row[] = {s.time_s,
                          s.state.pose.x_m,
                          s.state.pose.y_m,
                          s.state.pose.theta_rad,
                          s.state.twist.vx_mps,
                          s.state.twist.vy_mps,
                          s.state.twist.omega_radps,
                          s.applied_Nm[0],
                          s.applied_Nm[1],
                          s.applied_Nm[2],
                          s.applied_Nm[3],
                          s.commanded_Nm[0],
                          s.commanded_Nm[1],
                          s.commanded_Nm[2],
                          s.commanded_Nm[3],
                          s.goal_distance_m,
                          s.obstacle_distance_m,
                          s.obstacle_bearing_rad,
                          s.attraction,
                          s.repulsion};
    for (std::size_t c = 0; c < names.size(); ++c) columns[c].mutable_at(i) = row[c];
    actual.push_back(s.actual_faults.to_string());
    known.push_back(s.known_faults.to_string());
  }
  py::dict out;
  for (std::size_t c = 0; c < names.size(); ++c) out[py::str(names[c])] = columns[c];
  const py::module_ numpy = py::module_::import("numpy");
  out["actual_faults"] = numpy.attr("array")(actual, "str");
  out["known_faults"] = numpy.attr("array")(known, "str");
  return out;
}

// A run on the library's types: the options as the caller built them (RunOptions.for_scene and
// its attributes), the fault sets and events as FaultSet values.
struct DriveRequest {
  std::string planner;
  std::size_t mission = 0;
  FaultSet initial;
  std::vector<FaultEvent> schedule;
  RunOptions options;
  HybridOptions hybrid;
  std::string rules_dir;  // empty: the shipped rules
  std::optional<RobotParameters> plant_robot;
  std::string out_dir;
};

RunResult drive_request(const Scene& scene, DriveRequest& r) {
  if (r.planner != "fuzzy" && r.planner != "hybrid") {
    throw Error(fmt::format("planner: '{}' is not fuzzy or hybrid", r.planner));
  }
  if (r.mission >= scene.scenario.missions.size()) {
    throw Error(fmt::format("mission: {} is not a mission of {} (it has {})", r.mission, scene.scenario.source.string(),
                            scene.scenario.missions.size()));
  }
  if (r.plant_robot) {
    validate_plant(scene.robot, *r.plant_robot, "plant_robot");
    r.options.plant_model = std::make_shared<const MecanumModel>(*r.plant_robot);
  }
  validate(r.options, "RunOptions");
  validate(r.hybrid, "HybridOptions");
  const FuzzyRuleBases rules = r.rules_dir.empty() ? FuzzyRuleBases::load_shipped() : FuzzyRuleBases::load(r.rules_dir);
  const MecanumModel model(scene.robot);
  const Mission& mission = scene.scenario.missions[r.mission];
  if (r.planner == "hybrid") {
    return run_hybrid(model, *scene.world, rules, mission, r.initial, r.schedule, r.options, r.hybrid).run;
  }
  return run_closed_loop(model, *scene.world, rules, mission, r.initial, r.schedule, r.options);
}

py::tuple drive(const Scene& scene, DriveRequest request) {
  RunResult result;
  nlohmann::json summary;
  {
    const py::gil_scoped_release release;
    result = drive_request(scene, request);
    const Mission& mission = scene.scenario.missions[request.mission];
    summary = cli::result_json(result, mission, request.initial, request.schedule);
    if (!request.out_dir.empty() && result.outcome != Outcome::uncontrollable) {
      const std::string title = fmt::format("{} - faults {} ({})", scene.scenario.name, result.faults.to_string(),
                                            to_string(result.paper_state));
      cli::write_run_files(request.out_dir, title, *scene.world, mission, result, summary);
    }
  }
  return py::make_tuple(to_python(summary), trajectory_columns(result));
}

void bind_run(py::module_& m) {
  m.def(
      "drive",
      [](const Scene& scene, const std::string& planner, std::size_t mission, FaultSet initial,
         const std::vector<std::pair<double, FaultSet>>& schedule, const RunOptions& options,
         const HybridOptions& hybrid, const std::string& rules, std::optional<RobotParameters> plant_robot,
         const std::string& out) {
        DriveRequest r{planner, mission, initial, {}, options, hybrid, rules, std::move(plant_robot), out};
        for (const auto& [time_s, wheels] : schedule) r.schedule.push_back({time_s, wheels});
        return drive(scene, std::move(r));
      },
      py::arg("scene"), py::arg("planner"), py::arg("mission"), py::arg("faults"), py::arg("schedule"),
      py::arg("options"), py::arg("hybrid"), py::arg("rules"), py::arg("plant_robot"), py::arg("out"),
      "One mission on the library's closed loop (fuzzy) or hybrid planner: (result JSON, trajectory columns)");
  m.attr("DEFAULT_INFLUENCE_RANGE_M") = ControllerParameters{}.influence_range_m;
  m.attr("DEFAULT_REPULSION_GAIN") = ControllerParameters{}.repulsion_gain;
}

cli::MapOptions map_options(const ScenarioOverrides& overrides, const std::string& robot_file) {
  cli::MapOptions o;
  o.given = overrides;
  o.robot_file = robot_file;
  o.print_warnings = false;
  return o;
}

void bind_verify(py::module_& m) {
  m.def(
      "verify",
      [](const std::vector<std::string>& maps, const ScenarioOverrides& overrides, const std::string& robot,
         const std::vector<FaultSet>& faults, const std::string& planner, int jobs, std::uint64_t seed,
         std::optional<double> max_sim_time_s, const std::string& rules, const std::string& junit, bool progress,
         const std::string& plant_robot, std::optional<double> integration_step_s) {
        cli::VerifyOptions o;
        o.plant_robot_file = plant_robot;
        o.integration_step_s = integration_step_s;
        o.maps = maps;
        o.map_flags = map_options(overrides, robot);
        o.robot_file = robot;
        o.fault_sets = faults;
        o.planner = planner;
        o.jobs = jobs;
        o.seed = seed;
        o.max_sim_time_s = max_sim_time_s;
        o.rules_dir = rules;
        o.junit = junit;
        o.quiet = !progress;
        cli::VerifyReport report;
        {
          const py::gil_scoped_release release;
          report = cli::verify_maps(o);
          if (!o.junit.empty()) cli::write_file_atomically(o.junit, cli::junit_xml(report));
        }
        return to_python(report.cases);
      },
      py::arg("maps"), py::arg("overrides"), py::arg("robot"), py::arg("faults"), py::arg("planner"), py::arg("jobs"),
      py::arg("seed"), py::arg("max_time_s"), py::arg("rules"), py::arg("junit"), py::arg("progress"),
      py::arg("plant_robot"), py::arg("integration_step_s"));
}

void bind_bench(py::module_& m) {
  m.def(
      "bench",
      [](const std::vector<std::string>& maps, const ScenarioOverrides& overrides, const std::string& robot,
         const std::string& planners, const std::vector<FaultSet>& faults, int runs, double time_s, double memory_mb,
         int jobs, const std::string& out, const std::string& shard, std::uint64_t seed, bool progress) {
        cli::BenchOptions o;
        o.maps = maps;
        o.map_flags = map_options(overrides, robot);
        o.planners = planners;
        o.fault_sets = faults;
        o.runs = runs;
        o.time_s = time_s;
        o.memory_mb = memory_mb;
        o.jobs = jobs;
        o.out_dir = out;
        o.shard = shard;
        o.seed = seed;
        o.quiet = !progress;
        o.print_summary = false;
        nlohmann::json summary;
        {
          const py::gil_scoped_release release;
          summary = cli::bench_sweep(o);
        }
        return to_python(summary);
      },
      py::arg("maps"), py::arg("overrides"), py::arg("robot"), py::arg("planners"), py::arg("faults"), py::arg("runs"),
      py::arg("time_s"), py::arg("memory_mb"), py::arg("jobs"), py::arg("out"), py::arg("shard"), py::arg("seed"),
      py::arg("progress"));
  m.attr("DEFAULT_BENCH_PLANNERS") = cli::kDefaultPlanners;
}

}  // namespace

void bind_runs(py::module_& m) {
  bind_run(m);
  bind_verify(m);
  bind_bench(m);
}

}  // namespace faultnav::python
