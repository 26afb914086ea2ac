#pragma once
// Each subcommand registers itself on the app and, when parsed, sets the runner.

#include <functional>

namespace CLI {
class App;
}

namespace faultnav::cli {

using CommandRunner = std::function<int()>;

void add_faults_commands(CLI::App& app, CommandRunner& runner);
void add_map_commands(CLI::App& app, CommandRunner& runner);
void add_run_commands(CLI::App& app, CommandRunner& runner);
void add_fis_commands(CLI::App& app, CommandRunner& runner);
void add_verify_commands(CLI::App& app, CommandRunner& runner);
void add_fdi_commands(CLI::App& app, CommandRunner& runner);
void add_bench_commands(CLI::App& app, CommandRunner& runner);
void add_export_commands(CLI::App& app, CommandRunner& runner);
void add_params_commands(CLI::App& app, CommandRunner& runner);

}  // namespace faultnav::cli
