// `faultnav verify`: CI checks of maps — every map × mission × fault set is run and its
// trajectory re-checked for collisions independently of the controller; a terminal table,
// JUnit XML and JSON. Exit 0 when every case passes, 1 when any fails, 2 on bad input.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "faultnav/core/error.hpp"
#include "run_support.hpp"
#include "verify.hpp"

namespace faultnav::cli {
namespace {

struct VerifyCase {
  std::size_t map = 0;
  std::size_t mission = 0;
  FaultSet faults;
  std::string invalid;  // why the mission itself is invalid, if it is
  // results
  bool passed = false;
  std::string outcome;
  std::string message;
  double path_length_m = 0.0;
  std::optional<double> min_clearance_m;  // none: nothing was driven
  double wall_time_s = 0.0;
  std::string state;
  // FDI: the longest detection latency, wheels never reported, healthy wheels reported
  std::optional<double> fdi_latency_s;
  int fdi_missed = 0;
  int fdi_false_alarms = 0;
};

struct LoadedVerifyMap {
  Scenario scenario;
  RobotParameters robot;
  std::unique_ptr<MecanumModel> model;
  std::unique_ptr<CollisionWorld> world;
};

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

// The trajectory re-checked with the world alone, motion by motion: the controller's own
// checks are not trusted.
std::string independent_collision_check(const CollisionWorld& world, const RunResult& r) {
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const auto& a = r.trajectory[i - 1];
    const auto& b = r.trajectory[i];
    if (!check_motion(world, a.state.pose, b.state.pose, 1e-6).free) {
      return fmt::format(
          "independent check: the footprint touches an obstacle or the boundary between t = {:.2f} s and "
          "{:.2f} s near ({:.2f}, {:.2f})",
          a.time_s, b.time_s, b.state.pose.x_m, b.state.pose.y_m);
    }
  }
  return "";
}

// Loads one map for verify and appends its cases (one per mission × fault set); a mission whose
// start or goal is in collision or out of bounds fails its cases instead of the command.
LoadedVerifyMap load_verify_map(const VerifyOptions& options, std::size_t m, const std::vector<FaultSet>& sets,
                                std::vector<VerifyCase>& cases) {
  LoadedVerifyMap loaded;
  ScenarioOverrides overrides = options.map_flags.overrides();
  overrides.validate_missions = false;
  loaded.scenario = load_scenario(options.maps[m], overrides);  // malformed input: exit 2
  for (const auto& warning : loaded.scenario.warnings) std::cerr << "faultnav: warning: " << warning << "\n";
  loaded.robot = scenario_robot(loaded.scenario, options.robot_file);
  loaded.model = std::make_unique<MecanumModel>(loaded.robot);
  loaded.world = std::make_unique<CollisionWorld>(make_collision_world(loaded.scenario, loaded.robot));
  if (loaded.scenario.missions.empty()) {
    // Alone it is a mistake; among others (`verify maps/*.yaml`, which holds a bare grid) it is
    // skipped, and verify fails only if no map has a mission.
    const std::string message =
        fmt::format("{}: the map has no start/goal mission to verify", loaded.scenario.source.string());
    if (options.maps.size() == 1) throw Error(message);
    std::cerr << "faultnav: warning: " << message << "; skipped\n";
  }
  for (std::size_t k = 0; k < loaded.scenario.missions.size(); ++k) {
    std::string invalid;
    Scenario one = loaded.scenario;
    one.missions = {loaded.scenario.missions[k]};
    try {
      validate_missions(one, *loaded.world);
    } catch (const Error& e) {
      invalid = e.what();
    }
    for (const auto set : sets) {
      VerifyCase c;
      c.map = m;
      c.mission = k;
      c.faults = set;
      c.invalid = invalid;
      cases.push_back(std::move(c));
    }
  }
  return loaded;
}

// Drives one case and judges it: reached, and no collision or boundary violation by the
// loop's own account or by an independent re-check of the trajectory.
void run_case(VerifyCase& c, const LoadedVerifyMap& map, const FuzzyRuleBases& rules, const VerifyOptions& options,
              const std::shared_ptr<const MecanumModel>& plant) {
  c.state = std::string(to_string(classify(c.faults)));
  if (!c.invalid.empty()) {
    c.outcome = "invalid_mission";
    c.message = c.invalid;
    return;
  }
  RunSettings settings = default_settings(map.robot);
  RunOptions& o = settings.run;
  o = run_options_for(map.scenario, o);
  if (options.max_sim_time_s) {
    o.max_sim_time_s = *options.max_sim_time_s;
    o.time_limit_fits_mission = false;  // the user said how long
  }
  o.seed = options.seed;
  options.fdi.apply(o.fdi);  // the flags over the robot's defaults
  for (const auto& assignment : options.params) set_parameter(settings, assignment, "--param");
  o.plant_model = plant;
  o.integration_step_s = options.integration_step_s.value_or(0.0);  // checked in run_verify
  const Mission& mission = map.scenario.missions[c.mission];
  const RunResult r =
      drive(options.planner, *map.model, *map.world, rules, mission, c.faults, map.scenario.fault_schedule, settings);
  c.outcome = std::string(to_string(r.outcome));
  c.message = r.message;
  c.path_length_m = r.path_length_m;
  c.min_clearance_m = r.min_clearance_m;
  c.wall_time_s = r.wall_time_s;
  const std::string check = r.outcome == Outcome::uncontrollable ? "" : independent_collision_check(*map.world, r);
  if (!check.empty()) {
    c.outcome = "collision";
    c.message = check;
  }
  for (const auto& d : r.fdi.detections) {
    if (!d.detection_time_s) {
      ++c.fdi_missed;
    } else {
      c.fdi_latency_s = std::max(c.fdi_latency_s.value_or(0.0), *d.latency_s());
    }
  }
  c.fdi_false_alarms = r.fdi.false_alarms;
  c.passed = r.reached && check.empty() && r.collisions == 0 && r.boundary_violations == 0;
  // A failed wheel the FDI never reported, or a healthy one it did, fails the case too.
  if (c.passed && (c.fdi_missed > 0 || c.fdi_false_alarms > 0)) {
    c.passed = false;
    c.message +=
        fmt::format(" (FDI: {} failed wheel(s) never reported, {} false alarm(s))", c.fdi_missed, c.fdi_false_alarms);
  }
}

nlohmann::json case_json(const VerifyCase& c, const LoadedVerifyMap& map) {
  return {{"map", map.scenario.source.string()},
          {"map_index", c.map},
          {"map_name", map.scenario.name},
          {"mission", map.scenario.missions[c.mission].name},
          {"faults", c.faults.wheels()},
          {"faults_name", c.faults.to_string()},
          {"state", c.state},
          {"passed", c.passed},
          {"outcome", c.outcome},
          {"message", c.message},
          {"path_length_m", c.path_length_m},
          {"min_clearance_m", c.min_clearance_m ? nlohmann::json(*c.min_clearance_m) : nlohmann::json()},
          {"wall_time_s", c.wall_time_s},
          {"fdi_latency_s", c.fdi_latency_s ? nlohmann::json(*c.fdi_latency_s) : nlohmann::json()},
          {"fdi_missed", c.fdi_missed},
          {"fdi_false_alarms", c.fdi_false_alarms},
          {"robot", map.robot.name}};
}

}  // namespace

