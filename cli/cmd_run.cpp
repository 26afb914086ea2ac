// `faultnav run` (one mission under a fault set) and `faultnav sweep` (many fault sets, with a
// summary table and combined plots).

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "plot.hpp"
#include "run_support.hpp"

namespace faultnav::cli {

void RunCommandOptions::add_to(CLI::App& command) {
  map.add_to(command);
  command.add_option("--faults", faults, "Failed wheels from the start, as digits (24) or none (default: the map's)");
  command.add_option("--fault-at", fault_at, "T:W fails wheels W at time T s, e.g. 12.5:1 (repeatable)");
  command.add_option("--out", out_dir, "Write trajectory CSV, plots (PNG+SVG) and result.json into this directory");
  command
      .add_option("--planner", planner,
                  "fuzzy: the paper's controller; hybrid: a global route as via points, re-planned when stuck")
      ->check(CLI::IsMember({"fuzzy", "hybrid"}));
  command.add_option("--rules", rules_dir, "Directory with run_to_goal.fis and obstacle_avoidance.fis");
  command.add_option("--seed", seed, "Sensor-noise seed")->check(non_negative_integer());
  command.add_option("--max-time", max_sim_time_s,
                     fmt::format("Time-out [s] (default: the map's time_limit_s, else {:g})", kDefaultMaxSimTime_s));
  command.add_option("--control-period", control_period_s, "Control period [s]");
  add_integration_step_option(command, integration_step_s);
  command.add_option("--influence-range", influence_range_m,
                     "d_o: obstacle controller range [m] (default: 1.5 x the robot's size next to the omniRob)");
  command.add_option("--repulsion-gain", repulsion_gain, "alpha: weight of the obstacle controller (default 1)");
  add_plant_robot_option(command, plant_robot_file);
  command.add_flag("--no-fdi", no_fdi, "The controller knows the faults at once instead of detecting them");
  fdi.add_to(command);
  add_param_option(command, params);
  command.add_flag("--json", json, "Print the result as JSON");
  command.add_flag("--quiet", quiet, "No progress on stderr");
}

RunSettings RunCommandOptions::settings(const Scenario& scenario, const RobotParameters& robot) const {
  RunSettings settings = default_settings(robot);
  RunOptions& o = settings.run;
  o = run_options_for(scenario, o);
  if (max_sim_time_s) {
    o.max_sim_time_s = *max_sim_time_s;
    o.time_limit_fits_mission = false;  // the user said how long
  }
  o.seed = seed;
  o.use_fdi = !no_fdi;
  o.control_period_s = control_period_s;
  if (influence_range_m) o.controller.influence_range_m = *influence_range_m;
  if (repulsion_gain) o.controller.repulsion_gain = *repulsion_gain;
  o.exact_obstacle_distance = true;  // the trajectory CSV and plots show the exact distance
  fdi.apply(o.fdi);
  if (integration_step_s) o.integration_step_s = *integration_step_s;
  // --param applies after the other flags, so its integration_step wins over --integration-step.
  bool step_from_param = false;
  for (const auto& assignment : params) {
    set_parameter(settings, assignment, "--param");
    step_from_param = step_from_param || assignment.rfind("integration_step=", 0) == 0;
  }
  o.plant_model = plant_model(plant_robot_file);
  if (o.plant_model) validate_plant(robot, o.plant_model->parameters(), "--plant-robot " + plant_robot_file);
  // integration_step=0 through --param follows the robot, as the default does.
  if (step_from_param ? o.integration_step_s > 0.0 : integration_step_s.has_value()) {
    o.integration_step_s = checked_integration_step(
        o.integration_step_s, o.plant_model ? *o.plant_model : MecanumModel(robot), o.control_period_s,
        step_from_param ? "--param integration_step" : "--integration-step");
  }
  validate(o, "command line");
  validate(settings.hybrid, "command line");
  return settings;
}

FaultEvent parse_fault_at(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw Error(fmt::format("--fault-at: '{}' must be T:W, e.g. 12.5:1", text));
  const auto t = parse_numbers(text.substr(0, colon), "--fault-at", 1, 1)[0];
  if (t < 0) throw Error(fmt::format("--fault-at: time {} must be >= 0", t));
  const FaultSet wheels = FaultSet::parse(text.substr(colon + 1), "--fault-at");
  if (wheels.empty()) throw Error(fmt::format("--fault-at: '{}' names no wheel", text));
  return {t, wheels};
}

RunResult drive(const std::string& planner, const MecanumModel& model, const CollisionWorld& world,
                const FuzzyRuleBases& rules, const Mission& mission, FaultSet initial,
                const std::vector<FaultEvent>& schedule, const RunSettings& settings) {
  if (planner == "hybrid") {
    return run_hybrid(model, world, rules, mission, initial, schedule, settings.run, settings.hybrid).run;
  }
  if (planner != "fuzzy") throw Error(fmt::format("--planner: '{}' is not fuzzy or hybrid", planner));
  return run_closed_loop(model, world, rules, mission, initial, schedule, settings.run);
}

FuzzyRuleBases load_rules(const std::string& rules_dir) {
  return rules_dir.empty() ? FuzzyRuleBases::load_shipped() : FuzzyRuleBases::load(rules_dir);
}

nlohmann::json result_json(const RunResult& r, const Mission& mission, FaultSet initial,
                           const std::vector<FaultEvent>& schedule) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : schedule) events.push_back({{"time_s", e.time_s}, {"wheels", e.wheels.wheels()}});
  nlohmann::json detections = nlohmann::json::array();
  for (const auto& d : r.fdi.detections) {
    detections.push_back({{"wheel", d.wheel},
                          {"fault_time_s", d.fault_time_s},
                          {"detected", d.detection_time_s.has_value()},
                          {"latency_s", d.latency_s() ? nlohmann::json(*d.latency_s()) : nlohmann::json(nullptr)}});
  }
  return {
      {"mission", mission.name},
      {"outcome", std::string(to_string(r.outcome))},
      {"reached", r.reached},
      {"message", r.message},
      {"collisions", r.collisions},
      {"boundary_violations", r.boundary_violations},
      {"path_length_m", r.path_length_m},
      {"min_clearance_m", r.min_clearance_m ? nlohmann::json(*r.min_clearance_m) : nlohmann::json(nullptr)},
      {"time_to_goal_s", r.reached ? nlohmann::json(r.time_to_goal_s) : nlohmann::json(nullptr)},
      {"time_s", r.time_s},
      {"control_effort_N2m2s", r.control_effort_N2m2s},
      {"steps", r.steps},
      {"safety_stops", r.safety_stops},
      {"safety_withheld", r.safety_withheld},
      {"wall_time_s", r.wall_time_s},
      {"state", std::string(to_string(r.paper_state))},
      {"faults", r.faults.wheels()},
      {"initial_faults", initial.wheels()},
      {"fault_schedule", events},
      {"fdi", {{"detections", detections}, {"false_alarms", r.fdi.false_alarms}}},
  };
}

