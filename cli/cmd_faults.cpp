// `faultnav faults` and `faultnav robot`: the fault-set table and the robot summary.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fault_report.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"

namespace faultnav::cli {

nlohmann::json analysis_json(const FaultAnalysis& a) {
  nlohmann::json basis = nlohmann::json::array();
  for (Eigen::Index c = 0; c < a.commandable_twists.cols(); ++c) {
    basis.push_back({a.commandable_twists(0, c), a.commandable_twists(1, c), a.commandable_twists(2, c)});
  }
  return {
      {"failed", a.faults.wheels()},
      {"name", a.faults.to_string()},
      {"state", std::string(to_string(a.state))},
      {"state_description", std::string(describe(a.state))},
      {"controllable", a.controllable},
      {"fully_actuated", a.fully_actuated},
      {"force_rank", a.force_rank},
      {"lie_closure_rank", a.lie_closure_rank},
      {"commandable_twists", basis},
      {"commandable_motions", a.motions_text()},
      {"pure_motions",
       {{"vx", a.can_translate_x},
        {"vy", a.can_translate_y},
        {"diagonal_vx_eq_vy", a.can_translate_diagonal_pos},
        {"diagonal_vx_eq_minus_vy", a.can_translate_diagonal_neg},
        {"rotate_in_place", a.can_rotate_in_place}}},
  };
}

namespace {

std::string pure_motion_list(const FaultAnalysis& a) {
  std::string out;
  const auto add = [&](bool yes, const char* name) {
    if (!yes) return;
    if (!out.empty()) out += ",";
    out += name;
  };
  add(a.can_translate_x, "x");
  add(a.can_translate_y, "y");
  add(a.can_translate_diagonal_pos, "diag+");
  add(a.can_translate_diagonal_neg, "diag-");
  add(a.can_rotate_in_place, "rot");
  return out.empty() ? "-" : out;
}

struct FaultsOptions {
  bool json = false;
  std::string robot_file;
};

int run_faults(const FaultsOptions& options) {
  const MecanumModel model(robot_from_option(options.robot_file));
  if (options.json) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto set : all_fault_sets()) all.push_back(analysis_json(analyze(model, set)));
    std::cout << all.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{:<7} {:<6} {:<22} {:<13} {:<5} {:<5} {:<22} {}\n", "failed", "state", "kind",
                           "controllable", "rank", "lie", "pure motions", "commandable twists (vx, vy, wz)");
  for (const auto set : all_fault_sets()) {
    const auto a = analyze(model, set);
    std::cout << fmt::format("{:<7} {:<6} {:<22} {:<13} {:<5} {:<5} {:<22} {}\n", set.to_string(), to_string(a.state),
                             describe(a.state), a.controllable ? "yes" : "NO", a.force_rank, a.lie_closure_rank,
                             pure_motion_list(a), a.motions_text());
  }
  return kExitOk;
}

struct RobotOptions {
  bool json = false;
  std::string robot_file;
};

int run_robot(const RobotOptions& options) {
  const auto params = robot_from_option(options.robot_file);
  const MecanumModel model(params);
  const double top_speed = params.max_wheel_torque_Nm * params.wheel_radius_m / params.wheel_friction_Nms;
  nlohmann::json j = {
      {"name", params.name},
      {"wheel_radius_m", params.wheel_radius_m},
      {"half_track_m", params.half_track_m},
      {"half_wheelbase_m", params.half_wheelbase_m},
      {"mass_kg", params.mass_kg},
      {"yaw_inertia_kgm2", params.yaw_inertia_kgm2},
      {"wheel_inertia_kgm2", params.wheel_inertia_kgm2},
      {"wheel_friction_Nms", params.wheel_friction_Nms},
      {"max_wheel_torque_Nm", params.max_wheel_torque_Nm},
      {"max_wheel_speed_radps", params.max_wheel_speed_radps},
      {"footprint_m", {params.footprint_length_m, params.footprint_width_m, params.footprint_height_m}},
      {"torque_constant_NmA", params.torque_constant_NmA},
      {"top_speed_mps", top_speed},
      {"max_stable_step_s", model.max_stable_step_s()},
  };
  if (options.json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "robot {}\n  footprint {:.6g} x {:.6g} x {:.6g} m, wheel radius {:.6g} m, a = {:.6g} m, b = {:.6g} m\n"
      "  mass {:.6g} kg, I_z {:.6g} kg m^2, I_w {:.6g} kg m^2, mu_k {:.6g} N m s/rad\n"
      "  tau_max {:.6g} N m per wheel, top speed {:.3g} m/s, RK4 step limit {:.4g} s\n",
      params.name, params.footprint_length_m, params.footprint_width_m, params.footprint_height_m,
      params.wheel_radius_m, params.half_track_m, params.half_wheelbase_m, params.mass_kg, params.yaw_inertia_kgm2,
      params.wheel_inertia_kgm2, params.wheel_friction_Nms, params.max_wheel_torque_Nm, top_speed,
      model.max_stable_step_s());
  return kExitOk;
}

}  // namespace

void add_faults_commands(CLI::App& app, CommandRunner& runner) {
  auto faults_options = std::make_shared<FaultsOptions>();
  auto* faults = app.add_subcommand("faults",
                                    "Table of all 16 wheel-fault sets: paper state, controllability, "
                                    "what the healthy wheels can still command");
  faults->add_flag("--json", faults_options->json, "Print a JSON array of 16 objects");
  faults->add_option("--robot", faults_options->robot_file, "Robot parameter YAML (default: the shipped omniRob)");
  faults->callback([&runner, faults_options] { runner = [faults_options] { return run_faults(*faults_options); }; });

  auto robot_options = std::make_shared<RobotOptions>();
  auto* robot = app.add_subcommand("robot", "Summary of the robot parameters and derived limits");
  robot->add_flag("--json", robot_options->json, "Print JSON");
  robot->add_option("--robot", robot_options->robot_file, "Robot parameter YAML (default: the shipped omniRob)");
  robot->callback([&runner, robot_options] { runner = [robot_options] { return run_robot(*robot_options); }; });
}

}  // namespace faultnav::cli
