#include "faultnav/ompl/planner_benchmark.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <ompl/base/PlannerStatus.h>
#include <ompl/config.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/tools/benchmark/MachineSpecs.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <sstream>
#include <type_traits>

#include "faultnav/ompl/fuzzy_planner.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

std::string experiment_name(const std::string& map_name, FaultSet faults,
                            const std::map<std::string, std::string>& planner_parameters) {
  std::string name = fmt::format("{}_faults_{}", map_name, faults.to_string());
  for (const auto& [parameter, value] : planner_parameters) name += fmt::format("_{}={}", parameter, value);
  return name;
}

std::size_t ExperimentRecord::run_count() const {
  std::size_t n = 0;
  for (const auto& p : planners) n = std::max(n, p.runs.size());
  return n;
}

namespace {

std::string real(double v) {
  return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("nan");
}

// (A named helper: GCC 12 warns falsely (-Wrestrict, bug 105329) on map[key] = "literal".)
void set_property(RunProperties& run, const std::string& key, bool value) {
  run.insert_or_assign(key, std::string(value ? "1" : "0"));
}

template <typename Planner>
PlannerEntry ompl_planner(const char* name, PlannerKind kind) {
  return {name, kind, [](const ob::SpaceInformationPtr& si, const BenchmarkProblem&) -> ob::PlannerPtr {
            // Geometric planners take the base space information; control planners need the
            // control one, which a kind::control entry is always given.
            if constexpr (std::is_constructible_v<Planner, const ob::SpaceInformationPtr&>) {
              return std::make_shared<Planner>(si);
            } else {
              return std::make_shared<Planner>(std::static_pointer_cast<oc::SpaceInformation>(si));
            }
          }};
}

PlannerEntry fuzzy_planner(const char* name, bool hybrid) {
  return {name, PlannerKind::control, [hybrid](const ob::SpaceInformationPtr& si, const BenchmarkProblem& problem) {
            auto fuzzy = std::make_shared<FuzzyControlPlanner>(si, problem.model, problem.world, problem.rules);
            fuzzy->set_hybrid(hybrid);
            fuzzy->run_options().max_sim_time_s = problem.max_drive_time_s;
            fuzzy->run_options().time_limit_fits_mission = problem.drive_time_fits_mission;
            fuzzy->run_options().integration_step_s = problem.integration_step_s;
            fuzzy->run_options().plant_model = problem.plant_model;
            return ob::PlannerPtr(fuzzy);
          }};
}

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si,
                            const BenchmarkProblem& problem) {
  const PlannerEntry* entry = find_planner(name);
  if (entry == nullptr) {
    throw Error(fmt::format("unknown planner '{}' (known: {})", name, fmt::join(benchmark_planner_names(), ", ")));
  }
  ob::PlannerPtr p = entry->make(si, problem);
  p->setName(name);
  for (const auto& [parameter, value] : problem.planner_parameters) {
    if (p->params().hasParam(parameter) && !p->params().setParam(parameter, value)) {
      throw Error(fmt::format("planner parameter {}={}: {} refuses the value", parameter, value, name));
    }
  }
  return p;
}

double planar_length(const std::vector<Pose2>& poses) {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    length += std::hypot(poses[i].x_m - poses[i - 1].x_m, poses[i].y_m - poses[i - 1].y_m);
  }
  return length;
}

// Minimum clearance over the poses and the segments between them that cross an obstacle
// (check_motion: conservative advancement, so a segment through a thin wall is caught).
void add_geometry_metrics(const CollisionWorld& world, const std::vector<Pose2>& poses, RunProperties& run) {
  double min_clearance = std::numeric_limits<double>::infinity();
  int collisions = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    min_clearance = std::min(min_clearance, world.clearance(poses[i]));
    if (i > 0 && !check_motion(world, poses[i - 1], poses[i], 0.0).free) ++collisions;
  }
  if (!poses.empty() && !world.is_valid(poses.front())) ++collisions;
  run["path length m REAL"] = real(planar_length(poses));
  run["min clearance m REAL"] = real(poses.empty() ? std::nan("") : min_clearance);
  run["collisions INTEGER"] = std::to_string(collisions);
}

PlannerRuns* find_planner(ExperimentRecord& e, const std::string& name) {
  for (auto& p : e.planners) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string iso_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  return buffer;
}

