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
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "bench.hpp"
#include "bench_sweep_plan.hpp"
#include "bench_worker_pool.hpp"
#include "bench_writers.hpp"
#include "commands.hpp"
#include "faultnav/core/error.hpp"
#include "run_support.hpp"

namespace faultnav::cli {

using bench::Experiment;
using bench::Unit;

nlohmann::json bench_sweep(const BenchOptions& options) {
  bench::validate_bench_options(options);
  const auto [shard, shards] = bench::parse_shard(options.shard);
  const auto planners = bench::bench_planners(options);
  const std::vector<Experiment> experiments = bench::bench_experiments(options, planners);
  const std::vector<Unit> all_units = bench::shard_units(experiments.size(), options.runs, shard, shards);
  const std::vector<Unit> units =
      bench::prepare_output(options, experiments, bench::sweep_manifest(options, experiments, planners), all_units);
  if (!options.quiet) {
    std::cerr << fmt::format(
        "bench: {} experiments x {} runs x {} planners, shard {}/{}: {} units, {} jobs, {:g} s per planner run\n",
        experiments.size(), options.runs, planners.size(), shard, shards, all_units.size(), options.jobs,
        options.time_s);
  }
  bench::run_units(options, experiments, units, planners);
  return bench::write_results(options.out_dir, options.print_summary);
}

namespace {

struct BenchMergeOptions {
  std::vector<std::string> inputs;
  std::string out_dir;
};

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
  static_cast<void>(bench::write_results(out, true));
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
