// `faultnav bench` (the fuzzy planner against OMPL's planners: OMPL benchmark logs, summary,
// plots; shardable) and `faultnav bench-merge` (joins shards).
//
// Work is split into units: one run of every planner on one experiment (map × fault set).
// Each unit runs in its own process (so OMPL's per-process memory figure means something
// and a crashing planner cannot take the sweep down), seeded by its unit number, and writes
// DIR/units/EXPERIMENT.runR.json. Logs, summary and plots are built from the unit files, so
// merged shards give exactly the runs one unsharded invocation gives.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "bench.hpp"
#include "commands.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"
#include "faultnav/ompl/planner_benchmark.hpp"
#include "plot.hpp"
#include "run_support.hpp"

namespace faultnav::cli {

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (at - static_cast<double>(below)) * (v[above] - v[below]);
}
namespace {

struct BenchMergeOptions {
  std::vector<std::string> inputs;
  std::string out_dir;
};

nlohmann::json to_json(const ExperimentRecord& e) {
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& p : e.planners) {
    planners.push_back({{"name", p.name},
                        {"planner", p.planner},
                        {"common", p.common},
                        {"runs", p.runs},
                        {"run_indices", p.run_indices}});
  }
  return {{"name", e.name},
          {"host", e.host},
          {"cpu_info", e.cpu_info},
          {"start_time", e.start_time},
          {"setup_info", e.setup_info},
          {"ompl_version", e.ompl_version},
          {"seed", e.seed},
          {"time_limit_s", e.time_limit_s},
          {"memory_limit_mb", e.memory_limit_mb},
          {"total_duration_s", e.total_duration_s},
          {"parameters", e.parameters},
          {"planners", planners}};
}

ExperimentRecord from_json(const nlohmann::json& j) {
  ExperimentRecord e;
  e.name = j.at("name");
  e.host = j.at("host");
  e.cpu_info = j.at("cpu_info");
  e.start_time = j.at("start_time");
  e.setup_info = j.at("setup_info");
  e.ompl_version = j.at("ompl_version");
  e.seed = j.at("seed");
  e.time_limit_s = j.at("time_limit_s");
  e.memory_limit_mb = j.at("memory_limit_mb");
  e.total_duration_s = j.at("total_duration_s");
  e.parameters = j.at("parameters").get<std::map<std::string, std::string>>();
  for (const auto& p : j.at("planners")) {
    PlannerRuns runs;
    runs.name = p.at("name");
    runs.planner = p.at("planner");
    runs.common = p.at("common").get<RunProperties>();
    runs.runs = p.at("runs").get<std::vector<RunProperties>>();
    runs.run_indices = p.at("run_indices").get<std::vector<int>>();
    e.planners.push_back(std::move(runs));
  }
  return e;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, separator);) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : parse_finite_number(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parse_finite_number(text.substr(slash + 1));
  if (!k || !n || *k != std::floor(*k) || *n != std::floor(*n) || *n < 1 || *k < 1 || *k > *n || *n > 100000) {
    throw Error(fmt::format("--shard: '{}' must be k/n with 1 <= k <= n, e.g. 2/8", text));
  }
  return {static_cast<int>(*k), static_cast<int>(*n)};
}

struct Experiment {
  BenchmarkProblem problem;
  std::string name;
};

struct Unit {
  std::size_t experiment = 0;
  int run = 0;
  std::size_t number = 0;  //!< across the whole sweep: the seed and the shard key
};

double median(const std::vector<double>& v) {
  return quantile(v, 0.5);
}

double number(const RunProperties& run, const std::string& key) {
  const auto it = run.find(key);
  if (it == run.end()) return std::nan("");
  const auto v = parse_finite_number(it->second);
  return v ? *v : std::nan("");
}

std::string cell(double v, const char* format = "{:.3g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : "-";
}

