#include "parameter_catalog.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>

#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav::cli {

namespace {

template <typename Struct>
void add_table(std::vector<CatalogEntry>& out, std::string_view structure, span<const Parameter<Struct>> table,
               Struct& (*of)(RunSettings&)) {
  for (const Parameter<Struct>& e : table) {
    out.push_back({structure, e.name, e.ompl_name, e.kind, e.range, e.doc, e.scales_with_robot,
                   [get = e.get, of](RunSettings& s) { return get(of(s)); },
                   [set = e.set, of](RunSettings& s, double v) { set(of(s), v); }});
  }
}

std::vector<CatalogEntry> all_tables() {
  std::vector<CatalogEntry> c;
  add_table<RunOptions>(c, "RunOptions", run_parameter_table(), [](RunSettings& s) -> RunOptions& { return s.run; });
  add_table<FdiParameters>(c, "FdiParameters", fdi_parameter_table(),
                           [](RunSettings& s) -> FdiParameters& { return s.run.fdi; });
  add_table<ControllerParameters>(c, "ControllerParameters", controller_parameter_table(),
                                  [](RunSettings& s) -> ControllerParameters& { return s.run.controller; });
  add_table<SafetyParameters>(c, "SafetyParameters", safety_parameter_table(),
                              [](RunSettings& s) -> SafetyParameters& { return s.run.safety; });
  add_table<HybridOptions>(c, "HybridOptions", hybrid_parameter_table(),
                           [](RunSettings& s) -> HybridOptions& { return s.hybrid; });
  add_table<RouteTracking>(c, "RouteTracking", route_tracking_table(),
                           [](RunSettings& s) -> RouteTracking& { return s.hybrid.tracking; });
  add_table<RouteParameters>(c, "RouteParameters", route_parameter_table(),
                             [](RunSettings& s) -> RouteParameters& { return s.hybrid.route; });
  return c;
}

std::string value_text(const CatalogEntry& e, double value) {
  if (e.kind == UnitKind::flag) return value != 0.0 ? "true" : "false";
  return fmt::format("{:.6g}", value);
}

std::optional<double> parse_value(const CatalogEntry& e, const std::string& text) {
  if (e.kind == UnitKind::flag) {
    if (text == "true" || text == "1") return 1.0;
    if (text == "false" || text == "0") return 0.0;
    return std::nullopt;
  }
  return parse_finite_number(text);
}

}  // namespace

RunSettings default_settings(const RobotParameters& robot) {
  return {default_run_options(robot), hybrid_options_for(robot)};
}

std::vector<CatalogEntry> parameter_catalog() {
  return all_tables();
}

void set_parameter(RunSettings& settings, const std::string& assignment, std::string_view flag) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw Error(fmt::format("{}: '{}' must be NAME=VALUE, e.g. influence_range=1.2", flag, assignment));
  }
  const std::string name = assignment.substr(0, equals);
  const std::vector<CatalogEntry> catalog = parameter_catalog();
  const auto entry = std::find_if(catalog.begin(), catalog.end(),
                                  [&](const CatalogEntry& e) { return !e.ompl_name.empty() && e.ompl_name == name; });
  if (entry == catalog.end()) {
    throw Error(fmt::format("{}: '{}' is not a parameter (`faultnav params` lists them)", flag, name));
  }
  const auto value = parse_value(*entry, assignment.substr(equals + 1));
  if (!value || !parameter_accepts(entry->kind, entry->range, *value)) {
    const std::string expected =
        entry->kind == UnitKind::flag ? "true or false" : fmt::format("a number in {}", entry->range.to_string());
    throw Error(fmt::format("{}: {} must be {}, got '{}'", flag, name, expected, assignment.substr(equals + 1)));
  }
  entry->set(settings, *value);
}

void add_param_option(CLI::App& command, std::vector<std::string>& assignments) {
  std::vector<std::string_view> names;
  for (const CatalogEntry& e : parameter_catalog()) {
    if (!e.ompl_name.empty()) names.push_back(e.ompl_name);
  }
  command.add_option("--param", assignments,
                     fmt::format("NAME=VALUE: set a tuning value over the robot's default, after the other flags "
                                 "(repeatable; `faultnav params` gives each one's range, default and meaning). "
                                 "NAME: {}",
                                 fmt::join(names, ", ")));
}

std::string parameters_markdown(RunSettings settings, std::string_view robot_name) {
  std::string out = fmt::format(
      "<!-- Written by `faultnav params`; a test checks that it matches. -->\n"
      "# Parameters\n\n"
      "Every tuning value of a run, from the tables `validate()`, the robot scaling and the OMPL\n"
      "parameters read. Set one with `faultnav run --param NAME=VALUE` or\n"
      "`planner->params().setParam(NAME, VALUE)`, sweep one with `faultnav bench --param`, or set\n"
      "the field in C++ or Python. Values are the defaults for {}; `faultnav params --robot FILE`\n"
      "lists another robot's. Kinds say how a default scales with the robot (docs/robots.md):\n"
      "lengths × λ, speeds × ν, times × λ/ν, rates × ν/λ, decelerations × ν²/λ; the rest stay.\n"
      "A field marked *as tuned* keeps its value on every robot.\n",
      robot_name);
  std::string_view current;
  for (const CatalogEntry& e : parameter_catalog()) {
    if (e.structure != current) {
      current = e.structure;
      out += fmt::format("\n## {}\n\n| NAME | field | kind | range | default | meaning |\n|---|---|---|---|---|---|\n",
                         current);
    }
    const bool scaling_kind = e.kind == UnitKind::length || e.kind == UnitKind::speed || e.kind == UnitKind::time ||
                              e.kind == UnitKind::rate || e.kind == UnitKind::deceleration ||
                              e.kind == UnitKind::periods;
    out += fmt::format("| {} | `{}` | {}{} | {} | {} | {} |\n", e.ompl_name.empty() ? "—" : e.ompl_name, e.name,
                       to_string(e.kind), scaling_kind && !e.scales_with_robot ? ", as tuned" : "",
                       e.kind == UnitKind::flag ? "true, false" : e.range.to_string(), value_text(e, e.get(settings)),
                       e.doc);
  }
  return out;
}

nlohmann::json parameters_json(RunSettings settings) {
  nlohmann::json out = nlohmann::json::array();
  for (const CatalogEntry& e : parameter_catalog()) {
    const double value = e.get(settings);
    out.push_back({{"structure", e.structure},
                   {"name", e.name},
                   {"ompl_name", e.ompl_name},
                   {"kind", to_string(e.kind)},
                   {"range", e.range.to_string()},
                   {"value", e.kind == UnitKind::flag ? nlohmann::json(value != 0.0) : nlohmann::json(value)},
                   {"scales_with_robot", e.scales_with_robot},
                   {"doc", e.doc}});
  }
  return out;
}

}  // namespace faultnav::cli
