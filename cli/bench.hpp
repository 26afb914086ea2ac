#pragma once
// `faultnav bench` as a function: shared by the command and the Python bindings.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"

namespace faultnav::cli {

inline constexpr const char* kDefaultPlanners =
    "fuzzy,RRTConnect,RRTstar,PRMstar,BITstar,KPIECE1,cRRT,cKPIECE1,cSST,cEST,cPDST";

struct BenchOptions {
  std::vector<std::string> maps;
  MapOptions map_flags;  // --start/--goal/--bounds, band and SDF flags, for every MAP
  std::string planners = kDefaultPlanners;
  std::string faults = "all";
  std::vector<FaultSet> fault_sets;  // given as values (Python); empty: `faults` is parsed
  int runs = 10;
  double time_s = 5.0;
  double memory_mb = 4096.0;
  int jobs = 1;
  std::string out_dir = "bench-out";
  std::string shard = "1/1";
  std::uint64_t seed = 1;
  bool quiet = false;         // no progress on stderr
  bool print_summary = true;  // the Markdown summary on stdout
  bool resume = false;        // keep finished units of the same sweep in out_dir/units
  //! --param NAME=V1,V2,…: an OMPL planner parameter swept over its values (every combination
  //! of the given parameters is its own experiment per map and fault set).
  std::vector<std::string> params;
  std::optional<double> integration_step_s;  // --integration-step; unset: follow the robot
  std::string plant_robot_file;              // --plant-robot: simulated where a closed loop drives
};

//! Runs the sweep (one worker process per unit), writes logs, summary and plots into out_dir and
//! returns the summary rows (summary.json). Throws faultnav::Error on bad input or failed units.
[[nodiscard]] nlohmann::json bench_sweep(const BenchOptions& options);

}  // namespace faultnav::cli