// Every unit file under out/units, merged per experiment, ordered by map then name.
std::pair<std::map<std::string, ExperimentRecord>, std::vector<std::string>> read_units(
    const std::filesystem::path& out) {
  std::map<std::string, ExperimentRecord> experiments;
  std::vector<std::string> order;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(out / "units")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(std::ifstream(file));
    } catch (const nlohmann::json::exception& e) {
      throw Error(fmt::format("{}: not a faultnav bench unit: {}", file.string(), e.what()));
    }
    ExperimentRecord record = from_json(j);
    const auto it = experiments.find(record.name);
    if (it == experiments.end()) {
      order.push_back(record.name);
      experiments.emplace(record.name, std::move(record));
    } else {
      merge_experiment(it->second, record);
    }
  }
  if (experiments.empty()) throw Error(fmt::format("{}: no benchmark units found", (out / "units").string()));
  std::sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
    const auto& ea = experiments.at(a).parameters;
    const auto& eb = experiments.at(b).parameters;
    return std::make_pair(ea.at("map TEXT"), a) < std::make_pair(eb.at("map TEXT"), b);
  });
  return {std::move(experiments), std::move(order)};
}

// One planner on one experiment: what summary.md, summary.csv and summary.json each show.
struct SummaryRow {
  std::string experiment, map, faults, state, planner, log_name;
  std::string parameters;  // "look_ahead_time=0.3 heading_gain=2": the swept planner parameters
  std::size_t runs = 0;
  int solved = 0, executes = 0, collisions = 0;
  double success = 0.0, median_time = 0.0, median_solved_time = 0.0, median_length = 0.0, median_clearance = 0.0,
         median_effort = 0.0, median_to_goal = 0.0;
  // How far the median can move between runs: the spread of the solved runs' times.
  double q25_solved_time = 0.0, q75_solved_time = 0.0;
};

SummaryRow summarize(const std::string& name, const ExperimentRecord& e, const PlannerRuns& p) {
  SummaryRow row{name,
                 e.parameters.at("map TEXT"),
                 e.parameters.at("faults TEXT"),
                 e.parameters.at("paper state TEXT"),
                 p.planner,
                 p.name,
                 ""};
  constexpr std::string_view kPrefix = "planner parameter ";
  constexpr std::string_view kSuffix = " TEXT";
  for (const auto& [key, value] : e.parameters) {
    if (key.size() > kPrefix.size() + kSuffix.size() && key.compare(0, kPrefix.size(), kPrefix) == 0) {
      const std::string name = key.substr(kPrefix.size(), key.size() - kPrefix.size() - kSuffix.size());
      row.parameters += fmt::format("{}{}={}", row.parameters.empty() ? "" : " ", name, value);
    }
  }
  row.runs = p.runs.size();
  std::vector<double> time, solved_time, length, clearance, effort, to_goal;
  for (const auto& run : p.runs) {
    const bool exact = number(run, "solved BOOLEAN") == 1.0;
    const double hits_reported = number(run, "collisions INTEGER");
    const int hits = static_cast<int>(std::isfinite(hits_reported) ? hits_reported : 0);
    row.collisions += hits;
    time.push_back(number(run, "time REAL"));
    if (exact && hits == 0) {
      ++row.solved;
      solved_time.push_back(number(run, "time REAL"));
      length.push_back(number(run, "path length m REAL"));
      clearance.push_back(number(run, "min clearance m REAL"));
    }
    if (number(run, "executes under faults BOOLEAN") == 1.0) {
      ++row.executes;
      effort.push_back(number(run, "control effort REAL"));
      to_goal.push_back(number(run, "time to goal s REAL"));
    }
  }
  const double n = static_cast<double>(row.runs);
  row.success = n > 0 ? row.solved / n : std::nan("");
  row.median_time = median(time);
  row.median_solved_time = median(solved_time);
  row.median_length = median(length);
  row.median_clearance = median(clearance);
  row.median_effort = median(effort);
  row.median_to_goal = median(to_goal);
  row.q25_solved_time = quantile(solved_time, 0.25);
  row.q75_solved_time = quantile(solved_time, 0.75);
  return row;
}