namespace {

std::string trajectory_csv(const RunResult& r) {
  std::ostringstream out;
  out << "time_s,x_m,y_m,theta_rad,vx_mps,vy_mps,omega_radps,tau1_Nm,tau2_Nm,tau3_Nm,tau4_Nm,"
         "cmd1_Nm,cmd2_Nm,cmd3_Nm,cmd4_Nm,goal_distance_m,obstacle_distance_m,obstacle_bearing_rad,"
         "attraction,repulsion,actual_faults,known_faults\n";
  for (const auto& s : r.trajectory) {
    out << fmt::format(
        "{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},"
        "{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{}\n",
        s.time_s, s.state.pose.x_m, s.state.pose.y_m, s.state.pose.theta_rad, s.state.twist.vx_mps,
        s.state.twist.vy_mps, s.state.twist.omega_radps, s.applied_Nm[0], s.applied_Nm[1], s.applied_Nm[2],
        s.applied_Nm[3], s.commanded_Nm[0], s.commanded_Nm[1], s.commanded_Nm[2], s.commanded_Nm[3], s.goal_distance_m,
        std::isfinite(s.obstacle_distance_m) ? s.obstacle_distance_m : -1.0, s.obstacle_bearing_rad, s.attraction,
        s.repulsion, s.actual_faults.to_string(), s.known_faults.to_string());
  }
  return out.str();
}

}  // namespace

void write_run_files(const std::filesystem::path& dir, const std::string& title, const CollisionWorld& world,
                     const Mission& mission, const RunResult& r, const nlohmann::json& summary) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "trajectory.csv", trajectory_csv(r));
  write_file_atomically(dir / "result.json", summary.dump(2) + "\n");
  Series path{"path", {}, {}};
  std::vector<Chart> torques;
  Series error{"position error", {}, {}};
  std::array<Series, 4> wheel;
  for (int w = 0; w < 4; ++w) wheel[w].label = fmt::format("wheel {}", w + 1);
  for (const auto& s : r.trajectory) {
    path.x.push_back(s.state.pose.x_m);
    path.y.push_back(s.state.pose.y_m);
    error.x.push_back(s.time_s);
    error.y.push_back(s.goal_distance_m);
    for (int w = 0; w < 4; ++w) {
      wheel[w].x.push_back(s.time_s);
      wheel[w].y.push_back(s.applied_Nm[w]);
    }
  }
  for (int w = 0; w < 4; ++w)
    torques.push_back({fmt::format("{}: torque of motor {}", title, w + 1), "time [s]", "torque [N m]", {wheel[w]}});
  for (const char* ext : {".png", ".svg"}) {
    write_map_plot(dir / (std::string("path") + ext), title, world, {path}, mission.start, mission.goal);
    write_charts(dir / (std::string("torques") + ext), torques, 900, 200);
    write_charts(dir / (std::string("error") + ext),
                 {{title + ": position error", "time [s]", "distance to goal [m]", {error}}});
  }
}

