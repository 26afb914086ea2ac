// faultnav: the command-line tool. Exit 0 on success, 1 when a run or check fails, 2 on bad
// input or usage.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "faultnav/core/error.hpp"

int main(int argc, char** argv) {
  using namespace faultnav::cli;
  // OMPL logs every planning call at INFO; faultnav reports what matters itself.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  // Routes (hybrid) and sampling planners repeat from run to run (bench re-seeds per unit).
  ompl::RNG::setSeed(20261214);
  CLI::App app{"faultnav: fault-tolerant fuzzy motion planning for four-Mecanum-wheel robots"};
  app.require_subcommand(1);
  CommandRunner runner;
  add_faults_commands(app, runner);
  add_map_commands(app, runner);
  add_run_commands(app, runner);
  add_fis_commands(app, runner);
  add_verify_commands(app, runner);
  add_fdi_commands(app, runner);
  add_bench_commands(app, runner);
  add_export_commands(app, runner);
  add_params_commands(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << fmt::format("faultnav: usage error: {}\nRun 'faultnav --help' or 'faultnav SUBCOMMAND --help'.\n",
                             e.what());
    return kExitBadInput;
  }
  try {
    return runner ? runner() : kExitBadInput;
  } catch (const faultnav::Error& e) {
    std::cerr << "faultnav: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // A library below us threw something faultnav did not turn into a message: still a clear
    // failure, not an abort.
    std::cerr << "faultnav: error: unexpected failure while reading input: " << e.what() << "\n";
    return kExitBadInput;
  }
}