void collect(ExperimentRecord& record, const ompl::tools::Benchmark::CompleteExperiment& exp,
             const std::vector<std::string>& cli_names, int run_index) {
  for (std::size_t i = 0; i < exp.planners.size(); ++i) {
    PlannerRuns runs;
    runs.name = exp.planners[i].name;
    runs.planner = cli_names[i];
    runs.common = exp.planners[i].common;
    runs.runs = exp.planners[i].runs;
    runs.run_indices.assign(runs.runs.size(), run_index);
    record.planners.push_back(std::move(runs));
  }
  record.total_duration_s += exp.totalDuration;
  record.setup_info += exp.setupInfo;
}

}  // namespace

const std::vector<PlannerEntry>& planner_registry() {
  static const std::vector<PlannerEntry> registry{
      fuzzy_planner("fuzzy", false),
      fuzzy_planner("hybrid", true),
      ompl_planner<og::RRTConnect>("RRTConnect", PlannerKind::geometric),
      ompl_planner<og::RRTstar>("RRTstar", PlannerKind::geometric),
      ompl_planner<og::PRMstar>("PRMstar", PlannerKind::geometric),
      ompl_planner<og::BITstar>("BITstar", PlannerKind::geometric),
      ompl_planner<og::KPIECE1>("KPIECE1", PlannerKind::geometric),
      ompl_planner<og::RRT>("RRT", PlannerKind::geometric),
      ompl_planner<og::EST>("EST", PlannerKind::geometric),
      ompl_planner<og::PRM>("PRM", PlannerKind::geometric),
      ompl_planner<oc::RRT>("cRRT", PlannerKind::control),
      ompl_planner<oc::KPIECE1>("cKPIECE1", PlannerKind::control),
      ompl_planner<oc::SST>("cSST", PlannerKind::control),
      ompl_planner<oc::EST>("cEST", PlannerKind::control),
      ompl_planner<oc::PDST>("cPDST", PlannerKind::control),
  };
  return registry;
}