namespace {

int run_one(const RunCommandOptions& options) {
  const LoadedMap loaded = load_map(options.map);
  if (loaded.scenario.missions.empty()) {
    throw Error(
        fmt::format("{}: the map has no start and goal (give --start and --goal)", loaded.scenario.source.string()));
  }
  const FaultSet initial =
      options.faults.empty() ? loaded.scenario.initial_faults : FaultSet::parse(options.faults, "--faults");
  std::vector<FaultEvent> schedule = loaded.scenario.fault_schedule;
  for (const auto& text : options.fault_at) schedule.push_back(parse_fault_at(text));
  const RunSettings settings = options.settings(loaded.scenario, loaded.robot);
  const FuzzyRuleBases rules = load_rules(options.rules_dir);
  const MecanumModel model(loaded.robot);
  const Mission& mission = loaded.scenario.missions[0];
  const RunResult result = drive(options.planner, model, loaded.world, rules, mission, initial, schedule, settings);
  const nlohmann::json summary = result_json(result, mission, initial, schedule);
  if (!options.out_dir.empty() && result.outcome != Outcome::uncontrollable) {
    const std::string title = fmt::format("{} - faults {} ({})", loaded.scenario.name, result.faults.to_string(),
                                          to_string(result.paper_state));
    write_run_files(options.out_dir, title, loaded.world, mission, result, summary);
  }
  if (options.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{}: faults {} ({}): {} - {}\n  path {:.2f} m, min clearance {}, {} steps, {:.3f} s wall\n",
        loaded.scenario.name, result.faults.to_string(), to_string(result.paper_state), to_string(result.outcome),
        result.message, result.path_length_m,
        result.min_clearance_m ? fmt::format("{:.3f} m", *result.min_clearance_m) : "none (nothing driven)",
        result.steps, result.wall_time_s);
    for (const auto& d : result.fdi.detections) {
      std::cout << (d.latency_s()
                        ? fmt::format("  FDI: wheel {} failed at {:.2f} s, detected after {:.0f} ms\n", d.wheel,
                                      d.fault_time_s, 1000 * *d.latency_s())
                        : fmt::format("  FDI: wheel {} failed at {:.2f} s, not detected\n", d.wheel, d.fault_time_s));
    }
    if (result.fdi.false_alarms > 0) std::cout << fmt::format("  FDI: {} false alarm(s)\n", result.fdi.false_alarms);
  }
  if (result.outcome == Outcome::uncontrollable) std::cerr << "faultnav: " << result.message << "\n";
  return result.reached ? kExitOk : kExitFailed;
}

struct SweepOptions {
  RunCommandOptions run;
  std::string fault_list = "all";
};

}  // namespace

