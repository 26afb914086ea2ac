#pragma once
// Every tuning value a run takes, from the parameter tables of its structs: what `faultnav
// params` lists, docs/parameters.md shows and `--param NAME=VALUE` sets.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "faultnav/core/parameter_table.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/planner/closed_loop.hpp"

namespace CLI {
class App;
}

namespace faultnav::cli {

//! What a run is driven with: the closed loop's options and the hybrid planner's.
struct RunSettings {
  RunOptions run;
  HybridOptions hybrid;
};

//! The robot's defaults: default_run_options and hybrid_options_for.
[[nodiscard]] RunSettings default_settings(const RobotParameters& robot);

//! One table entry, reached from RunSettings.
struct CatalogEntry {
  std::string_view structure;  //!< "RunOptions", "FdiParameters", ...
  std::string_view name;       //!< its path in the structure
  std::string_view ompl_name;  //!< the key of --param and setParam; empty: not settable so
  UnitKind kind;
  ParameterRange range;
  std::string_view doc;
  bool scales_with_robot;
  std::function<double(RunSettings&)> get;
  std::function<void(RunSettings&, double)> set;
};

//! Every entry of every table a run reads, grouped by structure in the order runs nest them.
[[nodiscard]] std::vector<CatalogEntry> parameter_catalog();

//! Applies "NAME=VALUE" (NAME an OMPL name; a flag takes true, false, 1 or 0); throws
//! faultnav::Error naming `flag` on an unknown name or a value outside the entry's range.
void set_parameter(RunSettings& settings, const std::string& assignment, std::string_view flag);

//! `--param NAME=VALUE` (repeatable) on `command`; its help lists every NAME.
void add_param_option(CLI::App& command, std::vector<std::string>& assignments);

//! The catalogue as a Markdown table per structure, with the values of `settings`.
[[nodiscard]] std::string parameters_markdown(RunSettings settings, std::string_view robot_name);
//! The catalogue as JSON: [{structure, name, ompl_name, kind, range, value, scales_with_robot, doc}].
[[nodiscard]] nlohmann::json parameters_json(RunSettings settings);

}  // namespace faultnav::cli