constexpr const char* kBenchMarkdownHeader =
    "| experiment | faults | planner | runs | solved | executes under faults | median time [s] | "
    "median time, solved [s] | median path [m] | median min clearance [m] | median effort [N²m²s] | "
    "median time to goal [s] | collisions | time, solved: quartiles [s] |\n"
    "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";

std::string markdown_row(const SummaryRow& r) {
  const double n = static_cast<double>(r.runs);
  return fmt::format(
      "| {} | {} | {} | {} | {:.0f} % | {:.0f} % | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.experiment, r.faults,
      r.planner, r.runs, 100 * r.success, n > 0 ? 100 * r.executes / n : 0.0, cell(r.median_time),
      cell(r.median_solved_time), cell(r.median_length, "{:.1f}"), cell(r.median_clearance, "{:.2f}"),
      cell(r.median_effort, "{:.0f}"), cell(r.median_to_goal, "{:.1f}"), r.collisions,
      std::isfinite(r.q25_solved_time) ? fmt::format("{:.3g}–{:.3g}", r.q25_solved_time, r.q75_solved_time) : "-");
}

constexpr const char* kBenchCsvHeader =
    "experiment,map,faults,state,planner,log_name,runs,solved,executes_under_faults,median_time_s,"
    "median_solved_time_s,median_path_length_m,median_min_clearance_m,median_control_effort,"
    "median_time_to_goal_s,collisions,q25_solved_time_s,q75_solved_time_s,parameters\n";

std::string csv_row(const SummaryRow& r) {
  const auto full = [](double v) { return cell(v, "{:.6g}"); };
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.experiment, r.map, r.faults,
                     r.state, r.planner, r.log_name, r.runs, r.solved, r.executes, full(r.median_time),
                     full(r.median_solved_time), full(r.median_length), full(r.median_clearance), full(r.median_effort),
                     full(r.median_to_goal), r.collisions, full(r.q25_solved_time), full(r.q75_solved_time),
                     r.parameters);
}

nlohmann::json json_row(const SummaryRow& r) {
  const auto json_number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"experiment", r.experiment},
          {"map", r.map},
          {"faults", r.faults},
          {"state", r.state},
          {"planner", r.planner},
          {"log_name", r.log_name},
          {"runs", r.runs},
          {"solved", r.solved},
          {"executes_under_faults", r.executes},
          {"success_rate", json_number(r.success)},
          {"median_time_s", json_number(r.median_time)},
          {"median_solved_time_s", json_number(r.median_solved_time)},
          {"median_path_length_m", json_number(r.median_length)},
          {"median_min_clearance_m", json_number(r.median_clearance)},
          {"median_control_effort", json_number(r.median_effort)},
          {"median_time_to_goal_s", json_number(r.median_to_goal)},
          {"collisions", r.collisions},
          {"q25_solved_time_s", json_number(r.q25_solved_time)},
          {"q75_solved_time_s", json_number(r.q75_solved_time)},
          {"parameters", r.parameters}};
}

// Success, time and length per (map and faults) × planner, as bars: summary.png and .svg.
void write_summary_charts(const std::filesystem::path& out, const std::vector<SummaryRow>& rows) {
  std::vector<std::string> labels;
  std::vector<std::string> planners;
  std::map<std::pair<std::string, std::string>, std::array<double, 3>> plotted;
  for (const SummaryRow& r : rows) {
    const std::string label = r.parameters.empty() ? fmt::format("{} {}", r.map, r.faults)
                                                   : fmt::format("{} {} {}", r.map, r.faults, r.parameters);
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
    plotted[{label, r.planner}] = {100 * r.success, r.median_solved_time, r.median_length};
  }
  std::vector<BarChart> charts{{"success rate (exact solution, no collision)", "success [%]", labels, {}, false},
                               {"median time to first solution (solved runs)", "time [s]", labels, {}, true},
                               {"median path length (solved runs)", "path [m]", labels, {}, false}};
  for (const auto& planner : planners) {
    for (std::size_t c = 0; c < charts.size(); ++c) {
      Series s{planner, {}, {}};
      for (const auto& label : labels) {
        const auto it = plotted.find({label, planner});
        s.y.push_back(it == plotted.end() ? std::nan("") : it->second[c]);
      }
      charts[c].series.push_back(std::move(s));
    }
  }
  for (const char* ext : {".png", ".svg"}) write_bar_charts(out / (std::string("summary") + ext), charts);
}

