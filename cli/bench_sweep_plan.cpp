#include "bench_sweep_plan.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "bench_records.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"
#include "run_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

namespace faultnav::cli::bench {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, separator);) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

// Checking the planner parameters builds planners, and each draws a seed from OMPL's seed
// generator. After that a worker's ompl::RNG::setSeed no longer moves ompl::RNG::getSeed() (OMPL
// keeps the first seed), which seeds the hybrid planner's route search and is the seed a run's
// record names: every run of a sweep would be the same run. So the check runs in a child process
// and leaves this one's generator untouched; its message comes back through a pipe.
void validate_in_child(const BenchmarkProblem& problem, const std::vector<std::string>& planners) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error("bench: cannot create a pipe to check the planner parameters");
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("bench: cannot fork to check the planner parameters");
  if (pid == 0) {
    ::close(fds[0]);
    int code = 0;
    try {
      validate_planner_parameters(problem, planners);
    } catch (const std::exception& e) {
      const std::string message = e.what();
      code = ::write(fds[1], message.data(), message.size()) >= 0 ? 2 : 3;
    }
    ::close(fds[1]);
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string message;
  std::array<char, 512> buffer{};
  for (ssize_t n = 0; (n = ::read(fds[0], buffer.data(), buffer.size())) > 0;) message.append(buffer.data(), n);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(message.empty() ? std::string("the planner parameter check failed") : message);
  }
}

}  // namespace

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : parse_finite_number(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parse_finite_number(text.substr(slash + 1));
  if (!k || !n || *k != std::floor(*k) || *n != std::floor(*n) || *n < 1 || *k < 1 || *k > *n || *n > 100000) {
    throw Error(fmt::format("--shard: '{}' must be k/n with 1 <= k <= n, e.g. 2/8", text));
  }
  return {static_cast<int>(*k), static_cast<int>(*n)};
}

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
  const auto sets = options.fault_sets.empty() ? parse_fault_list(options.faults) : options.fault_sets;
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
          validate_in_child(e.problem, planners);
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

}  // namespace faultnav::cli::bench
