#include "cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav::cli {
RobotParameters robot_from_option(const std::string& robot_file) {
  return robot_file.empty() ? load_robot_parameters() : load_robot_parameters(robot_file);
}

std::vector<double> parse_numbers(const std::string& text, std::string_view flag, std::size_t min_count,
                                  std::size_t max_count) {
  std::vector<double> values;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto v = parse_finite_number(item);
    if (!v) throw Error(fmt::format("{}: '{}' is not a list of finite numbers separated by commas", flag, text));
    values.push_back(*v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (values.size() < min_count || values.size() > max_count) {
    throw Error(fmt::format(
        "{}: expected {} numbers, got {}", flag,
        min_count == max_count ? fmt::format("{}", min_count) : fmt::format("{} to {}", min_count, max_count),
        values.size()));
  }
  return values;
}

void MapOptions::add_to(CLI::App& command, bool map_required) {
  auto* map =
      command.add_option("MAP", map_file, "Scene YAML, ROS map_server YAML, or a mesh file (STL, OBJ, DAE, ...)");
  if (map_required) map->required();
  add_map_flags(command);
  command.add_option("--robot", robot_file, "Robot parameter YAML (default: the map's, else the shipped omniRob)");
}

void MapOptions::add_map_flags(CLI::App& command) {
  command.add_option("--start", start, "Start pose x,y,theta [m, m, rad] (required for a bare mesh)");
  command.add_option("--goal", goal, "Goal x,y [m] (required for a bare mesh)");
  command.add_option("--bounds", bounds,
                     "Workspace x_min,y_min,x_max,y_max [m] (default: the map's, or the mesh extent + 1 m)");
  command.add_option(
      "--min-obstacle-height", min_obstacle_height,
      "Bottom of the height band [m]: what lies at or below it is ground (default: the map's, else 0.05)");
  command.add_option("--max-obstacle-height", max_obstacle_height,
                     "Top of the height band [m]: what lies at or above it can be driven under (default: the map's, "
                     "else the robot's footprint_height_m)");
  command.add_option("--model-path", model_paths, "SDF: a directory of models for model:// URIs (repeatable)");
  command.add_option("--exclude-model", exclude_models,
                     "SDF: leave this model out, e.g. the robot itself (repeatable)");
  command.add_flag("--skip-missing-models", skip_missing_models,
                   "SDF: an <include> or collision mesh that is not found is skipped with a warning, not an error");
  command.add_flag("--strict", strict_sdf,
                   "SDF: loader warnings (inertia, reserved names, <state> naming nothing, ...) are errors, and so "
                   "is whatever libsdformat's own checks refuse");
}

ScenarioOverrides MapOptions::overrides() const {
  ScenarioOverrides o = given;
  if (!start.empty()) {
    const auto v = parse_numbers(start, "--start", 2, 3);
    o.start = Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
  }
  if (!goal.empty()) {
    const auto v = parse_numbers(goal, "--goal", 2, 2);
    o.goal = Eigen::Vector2d(v[0], v[1]);
  }
  if (!bounds.empty()) {
    const auto v = parse_numbers(bounds, "--bounds", 4, 4);
    if (!(v[2] > v[0] && v[3] > v[1])) throw Error("--bounds: need x_min < x_max and y_min < y_max");
    o.bounds = Bounds2{v[0], v[1], v[2], v[3]};
  }
  if (!min_obstacle_height.empty()) {
    o.min_obstacle_height_m = parse_numbers(min_obstacle_height, "--min-obstacle-height", 1, 1)[0];
    if (*o.min_obstacle_height_m < 0.0) throw Error("--min-obstacle-height: must be >= 0");
  }
  if (!max_obstacle_height.empty()) {
    o.max_obstacle_height_m = parse_numbers(max_obstacle_height, "--max-obstacle-height", 1, 1)[0];
    if (*o.max_obstacle_height_m <= 0.0) throw Error("--max-obstacle-height: must be > 0");
  }
  for (const auto& dir : model_paths) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error(fmt::format("--model-path: '{}' is not a directory", dir));
    o.sdf.model_paths.emplace_back(dir);
  }
  o.sdf.exclude_models.insert(o.sdf.exclude_models.end(), exclude_models.begin(), exclude_models.end());
  o.sdf.skip_missing_models = o.sdf.skip_missing_models || skip_missing_models;
  o.sdf.strict = o.sdf.strict || strict_sdf;
  return o;
}

void add_plant_robot_option(CLI::App& command, std::string& file) {
  command.add_option("--plant-robot", file,
                     "Robot parameter YAML of the robot simulated, while the controller believes --robot's "
                     "(model error: another mass, friction or torque limit)");
}

std::shared_ptr<const MecanumModel> plant_model(const std::string& file) {
  if (file.empty()) return nullptr;
  try {
    return std::make_shared<const MecanumModel>(load_robot_parameters(file));
  } catch (const Error& e) {
    throw Error(fmt::format("--plant-robot: {}", e.what()));
  }
}

