#pragma once
// `faultnav verify` as a function: shared by the command and the Python bindings.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"

namespace faultnav::cli {

struct VerifyOptions {
  std::vector<std::string> maps;
  MapOptions map_flags;  // --start/--goal/--bounds, band and SDF flags, for every MAP
  FdiFlags fdi;          // --fdi-threshold, --fdi-debounce, --sensor-noise
  std::string faults = "all";
  std::vector<FaultSet> fault_sets;  // given as values (Python); empty: `faults` is parsed
  std::string planner = "fuzzy";
  std::string junit;
  std::string robot_file;
  std::string plant_robot_file;  // --plant-robot: simulated instead of the controller's robot
  std::string rules_dir;
  bool json = false;
  bool quiet = false;  // no progress on stderr
  int jobs = 1;
  std::uint64_t seed = 1;
  std::optional<double> integration_step_s;  // unset: follow the robot
  std::optional<double> max_sim_time_s;      // unset: each map's time_limit_s, else kDefaultMaxSimTime_s
  std::vector<std::string> params;           // --param NAME=VALUE, over each map's robot's defaults
};

struct VerifyReport {
  //! One object per map x mission x fault set, as `verify --json` prints it.
  nlohmann::json cases = nlohmann::json::array();
  std::size_t failures = 0;
  double total_time_s = 0.0;
};

//! Runs every case; throws faultnav::Error on bad input (a map that does not load, bad options).
[[nodiscard]] VerifyReport verify_maps(const VerifyOptions& options);

//! The report as JUnit XML: a testsuite per map, a testcase per mission x fault set.
[[nodiscard]] std::string junit_xml(const VerifyReport& report);

}  // namespace faultnav::cli