std::vector<FaultSet> parse_fault_list(const std::string& text) {
  if (text == "all") {  // the 11 controllable sets, in the paper's order of states
    std::vector<FaultSet> sets;
    for (const char* s : {"none", "1", "2", "3", "4", "12", "34", "23", "14", "13", "24"})
      sets.push_back(FaultSet::parse(s));
    return sets;
  }
  std::vector<FaultSet> sets;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw Error(fmt::format("--faults: empty item in '{}'", text));
    sets.push_back(FaultSet::parse(item, "--faults"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return sets;
}

namespace {

int run_sweep(const SweepOptions& options) {
  const LoadedMap loaded = load_map(options.run.map);
  if (loaded.scenario.missions.empty()) {
    throw Error(
        fmt::format("{}: the map has no start and goal (give --start and --goal)", loaded.scenario.source.string()));
  }
  const auto sets = parse_fault_list(options.fault_list);
  std::vector<FaultEvent> schedule;
  for (const auto& text : options.run.fault_at) schedule.push_back(parse_fault_at(text));
  const RunSettings settings = options.run.settings(loaded.scenario, loaded.robot);
  const FuzzyRuleBases rules = load_rules(options.run.rules_dir);
  const MecanumModel model(loaded.robot);
  const Mission& mission = loaded.scenario.missions[0];
  const std::filesystem::path out = options.run.out_dir;
  nlohmann::json all = nlohmann::json::array();
  std::vector<Series> paths;
  std::vector<Series> errors;
  std::string table =
      "| faults | state | outcome | path [m] | min clearance [m] | time to goal [s] | FDI latency [ms] |\n"
      "|---|---|---|---:|---:|---:|---:|\n";
  std::string csv =
      "faults,state,outcome,reached,path_length_m,min_clearance_m,time_to_goal_s,max_fdi_latency_s,collisions,boundary_"
      "violations\n";
  bool every_reached = true;
  Progress progress(sets.size(), "sweep", options.run.quiet);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const FaultSet set = sets[k];
    const RunResult r = drive(options.run.planner, model, loaded.world, rules, mission, set, schedule, settings);
    nlohmann::json j = result_json(r, mission, set, schedule);
    double latency = 0.0;
    for (const auto& d : r.fdi.detections) latency = std::max(latency, d.latency_s().value_or(0.0));
    every_reached = every_reached && r.reached;
    if (!out.empty() && r.outcome != Outcome::uncontrollable) {
      const std::string title =
          fmt::format("{} - faults {} ({})", loaded.scenario.name, r.faults.to_string(), to_string(r.paper_state));
      write_run_files(out / fmt::format("faults_{}", set.to_string()), title, loaded.world, mission, r, j);
      Series p{set.to_string(), {}, {}};
      Series e{set.to_string(), {}, {}};
      for (const auto& s : r.trajectory) {
        p.x.push_back(s.state.pose.x_m);
        p.y.push_back(s.state.pose.y_m);
        e.x.push_back(s.time_s);
        e.y.push_back(s.goal_distance_m);
      }
      paths.push_back(std::move(p));
      errors.push_back(std::move(e));
    }
    const std::string time_to_goal = r.reached ? fmt::format("{:.1f}", r.time_to_goal_s) : "-";
    table +=
        fmt::format("| {} | {} | {} | {:.2f} | {} | {} | {:.0f} |\n", set.to_string(), to_string(r.paper_state),
                    to_string(r.outcome), r.path_length_m,
                    r.min_clearance_m ? fmt::format("{:.3f}", *r.min_clearance_m) : "-", time_to_goal, 1000 * latency);
    csv += fmt::format(
        "{},{},{},{},{:.4f},{},{},{:.4f},{},{}\n", set.to_string(), to_string(r.paper_state), to_string(r.outcome),
        r.reached, r.path_length_m, r.min_clearance_m ? fmt::format("{:.4f}", *r.min_clearance_m) : "",
        r.reached ? fmt::format("{:.3f}", r.time_to_goal_s) : "", latency, r.collisions, r.boundary_violations);
    all.push_back(j);
    progress.finished(fmt::format("faults {}: {}", set.to_string(), to_string(r.outcome)));
  }
  progress.close();
  if (!out.empty()) {
    write_file_atomically(out / "summary.md", table);
    write_file_atomically(out / "summary.csv", csv);
    write_file_atomically(out / "summary.json", all.dump(2) + "\n");
    for (const char* ext : {".png", ".svg"}) {
      write_map_plot(out / (std::string("paths") + ext), loaded.scenario.name + ": paths per fault set", loaded.world,
                     paths, mission.start, mission.goal);
      write_charts(out / (std::string("errors") + ext), {{loaded.scenario.name + ": position error per fault set",
                                                          "time [s]", "distance to goal [m]", errors}});
    }
  }
  if (options.run.json) {
    std::cout << all.dump(2) << "\n";
  } else {
    std::cout << table;
  }
  return every_reached ? kExitOk : kExitFailed;
}

}  // namespace

void add_run_commands(CLI::App& app, CommandRunner& runner) {
  auto options = std::make_shared<RunCommandOptions>();
  auto* run = app.add_subcommand("run", "Drive the robot to the goal with the fault-tolerant fuzzy controller");
  options->add_to(*run);
  run->callback([&runner, options] { runner = [options] { return run_one(*options); }; });

  auto sweep_options = std::make_shared<SweepOptions>();
  auto* sweep =
      app.add_subcommand("sweep", "Run one map under many fault sets: summary table (Markdown, CSV) and plots");
  sweep_options->run.add_to(*sweep);
  // Here --faults is a list: all (the 11 controllable sets) or none,1,24,...
  sweep->get_option("--faults")->description("Fault sets: all (the 11 controllable) or a list such as none,1,24");
  sweep->final_callback([&runner, sweep_options] {
    sweep_options->fault_list = sweep_options->run.faults.empty() ? "all" : sweep_options->run.faults;
    runner = [sweep_options] { return run_sweep(*sweep_options); };
  });
}

}  // namespace faultnav::cli
