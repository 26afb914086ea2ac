#include "bench_writers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench_records.hpp"
#include "bench_statistics.hpp"
#include "cli_common.hpp"
#include "plot.hpp"

namespace faultnav::cli::bench {
namespace {

std::string cell(double v, const char* format = "{:.3g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : "-";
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

}  // namespace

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

}  // namespace faultnav::cli::bench
