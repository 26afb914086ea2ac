#include "bench_worker_pool.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "bench_records.hpp"
#include "cli_common.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav::cli::bench {
namespace {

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

}  // namespace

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

}  // namespace faultnav::cli::bench