const PlannerEntry* find_planner(const std::string& name) {
  for (const PlannerEntry& entry : planner_registry()) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

std::vector<std::string> benchmark_planner_names() {
  std::vector<std::string> names;
  for (const PlannerEntry& entry : planner_registry()) names.push_back(entry.name);
  return names;
}

bool is_geometric_planner(const std::string& name) {
  const PlannerEntry* entry = find_planner(name);
  return entry != nullptr && entry->kind == PlannerKind::geometric;
}

void validate_planner_parameters(const BenchmarkProblem& problem, const std::vector<std::string>& planners) {
  if (problem.planner_parameters.empty()) return;
  const auto geometric = make_geometric_setup(problem.world, problem.mission, problem.goal_tolerance_m);
  const auto control =
      make_control_setup(problem.model, problem.world, problem.mission, problem.faults, problem.goal_tolerance_m);
  std::map<std::string, bool> declared;
  for (const auto& name : planners) {
    const ob::SpaceInformationPtr si = is_geometric_planner(name)
                                           ? geometric->getSpaceInformation()
                                           : ob::SpaceInformationPtr(control->getSpaceInformation());
    const ob::PlannerPtr planner = make_planner(name, si, problem);  // throws on a refused value
    for (const auto& [parameter, value] : problem.planner_parameters) {
      if (planner->params().hasParam(parameter)) declared[parameter] = true;
    }
  }
  for (const auto& [parameter, value] : problem.planner_parameters) {
    if (!declared[parameter]) {
      throw Error(fmt::format("planner parameter {}: none of the planners {} declares it", parameter,
                              fmt::join(planners, ", ")));
    }
  }
}

namespace {

// The record's header: the experiment, the machine, the limits and the problem's parameters.
ExperimentRecord new_record(const BenchmarkProblem& problem, double time_limit_s, double memory_limit_mb) {
  ExperimentRecord record;
  record.name = experiment_name(problem.map_name, problem.faults, problem.planner_parameters);
  record.host = ompl::machine::getHostname();
  record.cpu_info = ompl::machine::getCPUInfo();
  record.start_time = iso_now();
  record.ompl_version = fmt::format("{}.{}.{}", OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION, OMPL_PATCH_VERSION);
  record.seed = ompl::RNG::getSeed();
  record.time_limit_s = time_limit_s;
  record.memory_limit_mb = memory_limit_mb;
  record.parameters["map TEXT"] = problem.map_name;
  record.parameters["faults TEXT"] = problem.faults.to_string();
  record.parameters["paper state TEXT"] = std::string(to_string(classify(problem.faults)));
  record.parameters["goal tolerance m REAL"] = real(problem.goal_tolerance_m);
  for (const auto& [parameter, value] : problem.planner_parameters) {
    record.parameters["planner parameter " + parameter + " TEXT"] = value;
  }
  return record;
}

void add_planners(ompl::tools::Benchmark& benchmark, const std::vector<std::string>& names,
                  const ob::SpaceInformationPtr& si, const BenchmarkProblem& problem) {
  for (const auto& name : names) benchmark.addPlanner(make_planner(name, si, problem));
}

// The geometric planners' runs, each path also driven by the fuzzy controller under the faults.
void run_geometric(ExperimentRecord& record, const BenchmarkProblem& problem, const std::vector<std::string>& names,
                   const ompl::tools::Benchmark::Request& request, int run_index) {
  auto setup = make_geometric_setup(problem.world, problem.mission, problem.goal_tolerance_m);
  ompl::tools::Benchmark benchmark(*setup, record.name);
  add_planners(benchmark, names, setup->getSpaceInformation(), problem);
  benchmark.setPostRunEvent([&](const ob::PlannerPtr&, ompl::tools::Benchmark::RunProperties& run) {
    set_property(run, "executes under faults BOOLEAN", false);
    if (!setup->haveSolutionPath()) return;
    og::PathGeometric& path = setup->getSolutionPath();  // simplified by the Benchmark
    std::vector<Pose2> poses;
    for (const ob::State* s : path.getStates()) poses.push_back(pose_of(*setup->getStateSpace(), s));
    add_geometry_metrics(*problem.world, poses, run);
    if (!setup->haveExactSolutionPath()) return;
    // Can the robot with these faults drive it? The fuzzy controller follows its vertices.
    Mission follow = problem.mission;
    for (std::size_t i = 1; i + 1 < poses.size(); ++i) follow.via_m.emplace_back(poses[i].x_m, poses[i].y_m);
    RunOptions options = default_run_options(problem.model->parameters());
    options.goal_tolerance_m = problem.goal_tolerance_m;
    options.max_sim_time_s = problem.max_drive_time_s;
    options.time_limit_fits_mission = problem.drive_time_fits_mission;
    options.record_trajectory = false;
    options.integration_step_s = problem.integration_step_s;
    options.plant_model = problem.plant_model;
    const RunResult driven =
        run_closed_loop(*problem.model, *problem.world, *problem.rules, follow, problem.faults, {}, options);
    const bool executes = driven.reached && driven.collisions == 0 && driven.boundary_violations == 0;
    set_property(run, "executes under faults BOOLEAN", executes);
    run["executed path length m REAL"] = real(driven.path_length_m);
    run["control effort REAL"] = real(executes ? driven.control_effort_N2m2s : std::nan(""));
    run["time to goal s REAL"] = real(executes ? driven.time_to_goal_s : std::nan(""));
  });
  benchmark.benchmark(request);
  collect(record, benchmark.getRecordedExperimentData(), names, run_index);
}

// The kinodynamic planners' runs, with the torques their solutions really apply.
void run_control(ExperimentRecord& record, const BenchmarkProblem& problem, const std::vector<std::string>& names,
                 const ompl::tools::Benchmark::Request& request, int run_index) {
  KinodynamicSettings settings;
  settings.max_integration_step_s = problem.integration_step_s;
  auto setup = make_control_setup(problem.model, problem.world, problem.mission, problem.faults,
                                  problem.goal_tolerance_m, settings);
  ompl::tools::Benchmark benchmark(*setup, record.name);
  add_planners(benchmark, names, setup->getSpaceInformation(), problem);
  benchmark.setPostRunEvent([&](const ob::PlannerPtr&, ompl::tools::Benchmark::RunProperties& run) {
    set_property(run, "executes under faults BOOLEAN", false);
    if (!setup->haveSolutionPath()) return;
    // Every propagation step of the solution, with the torques it really applies.
    oc::PathControl path(setup->getSolutionPath());
    path.interpolate();
    const auto si = setup->getSpaceInformation();
    const auto* propagator = static_cast<const WheelTorquePropagator*>(si->getStatePropagator().get());
    std::vector<Pose2> poses;
    for (const ob::State* s : path.getStates()) poses.push_back(pose_of(*setup->getStateSpace(), s));
    double effort = 0.0;
    for (std::size_t i = 0; i < path.getControlCount(); ++i) {
      const WheelVector applied = propagator->applied_torques(robot_state_of(path.getState(i)), path.getControl(i));
      effort += applied.squaredNorm() * path.getControlDuration(i);
    }
    add_geometry_metrics(*problem.world, poses, run);
    run["control effort REAL"] = real(effort);
    const bool exact = setup->haveExactSolutionPath();
    run["time to goal s REAL"] = real(exact ? path.length() : std::nan(""));
    set_property(run, "executes under faults BOOLEAN", exact && run["collisions INTEGER"] == "0");
    run["solution smoothness REAL"] = real(path.asGeometric().smoothness());
  });
  benchmark.benchmark(request);
  collect(record, benchmark.getRecordedExperimentData(), names, run_index);
}

}  // namespace

ExperimentRecord run_benchmark_experiment(const BenchmarkProblem& problem, const std::vector<std::string>& planners,
                                          double time_limit_s, int run_index, double memory_limit_mb) {
  if (!(time_limit_s > 0.0) || !std::isfinite(time_limit_s)) {
    throw Error(fmt::format("benchmark: time limit must be positive, got {}", time_limit_s));
  }
  ExperimentRecord record = new_record(problem, time_limit_s, memory_limit_mb);
  std::vector<std::string> geometric_names;
  std::vector<std::string> control_names;
  for (const auto& name : planners) (is_geometric_planner(name) ? geometric_names : control_names).push_back(name);
  // The Benchmark's request: one run, no console file, OMPL's own simplification.
  const ompl::tools::Benchmark::Request request(time_limit_s, memory_limit_mb, 1, 0.05, false, false, true);
  if (!geometric_names.empty()) run_geometric(record, problem, geometric_names, request, run_index);
  if (!control_names.empty()) run_control(record, problem, control_names, request, run_index);
  // Keep the command-line order of planners.
  std::vector<PlannerRuns> ordered;
  for (const auto& name : planners) {
    for (auto& p : record.planners) {
      if (p.planner == name) ordered.push_back(std::move(p));
    }
  }
  record.planners = std::move(ordered);
  return record;
}

void merge_experiment(ExperimentRecord& into, const ExperimentRecord& more) {
  if (into.name != more.name) throw Error(fmt::format("cannot merge experiment {} into {}", more.name, into.name));
  for (const auto& p : more.planners) {
    PlannerRuns* target = find_planner(into, p.name);
    if (target == nullptr) {
      into.planners.push_back(p);
      continue;
    }
    target->runs.insert(target->runs.end(), p.runs.begin(), p.runs.end());
    target->run_indices.insert(target->run_indices.end(), p.run_indices.begin(), p.run_indices.end());
  }
  // Runs in run order, whatever order the shards arrived in.
  for (auto& p : into.planners) {
    std::vector<std::size_t> order(p.runs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return p.run_indices[a] < p.run_indices[b]; });
    std::vector<RunProperties> runs;
    std::vector<int> indices;
    for (const std::size_t i : order) {
      runs.push_back(p.runs[i]);
      indices.push_back(p.run_indices[i]);
    }
    p.runs = std::move(runs);
    p.run_indices = std::move(indices);
  }
  into.total_duration_s += more.total_duration_s;
  into.start_time = std::min(into.start_time, more.start_time);
}