// Logs, summary (Markdown, CSV, JSON) and plots from every unit file under out/units.
nlohmann::json write_results(const std::filesystem::path& out, bool print) {
  const auto [experiments, order] = read_units(out);
  std::vector<SummaryRow> rows;
  std::size_t total_runs = 0;
  for (const auto& name : order) {
    const ExperimentRecord& e = experiments.at(name);
    std::ostringstream log;
    write_ompl_log(log, e);
    write_file_atomically(out / (name + ".log"), log.str());
    for (const auto& p : e.planners) {
      rows.push_back(summarize(name, e, p));
      total_runs += p.runs.size();
    }
  }
  std::string md = kBenchMarkdownHeader;
  std::string csv = kBenchCsvHeader;
  nlohmann::json summary = nlohmann::json::array();
  for (const SummaryRow& r : rows) {
    md += markdown_row(r);
    csv += csv_row(r);
    summary.push_back(json_row(r));
  }
  write_file_atomically(out / "summary.md", md);
  write_file_atomically(out / "summary.csv", csv);
  write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  write_summary_charts(out, rows);
  if (print) {
    std::cout << md;
    std::cerr << fmt::format(
        "{} experiments, {} runs: {}/*.log (ompl_benchmark_statistics {}/*.log -d {}/bench.db), summary.md, "
        "summary.csv, summary.json, summary.png, summary.svg\n",
        order.size(), total_runs, out.string(), out.string(), out.string());
  }
  return summary;
}

}  // namespace

namespace {

void validate_bench_options(const BenchOptions& options) {
  if (options.runs < 1 || options.runs > 100000) throw Error("--runs: must be in 1..100000");
  if (!(options.time_s > 0.0) || options.time_s > 86400) throw Error("--time: must be in (0, 86400] s");
  if (!(options.memory_mb > 0.0)) throw Error("--memory: must be positive");
  if (options.jobs < 1 || options.jobs > 256) throw Error("--jobs: must be in 1..256");
}

std::vector<std::string> bench_planners(const BenchOptions& options) {
  const auto planners = split(options.planners, ',');
  if (planners.empty()) throw Error("--planners: name at least one planner");
  const auto& known = benchmark_planner_names();
  for (const auto& p : planners) {
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      throw Error(fmt::format("--planners: unknown planner '{}' (known: {})", p, fmt::join(known, ", ")));
    }
  }
  return planners;
}

// One experiment per map x fault set, every fault set controllable.
// --param NAME=V1,V2 … as every combination of one value per parameter (one empty combination
// without --param), in the order given.
std::vector<std::map<std::string, std::string>> parameter_combinations(const std::vector<std::string>& params) {
  std::vector<std::map<std::string, std::string>> combinations{{}};
  for (const std::string& param : params) {
    const auto equals = param.find('=');
    const std::string name = equals == std::string::npos ? "" : param.substr(0, equals);
    std::vector<std::string> values;
    for (std::size_t pos = equals + 1; equals != std::string::npos && pos <= param.size();) {
      const std::size_t comma = std::min(param.find(',', pos), param.size());
      values.push_back(param.substr(pos, comma - pos));
      pos = comma + 1;
    }
    const bool empty_value = std::any_of(values.begin(), values.end(), [](const auto& v) { return v.empty(); });
    if (name.empty() || values.empty() || empty_value) {
      throw Error(fmt::format("--param: '{}' must be NAME=V1[,V2...], e.g. look_ahead_time=0.3,0.5", param));
    }
    if (combinations.front().count(name) != 0) throw Error(fmt::format("--param: {} is given twice", name));
    std::vector<std::map<std::string, std::string>> next;
    for (const auto& combination : combinations) {
      for (const auto& value : values) {
        auto extended = combination;
        extended[name] = value;
        next.push_back(std::move(extended));
      }
    }
    combinations = std::move(next);
  }
  return combinations;
}

