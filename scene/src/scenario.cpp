#include "faultnav/scene/scenario.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <Eigen/Geometry>

#include "faultnav/core/field_checks.hpp"
#include "faultnav/scene/mesh_loader.hpp"
#include "faultnav/scene/occupancy_grid.hpp"
#include "yaml_fields.hpp"

namespace faultnav {
namespace {

using detail::YamlFile;

std::filesystem::path resolve(const std::filesystem::path& base_file, const std::string& name) {
  std::filesystem::path p = name;
  return p.is_relative() ? (base_file.parent_path() / p).lexically_normal() : p;
}

Bounds2 extent_of(const std::vector<Obstacle>& obstacles) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Bounds2 e{inf, inf, -inf, -inf};
  for (const auto& o : obstacles) {
    const Bounds2 b = planar_extent(o);
    e = {std::min(e.x_min_m, b.x_min_m), std::min(e.y_min_m, b.y_min_m), std::max(e.x_max_m, b.x_max_m),
         std::max(e.y_max_m, b.y_max_m)};
  }
  return e;
}

Bounds2 with_margin(Bounds2 b, double margin) {
  return {b.x_min_m - margin, b.y_min_m - margin, b.x_max_m + margin, b.y_max_m + margin};
}

Pose2 read_start(const YamlFile& f, const YAML::Node& node, const std::string& field) {
  const auto v = f.numbers(node, field, 2, 3);
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

Eigen::Vector2d read_goal(const YamlFile& f, const YAML::Node& node, const std::string& field) {
  const auto v = f.numbers(node, field, 2, 3);
  return {v[0], v[1]};
}

// Faults as digits ("24", "none") or as a list of wheel numbers ([2, 4], []).
FaultSet read_faults(const YamlFile& f, const YAML::Node& node, const std::string& field) {
  std::string digits;
  if (!node.IsDefined()) f.fail(node, field, "is missing (wheel digits such as \"24\", none, or a list of wheels)");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const double wheel = f.number(node[i], fmt::format("{}[{}]", field, i));
      if (wheel != std::floor(wheel) || wheel < 1 || wheel > 4) {
        f.fail(node[i], fmt::format("{}[{}]", field, i),
               fmt::format("names wheel {}; wheels are 1 front-left, 2 front-right, 3 rear-right, 4 rear-left", wheel));
      }
      digits += static_cast<char>('0' + static_cast<int>(wheel));
    }
    if (digits.empty()) digits = "none";
  } else {
    if (!node.IsScalar()) f.fail(node, field, "must be wheel digits (\"24\"), none, or a list of wheels");
    digits = node.Scalar();
  }
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  return FaultSet::parse(digits, line > 0 ? fmt::format("{}:{}: field '{}'", f.source(), line, field)
                                          : fmt::format("{}: field '{}'", f.source(), field));
}

struct ObstacleContext {
  const YamlFile& f;
  const std::filesystem::path& path;
  const SdfOptions& sdf;
  std::vector<std::string>& warnings;
  SdfReport& report;
};

void read_obstacle_shape(const ObstacleContext& context, const YAML::Node& node, const std::string& field,
                         const std::string& name, std::vector<Obstacle>& out);

void read_obstacle(const ObstacleContext& context, const YAML::Node& node, std::size_t index,
                   std::vector<Obstacle>& out) {
  const YamlFile& f = context.f;
  const std::string field = fmt::format("obstacles[{}]", index);
  if (!node.IsMap()) f.fail(node, field, "must be a mapping with one of mesh, box, occupancy_grid, sdf");
  static const std::set<std::string> known{"mesh",
                                           "box",
                                           "occupancy_grid",
                                           "sdf",
                                           "pose",
                                           "scale",
                                           "up_axis",
                                           "name",
                                           "z_m",
                                           "height",
                                           "min_obstacle_height_m",
                                           "max_obstacle_height_m",
                                           "model_paths",
                                           "exclude_models",
                                           "skip_missing_models"};
  for (const auto& kv : node) {
    const auto key = f.key(kv.first, field);
    if (!known.contains(key)) f.fail(kv.first, fmt::format("{}.{}", field, key), "is not a known obstacle field");
  }
  const int kinds =
      (node["mesh"] ? 1 : 0) + (node["box"] ? 1 : 0) + (node["occupancy_grid"] ? 1 : 0) + (node["sdf"] ? 1 : 0);
  if (kinds != 1) f.fail(node, field, "must have exactly one of mesh, box, occupancy_grid, sdf");
  const std::string name = node["name"] ? f.text(node["name"], field + ".name") : field;
  const std::size_t first_new = out.size();
  read_obstacle_shape(context, node, field, name, out);
  for (std::size_t k = first_new; k < out.size(); ++k) {
    if (node["min_obstacle_height_m"]) {
      out[k].min_obstacle_height_m = f.non_negative(node["min_obstacle_height_m"], field + ".min_obstacle_height_m");
    }
    if (node["max_obstacle_height_m"]) {
      out[k].max_obstacle_height_m = f.positive(node["max_obstacle_height_m"], field + ".max_obstacle_height_m");
    }
  }
}