void write_ompl_log(std::ostream& out, const ExperimentRecord& e) {
  out << "OMPL version " << e.ompl_version << "\n";
  out << "Experiment " << e.name << "\n";
  out << e.parameters.size() << " experiment properties\n";
  for (const auto& [key, value] : e.parameters) out << key << " = " << value << "\n";
  out << "Running on " << (e.host.empty() ? "UNKNOWN" : e.host) << "\n";
  out << "Starting at " << e.start_time << "\n";
  out << "<<<|\n" << e.setup_info << "|>>>\n";
  out << "<<<|\n" << e.cpu_info << "|>>>\n";
  out << e.seed << " is the random seed\n";
  out << e.time_limit_s << " seconds per run\n";
  out << e.memory_limit_mb << " MB per run\n";
  out << e.run_count() << " runs per planner\n";
  out << e.total_duration_s << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (int i = 0; i < ob::PlannerStatus::TYPE_COUNT; ++i) {
    out << '|' << ob::PlannerStatus(static_cast<ob::PlannerStatus::StatusType>(i)).asString();
  }
  out << "\n" << e.planners.size() << " planners\n";
  for (const auto& p : e.planners) {
    out << p.name << "\n" << p.common.size() << " common properties\n";
    for (const auto& [key, value] : p.common) out << key << " = " << value << "\n";
    std::vector<std::string> properties;
    for (const auto& run : p.runs) {
      for (const auto& [key, value] : run) {
        if (std::find(properties.begin(), properties.end(), key) == properties.end()) properties.push_back(key);
      }
    }
    std::sort(properties.begin(), properties.end());
    out << properties.size() << " properties for each run\n";
    for (const auto& name : properties) out << name << "\n";
    out << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      for (const auto& name : properties) {
        const auto it = run.find(name);
        if (it != run.end()) out << it->second;
        out << "; ";
      }
      out << "\n";
    }
    out << ".\n";
  }
}

}  // namespace faultnav
