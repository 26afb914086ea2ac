// Random robots, as a property test: robots drawn from physically plausible ranges drive the
// paper map scaled to their size under three drawn controllable fault sets with the FDI on, with
// the paper's controller alone and with the hybrid planner. FAULTNAV_TEST_CASES sets the number
// of robots (default 200) and FAULTNAV_TEST_SEED the seed (the robots' and the route search's),
// as in the other property tests.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <ompl/util/RandomNumbers.h>

#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/robot/robot_scale.hpp"
#include "faultnav/scene/scenario.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

double log_uniform(test::Random& rnd, double lo, double hi) {
  return std::exp(rnd.uniform(std::log(lo), std::log(hi)));
}

// Footprint 0.2–2 m, mass 2–500 kg (from the footprint), wheel radius 0.03–0.2 m (at most a third of the width),
// wheels a disc holding 1–10 % of the mass, a top speed of 0.3–3 m/s from τ_max r / μ_k,
// τ_max from an acceleration of 0.5–3 m/s², K from a peak current of 5–40 A.
RobotParameters draw_robot(test::Random& rnd, int index) {
  RobotParameters r;
  r.name = fmt::format("random_{}", index);
  r.footprint_length_m = log_uniform(rnd, 0.2, 2.0);
  r.footprint_width_m = r.footprint_length_m * rnd.uniform(0.5, 1.0);
  r.footprint_height_m = r.footprint_length_m * rnd.uniform(0.2, 0.6);
  // Mass from an areal density of 30–300 kg/m² (the youBot 91, the omniRob 179), within 2–500 kg.
  const double area_m2 = r.footprint_length_m * r.footprint_width_m;
  r.mass_kg = std::clamp(area_m2 * log_uniform(rnd, 30.0, 300.0), 2.0, 500.0);
  r.wheel_radius_m = rnd.uniform(0.03, std::clamp(r.footprint_width_m / 3.0, 0.03, 0.2));
  r.half_track_m = 0.5 * r.footprint_width_m - 0.4 * r.wheel_radius_m;
  r.half_wheelbase_m = 0.5 * r.footprint_length_m - r.wheel_radius_m;
  r.yaw_inertia_kgm2 =
      r.mass_kg * (r.footprint_length_m * r.footprint_length_m + r.footprint_width_m * r.footprint_width_m) / 12.0;
  const double wheel_mass_kg = rnd.uniform(0.01, 0.10) * r.mass_kg / 4.0;
  r.wheel_inertia_kgm2 = 0.5 * wheel_mass_kg * r.wheel_radius_m * r.wheel_radius_m;
  const double top_speed_mps = log_uniform(rnd, 0.3, 3.0);
  const double acceleration_mps2 = rnd.uniform(0.5, 3.0);
  r.max_wheel_torque_Nm = r.mass_kg * acceleration_mps2 * r.wheel_radius_m / 4.0;
  r.wheel_friction_Nms = r.max_wheel_torque_Nm * r.wheel_radius_m / top_speed_mps;
  r.max_wheel_speed_radps = 1.2 * top_speed_mps / r.wheel_radius_m;
  r.torque_constant_NmA = r.max_wheel_torque_Nm / rnd.uniform(5.0, 40.0);
  return r;
}

// maps/paper.yaml with every length times `s` (the walls' meshes scaled in the plane about the
// origin, where their coordinates are given); the walls keep their height.
Scenario scaled_paper_map(double s, const std::filesystem::path& directory) {
  const std::string meshes = test::source_path("meshes");
  std::string yaml = fmt::format(
      "name: paper_x{0:.3f}\nbounds: [0, 0, {1}, {1}]\nstart: [{2}, {2}, 0.7853981633974483]\n"
      "goal: [{3}, {3}]\ngoal_tolerance_m: {4}\nobstacles:\n",
      s, 45 * s, 10 * s, 35 * s, 0.5 * s);
  for (int wall = 1; wall <= 4; ++wall) {
    yaml +=
        fmt::format("  - {{name: wall_{0}, mesh: {1}/paper_wall_{0}.stl, scale: [{2}, {2}, 1]}}\n", wall, meshes, s);
  }
  const auto path = directory / fmt::format("paper_x{:.6f}.yaml", s);
  std::ofstream(path) << yaml;
  return load_scenario(path);
}

constexpr std::array<const char*, 10> kFaultSets{"1", "2", "3", "4", "12", "34", "23", "14", "13", "24"};