VerifyReport verify_maps(const VerifyOptions& options) {
  if (options.jobs < 1 || options.jobs > 256) throw Error("--jobs: must be in 1..256");
  if (options.max_sim_time_s && (!std::isfinite(*options.max_sim_time_s) || *options.max_sim_time_s <= 0.0)) {
    throw Error(
        fmt::format("--max-time: must be a finite positive number of seconds, got {}", *options.max_sim_time_s));
  }
  // Explicit S6 sets are kept (and fail as uncontrollable); "all" is the 11 controllable ones.
  const std::vector<FaultSet> sets = options.fault_sets.empty() ? parse_fault_list(options.faults) : options.fault_sets;
  const FuzzyRuleBases rules = load_rules(options.rules_dir);
  FdiParameters checked;
  options.fdi.apply(checked);  // a bad flag fails before any map loads
  RunSettings checked_settings;
  for (const auto& assignment : options.params) set_parameter(checked_settings, assignment, "--param");
  validate(checked_settings.run, "--param");
  validate(checked_settings.hybrid, "--param");
  const std::shared_ptr<const MecanumModel> plant = plant_model(options.plant_robot_file);
  std::vector<LoadedVerifyMap> maps;
  std::vector<VerifyCase> cases;
  for (std::size_t m = 0; m < options.maps.size(); ++m) {
    maps.push_back(load_verify_map(options, m, sets, cases));
    if (plant) validate_plant(maps.back().robot, plant->parameters(), "--plant-robot " + options.plant_robot_file);
    (void)checked_integration_step(options.integration_step_s, plant ? *plant : *maps.back().model,
                                   RunOptions{}.control_period_s);  // a step a robot cannot take fails here
  }
  if (cases.empty()) throw Error("none of the maps has a start/goal mission to verify");

  const auto start_time = std::chrono::steady_clock::now();
  Progress progress(cases.size(), "verify", options.quiet);
  const auto case_name = [&](std::size_t i) {
    const VerifyCase& c = cases[i];
    return fmt::format("{} {} faults {}: {}", maps[c.map].scenario.name, maps[c.map].scenario.missions[c.mission].name,
                       c.faults.to_string(), c.passed ? "pass" : "FAIL (" + c.outcome + ")");
  };
  run_parallel(cases.size(), options.jobs, progress, case_name,
               [&](std::size_t i) { run_case(cases[i], maps[cases[i].map], rules, options, plant); });

  VerifyReport report;
  report.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  for (const auto& c : cases) {
    report.failures += c.passed ? 0 : 1;
    report.cases.push_back(case_json(c, maps[c.map]));
  }
  return report;
}

