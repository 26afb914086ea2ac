// `faultnav fdi-sweep`: false alarms per hour and detection latency of the residual FDI over a
// grid of sensor noise, threshold r* and debounce, to choose defaults by measurement.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <optional>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bench_statistics.hpp"
#include "commands.hpp"
#include "faultnav/core/error.hpp"
#include "plot.hpp"
#include "run_support.hpp"

namespace faultnav::cli {
namespace {

struct FdiSweepOptions {
  MapOptions map;
  std::string noise;       // empty: the robot's sensor σ (fdi_parameters_for) × kNoiseFactors
  std::string thresholds;  // empty: the robot's r* × kThresholdFactors
  std::string debounce = "1,2,3,5";
  std::string fault_times = "5,15,25,35";
  double hours = 10.0;
  int jobs = 1;
  std::uint64_t seed = 1;
  std::optional<double> integration_step_s;  // unset: follow the robot
  std::string plant_robot_file;              // --plant-robot: simulated instead of the map's robot
  std::string out_dir;
  bool json = false;
  bool quiet = false;
};

struct SweepPoint {
  FdiParameters fdi;
  double expected_per_hour = 0.0;
  FalseAlarmMeasurement simulated;
  std::vector<double> latencies_s;
  int missed = 0;
  int runs = 0;
  int reached = 0;
  int closed_loop_false_alarms = 0;
};

double maximum(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
}

std::string ms(double seconds) {
  return std::isnan(seconds) ? "-" : fmt::format("{:.0f}", 1000 * seconds);
}

// The noise × threshold × debounce grid, each point validated.
// The default grid, around the robot's FDI defaults; for the omniRob σ 0.1..0.4 and r* 0.5..3 N·m.
constexpr std::array kNoiseFactors{0.5, 1.0, 1.5, 2.0};
constexpr std::array kThresholdFactors{1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0, 4.0 / 3.0, 2.0};

struct SensorNoise {
  double torque_std_Nm;
  double current_std_A;
};

// --noise σ sets both sigmas to σ (N·m and A); without it, multiples of the robot's.
std::vector<SensorNoise> noise_levels(const std::string& text, const FdiParameters& robot_fdi) {
  std::vector<SensorNoise> levels;
  if (!text.empty()) {
    for (const double sigma : parse_number_list(text, "--noise")) levels.push_back({sigma, sigma});
    return levels;
  }
  for (const double f : kNoiseFactors) {
    levels.push_back({f * robot_fdi.torque_noise_std_Nm, f * robot_fdi.current_noise_std_A});
  }
  return levels;
}

std::vector<double> threshold_levels(const std::string& text, const FdiParameters& robot_fdi) {
  if (!text.empty()) return parse_number_list(text, "--thresholds");
  std::vector<double> levels;
  for (const double f : kThresholdFactors) levels.push_back(f * robot_fdi.residual_threshold_Nm);
  return levels;
}

std::vector<SweepPoint> sweep_points(const std::vector<SensorNoise>& noise, const std::vector<double>& thresholds,
                                     const std::vector<double>& debounce) {
  std::vector<SweepPoint> points;
  for (const SensorNoise& sigma : noise) {
    for (double r : thresholds) {
      for (double d : debounce) {
        SweepPoint p;
        p.fdi.torque_noise_std_Nm = sigma.torque_std_Nm;
        p.fdi.current_noise_std_A = sigma.current_std_A;
        p.fdi.residual_threshold_Nm = r;
        if (d != std::floor(d)) throw Error(fmt::format("--debounce: {} is not a whole number of samples", d));
        p.fdi.debounce_samples = static_cast<int>(d);
        validate(p.fdi, fmt::format("--noise {} --thresholds {} --debounce {}", sigma.torque_std_Nm, r, d));
        points.push_back(p);
      }
    }
  }
  return points;
}

// Latency in the closed loop: each wheel fails alone at each time, with the commands the
// controller really sends then (a wheel commanded below r* is not seen until it is).
void measure_latency(SweepPoint& p, const LoadedMap& loaded, const MecanumModel& model, const FuzzyRuleBases& rules,
                     RunOptions o, const std::vector<double>& fault_times) {
  o.fdi = p.fdi;
  for (int wheel = 1; wheel <= 4; ++wheel) {
    for (double t : fault_times) {
      const std::vector<FaultEvent> schedule{{t, FaultSet::parse(std::to_string(wheel))}};
      const RunResult r =
          run_closed_loop(model, loaded.world, rules, loaded.scenario.missions[0], FaultSet{}, schedule, o);
      ++p.runs;
      p.reached += r.reached ? 1 : 0;
      p.closed_loop_false_alarms += r.fdi.false_alarms;
      for (const auto& d : r.fdi.detections) {
        if (d.fault_time_s >= r.time_s) continue;  // the run ended before the fault
        if (d.latency_s()) {
          p.latencies_s.push_back(*d.latency_s());
        } else {
          ++p.missed;
        }
      }
    }
  }
}

constexpr const char* kSweepCsvHeader =
    "noise_std,residual_std_Nm,threshold_Nm,debounce_samples,simulated_hours,false_alarms,false_alarms_per_hour,"
    "expected_false_alarms_per_hour,median_latency_s,max_latency_s,missed,runs,reached,closed_loop_false_alarms\n";
constexpr const char* kSweepMarkdownHeader =
    "| σ [N·m, A] | r* [N·m] | debounce | false alarms / h (simulated) | expected / h | latency median / max [ms] | "
    "missed | reached |\n"
    "|---:|---:|---:|---:|---:|---:|---:|---:|\n";

nlohmann::json json_row(const SweepPoint& p, double residual_std_Nm) {
  const double med = quantile(p.latencies_s, 0.5);
  const double worst = maximum(p.latencies_s);
  return {{"noise_std", p.fdi.torque_noise_std_Nm},
          {"current_noise_std_A", p.fdi.current_noise_std_A},
          {"residual_std_Nm", residual_std_Nm},
          {"threshold_Nm", p.fdi.residual_threshold_Nm},
          {"debounce_samples", p.fdi.debounce_samples},
          {"simulated_hours", p.simulated.hours},
          {"false_alarms", p.simulated.false_alarms},
          {"false_alarms_per_hour", p.simulated.per_hour()},
          {"expected_false_alarms_per_hour", p.expected_per_hour},
          {"median_latency_s", std::isnan(med) ? nlohmann::json() : nlohmann::json(med)},
          {"max_latency_s", std::isnan(worst) ? nlohmann::json() : nlohmann::json(worst)},
          {"missed", p.missed},
          {"runs", p.runs},
          {"reached", p.reached},
          {"closed_loop_false_alarms", p.closed_loop_false_alarms}};
}

std::string csv_row(const SweepPoint& p, double residual_std_Nm) {
  const double med = quantile(p.latencies_s, 0.5);
  const double worst = maximum(p.latencies_s);
  return fmt::format(
      "{},{:.6g},{},{},{},{},{:.6g},{:.6g},{},{},{},{},{},{}\n", p.fdi.torque_noise_std_Nm, residual_std_Nm,
      p.fdi.residual_threshold_Nm, p.fdi.debounce_samples, p.simulated.hours, p.simulated.false_alarms,
      p.simulated.per_hour(), p.expected_per_hour, std::isnan(med) ? "" : fmt::format("{:.4f}", med),
      std::isnan(worst) ? "" : fmt::format("{:.4f}", worst), p.missed, p.runs, p.reached, p.closed_loop_false_alarms);
}

std::string markdown_row(const SweepPoint& p) {
  return fmt::format("| {} | {} | {} | {:.3g} | {:.2g} | {} / {} | {} | {}/{} |\n", p.fdi.torque_noise_std_Nm,
                     p.fdi.residual_threshold_Nm, p.fdi.debounce_samples, p.simulated.per_hour(), p.expected_per_hour,
                     ms(quantile(p.latencies_s, 0.5)), ms(maximum(p.latencies_s)), p.missed, p.reached, p.runs);
}

// One chart per debounce: log10 expected false alarms per hour and median latency over r*,
// one line per noise level (simulated counts are in the CSV; most are 0 where it matters).
void write_fdi_charts(const std::filesystem::path& out, const std::vector<SweepPoint>& points,
                      const std::vector<double>& noise, const std::vector<double>& debounce) {
  std::vector<Chart> alarms;
  std::vector<Chart> latency;
  for (double d : debounce) {
    Chart a{fmt::format("false alarms, debounce {} (log10 per hour, expected; floor -6)", d),
            "threshold r* [N m]",
            "log10 alarms/h",
            {}};
    Chart l{fmt::format("detection latency, debounce {} (median of single-wheel faults)", d),
            "threshold r* [N m]",
            "latency [ms]",
            {}};
    for (double sigma : noise) {
      Series sa{fmt::format("sigma {}", sigma), {}, {}};
      Series sl{fmt::format("sigma {}", sigma), {}, {}};
      for (const auto& p : points) {
        if (p.fdi.torque_noise_std_Nm != sigma || p.fdi.debounce_samples != static_cast<int>(d)) continue;
        sa.x.push_back(p.fdi.residual_threshold_Nm);
        sa.y.push_back(std::max(-6.0, std::log10(std::max(p.expected_per_hour, 1e-300))));
        const double med = quantile(p.latencies_s, 0.5);
        if (!std::isnan(med)) {
          sl.x.push_back(p.fdi.residual_threshold_Nm);
          sl.y.push_back(1000 * med);
        }
      }
      a.series.push_back(std::move(sa));
      l.series.push_back(std::move(sl));
    }
    alarms.push_back(std::move(a));
    latency.push_back(std::move(l));
  }
  for (const char* ext : {".png", ".svg"}) {
    write_charts(out / (std::string("fdi_false_alarms") + ext), alarms);
    write_charts(out / (std::string("fdi_latency") + ext), latency);
  }
}

int run_fdi_sweep(const FdiSweepOptions& options) {
  if (options.jobs < 1 || options.jobs > 256) throw Error("--jobs: must be in 1..256");
  if (!(options.hours > 0.0) || options.hours > 1e4) throw Error("--hours: must be in (0, 10000]");
  const LoadedMap loaded = load_map(options.map);
  if (loaded.scenario.missions.empty()) {
    throw Error(
        fmt::format("{}: the map has no start and goal (give --start and --goal)", loaded.scenario.source.string()));
  }
  const FdiParameters robot_fdi = fdi_parameters_for(loaded.robot);
  const std::vector<SensorNoise> noise_grid = noise_levels(options.noise, robot_fdi);
  std::vector<double> noise;  // the torque σ of each level names it in the charts
  for (const SensorNoise& level : noise_grid) noise.push_back(level.torque_std_Nm);
  const auto debounce = parse_number_list(options.debounce, "--debounce");
  const auto fault_times = parse_number_list(options.fault_times, "--fault-times");
  for (double t : fault_times) {
    if (t < 0) throw Error(fmt::format("--fault-times: {} must be >= 0", t));
  }
  std::vector<SweepPoint> points = sweep_points(noise_grid, threshold_levels(options.thresholds, robot_fdi), debounce);
  const FuzzyRuleBases rules = load_rules("");
  const MecanumModel model(loaded.robot);
  RunOptions base = run_options_for(loaded.scenario, default_run_options(loaded.robot));
  base.record_trajectory = false;
  base.seed = options.seed;
  base.plant_model = plant_model(options.plant_robot_file);
  if (base.plant_model) {
    validate_plant(loaded.robot, base.plant_model->parameters(), "--plant-robot " + options.plant_robot_file);
  }
  base.integration_step_s = checked_integration_step(
      options.integration_step_s, base.plant_model ? *base.plant_model : model, base.control_period_s);
  const double torque_constant_NmA = loaded.robot.torque_constant_NmA;
  Progress progress(points.size(), "FDI configurations", options.quiet);
  const auto point_name = [&](std::size_t i) {
    return fmt::format("noise {:g}, r* {:g} N·m, debounce {}", points[i].fdi.torque_noise_std_Nm,
                       points[i].fdi.residual_threshold_Nm, points[i].fdi.debounce_samples);
  };
  run_parallel(points.size(), options.jobs, progress, point_name, [&](std::size_t i) {
    SweepPoint& p = points[i];
    p.expected_per_hour = expected_false_alarms_per_hour(p.fdi, torque_constant_NmA, base.control_period_s);
    p.simulated =
        simulate_false_alarms(p.fdi, torque_constant_NmA, base.control_period_s, options.hours, options.seed + i);
    measure_latency(p, loaded, model, rules, base, fault_times);
  });

  nlohmann::json all = nlohmann::json::array();
  std::string csv = kSweepCsvHeader;
  std::string table = kSweepMarkdownHeader;
  for (const auto& p : points) {
    const double residual_std_Nm = residual_noise_std_Nm(p.fdi, torque_constant_NmA);
    all.push_back(json_row(p, residual_std_Nm));
    csv += csv_row(p, residual_std_Nm);
    table += markdown_row(p);
  }
  if (!options.out_dir.empty()) {
    const std::filesystem::path out = options.out_dir;
    std::filesystem::create_directories(out);
    write_file_atomically(out / "fdi_sweep.csv", csv);
    write_file_atomically(out / "fdi_sweep.json", all.dump(2) + "\n");
    write_file_atomically(out / "fdi_sweep.md", table);
    write_fdi_charts(out, points, noise, debounce);
  }
  std::cout << (options.json ? all.dump(2) + "\n" : table);
  return kExitOk;
}

}  // namespace

void add_fdi_commands(CLI::App& app, CommandRunner& runner) {
  auto options = std::make_shared<FdiSweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "fdi-sweep", "Sweep sensor noise, threshold r* and debounce: false alarms per hour and detection latency");
  options->map.add_to(*sweep, false);
  sweep->add_option("--noise", options->noise,
                    "Sensor noise σ levels (torque σ [N·m] = current σ [A]), comma separated (default: 0.5, 1, 1.5 "
                    "and 2 x the robot's sensor σ: 0.1,0.2,0.3,0.4 for the omniRob)");
  sweep->add_option("--thresholds", options->thresholds,
                    "Residual thresholds r* [N·m] (default: 1/3, 1/2, 2/3, 1, 4/3 and 2 x the robot's r* = 0.15 "
                    "tau_max: 0.5,0.75,1,1.5,2,3 for the omniRob)");
  sweep->add_option("--debounce", options->debounce, "Debounce lengths [samples]")->capture_default_str();
  sweep->add_option("--fault-times", options->fault_times, "Times [s] at which each wheel fails in the latency runs")
      ->capture_default_str();
  sweep->add_option("--hours", options->hours, "Hours of healthy driving simulated per configuration")
      ->capture_default_str();
  sweep->add_option("--jobs", options->jobs, "Configurations run in parallel")->capture_default_str();
  sweep->add_option("--seed", options->seed, "Noise seed")->check(non_negative_integer());
  add_integration_step_option(*sweep, options->integration_step_s);
  add_plant_robot_option(*sweep, options->plant_robot_file);
  sweep->add_option("--out", options->out_dir, "Write fdi_sweep.{csv,json,md} and PNG/SVG plots into this directory");
  sweep->add_flag("--json", options->json, "Print JSON instead of the Markdown table");
  sweep->add_flag("--quiet", options->quiet, "No progress on stderr");
  sweep->callback([options, &runner] {
    runner = [options] {
      FdiSweepOptions o = *options;
      if (o.map.map_file.empty()) o.map.map_file = find_data_file("maps/paper.yaml").string();
      return run_fdi_sweep(o);
    };
  });
}

}  // namespace faultnav::cli