struct Draw {
  RobotParameters robot;
  std::array<FaultSet, 3> faults;
};

struct Outcomes {
  int runs = 0;
  int reached = 0;
  std::vector<std::string> unsafe;       // a collision, a false alarm or a missed fault
  std::vector<std::string> not_reached;  // stuck or timed out, safely
};

std::string describe(const RobotParameters& r, FaultSet faults) {
  return fmt::format("{} (L {:.2f} m, m {:.1f} kg, r {:.3f} m, tau {:.2f} N m, mu {:.4f}, I_w {:.2e}), faults {}",
                     r.name, r.footprint_length_m, r.mass_kg, r.wheel_radius_m, r.max_wheel_torque_Nm,
                     r.wheel_friction_Nms, r.wheel_inertia_kgm2, faults.to_string());
}

// The robot as a robot file beside the scaled maps, so that a miss can be rerun with the CLI.
std::filesystem::path write_robot_file(const RobotParameters& r, const std::filesystem::path& directory) {
  const auto path = directory / (r.name + ".yaml");
  std::ofstream(path) << fmt::format(
      "name: {}\nfootprint_length_m: {:.17g}\nfootprint_width_m: {:.17g}\nfootprint_height_m: {:.17g}\n"
      "wheel_radius_m: {:.17g}\nhalf_track_m: {:.17g}\nhalf_wheelbase_m: {:.17g}\nmass_kg: {:.17g}\n"
      "yaw_inertia_kgm2: {:.17g}\nwheel_inertia_kgm2: {:.17g}\nwheel_friction_Nms: {:.17g}\n"
      "max_wheel_torque_Nm: {:.17g}\nmax_wheel_speed_radps: {:.17g}\ntorque_constant_NmA: {:.17g}\n",
      r.name, r.footprint_length_m, r.footprint_width_m, r.footprint_height_m, r.wheel_radius_m, r.half_track_m,
      r.half_wheelbase_m, r.mass_kg, r.yaw_inertia_kgm2, r.wheel_inertia_kgm2, r.wheel_friction_Nms,
      r.max_wheel_torque_Nm, r.max_wheel_speed_radps, r.torque_constant_NmA);
  return path;
}

enum class Planner { fuzzy, hybrid };

void drive(const Draw& draw, Planner planner, const FuzzyRuleBases& rules, const std::filesystem::path& directory,
           Outcomes& out) {
  const RobotParameters& robot = draw.robot;
  const MecanumModel model(robot);
  const Scenario scenario = scaled_paper_map(robot_scale(robot).length, directory);
  const CollisionWorld world = make_collision_world(scenario, robot);
  RunOptions options = run_options_for(scenario, default_run_options(robot));
  options.record_trajectory = false;
  for (const FaultSet faults : draw.faults) {
    const Mission& mission = scenario.missions[0];
    const RunResult r =
        planner == Planner::hybrid
            ? run_hybrid(model, world, rules, mission, faults, {}, options, hybrid_options_for(robot)).run
            : run_closed_loop(model, world, rules, mission, faults, {}, options);
    bool safe = r.collisions == 0 && r.boundary_violations == 0 && r.fdi.false_alarms == 0;
    for (const auto& d : r.fdi.detections) safe = safe && d.detection_time_s.has_value();
    ++out.runs;
    out.reached += r.outcome == Outcome::reached ? 1 : 0;
    const std::string what = describe(robot, faults) + ": " + r.message;
    if (!safe)
      out.unsafe.push_back(fmt::format("{}; collisions {}, false alarms {}", what, r.collisions, r.fdi.false_alarms));
    if (r.outcome != Outcome::reached) {
      out.not_reached.push_back(fmt::format("{} (faultnav run {} --robot {} --faults {}{})", what,
                                            scenario.source.string(), write_robot_file(robot, directory).string(),
                                            faults.to_string(), planner == Planner::hybrid ? " --planner hybrid" : ""));
    }
  }
}

std::vector<Draw> draw_robots() {
  test::Random rnd(test::seed());
  const int robots = test::case_count(200);
  std::vector<Draw> draws;
  for (int k = 0; k < robots; ++k) {
    Draw d{draw_robot(rnd, k), {}};
    validate(d.robot, d.robot.name);
    for (auto& f : d.faults) f = FaultSet::parse(kFaultSets[static_cast<std::size_t>(rnd.integer(0, 9))]);
    draws.push_back(d);
  }
  return draws;
}

