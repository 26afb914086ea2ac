// `faultnav params`: every tuning value of a run, its range and its default for a robot, from
// the parameter tables (docs/parameters.md is its output).

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "parameter_catalog.hpp"

namespace faultnav::cli {

namespace {

struct ParamsOptions {
  std::string robot_file;
  bool json = false;
};

int run_params(const ParamsOptions& o) {
  const RobotParameters robot = o.robot_file.empty() ? load_robot_parameters() : load_robot_parameters(o.robot_file);
  const RunSettings settings = default_settings(robot);
  if (o.json) {
    std::cout << parameters_json(settings).dump(2) << "\n";
  } else {
    std::cout << parameters_markdown(settings, o.robot_file.empty() ? "the shipped omniRob" : robot.name);
  }
  return 0;
}

}  // namespace

void add_params_commands(CLI::App& app, CommandRunner& runner) {
  auto options = std::make_shared<ParamsOptions>();
  auto* params = app.add_subcommand(
      "params", "Every tuning value of a run: its --param NAME, field, kind, range, default and meaning (Markdown)");
  params->add_option("--robot", options->robot_file, "Robot parameter YAML whose defaults to list (default: omniRob)");
  params->add_flag("--json", options->json, "Print JSON instead of Markdown");
  params->callback([&runner, options] { runner = [options] { return run_params(*options); }; });
}

}  // namespace faultnav::cli
