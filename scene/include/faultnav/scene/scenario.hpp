#pragma once
//! Scenario (map) files: workspace bounds, obstacles, missions, robot and fault schedule.
//!
//! ```yaml
//! name: paper
//! robot: ../robot/kuka_omnirob.yaml      # optional; relative to this file
//! bounds: [0, 0, 45, 45]                 # x_min, y_min, x_max, y_max [m]
//! start: [10, 10, 0.0]                   # x, y [m], heading [rad]
//! goal: [35, 35]                         # x, y [m]
//! goal_tolerance_m: 0.5
//! min_obstacle_height_m: 0.05           # optional height band [m]: what reaches into
//! max_obstacle_height_m: 0.6            #   (min, max) blocks; default max: robot height
//! obstacles:
//!   - mesh: ../meshes/paper_wall_1.stl   # any file assimp reads
//!     pose: [0, 0, 0]                    # x, y, yaw [m, m, rad]; optional z_m
//!     scale: 1.0                         # or [sx, sy, sz]
//!     up_axis: z                         # x, y or z
//!     max_obstacle_height_m: 2.0         # optional: this obstacle's own band limit
//!   - box: {center: [20, 5], size: [4, 0.3], yaw: 0.0, height: 1.0}
//!   - occupancy_grid: ros_map.yaml        # ROS map_server map
//!   - sdf: house.world                    # a Gazebo world's collisions
//!     pose: [0, 0, 0]                     # x, y, yaw placing it
//! faults: "24"                           # optional: wheels failed from the start
//! fault_schedule:                        # optional: wheels that fail during the run
//!   - {time_s: 12.5, wheels: "1"}
//! missions:                              # optional: more start/goal cases
//!   - {name: second, start: [5, 40, 0], goal: [40, 5]}
//! ```

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/geometry.hpp"
#include "faultnav/robot/fault_detection.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/robot_parameters.hpp"
#include "faultnav/scene/sdf_world.hpp"

namespace faultnav {

struct Mission {
  std::string name = "main";
  Pose2 start;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  //! Where the file gives this mission, for error messages: "" (the top-level start and goal)
  //! or "missions[i]".
  std::string source_field;
  //! Visited in order before the goal (a route to follow, e.g. a geometric planner's path).
  std::vector<Eigen::Vector2d> via_m = {};

  //! The name of one of this mission's fields as the file spells it: "start" or "missions[1].start".
  [[nodiscard]] std::string field(const std::string& name) const {
    return source_field.empty() ? name : source_field + "." + name;
  }
};

struct Scenario {
  std::filesystem::path source;  //!< the file it was read from
  std::string name;
  Bounds2 bounds;
  std::vector<Obstacle> obstacles;
  std::vector<Mission> missions;     //!< missions[0] is start → goal
  std::filesystem::path robot_file;  //!< empty: the shipped default robot
  double goal_tolerance_m = 0.5;
  double time_limit_s = 0.0;  //!< simulated time a run may take; 0: the tool's default
  FaultSet initial_faults;
  std::vector<FaultEvent> fault_schedule;
  //! The height band obstacles are read through (unset: 0.05 m and the robot's
  //! footprint_height_m); an obstacle's own limits win.
  std::optional<double> min_obstacle_height_m;
  std::optional<double> max_obstacle_height_m;
  std::vector<std::string> warnings;  //!< what loading passed over (skipped SDF includes, ...)
  SdfReport sdf_report;               //!< what reading its SDF worlds met (warnings by kind, <state>)
};

//! Values given on the command line for a bare mesh file (or to override a scene's).
struct ScenarioOverrides {
  std::optional<Pose2> start;
  std::optional<Eigen::Vector2d> goal;
  std::optional<Bounds2> bounds;
  std::optional<double> min_obstacle_height_m;  //!< the scene's band limits (obstacles' own still win)
  std::optional<double> max_obstacle_height_m;
  SdfOptions sdf;  //!< model paths, excluded models, missing includes (SDF worlds and `sdf:` entries)
  //! Check every mission (validate_missions) while loading: false leaves that to the caller,
  //! e.g. one that plans with another robot or reports a bad mission as one failed case.
  bool validate_missions = true;
};

//! Throws faultnav::Error naming `source` and the field: a non-finite start or goal, bounds that
//! are not finite or not min < max, a negative band floor or non-positive ceiling, a model path
//! that is not a directory. load_scenario and load_scene call it.
void validate(const ScenarioOverrides& overrides, std::string_view source);

//! A scenario with the robot it is planned for and that robot's collision world.
struct Scene {
  Scenario scenario;
  RobotParameters robot;
  CollisionWorld world;
};

//! Loads a scene YAML, a ROS map_server YAML, a Gazebo SDF world (.world, .sdf) or a bare mesh
//! file (bounds inferred from the obstacles with a margin when absent). Throws faultnav::Error
//! naming the file and field, also when a mission's start or goal is out of bounds or in an
//! obstacle for the scenario's robot (scenario_robot), unless overrides.validate_missions is
//! false. Checking missions builds the collision world once more; load_scene builds it once.
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& path, const ScenarioOverrides& overrides = {});

//! The robot a scenario is planned for: `robot_file` when given, else the scenario's `robot:`
//! file, else the shipped default (load_robot_parameters()).
[[nodiscard]] RobotParameters scenario_robot(const Scenario& scenario, const std::filesystem::path& robot_file = {});

//! load_scenario, scenario_robot and make_collision_world in one, with the missions checked
//! against that world (unless overrides.validate_missions is false).
[[nodiscard]] Scene load_scene(const std::filesystem::path& path, const ScenarioOverrides& overrides = {},
                               const std::filesystem::path& robot_file = {});

//! The band a scenario's obstacles are read through for a robot: the scene's limits, else
//! 0.05 m and the robot's footprint_height_m.
[[nodiscard]] HeightBand height_band(const Scenario& scenario, const RobotParameters& robot);

//! Builds the collision world of a scenario for a robot, through height_band(scenario, robot).
[[nodiscard]] CollisionWorld make_collision_world(const Scenario& scenario, const RobotParameters& robot);

//! Throws faultnav::Error naming the file and field when a mission's start is out of bounds
//! or in collision, or its goal is out of bounds or cannot hold the footprint at any heading.
void validate_missions(const Scenario& scenario, const CollisionWorld& world);

}  // namespace faultnav
