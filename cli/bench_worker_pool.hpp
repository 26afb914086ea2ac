#pragma once
// `bench`'s workers: one process per unit (so OMPL's per-process memory figure means something
// and a crashing planner cannot take the sweep down), at most --jobs at a time, each writing
// its unit file atomically.

#include <string>
#include <vector>

#include "bench_sweep_plan.hpp"

namespace faultnav::cli::bench {

//! Runs `units`, with progress on stderr unless options.quiet. Throws faultnav::Error when any
//! unit failed, naming the first.
void run_units(const BenchOptions& options, const std::vector<Experiment>& experiments, const std::vector<Unit>& units,
               const std::vector<std::string>& planners);

}  // namespace faultnav::cli::bench
