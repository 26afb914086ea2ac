// `faultnav fis eval FILE.fis`: evaluates a MATLAB .fis file like evalfis, rows from stdin.
// `faultnav fis show FILE.fis`: prints the system as faultnav reads (and would write) it.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav::cli {
namespace {

struct FisOptions {
  std::string file;
};

int run_eval(const FisOptions& options) {
  const SugenoEngine engine(load_fis(options.file));
  const std::size_t n = engine.system().inputs.size();
  std::vector<double> x(n);
  std::vector<double> y(engine.system().outputs.size());
  std::string line;
  long number = 0;
  while (std::getline(std::cin, line)) {
    ++number;
    std::istringstream in(line);
    std::vector<std::string> items;
    std::string item;
    while (in >> item) items.push_back(item);
    if (items.empty()) continue;
    if (items.size() != n)
      throw Error(fmt::format("stdin:{}: expected {} input values, got {}", number, n, items.size()));
    for (std::size_t i = 0; i < n; ++i) x[i] = parse_numbers(items[i], fmt::format("stdin:{}", number), 1, 1)[0];
    engine.evaluate(x, y);
    std::string out;
    for (std::size_t o = 0; o < y.size(); ++o) out += fmt::format("{}{:.17g}", o ? " " : "", y[o]);
    std::cout << out << "\n";
  }
  return kExitOk;
}

int run_show(const FisOptions& options) {
  std::cout << format_fis(load_fis(options.file));
  return kExitOk;
}

}  // namespace

void add_fis_commands(CLI::App& app, CommandRunner& runner) {
  auto* fis = app.add_subcommand("fis", "MATLAB .fis files: evaluate or print");
  fis->require_subcommand(1);
  auto eval_options = std::make_shared<FisOptions>();
  auto* eval = fis->add_subcommand(
      "eval", "Read rows of inputs from stdin, print one row of outputs each (%.17g), like evalfis");
  eval->add_option("FILE", eval_options->file, "The .fis file")->required();
  eval->callback([&runner, eval_options] { runner = [eval_options] { return run_eval(*eval_options); }; });
  auto show_options = std::make_shared<FisOptions>();
  auto* show = fis->add_subcommand("show", "Print the system as faultnav reads it, in .fis format");
  show->add_option("FILE", show_options->file, "The .fis file")->required();
  show->callback([&runner, show_options] { runner = [show_options] { return run_show(*show_options); }; });
}

}  // namespace faultnav::cli
