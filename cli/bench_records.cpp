#include "bench_records.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "faultnav/core/error.hpp"

namespace faultnav::cli::bench {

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

ExperimentRecord record_from_json(const nlohmann::json& j) {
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
    ExperimentRecord record = record_from_json(j);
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

bool unit_file_complete(const std::filesystem::path& file, const std::string& experiment) {
  try {
    const auto j = nlohmann::json::parse(std::ifstream(file));
    return j.at("name").get<std::string>() == experiment;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace faultnav::cli::bench