// An SDF world's obstacles placed by a planar pose (x, y, yaw).
void read_sdf_entry(const ObstacleContext& context, const YAML::Node& node, const std::string& field,
                    std::vector<Obstacle>& out) {
  const YamlFile& f = context.f;
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  if (node["pose"]) {
    const auto pose = f.numbers(node["pose"], field + ".pose", 2, 3);
    placement.translation() = Eigen::Vector3d(pose[0], pose[1], 0.0);
    placement.linear() =
        Eigen::AngleAxisd(pose.size() == 3 ? pose[2] : 0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  for (const auto& key : {"scale", "up_axis", "z_m", "height"}) {
    if (node[key]) f.fail(node[key], fmt::format("{}.{}", field, key), "does not apply to an sdf entry");
  }
  const auto sdf_path = resolve(context.path, f.text(node["sdf"], field + ".sdf"));
  SdfOptions options = context.sdf;
  for (const char* key : {"model_paths", "exclude_models"}) {
    const YAML::Node list = node[key];
    if (!list) continue;
    if (!list.IsSequence()) f.fail(list, fmt::format("{}.{}", field, key), "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = f.text(list[i], fmt::format("{}.{}[{}]", field, key, i));
      if (std::string(key) == "model_paths") {
        options.model_paths.push_back(resolve(context.path, item));
      } else {
        options.exclude_models.push_back(item);
      }
    }
  }
  if (node["skip_missing_models"]) {
    options.skip_missing_models = f.boolean(node["skip_missing_models"], field + ".skip_missing_models");
  }
  SdfWorld world;
  try {
    world = load_sdf_world(sdf_path, options);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: field '{}.sdf': {}", f.source(), field, e.what()));
  }
  for (Obstacle& o : world.obstacles) {
    for (auto& v : std::get<TriangleMesh>(o.shape).vertices) v = placement * v;
    out.push_back(std::move(o));
  }
  for (const SdfWarning& w : world.report.warnings) context.warnings.push_back(w.message);
  context.report += world.report;
}

void read_obstacle_shape(const ObstacleContext& context, const YAML::Node& node, const std::string& field,
                         const std::string& name, std::vector<Obstacle>& out) {
  const YamlFile& f = context.f;
  const std::filesystem::path& path = context.path;
  if (node["sdf"]) {
    read_sdf_entry(context, node, field, out);
  } else if (node["mesh"]) {
    MeshPlacement placement;
    if (node["pose"]) {
      const auto pose = f.numbers(node["pose"], field + ".pose", 2, 3);
      placement.x_m = pose[0];
      placement.y_m = pose[1];
      placement.yaw_rad = pose.size() == 3 ? pose[2] : 0.0;
    }
    if (node["z_m"]) placement.z_m = f.number(node["z_m"], field + ".z_m");
    if (node["scale"]) {
      if (node["scale"].IsSequence()) {
        const auto s = f.numbers(node["scale"], field + ".scale", 3, 3);
        placement.scale = {s[0], s[1], s[2]};
      } else {
        placement.scale.setConstant(f.number(node["scale"], field + ".scale"));
      }
      if (!(placement.scale.array() > 0).all()) f.fail(node["scale"], field + ".scale", "must be > 0");
    }
    if (node["up_axis"]) {
      const std::string axis = f.text(node["up_axis"], field + ".up_axis");
      if (axis != "x" && axis != "y" && axis != "z") f.fail(node["up_axis"], field + ".up_axis", "must be x, y or z");
      placement.up_axis = axis[0];
    }
    const auto mesh_path = resolve(path, f.text(node["mesh"], field + ".mesh"));
    try {
      out.push_back({name, load_mesh(mesh_path, placement)});
    } catch (const Error& e) {
      throw Error(fmt::format("{}: field '{}.mesh': {}", f.source(), field, e.what()));
    }
  } else if (node["box"]) {
    const YAML::Node box_node = node["box"];
    if (!box_node.IsMap()) f.fail(box_node, field + ".box", "must be a mapping {center, size, yaw, height}");
    BoxObstacle box;
    const auto center = f.numbers(box_node["center"], field + ".box.center", 2, 2);
    const auto size = f.numbers(box_node["size"], field + ".box.size", 2, 2);
    if (size[0] <= 0 || size[1] <= 0) f.fail(box_node["size"], field + ".box.size", "must be > 0");
    box.center_x_m = center[0];
    box.center_y_m = center[1];
    box.length_m = size[0];
    box.width_m = size[1];
    if (box_node["yaw"]) box.yaw_rad = f.number(box_node["yaw"], field + ".box.yaw");
    if (box_node["height"]) box.height_m = f.positive(box_node["height"], field + ".box.height");
    if (box_node["z_min"]) box.z_min_m = f.number(box_node["z_min"], field + ".box.z_min");
    out.push_back({name, box});
  } else {
    const auto grid_path = resolve(path, f.text(node["occupancy_grid"], field + ".occupancy_grid"));
    const double height = node["height"] ? f.positive(node["height"], field + ".height") : 1.0;
    auto grid = load_occupancy_grid(grid_path, height);
    for (auto& o : grid.obstacles) out.push_back(std::move(o));
  }
}

// `bounds`, or the obstacles' extent with a metre's margin.
void read_bounds(const YAML::Node& root, const YamlFile& f, Scenario& s) {
  if (root["bounds"]) {
    const auto b = f.numbers(root["bounds"], "bounds", 4, 4);
    s.bounds = {b[0], b[1], b[2], b[3]};
    if (!(s.bounds.x_max_m > s.bounds.x_min_m && s.bounds.y_max_m > s.bounds.y_min_m)) {
      f.fail(root["bounds"], "bounds", "must be [x_min, y_min, x_max, y_max] with max > min");
    }
  } else if (!s.obstacles.empty()) {
    s.bounds = with_margin(extent_of(s.obstacles), 1.0);
  } else {
    f.fail(root, "bounds", "is required when there are no obstacles");
  }
}

// `start` and `goal` (mission "main"), then `missions`.
void read_missions(const YAML::Node& root, const YamlFile& f, Scenario& s) {
  if (root["start"] || root["goal"]) {
    if (!root["start"]) f.fail(root, "start", "is required with goal");
    if (!root["goal"]) f.fail(root, "goal", "is required with start");
    s.missions.push_back({"main", read_start(f, root["start"], "start"), read_goal(f, root["goal"], "goal"), ""});
  }
  if (root["missions"]) {
    const YAML::Node list = root["missions"];
    if (!list.IsSequence()) f.fail(list, "missions", "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = fmt::format("missions[{}]", i);
      if (!list[i].IsMap()) f.fail(list[i], field, "must be a mapping {name, start, goal}");
      Mission m;
      m.source_field = field;
      m.name = list[i]["name"] ? f.text(list[i]["name"], field + ".name") : fmt::format("mission{}", i + 1);
      m.start = read_start(f, list[i]["start"], field + ".start");
      m.goal = read_goal(f, list[i]["goal"], field + ".goal");
      s.missions.push_back(m);
    }
  }
}

// `faults` and `fault_schedule`.
void read_fault_fields(const YAML::Node& root, const YamlFile& f, Scenario& s) {
  if (root["faults"]) s.initial_faults = read_faults(f, root["faults"], "faults");
  if (root["fault_schedule"]) {
    const YAML::Node list = root["fault_schedule"];
    if (!list.IsSequence()) f.fail(list, "fault_schedule", "must be a list of {time_s, wheels}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = fmt::format("fault_schedule[{}]", i);
      if (!list[i].IsMap()) f.fail(list[i], field, "must be a mapping {time_s, wheels}");
      const double t = f.number(list[i]["time_s"], field + ".time_s");
      if (t < 0) f.fail(list[i]["time_s"], field + ".time_s", "must be >= 0");
      s.fault_schedule.push_back({t, read_faults(f, list[i]["wheels"], field + ".wheels")});
    }
  }
}

Scenario load_scene_yaml(const std::filesystem::path& path, const YAML::Node& root, const YamlFile& f,
                         const SdfOptions& sdf) {
  Scenario s;
  s.source = path;
  s.name = path.stem().string();
  static const std::set<std::string> known{"name",
                                           "robot",
                                           "bounds",
                                           "start",
                                           "goal",
                                           "goal_tolerance_m",
                                           "time_limit_s",
                                           "obstacles",
                                           "faults",
                                           "fault_schedule",
                                           "missions",
                                           "description",
                                           "min_obstacle_height_m",
                                           "max_obstacle_height_m"};
  for (const auto& kv : root) {
    const auto key = f.key(kv.first, "scene");
    if (!known.contains(key)) f.fail(kv.first, key, "is not a known scene field");
  }
  if (root["name"]) s.name = f.text(root["name"], "name");
  if (root["robot"]) s.robot_file = resolve(path, f.text(root["robot"], "robot"));
  if (root["goal_tolerance_m"]) s.goal_tolerance_m = f.positive(root["goal_tolerance_m"], "goal_tolerance_m");
  if (root["time_limit_s"]) s.time_limit_s = f.positive(root["time_limit_s"], "time_limit_s");
  if (root["min_obstacle_height_m"]) {
    s.min_obstacle_height_m = f.non_negative(root["min_obstacle_height_m"], "min_obstacle_height_m");
  }
  if (root["max_obstacle_height_m"]) {
    s.max_obstacle_height_m = f.positive(root["max_obstacle_height_m"], "max_obstacle_height_m");
  }
  if (root["obstacles"]) {
    if (!root["obstacles"].IsSequence()) f.fail(root["obstacles"], "obstacles", "must be a list");
    const ObstacleContext context{f, path, sdf, s.warnings, s.sdf_report};
    for (std::size_t i = 0; i < root["obstacles"].size(); ++i)
      read_obstacle(context, root["obstacles"][i], i, s.obstacles);
  }
  read_bounds(root, f, s);
  read_missions(root, f, s);
  read_fault_fields(root, f, s);
  return s;
}

}  // namespace

namespace {

Scenario read_scenario(const std::filesystem::path& path, const ScenarioOverrides& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("{}: map file not found", path.string()));
  const std::string ext = path.extension().string();
  Scenario s;
  if (ext == ".yaml" || ext == ".yml") {
    const YamlFile f(path.string());
    const YAML::Node root = f.load();
    if (!root.IsMap()) throw Error(fmt::format("{}: expected a scene mapping", path.string()));
    if (root["image"]) {  // a ROS map_server map
      auto grid = load_occupancy_grid(path);
      s.source = path;
      s.name = path.stem().string();
      s.bounds = grid.extent;
      s.obstacles = std::move(grid.obstacles);
    } else {
      s = load_scene_yaml(path, root, f, overrides.sdf);
    }
  } else if (is_sdf_file(path)) {
    SdfOptions sdf = overrides.sdf;
    if (overrides.min_obstacle_height_m) sdf.min_obstacle_height_m = *overrides.min_obstacle_height_m;
    SdfWorld world = load_sdf_world(path, sdf);
    if (world.obstacles.empty()) throw Error(fmt::format("{}: the world has no collision geometry", path.string()));
    s.source = path;
    s.name = path.stem().string();
    s.obstacles = std::move(world.obstacles);
    for (const SdfWarning& w : world.report.warnings) s.warnings.push_back(w.message);
    s.sdf_report = std::move(world.report);
    s.bounds = with_margin(extent_of(s.obstacles), 1.0);
  } else {  // a bare mesh file
    s.source = path;
    s.name = path.stem().string();
    s.obstacles.push_back({path.filename().string(), load_mesh(path)});
    s.bounds = with_margin(extent_of(s.obstacles), 1.0);
  }
  if (overrides.bounds) s.bounds = *overrides.bounds;
  if (overrides.min_obstacle_height_m) s.min_obstacle_height_m = overrides.min_obstacle_height_m;
  if (overrides.max_obstacle_height_m) s.max_obstacle_height_m = overrides.max_obstacle_height_m;
  if (overrides.start || overrides.goal) {
    if (s.missions.empty()) {
      if (!overrides.start || !overrides.goal) {
        throw Error(fmt::format("{}: the map has no start/goal: give both --start and --goal", path.string()));
      }
      s.missions.push_back({"main", *overrides.start, *overrides.goal, ""});
    } else {
      if (overrides.start) s.missions[0].start = *overrides.start;
      if (overrides.goal) s.missions[0].goal = *overrides.goal;
    }
  }
  return s;
}

}  // namespace

