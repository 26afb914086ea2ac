#pragma once
// `bench`'s statistics: quantiles, and one summary row per planner and experiment from the runs
// of its OMPL benchmark record.

#include <cstddef>
#include <string>
#include <vector>

#include "faultnav/ompl/planner_benchmark.hpp"

namespace faultnav::cli {

//! The q-quantile (0 ≤ q ≤ 1) of the finite values, interpolated between order statistics as
//! numpy's and R's default: q = 0.5 is the median. NaN when there are none.
[[nodiscard]] double quantile(std::vector<double> values, double q);

namespace bench {

//! One planner on one experiment: what summary.md, summary.csv and summary.json each show.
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

//! The row of planner `p` in experiment `e` (named `name`).
[[nodiscard]] SummaryRow summarize(const std::string& name, const ExperimentRecord& e, const PlannerRuns& p);

}  // namespace bench
}  // namespace faultnav::cli
