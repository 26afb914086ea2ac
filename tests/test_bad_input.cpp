// The bad-input table of docs/bad-input.md, row by row: each case writes its files into a fresh
// directory, runs the faultnav binary as a user would, and expects exit code 2, one message
// naming the file (and the line or field), and no output left behind in --out.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "test_support.hpp"

namespace {

struct InputFile {
  std::string name;     //!< relative to the case directory
  std::string content;  //!< written verbatim
};

struct BadInputCase {
  std::string id;  //!< the row of the docs/bad-input.md table
  std::vector<InputFile> files;
  std::string args;                   //!< {dir} is the case directory, {src} the source tree
  std::vector<std::string> expected;  //!< substrings of the message
};

const std::string kRobot = faultnav::test::read_file(faultnav::test::source_path("robot/kuka_omnirob.yaml"));
const std::string kRunToGoal = faultnav::test::read_file(faultnav::test::source_path("planner/rules/run_to_goal.fis"));
const std::string kAvoidance =
    faultnav::test::read_file(faultnav::test::source_path("planner/rules/obstacle_avoidance.fis"));
const std::string kPgmMap =
    "image: grid.pgm\nresolution: 0.25\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
const std::string kPgm = faultnav::test::read_file(faultnav::test::source_path("tests/data/grid.pgm"));

std::string scene(const std::string& body) {
  return "bounds: [0, 0, 10, 10]\n" + body;
}
const std::string kFreeMission = "start: [1.5, 1.5, 0]\ngoal: [8, 8]\n";
const std::string kBox = "obstacles:\n  - {box: {center: [5, 5], size: [1, 1]}}\n";

std::string sdf_world(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\"><world name=\"w\">\n" + body + "\n</world></sdf>\n";
}
std::string sdf_model(const std::string& geometry) {
  return "<model name=\"m\"><static>true</static><link name=\"l\"><collision name=\"c\"><geometry>" + geometry +
         "</geometry></collision></link></model>";
}

std::string replace(std::string text, const std::string& pattern, const std::string& with) {
  return std::regex_replace(text, std::regex(pattern), with);
}

// One valid file each, with one thing broken, so the message must name exactly that.
std::vector<BadInputCase> cases() {
  const std::string run_scene = "run {dir}/scene.yaml --out {dir}/out";
  const std::string run_map = "run {dir}/map.yaml --out {dir}/out";
  const std::string run_robot = "run {src}/maps/paper.yaml --robot {dir}/robot.yaml --out {dir}/out";
  const std::string run_rules = "run {src}/maps/paper.yaml --rules {dir} --out {dir}/out";
  const std::string paper = "run {src}/maps/paper.yaml --out {dir}/out ";
  return {
      // Scene YAML
      {"scene_syntax",
       {{"scene.yaml", "bounds: [0, 0, 10\nstart: [1, 1, 0]\n"}},
       run_scene,
       {"scene.yaml:2", "malformed YAML"}},
      {"scene_empty", {{"scene.yaml", ""}}, run_scene, {"scene.yaml", "mapping"}},
      {"scene_missing_field", {{"scene.yaml", scene("goal: [8, 8]\n")}}, run_scene, {"scene.yaml", "'start'"}},
      {"scene_unknown_field",
       {{"scene.yaml", scene(kFreeMission + "goals: [1, 1]\n")}},
       run_scene,
       {"scene.yaml:4", "'goals'"}},
      {"scene_wrong_type",
       {{"scene.yaml", scene("start: [1.5, 1.5, 0]\ngoal: [8, eight]\n")}},
       run_scene,
       {"scene.yaml:3", "'goal[1]'", "must be a number"}},
      {"scene_nan",
       {{"scene.yaml", scene("start: [1.5, .nan, 0]\ngoal: [8, 8]\n")}},
       run_scene,
       {"scene.yaml:2", "'start[1]'", "finite"}},
      {"scene_inf",
       {{"scene.yaml", scene("start: [1.5, 1.5, 0]\ngoal: [.inf, 8]\n")}},
       run_scene,
       {"scene.yaml:3", "'goal[0]'", "finite"}},
      {"scene_negative_size",
       {{"scene.yaml", scene(kFreeMission + "obstacles:\n  - {box: {center: [5, 5], size: [-1, 1]}}\n")}},
       run_scene,
       {"scene.yaml:5", "'obstacles[0].box.size'", "> 0"}},
      {"scene_huge_value",
       {{"scene.yaml", "bounds: [0, 0, 1e300, 10]\n" + kFreeMission}},
       run_scene,
       {"scene.yaml:1", "'bounds[2]'", "limit"}},
      {"scene_non_scalar_key",
       {{"scene.yaml", scene(kFreeMission + "? [a, b]\n: 1\n")}},
       run_scene,
       {"scene.yaml", "not a plain name"}},
      {"scene_start_in_obstacle",
       {{"scene.yaml", scene("start: [5, 5, 0]\ngoal: [8, 8]\n" + kBox)}},
       run_scene,
       {"scene.yaml", "'start'", "inside an obstacle"}},
      {"scene_goal_in_obstacle",
       {{"scene.yaml", scene("start: [1.5, 1.5, 0]\ngoal: [5, 5]\n" + kBox)}},
       run_scene,
       {"scene.yaml", "'goal'", "inside an obstacle"}},
      {"scene_start_out_of_bounds",
       {{"scene.yaml", scene("start: [-3, 1, 0]\ngoal: [8, 8]\n")}},
       run_scene,
       {"scene.yaml", "'start'", "outside the bounds"}},
      {"scene_goal_out_of_bounds",
       {{"scene.yaml", scene("start: [1.5, 1.5, 0]\ngoal: [18, 8]\n")}},
       run_scene,
       {"scene.yaml", "'goal'", "outside the bounds"}},
      {"scene_fault_wheel_5",
       {{"scene.yaml", scene(kFreeMission + "faults: \"15\"\n")}},
       run_scene,
       {"scene.yaml:4", "'faults'", "wheel 5"}},
      {"scene_fault_list_wheel_5",
       {{"scene.yaml", scene(kFreeMission + "faults: [1, 5]\n")}},
       run_scene,
       {"scene.yaml:4", "'faults[1]'", "wheel 5"}},
      {"scene_fault_schedule_negative_time",
       {{"scene.yaml", scene(kFreeMission + "fault_schedule:\n  - {time_s: -1, wheels: \"2\"}\n")}},
       run_scene,
       {"scene.yaml:5", "'fault_schedule[0].time_s'"}},
      {"scene_fault_schedule_missing_wheels",
       {{"scene.yaml", scene(kFreeMission + "fault_schedule:\n  - {time_s: 1}\n")}},
       run_scene,
       {"scene.yaml", "'fault_schedule[0].wheels' is missing"}},
      {"scene_fault_schedule_entry_not_a_mapping",
       {{"scene.yaml", scene(kFreeMission + "fault_schedule: [3]\n")}},
       run_scene,
       {"scene.yaml:4", "'fault_schedule[0]'", "mapping"}},
      {"scene_mission_not_a_mapping",
       {{"scene.yaml", scene("missions: [go]\n")}},
       run_scene,
       {"scene.yaml:2", "'missions[0]'", "mapping"}},
      {"scene_missing_mesh",
       {{"scene.yaml", scene(kFreeMission + "obstacles:\n  - {mesh: nothere.stl}\n")}},
       run_scene,
       {"scene.yaml", "'obstacles[0].mesh'", "nothere.stl", "not found"}},
      {"scene_missing_robot",
       {{"scene.yaml", scene(kFreeMission + "robot: nothere.yaml\n")}},
       run_scene,
       {"nothere.yaml", "cannot open"}},
      {"scene_missing_file", {}, run_scene, {"scene.yaml", "not found"}},
      // ROS map_server YAML + image
      {"ros_missing_resolution",
       {{"map.yaml", replace(kPgmMap, "resolution: 0.25\n", "")}, {"grid.pgm", kPgm}},
       run_map,
       {"map.yaml", "'resolution' is missing"}},
      {"ros_negative_resolution",
       {{"map.yaml", replace(kPgmMap, "0.25", "-0.25")}, {"grid.pgm", kPgm}},
       run_map,
       {"map.yaml:2", "'resolution'", "> 0"}},
      {"ros_missing_image", {{"map.yaml", kPgmMap}}, run_map, {"map.yaml", "'image'", "grid.pgm", "not found"}},
      {"ros_swapped_thresholds",
       {{"map.yaml", replace(kPgmMap, "free_thresh: 0.196", "free_thresh: 0.9")}, {"grid.pgm", kPgm}},
       run_map,
       {"map.yaml:6", "'free_thresh'"}},
      {"ros_bad_mode",
       {{"map.yaml", kPgmMap + "mode: fancy\n"}, {"grid.pgm", kPgm}},
       run_map,
       {"map.yaml:7", "'mode'"}},
      {"ros_truncated_image",
       {{"map.yaml", kPgmMap}, {"grid.pgm", "P5\n4 4\n255\nab"}},
       run_map,
       {"grid.pgm", "ends early"}},
      {"ros_huge_image",
       {{"map.yaml", kPgmMap}, {"grid.pgm", "P5\n100000 100000\n255\n"}},
       run_map,
       {"grid.pgm", "100000x100000", "cells"}},
      {"ros_garbage_image", {{"map.yaml", kPgmMap}, {"grid.pgm", "this is no image"}}, run_map, {"grid.pgm"}},
      // Mesh files (as the map and inside a scene)
      {"mesh_missing", {}, "run {dir}/walls.stl --start 1,1,0 --goal 2,2 --out {dir}/out", {"walls.stl", "not found"}},
      {"mesh_empty",
       {{"walls.stl", ""}},
       "run {dir}/walls.stl --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"walls.stl"}},
      {"mesh_no_triangles",
       {{"walls.obj", "v 0 0 0\nv 1 0 0\n"}},
       "run {dir}/walls.obj --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"walls.obj"}},
      {"mesh_garbage",
       {{"walls.stl", "solid x\nfacet normal banana\nendsolid\n"}},
       "run {dir}/walls.stl --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"walls.stl"}},
      {"mesh_degenerate",
       {{"walls.obj", "v 0 0 0\nv 1 1 0\nv 2 2 0\nf 1 2 3\n"}},
       "run {dir}/walls.obj --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"walls.obj"}},
      {"mesh_empty_in_scene",
       {{"scene.yaml", scene(kFreeMission + "obstacles:\n  - {mesh: walls.stl}\n")}, {"walls.stl", ""}},
       run_scene,
       {"scene.yaml", "'obstacles[0].mesh'", "walls.stl"}},
      // Robot parameter YAML
      {"robot_missing_file", {}, run_robot, {"robot.yaml", "cannot open"}},
      {"robot_syntax", {{"robot.yaml", "mass_kg: [1, 2\n"}}, run_robot, {"robot.yaml", "malformed YAML"}},
      {"robot_missing_field",
       {{"robot.yaml", replace(kRobot, "\nmass_kg:[^\n]*", "")}},
       run_robot,
       {"robot.yaml", "'mass_kg'", "missing"}},
      {"robot_unknown_field",
       {{"robot.yaml", kRobot + "wheel_radius: 0.1\n"}},
       run_robot,
       {"robot.yaml", "'wheel_radius'"}},
      {"robot_wrong_type",
       {{"robot.yaml", replace(kRobot, "mass_kg: 150.0", "mass_kg: heavy")}},
       run_robot,
       {"robot.yaml:", "'mass_kg'", "number"}},
      {"robot_nan",
       {{"robot.yaml", replace(kRobot, "mass_kg: 150.0", "mass_kg: .nan")}},
       run_robot,
       {"robot.yaml", "'mass_kg'"}},
      {"robot_negative",
       {{"robot.yaml", replace(kRobot, "wheel_radius_m: 0.1", "wheel_radius_m: -0.1")}},
       run_robot,
       {"robot.yaml", "'wheel_radius_m'"}},
      {"robot_huge",
       {{"robot.yaml", replace(kRobot, "yaw_inertia_kgm2: 24.1", "yaw_inertia_kgm2: 1e300")}},
       run_robot,
       {"robot.yaml", "'yaw_inertia_kgm2'", "plausible"}},
      {"robot_wheels_outside_footprint",
       {{"robot.yaml", replace(kRobot, "half_track_m: 0.28", "half_track_m: 5")}},
       run_robot,
       {"robot.yaml", "outside the footprint"}},
      {"robot_top_speed",
       {{"robot.yaml", replace(kRobot, "wheel_friction_Nms: 1.0", "wheel_friction_Nms: 0.001")}},
       run_robot,
       {"robot.yaml", "top speed"}},
      {"robot_too_stiff",
       {{"robot.yaml", replace(replace(replace(kRobot, "mass_kg: 150.0", "mass_kg: 0.1"), "yaw_inertia_kgm2: 24.1",
                                       "yaw_inertia_kgm2: 0.00001"),
                               "wheel_inertia_kgm2: 0.025", "wheel_inertia_kgm2: 0.0000001")}},
       run_robot,
       {"robot.yaml", "too stiff", "yaw_inertia_kgm2"}},
      // .fis rule files
      {"fis_missing_file", {{"run_to_goal.fis", kRunToGoal}}, run_rules, {"obstacle_avoidance.fis", "cannot open"}},
      {"fis_syntax",
       {{"run_to_goal.fis", replace(kRunToGoal, "\\[Input2\\]", "[Input2")}, {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis:"}},
      {"fis_wrong_type",
       {{"run_to_goal.fis", replace(kRunToGoal, "NumRules=36", "NumRules=x")}, {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis:7", "NumRules"}},
      {"fis_missing_field",
       {{"run_to_goal.fis", replace(kRunToGoal, "NumInputs=2\n", "")}, {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis", "NumInputs"}},
      {"fis_nan_parameter",
       {{"run_to_goal.fis", replace(kRunToGoal, "\\[-2.6 -2 -1\\]", "[-2.6 nan -1]")},
        {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis:19"}},
      {"fis_huge_count",
       {{"run_to_goal.fis", replace(kRunToGoal, "NumMFs=9", "NumMFs=1000000000")},
        {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis", "NumMFs"}},
      {"fis_rule_index_out_of_range",
       {{"run_to_goal.fis", replace(kRunToGoal, "\n1 1, 1 \\(1\\) : 1", "\n12 1, 1 (1) : 1")},
        {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis"}},
      {"fis_unknown_method",
       {{"run_to_goal.fis", replace(kRunToGoal, "AndMethod='prod'", "AndMethod='tnorm9'")},
        {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis:8", "AndMethod"}},
      {"fis_wrong_shape",
       {{"run_to_goal.fis", kAvoidance}, {"obstacle_avoidance.fis", kAvoidance}},
       run_rules,
       {"run_to_goal.fis", "input"}},
      // Command-line arguments
      {"cli_unknown_flag", {}, paper + "--fast", {"--fast"}},
      {"cli_missing_map", {}, "run --out {dir}/out", {"MAP"}},
      {"cli_fault_wheel_5", {}, paper + "--faults 15", {"--faults", "wheel 5"}},
      {"cli_fault_at_bad_time", {}, paper + "--fault-at x:1", {"--fault-at"}},
      {"cli_fault_at_negative_time", {}, paper + "--fault-at -2:1", {"--fault-at"}},
      {"cli_negative_period", {}, paper + "--control-period -1", {"control"}},
      {"cli_nan_time", {}, paper + "--max-time nan", {"max_sim_time_s"}},
      {"cli_bad_start", {}, paper + "--start 1,x,0", {"--start"}},
      {"cli_start_in_obstacle", {}, paper + "--start 12,30,0", {"paper.yaml", "'start'"}},
      {"cli_goal_out_of_bounds", {}, paper + "--goal 500,5", {"paper.yaml", "'goal'", "outside the bounds"}},
      {"cli_negative_seed", {}, paper + "--seed -3", {"--seed"}},
      {"cli_unknown_planner", {}, paper + "--planner astar", {"--planner"}},
      {"cli_bench_unknown_planner",
       {},
       "bench {src}/maps/paper.yaml --planners fuzzy,astar --out {dir}/out",
       {"--planners", "astar"}},
      {"cli_bench_uncontrollable_faults",
       {},
       "bench {src}/maps/paper.yaml --faults 123 --out {dir}/out",
       {"--faults", "123", "not controllable"}},
      {"cli_bench_bad_shard", {}, "bench {src}/maps/paper.yaml --shard 3/2 --out {dir}/out", {"--shard"}},
      {"cli_verify_nan_time", {}, "verify {src}/maps/paper.yaml --max-time nan", {"--max-time"}},
      {"cli_bad_bounds", {}, paper + "--bounds 0,0,-5,5", {"--bounds"}},
      {"cli_fdi_threshold_negative", {}, paper + "--fdi-threshold -1", {"--fdi-threshold"}},
      {"cli_fdi_debounce_zero", {}, paper + "--fdi-debounce 0", {"--fdi-debounce"}},
      {"cli_sensor_noise_one_number", {}, paper + "--sensor-noise 0.2", {"--sensor-noise"}},
      {"cli_integration_step_unstable",
       {},
       paper + "--control-period 0.2 --integration-step 0.1",
       {"--integration-step", "stable RK4 step"}},
      {"cli_influence_range_negative", {}, paper + "--influence-range -1", {"influence_range_m"}},
      {"cli_plant_robot_missing", {}, paper + "--plant-robot {dir}/nothere.yaml", {"--plant-robot", "cannot open"}},
      {"cli_plant_robot_other_footprint",
       {},
       paper + "--plant-robot {src}/robot/heavy_agv.yaml",
       {"--plant-robot", "footprint"}},
      {"cli_verify_plant_robot_other_footprint",
       {},
       "verify {src}/maps/paper.yaml --plant-robot {src}/robot/compact_base.yaml",
       {"--plant-robot", "footprint"}},
      {"cli_fdi_sweep_missing_robot", {}, "fdi-sweep --robot {dir}/nothere.yaml --out {dir}/out", {"nothere.yaml"}},
      // Height band and SDF worlds
      {"band_inverted", {}, paper + "--max-obstacle-height 0.01", {"max_obstacle_height_m"}},
      {"scene_band_negative",
       {{"scene.yaml", scene(kFreeMission + "min_obstacle_height_m: -1\n" + kBox)}},
       run_scene,
       {"scene.yaml:4", "min_obstacle_height_m"}},
      {"sdf_malformed",
       {{"world.world", "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\"><world name=\"w\">\n"}},
       "run {dir}/world.world --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"world.world"}},
      {"sdf_missing_include",
       {{"world.world", sdf_world("<include><uri>model://no_such_model</uri></include>")}},
       "run {dir}/world.world --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"world.world", "model://no_such_model"}},
      {"sdf_heightmap",
       {{"world.world", sdf_world(sdf_model("<heightmap><uri>t.png</uri><size>9 9 1</size></heightmap>"))}},
       "run {dir}/world.world --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"world.world", "heightmap", "m::l::c"}},
      {"sdf_tilted_plane",
       {{"world.world", sdf_world(sdf_model("<plane><normal>0 1 1</normal></plane>"))}},
       "run {dir}/world.world --start 1,1,0 --goal 2,2 --out {dir}/out",
       {"world.world", "plane", "tilted"}},
      {"sdf_huge_radius",
       {{"world.world", sdf_world(sdf_model("<cylinder><radius>1e300</radius><length>1</length></cylinder>"))}},
       "check {dir}/world.world",
       {"world.world:3", "<radius>", "beyond the accepted range"}},
      {"sdf_nan_pose",
       {{"world.world", sdf_world("<model name=\"m\"><pose>nan 0 0 0 0 0</pose></model>")}},
       "check {dir}/world.world",
       {"world.world:3", "<pose>", "not a finite number"}},
  };
}

using faultnav::test::CommandResult;
using faultnav::test::run_cli;

class BadInput : public testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, ExitsTwoWithOneClearMessageAndNoOutput) {
  const BadInputCase& c = GetParam();
  const auto dir = std::filesystem::temp_directory_path() / ("faultnav_bad_input_" + c.id);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const auto& file : c.files) {
    std::ofstream(dir / file.name, std::ios::binary) << file.content;
  }
  const std::string args = std::regex_replace(std::regex_replace(c.args, std::regex("\\{dir\\}"), dir.string()),
                                              std::regex("\\{src\\}"), std::string(FAULTNAV_SOURCE_DIR));
  const CommandResult r = run_cli(args);
  RecordProperty("message", r.out);  // --gtest_output=xml collects the messages for docs/bad-input.md
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
  for (const auto& text : c.expected)
    EXPECT_NE(r.out.find(text), std::string::npos) << "missing '" << text << "' in:\n" << r.out;
  EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
  EXPECT_LE(std::count(r.out.begin(), r.out.end(), '\n'), 2) << "one message (plus a usage hint), got:\n" << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out") && !std::filesystem::is_empty(dir / "out")) << "output left behind";
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<BadInputCase>& info) { return info.param.id; });

TEST(BadInputTable, DocsListEveryCase) {
  const std::string table = faultnav::test::read_file(faultnav::test::source_path("docs/bad-input.md"));
  for (const auto& c : cases()) EXPECT_NE(table.find("`" + c.id + "`"), std::string::npos) << c.id;
}

TEST(BadInputTable, UnwritableOutputDirectoryFailsCleanly) {
  const auto file = std::filesystem::temp_directory_path() / "faultnav_bad_input_out_is_a_file";
  std::ofstream(file) << "x";
  const CommandResult r = run_cli("run " + faultnav::test::source_path("maps/paper.yaml") + " --out " + file.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(file.string()), std::string::npos) << r.out;
  std::filesystem::remove(file);
}

}  // namespace