RobotParameters scenario_robot(const Scenario& scenario, const std::filesystem::path& robot_file) {
  if (!robot_file.empty()) return load_robot_parameters(robot_file);
  if (!scenario.robot_file.empty()) return load_robot_parameters(scenario.robot_file);
  return load_robot_parameters();
}

Scenario load_scenario(const std::filesystem::path& path, const ScenarioOverrides& overrides) {
  validate(overrides, path.string());
  Scenario scenario = read_scenario(path, overrides);
  if (overrides.validate_missions && !scenario.missions.empty()) {
    validate_missions(scenario, make_collision_world(scenario, scenario_robot(scenario)));
  }
  return scenario;
}

Scene load_scene(const std::filesystem::path& path, const ScenarioOverrides& overrides,
                 const std::filesystem::path& robot_file) {
  validate(overrides, path.string());
  Scenario scenario = read_scenario(path, overrides);
  RobotParameters robot = scenario_robot(scenario, robot_file);
  CollisionWorld world = make_collision_world(scenario, robot);
  if (overrides.validate_missions) validate_missions(scenario, world);
  return {std::move(scenario), std::move(robot), std::move(world)};
}

HeightBand height_band(const Scenario& scenario, const RobotParameters& robot) {
  HeightBand band;
  band.max_obstacle_height_m = scenario.max_obstacle_height_m.value_or(robot.footprint_height_m);
  // What a robot drives over: 5 cm, or half its height for one lower than 10 cm.
  band.min_obstacle_height_m =
      scenario.min_obstacle_height_m.value_or(std::min(band.min_obstacle_height_m, 0.5 * robot.footprint_height_m));
  validate(band, scenario.source.string());
  return band;
}