std::vector<Experiment> bench_experiments(const BenchOptions& options, const std::vector<std::string>& planners) {
  const auto combinations = parameter_combinations(options.params);
  const auto sets = parse_fault_list(options.faults);
  const auto rules = std::make_shared<const FuzzyRuleBases>(load_rules(""));
  std::vector<Experiment> experiments;
  for (const auto& map_file : options.maps) {
    MapOptions map_options = options.map_flags;
    map_options.map_file = map_file;
    LoadedMap loaded = load_map(map_options);
    if (loaded.scenario.missions.empty()) throw Error(fmt::format("{}: the map has no start and goal", map_file));
    auto model = std::make_shared<const MecanumModel>(loaded.robot);
    const std::shared_ptr<const MecanumModel> plant = plant_model(options.plant_robot_file);
    if (plant) validate_plant(loaded.robot, plant->parameters(), "--plant-robot " + options.plant_robot_file);
    const double integration_step =
        checked_integration_step(options.integration_step_s, plant ? *plant : *model, RunOptions{}.control_period_s);
    auto world = std::make_shared<const CollisionWorld>(std::move(loaded.world));
    for (const FaultSet set : sets) {
      if (!analyze(*model, set).controllable) {
        throw Error(fmt::format("--faults: {} ({}) is not controllable; benchmark controllable sets only",
                                set.to_string(), to_string(classify(set))));
      }
      for (const auto& parameters : combinations) {
        Experiment e;
        e.problem = {loaded.scenario.name,
                     model,
                     world,
                     rules,
                     loaded.scenario.missions[0],
                     set,
                     loaded.scenario.goal_tolerance_m,
                     run_options_for(loaded.scenario).max_sim_time_s,
                     run_options_for(loaded.scenario).time_limit_fits_mission,
                     parameters};
        e.problem.integration_step_s = integration_step;
        e.problem.plant_model = plant;
        try {
          validate_planner_parameters(e.problem, planners);
        } catch (const Error& error) {
          throw Error(fmt::format("--param: {}", error.what()));
        }
        e.name = experiment_name(loaded.scenario.name, set, parameters);
        experiments.push_back(std::move(e));
      }
    }
  }
  return experiments;
}

// Every n-th unit of the whole sweep, numbered across it (the seed and the shard key).
std::vector<Unit> shard_units(std::size_t experiments, int runs, int shard, int shards) {
  std::vector<Unit> units;
  std::size_t number = 0;
  for (std::size_t e = 0; e < experiments; ++e) {
    for (int r = 0; r < runs; ++r, ++number) {
      if (static_cast<int>(number % static_cast<std::size_t>(shards)) == shard - 1) units.push_back({e, r, number});
    }
  }
  return units;
}

std::string unit_file_name(const Experiment& e, const Unit& u) {
  return fmt::format("{}.run{:05d}.json", e.name, u.run);
}

