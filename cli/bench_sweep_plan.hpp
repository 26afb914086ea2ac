#pragma once
// What a `bench` sweep runs: its planners, its experiments (map × fault set × planner-parameter
// values), the units of this shard (one run of every planner on one experiment), and the output
// directory prepared for them (a new sweep, or --resume of the same one).

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bench.hpp"
#include "faultnav/ompl/planner_benchmark.hpp"

namespace faultnav::cli::bench {

struct Experiment {
  BenchmarkProblem problem;
  std::string name;
};

struct Unit {
  std::size_t experiment = 0;
  int run = 0;
  std::size_t number = 0;  //!< across the whole sweep: the seed and the shard key
};

//! Throws faultnav::Error naming the flag out of range.
void validate_bench_options(const BenchOptions& options);
//! --shard k/n as (k, n); throws faultnav::Error unless 1 <= k <= n.
[[nodiscard]] std::pair<int, int> parse_shard(const std::string& text);
//! --planners, each checked against the benchmark's planner registry.
[[nodiscard]] std::vector<std::string> bench_planners(const BenchOptions& options);
//! --param NAME=V1,V2 … as every combination of one value per parameter (one empty combination
//! without --param), in the order given.
[[nodiscard]] std::vector<std::map<std::string, std::string>> parameter_combinations(
    const std::vector<std::string>& params);
//! One experiment per map × controllable fault set × parameter combination.
[[nodiscard]] std::vector<Experiment> bench_experiments(const BenchOptions& options,
                                                        const std::vector<std::string>& planners);
//! Every n-th unit of the whole sweep, numbered across it (the seed and the shard key).
[[nodiscard]] std::vector<Unit> shard_units(std::size_t experiments, int runs, int shard, int shards);
[[nodiscard]] std::string unit_file_name(const Experiment& e, const Unit& u);
//! What makes two invocations the same sweep: a resumed one must match the one it continues.
[[nodiscard]] nlohmann::json sweep_manifest(const BenchOptions& options, const std::vector<Experiment>& experiments,
                                            const std::vector<std::string>& planners);
//! Prepares DIR/units: emptied for a new sweep; for --resume, checked against DIR/sweep.json and
//! cleared of temporaries and incomplete files. Returns the units still to run.
[[nodiscard]] std::vector<Unit> prepare_output(const BenchOptions& options, const std::vector<Experiment>& experiments,
                                               const nlohmann::json& manifest, std::vector<Unit> units);

}  // namespace faultnav::cli::bench
