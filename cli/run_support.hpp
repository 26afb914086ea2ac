#pragma once
// Shared by `run` and `sweep`: options, the result as JSON, and the files a run writes.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "faultnav/planner/closed_loop.hpp"
#include "parameter_catalog.hpp"

namespace CLI {
class App;
}

namespace faultnav::cli {

struct RunCommandOptions {
  MapOptions map;
  FdiFlags fdi;                       // --fdi-threshold, --fdi-debounce, --sensor-noise
  std::string faults;                 // --faults (empty: the map's)
  std::vector<std::string> fault_at;  // --fault-at T:W
  std::string out_dir;
  std::string rules_dir;
  std::string planner = "fuzzy";
  bool json = false;
  bool quiet = false;  // no progress on stderr (sweep)
  bool no_fdi = false;
  std::uint64_t seed = 1;
  std::optional<double> max_sim_time_s;  // unset: the map's time_limit_s, else kDefaultMaxSimTime_s
  double control_period_s = 0.02;
  std::optional<double> integration_step_s;  // unset: follow the robot
  std::string plant_robot_file;              // --plant-robot: simulate this robot, control with --robot's
  std::optional<double> influence_range_m;   // unset: the robot's (default_run_options)
  std::optional<double> repulsion_gain;
  std::vector<std::string> params;  // --param NAME=VALUE
  void add_to(CLI::App& command);
  //! The robot's defaults (default_settings), then the scene's, then the flags, then --param.
  [[nodiscard]] RunSettings settings(const Scenario& scenario, const RobotParameters& robot) const;
};

//! "all" (the 11 controllable sets, in the paper's order of states) or "none,1,24,…".
[[nodiscard]] std::vector<FaultSet> parse_fault_list(const std::string& text);
//! Parses "T:W" (fail wheels W at time T s).
[[nodiscard]] FaultEvent parse_fault_at(const std::string& text);
[[nodiscard]] FuzzyRuleBases load_rules(const std::string& rules_dir);
//! Drives a mission with the named planner: "fuzzy" (the paper's controller alone) or
//! "hybrid" (route guidance, faultnav/ompl/hybrid_planner.hpp, with settings.hybrid).
[[nodiscard]] RunResult drive(const std::string& planner, const MecanumModel& model, const CollisionWorld& world,
                              const FuzzyRuleBases& rules, const Mission& mission, FaultSet initial,
                              const std::vector<FaultEvent>& schedule, const RunSettings& settings);
[[nodiscard]] nlohmann::json result_json(const RunResult& result, const Mission& mission, FaultSet initial,
                                         const std::vector<FaultEvent>& schedule);
//! trajectory.csv, path/torques/error plots (PNG and SVG) and result.json into `dir`.
void write_run_files(const std::filesystem::path& dir, const std::string& title, const CollisionWorld& world,
                     const Mission& mission, const RunResult& result, const nlohmann::json& summary);

}  // namespace faultnav::cli