// What makes two invocations the same sweep: a resumed one must match the one it continues.
nlohmann::json sweep_manifest(const BenchOptions& options, const std::vector<Experiment>& experiments,
                              const std::vector<std::string>& planners) {
  std::vector<std::string> names;
  for (const auto& e : experiments) names.push_back(e.name);
  return {{"experiments", names},
          {"planners", planners},
          {"runs", options.runs},
          {"time_s", options.time_s},
          {"memory_mb", options.memory_mb},
          {"shard", options.shard},
          {"seed", options.seed},
          {"params", options.params},
          {"robot", options.map_flags.robot_file},
          {"plant_robot", options.plant_robot_file},
          {"integration_step_s", options.integration_step_s.value_or(0.0)}};
}

// A unit file is kept when it is complete (they are written atomically, but a file may also be
// damaged by hand) and of the unit its name says.
bool unit_file_complete(const std::filesystem::path& file, const std::string& experiment) {
  try {
    const auto j = nlohmann::json::parse(std::ifstream(file));
    return j.at("name").get<std::string>() == experiment;
  } catch (const std::exception&) {
    return false;
  }
}

// Prepares DIR/units: emptied for a new sweep; for --resume, checked against DIR/sweep.json and
// cleared of temporaries and incomplete files. Returns the units still to run.
std::vector<Unit> prepare_output(const BenchOptions& options, const std::vector<Experiment>& experiments,
                                 const nlohmann::json& manifest, std::vector<Unit> units) {
  const std::filesystem::path out = options.out_dir;
  const auto manifest_file = out / "sweep.json";
  std::error_code ec;
  const bool has_units = std::filesystem::is_directory(out / "units", ec);
  if (!options.resume || !has_units) {
    std::filesystem::remove_all(out / "units");
    std::filesystem::create_directories(out / "units");
    write_file_atomically(manifest_file, manifest.dump(2) + "\n");
    return units;
  }
  nlohmann::json previous;
  try {
    previous = nlohmann::json::parse(std::ifstream(manifest_file));
  } catch (const nlohmann::json::exception&) {
    throw Error(fmt::format("--resume: {} is missing or damaged, so the units in {} cannot be matched to this sweep",
                            manifest_file.string(), (out / "units").string()));
  }
  for (const auto& [key, value] : manifest.items()) {
    if (previous.value(key, nlohmann::json()) != value) {
      throw Error(
          fmt::format("--resume: {} was written by a different sweep ({}: {} there, {} here); use another "
                      "--out or run without --resume",
                      out.string(), key, previous.value(key, nlohmann::json()).dump(), value.dump()));
    }
  }
  std::set<std::string> planned;
  for (const auto& u : units) planned.insert(unit_file_name(experiments[u.experiment], u));
  for (const auto& entry : std::filesystem::directory_iterator(out / "units")) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp") != std::string::npos) {
      std::filesystem::remove(entry.path());  // a worker killed while writing
    } else if (entry.path().extension() == ".json" && !planned.contains(name)) {
      throw Error(fmt::format("--resume: {} is not a unit of this sweep", entry.path().string()));
    }
  }
  std::vector<Unit> remaining;
  for (const auto& u : units) {
    const Experiment& e = experiments[u.experiment];
    const auto file = out / "units" / unit_file_name(e, u);
    if (std::filesystem::exists(file) && unit_file_complete(file, e.name)) continue;
    std::filesystem::remove(file);
    remaining.push_back(u);
  }
  if (!options.quiet) {
    std::cerr << fmt::format("bench: resuming in {}: {} of {} units already done, {} to run\n", out.string(),
                             units.size() - remaining.size(), units.size(), remaining.size());
  }
  return remaining;
}

// Two untimed solves of the fuzzy planner (deterministic: it draws no random numbers), so that
// the timed runs do not pay for a fresh worker's first-touch page faults. Those cost ~13 µs
// each on a VM, and a first solve takes several hundred of them (the heap settles after two: glibc
// raises its mmap and trim thresholds after the first large free); they were half of a cold
// fuzzy solve, while the planners after it in the same worker already ran on a warm heap.
// A planning stack that keeps running pays them once, as OMPL's Benchmark pays them in run 1.
void warm_up_worker(const BenchmarkProblem& problem, double time_s, int run, double memory_mb) {
  for (int k = 0; k < 2; ++k) (void)run_benchmark_experiment(problem, {"fuzzy"}, time_s, run, memory_mb);
}