// Cases come grouped by map, in the order the maps were given: one JUnit testsuite per group.
std::string junit_xml(const VerifyReport& report) {
  const auto& cases = report.cases;
  std::string xml = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"faultnav verify\" tests=\"{}\" "
      "failures=\"{}\" errors=\"0\" time=\"{:.3f}\">\n",
      cases.size(), report.failures, report.total_time_s);
  for (std::size_t first = 0; first < cases.size();) {
    std::size_t end = first;
    std::size_t failed = 0;
    double time = 0.0;
    for (; end < cases.size() && cases[end]["map_index"] == cases[first]["map_index"]; ++end) {
      failed += cases[end]["passed"].get<bool>() ? 0 : 1;
      time += cases[end]["wall_time_s"].get<double>();
    }
    const std::string map_name = cases[first]["map_name"];
    xml += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" time=\"{:.3f}\" file=\"{}\">\n",
        xml_escape(map_name), end - first, failed, time, xml_escape(cases[first]["map"].get<std::string>()));
    for (std::size_t i = first; i < end; ++i) {
      const auto& c = cases[i];
      xml +=
          fmt::format("    <testcase classname=\"{}.{}\" name=\"faults {} ({})\" time=\"{:.3f}\"", xml_escape(map_name),
                      xml_escape(c["mission"].get<std::string>()), c["faults_name"].get<std::string>(),
                      c["state"].get<std::string>(), c["wall_time_s"].get<double>());
      if (c["passed"].get<bool>()) {
        xml += "/>\n";
      } else {
        const std::string outcome = c["outcome"];
        const std::string message = xml_escape(c["message"].get<std::string>());
        xml += fmt::format(">\n      <failure type=\"{}\" message=\"{}: {}\">{}</failure>\n    </testcase>\n", outcome,
                           outcome, message, message);
      }
    }
    xml += "  </testsuite>\n";
    first = end;
  }
  return xml + "</testsuites>\n";
}