// Every robot's three runs with `planner`, on two worker threads (each with its own robots'
// worlds and results); the unsafe runs are test failures, the others not reached are printed.
Outcomes drive_all(const std::vector<Draw>& draws, Planner planner) {
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  const auto directory = std::filesystem::temp_directory_path() / "faultnav_random_robots";
  std::filesystem::create_directories(directory);
  std::array<Outcomes, 2> outcomes;
  std::vector<std::thread> workers;
  for (std::size_t w = 0; w < outcomes.size(); ++w) {
    workers.emplace_back([&, w] {
      for (std::size_t k = w; k < draws.size(); k += outcomes.size())
        drive(draws[k], planner, rules, directory, outcomes[w]);
    });
  }
  for (auto& t : workers) t.join();
  Outcomes all;
  for (const auto& o : outcomes) {
    all.runs += o.runs;
    all.reached += o.reached;
    all.unsafe.insert(all.unsafe.end(), o.unsafe.begin(), o.unsafe.end());
    all.not_reached.insert(all.not_reached.end(), o.not_reached.begin(), o.not_reached.end());
  }
  for (const auto& u : all.unsafe) ADD_FAILURE() << u;
  for (const auto& n : all.not_reached) std::printf("not reached: %s\n", n.c_str());
  std::printf("%zu robots, %d runs: %d reached, %zu unsafe\n", draws.size(), all.runs, all.reached, all.unsafe.size());
  EXPECT_EQ(all.runs, static_cast<int>(3 * draws.size()));
  return all;
}

// The paper's controller alone: every run safe (no collision, no boundary violation, every
// failed wheel detected, no false alarm). It reaches 571 of 600 at the default seed (the misses
// stop with no progress, 25 of them with wheels 2 and 4 failed); the test holds it at 93 %.
TEST(RandomRobots, EachDrivesTheScaledPaperMapSafelyUnderThreeFaultSets) {
  const Outcomes all = drive_all(draw_robots(), Planner::fuzzy);
  EXPECT_GE(all.reached, 0.93 * all.runs);
}

// The hybrid planner (routes for the reported faults, tracked under the same guard): every run
// safe. It reaches 600 of 600 at the default seed and at seed 1, 599 at seeds 2 and 3 (each miss
// a robot with wheels 2 and 3 failed, still driving at the 600 s limit); the test
// holds it at 99 %.
TEST(RandomRobots, TheHybridPlannerReachesTheGoalsSafely) {
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(test::seed()));  // the route search's draws
  const Outcomes all = drive_all(draw_robots(), Planner::hybrid);
  EXPECT_GE(all.reached, 0.99 * all.runs);
}

// Two slippery robots the draws above made (their wheel friction slows the yaw rate at a fifth
// of the twist loop's K, the omniRob's at 1.6 K): each must steer along its route, not swing off
// it and coast into a wall. With the yaw's loop gain K alone (least_yaw_damping_factor 0) the
// safety layer stopped both by a wall, and again at the start of the route planned from there.
TEST(RandomRobots, SlipperyRobotsSteerAlongTheirRoutes) {
  ompl::RNG::setSeed(20261214);  // the CLI's route-search seed, with which both were stopped
  const FuzzyRuleBases rules = FuzzyRuleBases::load_shipped();
  const auto directory = std::filesystem::temp_directory_path() / "faultnav_random_robots";
  std::filesystem::create_directories(directory);
  for (const auto& [name, faults] : {std::pair{"slippery_robot_1588", "14"}, std::pair{"slippery_robot_1670", "12"}}) {
    const RobotParameters robot = load_robot_parameters(test::source_path(fmt::format("tests/data/{}.yaml", name)));
    const MecanumModel model(robot);
    const Scenario scenario = scaled_paper_map(robot_scale(robot).length, directory);
    const CollisionWorld world = make_collision_world(scenario, robot);
    RunOptions options = run_options_for(scenario, default_run_options(robot));
    options.record_trajectory = false;
    const RunResult r = run_hybrid(model, world, rules, scenario.missions[0], FaultSet::parse(faults), {}, options,
                                   hybrid_options_for(robot))
                            .run;
    EXPECT_EQ(r.outcome, Outcome::reached) << robot.name << ", faults " << faults << ": " << r.message;
    EXPECT_EQ(r.collisions, 0) << robot.name;
  }
}

}  // namespace
}  // namespace faultnav