// The child process of one unit: runs it, writes its file, exits (never returns).
[[noreturn]] void run_unit_process(const BenchOptions& options, const Experiment& e, const Unit& u,
                                   const std::vector<std::string>& planners) {
  int code = 0;
  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed * 1000003ULL + u.number + 1));
    warm_up_worker(e.problem, options.time_s, u.run, options.memory_mb);
    const ExperimentRecord record =
        run_benchmark_experiment(e.problem, planners, options.time_s, u.run, options.memory_mb);
    write_file_atomically(std::filesystem::path(options.out_dir) / "units" / unit_file_name(e, u),
                          to_json(record).dump() + "\n");
  } catch (const std::exception& ex) {
    std::cerr << "\nfaultnav: bench worker: " << ex.what() << "\n";
    code = 2;
  }
  std::cout.flush();
  ::_exit(code);
}

// One process per unit, at most `jobs` at a time. Throws when any unit failed.
void run_units(const BenchOptions& options, const std::vector<Experiment>& experiments, const std::vector<Unit>& units,
               const std::vector<std::string>& planners) {
  Progress progress(units.size(), "bench", options.quiet);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0, failed = 0;
  std::string first_failure;
  const auto wait_one = [&] {
    int status = 0;
    const pid_t pid = ::wait(&status);
    if (pid <= 0) return;
    const Unit& u = units[running.at(pid)];
    running.erase(pid);
    ++done;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) {
      ++failed;
      if (first_failure.empty()) {
        first_failure = fmt::format("{} run {} {}", experiments[u.experiment].name, u.run,
                                    WIFSIGNALED(status) ? fmt::format("died of signal {}", WTERMSIG(status))
                                                        : fmt::format("exited {}", WEXITSTATUS(status)));
      }
    }
    progress.finished(fmt::format("{} run {}{}", experiments[u.experiment].name, u.run, ok ? "" : " FAILED"));
  };
  std::cout.flush();
  std::cerr.flush();
  while (done < units.size()) {
    while (next < units.size() && running.size() < static_cast<std::size_t>(options.jobs)) {
      const Unit& u = units[next];
      const pid_t pid = ::fork();
      if (pid < 0) throw Error("bench: cannot start a worker process (fork failed)");
      if (pid == 0) run_unit_process(options, experiments[u.experiment], u, planners);
      running[pid] = next++;
    }
    wait_one();
  }
  progress.close();
  if (failed > 0)
    throw Error(fmt::format("bench: {} of {} units failed (first: {})", failed, units.size(), first_failure));
}

}  // namespace

nlohmann::json bench_sweep(const BenchOptions& options) {
  validate_bench_options(options);
  const auto [shard, shards] = parse_shard(options.shard);
  const auto planners = bench_planners(options);
  const std::vector<Experiment> experiments = bench_experiments(options, planners);
  const std::vector<Unit> all_units = shard_units(experiments.size(), options.runs, shard, shards);
  const std::vector<Unit> units =
      prepare_output(options, experiments, sweep_manifest(options, experiments, planners), all_units);
  if (!options.quiet) {
    std::cerr << fmt::format(
        "bench: {} experiments x {} runs x {} planners, shard {}/{}: {} units, {} jobs, {:g} s per planner run\n",
        experiments.size(), options.runs, planners.size(), shard, shards, all_units.size(), options.jobs,
        options.time_s);
  }
  run_units(options, experiments, units, planners);
  return write_results(options.out_dir, options.print_summary);
}

