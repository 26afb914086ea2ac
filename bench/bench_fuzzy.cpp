// The two controllers: faultnav's Sugeno engine against fuzzylite 6 on the same .fis files and
// the same inputs, side by side in one run.

#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <memory>
#include <random>

#include "faultnav/fuzzy/fis_io.hpp"

namespace {

std::string rules(const char* name) {
  return std::string(FAULTNAV_SOURCE_DIR) + "/planner/rules/" + name;
}

std::vector<std::vector<double>> random_inputs(const faultnav::SugenoSystem& s) {
  std::mt19937_64 rng(99);
  std::vector<std::vector<double>> rows(1024);
  for (auto& row : rows) {
    for (const auto& in : s.inputs)
      row.push_back(std::uniform_real_distribution<double>(in.range_min, in.range_max)(rng));
  }
  return rows;
}

void faultnav_engine(benchmark::State& state, const char* file) {
  const faultnav::SugenoEngine engine(faultnav::load_fis(rules(file)));
  const auto rows = random_inputs(engine.system());
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(engine.evaluate(rows[i++ & 1023]));
}

void fuzzylite_engine(benchmark::State& state, const char* file) {
  const auto system = faultnav::load_fis(rules(file));
  std::unique_ptr<fl::Engine> engine(fl::FisImporter().fromFile(rules(file)));
  const auto rows = random_inputs(system);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& row = rows[i++ & 1023];
    for (std::size_t k = 0; k < row.size(); ++k) engine->getInputVariable(k)->setValue(row[k]);
    engine->process();
    benchmark::DoNotOptimize(engine->getOutputVariable(0)->getValue());
  }
}

BENCHMARK_CAPTURE(faultnav_engine, run_to_goal_36_rules, "run_to_goal.fis")->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fuzzylite_engine, run_to_goal_36_rules, "run_to_goal.fis")->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(faultnav_engine, obstacle_avoidance_324_rules, "obstacle_avoidance.fis")
    ->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fuzzylite_engine, obstacle_avoidance_324_rules, "obstacle_avoidance.fis")
    ->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
