#include "bench_statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "faultnav/core/text_input.hpp"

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

namespace bench {
namespace {

double median(const std::vector<double>& v) {
  return quantile(v, 0.5);
}

double number(const RunProperties& run, const std::string& key) {
  const auto it = run.find(key);
  if (it == run.end()) return std::nan("");
  const auto v = parse_finite_number(it->second);
  return v ? *v : std::nan("");
}

}  // namespace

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

}  // namespace bench
}  // namespace faultnav::cli