namespace {

int run_bench(const BenchOptions& options) {
  static_cast<void>(bench_sweep(options));
  return kExitOk;
}

int run_bench_merge(const BenchMergeOptions& options) {
  const std::filesystem::path out = options.out_dir;
  std::filesystem::create_directories(out / "units");
  std::size_t copied = 0;
  for (const auto& input : options.inputs) {
    const std::filesystem::path units = std::filesystem::path(input) / "units";
    std::error_code ec;
    if (!std::filesystem::is_directory(units, ec))
      throw Error(fmt::format("{}: not a bench output (no units/ directory)", input));
    for (const auto& entry : std::filesystem::directory_iterator(units)) {
      if (entry.path().extension() != ".json") continue;
      const auto target = out / "units" / entry.path().filename();
      if (std::filesystem::equivalent(entry.path().parent_path(), out / "units", ec)) continue;
      if (std::filesystem::exists(target)) {
        throw Error(fmt::format("{}: unit {} is in more than one input (overlapping shards?)", input,
                                entry.path().filename().string()));
      }
      std::filesystem::copy_file(entry.path(), target);
      ++copied;
    }
  }
  std::cerr << fmt::format("bench-merge: {} unit files from {} inputs\n", copied, options.inputs.size());
  static_cast<void>(write_results(out, true));
  return kExitOk;
}

}  // namespace

void add_bench_commands(CLI::App& app, CommandRunner& runner) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Benchmark the fuzzy planner against OMPL's geometric and kinodynamic planners under wheel faults");
  bench->add_option("MAP", options->maps, "Maps (scene YAML, ROS map YAML, Gazebo SDF world, mesh with its start/goal)")
      ->required();
  options->map_flags.add_map_flags(*bench);
  bench->add_option("--robot", options->map_flags.robot_file,
                    "Robot parameter YAML (default: each map's, else the shipped omniRob)");
  add_integration_step_option(*bench, options->integration_step_s);
  add_plant_robot_option(*bench, options->plant_robot_file);
  bench
      ->add_option("--planners", options->planners,
                   fmt::format("Comma-separated: {}", fmt::join(benchmark_planner_names(), ", ")))
      ->capture_default_str();
  bench->add_option("--faults", options->faults, "Fault sets: all (the 11 controllable) or none,1,24,...")
      ->capture_default_str();
  bench->add_option("--runs", options->runs, "Runs per planner and experiment")->capture_default_str();
  bench->add_option("--time", options->time_s, "Time limit per planner run [s]")->capture_default_str();
  bench->add_option("--memory", options->memory_mb, "Memory limit per planner run [MB]")->capture_default_str();
  bench->add_option("--jobs", options->jobs, "Worker processes")->capture_default_str();
  bench->add_option("--out", options->out_dir, "Output directory (its units/ is replaced)")->capture_default_str();
  bench->add_option("--shard", options->shard, "Run shard k of n (k/n) of the units; join with bench-merge")
      ->capture_default_str();
  bench->add_option("--seed", options->seed, "Base seed; unit u uses a seed derived from it and u")
      ->check(non_negative_integer());
  bench->add_option("--param", options->params,
                    "NAME=V1,V2,...: sweep an OMPL planner parameter (repeatable; every combination is an "
                    "experiment), set on each planner that declares it, e.g. look_ahead_time=0.3,0.5");
  bench->add_flag("--quiet", options->quiet, "No progress on stderr");
  bench->add_flag("--resume", options->resume,
                  "Keep the finished units already in --out (of the same sweep) and run only the rest");
  bench->callback([options, &runner] { runner = [options] { return run_bench(*options); }; });

  auto merge = std::make_shared<BenchMergeOptions>();
  CLI::App* bench_merge = app.add_subcommand("bench-merge", "Join the outputs of sharded bench runs into one");
  bench_merge->add_option("INPUT", merge->inputs, "Output directories of the shards")->required();
  bench_merge->add_option("--out", merge->out_dir, "Merged output directory")->required();
  bench_merge->callback([merge, &runner] { runner = [merge] { return run_bench_merge(*merge); }; });
}

}  // namespace faultnav::cli
