// Runs, verify and bench: the CLI's code paths, returning what its --json prints.

#include <fmt/format.h>

#include <optional>

#include "bench.hpp"
#include "bindings.hpp"
#include "faultnav/core/error.hpp"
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

struct RunArguments {
  std::string planner;
  std::string faults;  // empty: the scene's
  std::vector<std::string> fault_at;
  std::size_t mission = 0;
  std::uint64_t seed = 1;
  std::optional<double> max_sim_time_s;
  double control_period_s = 0.02;
  std::optional<double> influence_range_m;
  std::optional<double> repulsion_gain;
  bool fdi = true;
  std::string rules_dir;
  std::string out_dir;
  std::string plant_robot_file;  // empty: the simulated robot is the scene's
  std::optional<double> integration_step_s;  // unset: follow the robot
};

py::tuple run(const Scene& scene, const RunArguments& a) {
  if (a.mission >= scene.scenario.missions.size()) {
    throw Error(fmt::format("mission: {} is not a mission of {} (it has {})", a.mission, scene.scenario.source.string(),
                            scene.scenario.missions.size()));
  }
  cli::RunCommandOptions o;
  o.planner = a.planner;
  o.seed = a.seed;
  o.max_sim_time_s = a.max_sim_time_s;
  o.control_period_s = a.control_period_s;
  o.influence_range_m = a.influence_range_m;
  o.repulsion_gain = a.repulsion_gain;
  o.no_fdi = !a.fdi;
  o.plant_robot_file = a.plant_robot_file;
  o.integration_step_s = a.integration_step_s;
  const cli::RunSettings options = o.settings(scene.scenario, scene.robot);
  const FaultSet initial = a.faults.empty() ? scene.scenario.initial_faults : FaultSet::parse(a.faults, "faults");
  std::vector<FaultEvent> schedule = scene.scenario.fault_schedule;
  for (const auto& text : a.fault_at) schedule.push_back(cli::parse_fault_at(text));
  const FuzzyRuleBases rules = cli::load_rules(a.rules_dir);
  const Mission& mission = scene.scenario.missions[a.mission];
  RunResult result;
  nlohmann::json summary;
  {
    const py::gil_scoped_release release;
    result = cli::drive(a.planner, MecanumModel(scene.robot), *scene.world, rules, mission, initial, schedule, options);
    summary = cli::result_json(result, mission, initial, schedule);
    if (!a.out_dir.empty() && result.outcome != Outcome::uncontrollable) {
      const std::string title = fmt::format("{} - faults {} ({})", scene.scenario.name, result.faults.to_string(),
                                            to_string(result.paper_state));
      cli::write_run_files(a.out_dir, title, *scene.world, mission, result, summary);
    }
  }
  return py::make_tuple(to_python(summary), trajectory_columns(result));
}

void bind_run(py::module_& m) {
  m.def(
      "run",
      [](const Scene& scene, const std::string& planner, const std::string& faults,
         const std::vector<std::string>& fault_at, std::size_t mission, std::uint64_t seed,
         std::optional<double> max_sim_time_s, double control_period_s, std::optional<double> influence_range_m,
         std::optional<double> repulsion_gain, bool fdi, const std::string& rules, const std::string& out,
         const std::string& plant_robot, std::optional<double> integration_step_s) {
        return run(scene, {planner, faults, fault_at, mission, seed, max_sim_time_s, control_period_s,
                           influence_range_m, repulsion_gain, fdi, rules, out, plant_robot, integration_step_s});
      },
      py::arg("scene"), py::arg("planner"), py::arg("faults"), py::arg("fault_at"), py::arg("mission"), py::arg("seed"),
      py::arg("max_time_s"), py::arg("control_period_s"), py::arg("influence_range_m"), py::arg("repulsion_gain"),
      py::arg("fdi"), py::arg("rules"), py::arg("out"), py::arg("plant_robot"), py::arg("integration_step_s"));
  m.attr("DEFAULT_INFLUENCE_RANGE_M") = ControllerParameters{}.influence_range_m;
  m.attr("DEFAULT_REPULSION_GAIN") = ControllerParameters{}.repulsion_gain;
}

cli::MapOptions map_flags(const py::dict& flags) {
  cli::MapOptions o;
  o.start = flags["start"].cast<std::string>();
  o.goal = flags["goal"].cast<std::string>();
  o.bounds = flags["bounds"].cast<std::string>();
  o.min_obstacle_height = flags["min_obstacle_height"].cast<std::string>();
  o.max_obstacle_height = flags["max_obstacle_height"].cast<std::string>();
  o.model_paths = flags["model_paths"].cast<std::vector<std::string>>();
  o.exclude_models = flags["exclude_models"].cast<std::vector<std::string>>();
  o.skip_missing_models = flags["skip_missing_models"].cast<bool>();
  o.robot_file = flags["robot"].cast<std::string>();
  o.print_warnings = false;
  return o;
}

void bind_verify(py::module_& m) {
  m.def(
      "verify",
      [](const std::vector<std::string>& maps, const py::dict& flags, const std::string& faults,
         const std::string& planner, int jobs, std::uint64_t seed, std::optional<double> max_sim_time_s,
         const std::string& rules, const std::string& junit, bool progress, const std::string& plant_robot,
         std::optional<double> integration_step_s) {
        cli::VerifyOptions o;
        o.plant_robot_file = plant_robot;
        o.integration_step_s = integration_step_s;
        o.maps = maps;
        o.map_flags = map_flags(flags);
        o.robot_file = o.map_flags.robot_file;
        o.faults = faults;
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
      py::arg("maps"), py::arg("flags"), py::arg("faults"), py::arg("planner"), py::arg("jobs"), py::arg("seed"),
      py::arg("max_time_s"), py::arg("rules"), py::arg("junit"), py::arg("progress"), py::arg("plant_robot"),
      py::arg("integration_step_s"));
}

void bind_bench(py::module_& m) {
  m.def(
      "bench",
      [](const std::vector<std::string>& maps, const py::dict& flags, const std::string& planners,
         const std::string& faults, int runs, double time_s, double memory_mb, int jobs, const std::string& out,
         const std::string& shard, std::uint64_t seed, bool progress) {
        cli::BenchOptions o;
        o.maps = maps;
        o.map_flags = map_flags(flags);
        o.planners = planners;
        o.faults = faults;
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
      py::arg("maps"), py::arg("flags"), py::arg("planners"), py::arg("faults"), py::arg("runs"), py::arg("time_s"),
      py::arg("memory_mb"), py::arg("jobs"), py::arg("out"), py::arg("shard"), py::arg("seed"), py::arg("progress"));
  m.attr("DEFAULT_BENCH_PLANNERS") = cli::kDefaultPlanners;
}

}  // namespace

void bind_runs(py::module_& m) {
  bind_run(m);
  bind_verify(m);
  bind_bench(m);
}

}  // namespace faultnav::python