CollisionWorld make_collision_world(const Scenario& scenario, const RobotParameters& robot) {
  return CollisionWorld(scenario.bounds, scenario.obstacles,
                        Footprint{robot.footprint_length_m, robot.footprint_width_m}, height_band(scenario, robot));
}

void validate_missions(const Scenario& scenario, const CollisionWorld& world) {
  for (const Mission& m : scenario.missions) {
    const std::string where = scenario.source.string();
    require_finite(m.start, where, m.field("start"));
    if (!world.inside_bounds(m.start)) {
      throw Error(fmt::format("{}: field '{}': ({}, {}, {}) puts the footprint outside the bounds", where,
                              m.field("start"), m.start.x_m, m.start.y_m, m.start.theta_rad));
    }
    if (world.collides_with_obstacle(m.start)) {
      throw Error(fmt::format("{}: field '{}': ({}, {}) is inside an obstacle", where, m.field("start"), m.start.x_m,
                              m.start.y_m));
    }
    if (!world.bounds().contains(m.goal.x(), m.goal.y())) {
      throw Error(fmt::format("{}: field '{}': ({}, {}) is outside the bounds", where, m.field("goal"), m.goal.x(),
                              m.goal.y()));
    }
    if (!world.fits_at_some_heading(m.goal)) {
      throw Error(fmt::format("{}: field '{}': ({}, {}) is inside an obstacle (no heading fits the footprint)", where,
                              m.field("goal"), m.goal.x(), m.goal.y()));
    }
  }
}

}  // namespace faultnav