namespace {

void print_verify_table(const VerifyReport& report) {
  std::size_t map_width = 12;  // the columns widen to the longest map and mission names
  std::size_t mission_width = 10;
  for (const auto& c : report.cases) {
    map_width = std::max(map_width, c["map_name"].get<std::string>().size());
    mission_width = std::max(mission_width, c["mission"].get<std::string>().size());
  }
  std::cout << fmt::format("{:<{}} {:<{}} {:<7} {:<5} {:<15} {:>9} {:>10} {:>8}  {}\n", "map", map_width, "mission",
                           mission_width, "faults", "state", "outcome", "path [m]", "clear [m]", "time [s]", "result");
  for (const auto& c : report.cases) {
    std::cout << fmt::format(
        "{:<{}} {:<{}} {:<7} {:<5} {:<15} {:>9.2f} {:>10} {:>8.3f}  {}\n", c["map_name"].get<std::string>(), map_width,
        c["mission"].get<std::string>(), mission_width, c["faults_name"].get<std::string>(),
        c["state"].get<std::string>(), c["outcome"].get<std::string>(), c["path_length_m"].get<double>(),
        c["min_clearance_m"].is_null() ? "-" : fmt::format("{:.3f}", c["min_clearance_m"].get<double>()),
        c["wall_time_s"].get<double>(), c["passed"].get<bool>() ? "PASS" : "FAIL: " + c["message"].get<std::string>());
  }
  std::cout << fmt::format("{} passed, {} failed\n", report.cases.size() - report.failures, report.failures);
}

int run_verify(const VerifyOptions& options) {
  const VerifyReport report = verify_maps(options);
  if (!options.junit.empty()) write_file_atomically(options.junit, junit_xml(report));
  if (options.json) {
    std::cout << report.cases.dump(2) << "\n";
  } else {
    print_verify_table(report);
  }
  return report.failures == 0 ? kExitOk : kExitFailed;
}

}  // namespace

void add_verify_commands(CLI::App& app, CommandRunner& runner) {
  auto options = std::make_shared<VerifyOptions>();
  auto* verify =
      app.add_subcommand("verify", "CI check: every map x mission x fault set reaches its goal with no collision");
  verify
      ->add_option("MAP", options->maps,
                   "Maps (several allowed): scene YAML, ROS map_server YAML, Gazebo SDF world or mesh file")
      ->required();
  options->map_flags.add_map_flags(*verify);
  verify->add_option("--faults", options->faults,
                     "all (the 11 controllable sets) or a list such as none,1,24 (S6 sets fail)");
  verify->add_option("--planner", options->planner, "fuzzy (the paper's controller) or hybrid (route guidance)")
      ->check(CLI::IsMember({"fuzzy", "hybrid"}));
  verify->add_option("--junit", options->junit, "Write JUnit XML here (one testcase per map x mission x fault set)");
  verify->add_option("--jobs", options->jobs, "Cases run in parallel");
  verify->add_option("--robot", options->robot_file, "Robot parameter YAML (default: each map's)");
  verify->add_option("--rules", options->rules_dir, "Directory with the .fis rule bases");
  verify->add_option("--seed", options->seed, "Sensor-noise seed")->check(non_negative_integer());
  options->fdi.add_to(*verify);
  add_param_option(*verify, options->params);
  add_plant_robot_option(*verify, options->plant_robot_file);
  add_integration_step_option(*verify, options->integration_step_s);
  verify->add_option(
      "--max-time", options->max_sim_time_s,
      fmt::format("Time-out per case [s] (default: the map's time_limit_s, else {:g})", kDefaultMaxSimTime_s));
  verify->add_flag("--json", options->json, "Print JSON instead of the table");
  verify->add_flag("--quiet", options->quiet, "No progress on stderr");
  verify->callback([&runner, options] { runner = [options] { return run_verify(*options); }; });
}

}  // namespace faultnav::cli
