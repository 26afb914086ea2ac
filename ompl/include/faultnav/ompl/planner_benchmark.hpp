#pragma once
//! faultnav's planner against OMPL's geometric and kinodynamic planners on one mission under
//! one fault set, run through ompl::tools::Benchmark and written in OMPL's benchmark log
//! format (ompl_benchmark_statistics turns it into Planner Arena's SQLite database).
//!
//! One experiment = map × fault set. Its geometric part (SE(2), faultnav's checkers) and its
//! control part (SE(2) × twist, wheel torques, the failed wheels unactuated) are two
//! ompl::tools::Benchmark runs whose planners are merged into one log. Every planner stops at
//! its first exact solution, so "time" is the time to the first solution.

#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>

#include "faultnav/planner/closed_loop.hpp"

namespace faultnav {

struct BenchmarkProblem;

//! Which problem a benchmark planner solves: the geometric SE(2) setup or the kinodynamic one.
enum class PlannerKind { geometric, control };

//! One planner the benchmark knows: its name on the command line and in the logs, its problem,
//! and how to make it on that problem's space information.
struct PlannerEntry {
  std::string name;
  PlannerKind kind;
  std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&, const BenchmarkProblem&)> make;
};

//! Every planner the benchmark knows, in the order `bench` lists them: "fuzzy" and "hybrid"
//! (FuzzyControlPlanner without and with route guidance, on the control problem); geometric
//! RRTConnect, RRTstar, PRMstar, BITstar, KPIECE1, RRT, EST, PRM; kinodynamic cRRT, cKPIECE1,
//! cSST, cEST, cPDST.
[[nodiscard]] const std::vector<PlannerEntry>& planner_registry();
//! The registry entry of `name`, or nullptr.
[[nodiscard]] const PlannerEntry* find_planner(const std::string& name);
//! The registry's names, in order.
[[nodiscard]] std::vector<std::string> benchmark_planner_names();
[[nodiscard]] bool is_geometric_planner(const std::string& name);

struct BenchmarkProblem {
  std::string map_name;
  std::shared_ptr<const MecanumModel> model;
  std::shared_ptr<const CollisionWorld> world;
  std::shared_ptr<const FuzzyRuleBases> rules;
  Mission mission;
  FaultSet faults;
  double goal_tolerance_m = 0.5;
  double max_drive_time_s = kDefaultMaxSimTime_s;  //!< simulated time the fuzzy and hybrid planners may drive
  bool drive_time_fits_mission = true;             //!< may grow to fit the route (RunOptions)
  //! OMPL parameters (name → value) set on every planner of the experiment that declares them
  //! (`planner->params()`): the fuzzy planner's tuning values, or an OMPL planner's own.
  std::map<std::string, std::string> planner_parameters = {};
  //! RK4 sub-step of every simulation (closed loops and OMPL's propagator); 0: follow the
  //! robot (faultnav::integration_step_s).
  double integration_step_s = 0.0;
  //! The robot simulated where a closed loop drives (the fuzzy and hybrid planners, and the
  //! execution check of geometric paths) while the controllers believe `model`; null: `model`.
  std::shared_ptr<const MecanumModel> plant_model = nullptr;
};

//! Throws faultnav::Error when a planner parameter is declared by none of `planners`, or one
//! that declares it refuses the value.
void validate_planner_parameters(const BenchmarkProblem& problem, const std::vector<std::string>& planners);

//! "paper_faults_24": the experiment name (also the log's file stem); with planner
//! parameters, "paper_faults_24_look_ahead_time=0.3".
[[nodiscard]] std::string experiment_name(const std::string& map_name, FaultSet faults,
                                          const std::map<std::string, std::string>& planner_parameters = {});

//! OMPL's run properties, keyed "name TYPE" as in ompl::tools::Benchmark.
using RunProperties = std::map<std::string, std::string>;

struct PlannerRuns {
  std::string name;                 //!< as in the log: geometric_RRTConnect, control_fuzzy, …
  std::string planner;              //!< as on the command line: RRTConnect, fuzzy, …
  RunProperties common;             //!< planner and space parameters
  std::vector<RunProperties> runs;  //!< one per run, in run order
  std::vector<int> run_indices;     //!< the run number of each entry (shards interleave)
};

struct ExperimentRecord {
  std::string name;
  std::string host;
  std::string cpu_info;
  std::string start_time;  //!< ISO 8601
  std::string setup_info;
  std::string ompl_version;
  std::uint64_t seed = 0;
  double time_limit_s = 0.0;
  double memory_limit_mb = 0.0;
  double total_duration_s = 0.0;
  std::map<std::string, std::string> parameters;  //!< experiment properties: "map TEXT" = …
  std::vector<PlannerRuns> planners;
  [[nodiscard]] std::size_t run_count() const;  //!< runs per planner (the largest)
};

//! Runs every planner once (`run_index` is recorded with the runs) for at most `time_limit_s`
//! each. Extra properties per run, beside OMPL's: "path length m REAL" (planar, centre),
//! "min clearance m REAL", "control effort REAL" (∫ Σ τ² dt), "time to goal s REAL"
//! (duration of the driven or planned motion), "collisions INTEGER" (re-checked with
//! check_motion), and for geometric solutions "executes under faults BOOLEAN" with
//! "executed path length m REAL": the fuzzy controller follows the path as via points under
//! the fault set.
[[nodiscard]] ExperimentRecord run_benchmark_experiment(const BenchmarkProblem& problem,
                                                        const std::vector<std::string>& planners, double time_limit_s,
                                                        int run_index, double memory_limit_mb = 4096.0);

//! Appends `more`'s runs to `into` (same experiment: same planners), summing durations.
void merge_experiment(ExperimentRecord& into, const ExperimentRecord& more);

//! OMPL's benchmark log format (as ompl::tools::Benchmark::saveResultsToStream writes it).
void write_ompl_log(std::ostream& out, const ExperimentRecord& experiment);

}  // namespace faultnav