void add_integration_step_option(CLI::App& command, std::optional<double>& step_s) {
  command.add_option("--integration-step", step_s,
                     "RK4 sub-step of the simulation [s] (default: follow the robot, each control period split "
                     "into equal steps of at most 10 ms and its stable step; refused when longer than that)");
}

double checked_integration_step(const std::optional<double>& step_s, const MecanumModel& plant, double period_s,
                                std::string_view source) {
  if (!step_s) return 0.0;
  if (!std::isfinite(*step_s) || *step_s <= 0.0) {
    throw Error(fmt::format("{}: must be a finite positive number of seconds, got {}", source, *step_s));
  }
  if (*step_s > period_s) {
    throw Error(fmt::format("{}: {:g} s exceeds the control period {:g} s", source, *step_s, period_s));
  }
  try {
    return integration_step_s(plant, period_s, *step_s);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
}

void FdiFlags::add_to(CLI::App& command) {
  command.add_option("--fdi-threshold", threshold,
                     "FDI residual threshold r* [N·m] (default 0.15 tau_max: 1.5 for the omniRob)");
  command.add_option("--fdi-debounce", debounce,
                     "FDI debounce: samples over r* before a fault is reported (default 3)");
  command.add_option(
      "--sensor-noise", noise,
      "Sensor noise sigma: torque [N·m],current [A] (default 0.02 tau_max, 0.01 tau_max / K: 0.2,0.2 for the omniRob)");
}

void FdiFlags::apply(FdiParameters& fdi) const {
  if (!threshold.empty()) {
    fdi.residual_threshold_Nm = parse_numbers(threshold, "--fdi-threshold", 1, 1)[0];
    if (!(fdi.residual_threshold_Nm > 0.0)) throw Error("--fdi-threshold: must be a positive torque [N·m]");
  }
  if (!debounce.empty()) {
    const double samples = parse_numbers(debounce, "--fdi-debounce", 1, 1)[0];
    if (samples != std::floor(samples) || samples < 1 || samples > 10000) {
      throw Error(fmt::format("--fdi-debounce: must be a whole number of samples in 1..10000, got {}", debounce));
    }
    fdi.debounce_samples = static_cast<int>(samples);
  }
  if (!noise.empty()) {
    const auto v = parse_numbers(noise, "--sensor-noise", 2, 2);
    if (v[0] < 0.0 || v[1] < 0.0) throw Error("--sensor-noise: both sigmas must be >= 0");
    fdi.torque_noise_std_Nm = v[0];
    fdi.current_noise_std_A = v[1];
  }
  validate(fdi, "FDI flags");
}

LoadedMap load_map(const MapOptions& options) {
  ScenarioOverrides overrides = options.overrides();
  overrides.validate_missions = false;  // after the warnings, which may explain a bad mission
  Scene scene = load_scene(options.map_file, overrides, options.robot_file);
  if (options.print_warnings) {
    for (const auto& warning : scene.scenario.warnings) std::cerr << "faultnav: warning: " << warning << "\n";
  }
  validate_missions(scene.scenario, scene.world);
  return scene;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto temporary = path.string() + fmt::format(".tmp{}", ::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(fmt::format("{}: cannot write output file", path.string()));
    out << text;
    out.flush();
    if (!out) {
      std::filesystem::remove(temporary);
      throw Error(fmt::format("{}: write failed", path.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw Error(fmt::format("{}: cannot rename output into place: {}", path.string(), ec.message()));
  }
}

Progress::Progress(std::size_t total, std::string label, bool quiet)
    : total_(total), label_(std::move(label)), quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1) {}

void Progress::finished(const std::string& what) {
  ++done_;
  if (quiet_) return;
  if (terminal_) {
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = kWidth * done_ / std::max<std::size_t>(1, total_);
    std::cerr << fmt::format("\r[{}{}] {}/{} {}: {:<40}", std::string(filled, '#'), std::string(kWidth - filled, '.'),
                             done_, total_, label_, what)
              << std::flush;
  } else {
    std::cerr << fmt::format("[{}/{}] {}: {}\n", done_, total_, label_, what) << std::flush;
  }
}

void Progress::close() {
  if (!quiet_ && terminal_ && done_ > 0) std::cerr << "\n";
}

void run_parallel(std::size_t count, int jobs, Progress& progress, const std::function<std::string(std::size_t)>& name,
                  const std::function<void(std::size_t)>& task) {
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  const auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      task(i);
      const std::lock_guard lock(progress_mutex);
      progress.finished(name(i));
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  progress.close();
}

std::vector<double> parse_number_list(const std::string& text, std::string_view flag) {
  return parse_numbers(text, flag, 1, 1000);
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "must be a non-negative integer, got '" + text + "'";
        }
        return "";
      },
      "UINT>=0");
}

}  // namespace faultnav::cli
