#pragma once
// Shared helpers of the faultnav command-line tool.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "faultnav/core/data_dir.hpp"
#include "faultnav/robot/fault_detection.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"
#include "faultnav/robot/robot_parameters.hpp"
#include "faultnav/scene/scenario.hpp"

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace faultnav::cli {

//! Exit codes users script against.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

//! The robot parameters named by --robot, or the shipped default.
[[nodiscard]] RobotParameters robot_from_option(const std::string& robot_file);

//! Parses "x,y" or "x,y,theta" (m, m, rad); throws faultnav::Error naming `flag`.
[[nodiscard]] std::vector<double> parse_numbers(const std::string& text, std::string_view flag, std::size_t min_count,
                                                std::size_t max_count);

//! The map argument shared by every command that takes one: a scene YAML, a ROS map YAML or
//! a bare mesh file, with --start/--goal/--bounds for the latter (or to override).
struct MapOptions {
  std::string map_file;
  std::string start;
  std::string goal;
  std::string bounds;
  std::string min_obstacle_height;
  std::string max_obstacle_height;
  std::vector<std::string> model_paths;
  std::vector<std::string> exclude_models;
  bool skip_missing_models = false;
  bool strict_sdf = false;
  std::string robot_file;
  bool print_warnings = true;  // what loading passed over, on stderr
  //! Overrides a library caller (Python) gives as values; the flags' text, where given, goes over them.
  ScenarioOverrides given;
  void add_to(CLI::App& command, bool map_required = true);
  //! The flags that place or read a map (--start, --goal, --bounds, the band, SDF model paths),
  //! for commands with their own MAP and --robot arguments.
  void add_map_flags(CLI::App& command);
  [[nodiscard]] ScenarioOverrides overrides() const;
};

//! --fdi-threshold, --fdi-debounce and --sensor-noise (run, sweep, verify): the FDI's settings
//! over its defaults. Empty: the default stands.
//! --plant-robot FILE: the robot simulated, while the controller believes --robot's.
void add_plant_robot_option(CLI::App& command, std::string& file);
//! The model of --plant-robot's file; null when it is empty (the plant is the controller's robot).
[[nodiscard]] std::shared_ptr<const MecanumModel> plant_model(const std::string& file);

//! --integration-step S (run, verify, fdi-sweep, bench): the simulation's RK4 sub-step.
void add_integration_step_option(CLI::App& command, std::optional<double>& step_s);
//! The step to put in RunOptions::integration_step_s: 0 (follow the robot) when unset, else the
//! given step checked against the control period and the simulated robot's stable step.
//! Throws faultnav::Error naming `source`, the flag or parameter the step was given with.
[[nodiscard]] double checked_integration_step(const std::optional<double>& step_s, const MecanumModel& plant,
                                              double period_s, std::string_view source = "--integration-step");

struct FdiFlags {
  std::string threshold;  // r* [N·m]
  std::string debounce;   // samples
  std::string noise;      // "torque_Nm,current_A"
  void add_to(CLI::App& command);
  //! Throws faultnav::Error naming the flag on a bad value.
  void apply(FdiParameters& fdi) const;
};

//! A loaded map with its robot and collision world.
using LoadedMap = Scene;

//! Loads the map, its robot (--robot, the map's, or the shipped default) and builds the world.
[[nodiscard]] LoadedMap load_map(const MapOptions& options);

//! Progress of a sweep on stderr. On a terminal: one line redrawn in place (a bar). Otherwise
//! (a log file, CI, Slurm): one plain line per finished item, never a carriage return.
//! Quiet: nothing. Not thread-safe; callers serialise.
class Progress {
 public:
  Progress(std::size_t total, std::string label, bool quiet);
  //! Item `what` finished (e.g. "paper 24 run 3").
  void finished(const std::string& what);
  //! Ends the redrawn line (terminal only).
  void close();

 private:
  std::size_t total_;
  std::size_t done_ = 0;
  std::string label_;
  bool quiet_;
  bool terminal_;
};

//! Runs task(i) for i in [0, count) on `jobs` threads, reporting progress (see Progress) with
//! the item's name from name(i). Tasks must not throw.
void run_parallel(std::size_t count, int jobs, Progress& progress, const std::function<std::string(std::size_t)>& name,
                  const std::function<void(std::size_t)>& task);

//! Parses "a,b,c" into numbers; throws faultnav::Error naming `flag`.
[[nodiscard]] std::vector<double> parse_number_list(const std::string& text, std::string_view flag);

//! Accepts a decimal integer ≥ 0 (CLI11 would otherwise wrap "-3" into a huge unsigned).
[[nodiscard]] CLI::Validator non_negative_integer();

//! Writes text to path through a temporary file and a rename, so a reader never sees half.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace faultnav::cli
