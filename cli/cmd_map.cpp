// `faultnav check` and `faultnav query`: map validation and single-pose geometry queries.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "cli_common.hpp"
#include "commands.hpp"

namespace faultnav::cli {
namespace {

nlohmann::json bounds_json(const Bounds2& b) {
  return {b.x_min_m, b.y_min_m, b.x_max_m, b.y_max_m};
}

struct CheckOptions {
  MapOptions map;
  bool json = false;
  bool verbose = false;
};

nlohmann::json counts_json(const BandCounts& c) {
  return {{"kept", c.kept}, {"dropped_ground", c.dropped_ground}, {"dropped_overhead", c.dropped_overhead}};
}

// What the height band kept of each source file (meshes by file, boxes together), in order.
nlohmann::json sources_json(const Scenario& s, const CollisionWorld& world) {
  std::vector<std::pair<std::string, BandCounts>> sources;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto* mesh = std::get_if<TriangleMesh>(&s.obstacles[i].shape);
    const std::string source = mesh != nullptr ? mesh->source : "(boxes)";
    auto it = std::find_if(sources.begin(), sources.end(), [&](const auto& e) { return e.first == source; });
    if (it == sources.end()) it = sources.insert(sources.end(), {source, BandCounts{}});
    it->second += world.band_counts()[i];
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [source, counts] : sources) {
    nlohmann::json entry = counts_json(counts);
    entry["source"] = source;
    out.push_back(entry);
  }
  return out;
}

// What reading SDF worlds met: warnings by kind (the first of each verbatim), skipped files and
// the <state> poses applied.
nlohmann::json sdf_report_json(const SdfReport& r) {
  nlohmann::json counts = nlohmann::json::object();
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& w : r.warnings) {
    counts[w.kind] = counts.value(w.kind, 0) + 1;
    warnings.push_back({{"kind", w.kind}, {"message", w.message}});
  }
  return {{"warning_counts", counts},
          {"warnings", warnings},
          {"skipped", r.skipped},
          {"state_model_poses", r.state_model_poses},
          {"state_link_poses", r.state_link_poses},
          {"model_files_read", r.model_files_read},
          {"mesh_files_read", r.mesh_files_read},
          {"dropped_planes", r.dropped_planes}};
}

void print_sdf_report(const nlohmann::json& r) {
  if (r["model_files_read"].get<std::size_t>() + r["mesh_files_read"].get<std::size_t>() > 0) {
    std::cout << fmt::format("  sdf         {} model files and {} mesh files read (each once), {} ground planes dropped\n",
                             r["model_files_read"].get<std::size_t>(), r["mesh_files_read"].get<std::size_t>(),
                             r["dropped_planes"].get<std::size_t>());
  }
  const auto model_poses = r["state_model_poses"].get<std::size_t>();
  const auto link_poses = r["state_link_poses"].get<std::size_t>();
  if (model_poses + link_poses > 0) {
    std::cout << fmt::format("  state       the world's <state> placed {} models and {} links (as Gazebo Classic loads it)\n",
                             model_poses, link_poses);
  }
  for (const auto& [kind, count] : r["warning_counts"].items()) {
    std::cout << fmt::format("  warnings    {} x {}\n", count.get<std::size_t>(), kind);
    std::size_t shown = 0;
    for (const auto& w : r["warnings"]) {
      if (w["kind"] != kind || shown++ == 3) continue;
      std::cout << fmt::format("    {}\n", w["message"].get<std::string>());
    }
  }
  for (const auto& uri : r["skipped"]) std::cout << fmt::format("  skipped     {}\n", uri.get<std::string>());
}

int run_check(const CheckOptions& options) {
  MapOptions map = options.map;
  map.print_warnings = false;  // check reports them itself, by kind
  const LoadedMap loaded = load_map(map);
  const Scenario& s = loaded.scenario;
  const CollisionWorld& world = loaded.world;
  nlohmann::json j;
  j["map"] = s.source.string();
  j["name"] = s.name;
  j["valid"] = true;
  j["bounds"] = bounds_json(s.bounds);
  j["triangles"] = world.triangle_count();
  j["robot"] = loaded.robot.name;
  j["footprint_m"] = {loaded.robot.footprint_length_m, loaded.robot.footprint_width_m};
  j["faults"] = s.initial_faults.to_string();
  j["band_m"] = {world.band().min_obstacle_height_m, world.band().max_obstacle_height_m};
  nlohmann::json obstacles = nlohmann::json::array();
  BandCounts total;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const auto* mesh = std::get_if<TriangleMesh>(&o.shape);
    nlohmann::json entry = counts_json(world.band_counts()[i]);
    entry.update({{"name", o.name},
                  {"kind", mesh != nullptr ? "mesh" : "box"},
                  {"triangles", mesh != nullptr ? mesh->triangles.size() : 0},
                  {"source", mesh != nullptr ? mesh->source : ""},
                  {"extent", bounds_json(planar_extent(o))}});
    obstacles.push_back(entry);
    total += world.band_counts()[i];
  }
  j["obstacles"] = obstacles;
  j["sources"] = sources_json(s, world);
  j.update(counts_json(total));
  nlohmann::json missions = nlohmann::json::array();
  for (const auto& m : s.missions) {
    missions.push_back({{"name", m.name},
                        {"start", {m.start.x_m, m.start.y_m, m.start.theta_rad}},
                        {"goal", {m.goal.x(), m.goal.y()}},
                        {"start_clearance_m", world.clearance(m.start)},
                        {"goal_clearance_m", world.best_clearance_at(m.goal)}});
  }
  j["missions"] = missions;
  nlohmann::json schedule = nlohmann::json::array();
  for (const auto& e : s.fault_schedule) schedule.push_back({{"time_s", e.time_s}, {"wheels", e.wheels.wheels()}});
  j["fault_schedule"] = schedule;
  j["sdf"] = sdf_report_json(s.sdf_report);
  if (options.json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("map {} ({})\n", s.source.string(), s.name);
  std::cout << fmt::format("  bounds      [{:.6g}, {:.6g}] .. [{:.6g}, {:.6g}] m\n", s.bounds.x_min_m, s.bounds.y_min_m,
                           s.bounds.x_max_m, s.bounds.y_max_m);
  std::cout << fmt::format("  robot       {}, footprint {:.6g} x {:.6g} m\n", loaded.robot.name,
                           loaded.robot.footprint_length_m, loaded.robot.footprint_width_m);
  std::cout << fmt::format("  band        {:g} .. {:g} m (kept: reaches into it)\n", world.band().min_obstacle_height_m,
                           world.band().max_obstacle_height_m);
  for (const auto& src : j["sources"]) {
    std::cout << fmt::format("  source      {}: {} kept, {} dropped as ground, {} dropped as overhead\n",
                             src["source"].get<std::string>(), src["kept"].get<std::size_t>(),
                             src["dropped_ground"].get<std::size_t>(), src["dropped_overhead"].get<std::size_t>());
  }
  print_sdf_report(j["sdf"]);
  std::cout << fmt::format("  obstacles   {} ({} mesh triangles)\n", s.obstacles.size(), world.triangle_count());
  const std::size_t shown = options.verbose ? s.obstacles.size() : std::min<std::size_t>(s.obstacles.size(), 20);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& o = obstacles[i];
    std::cout << fmt::format("    {:<16} {:<4} {:>6} triangles  x [{:.3f}, {:.3f}]  y [{:.3f}, {:.3f}]\n",
                             o["name"].get<std::string>(), o["kind"].get<std::string>(),
                             o["triangles"].get<std::size_t>(), o["extent"][0].get<double>(),
                             o["extent"][2].get<double>(), o["extent"][1].get<double>(), o["extent"][3].get<double>());
  }
  if (shown < s.obstacles.size()) {
    std::cout << fmt::format("    ... and {} more (--verbose lists them all)\n", s.obstacles.size() - shown);
  }
  for (const auto& m : missions) {
    std::cout << fmt::format(
        "  mission {:<8} start ({:.6g}, {:.6g}, {:.4g} rad) clearance {:.3f} m; goal ({:.6g}, {:.6g}) clearance {:.3f} "
        "m\n",
        m["name"].get<std::string>(), m["start"][0].get<double>(), m["start"][1].get<double>(),
        m["start"][2].get<double>(), m["start_clearance_m"].get<double>(), m["goal"][0].get<double>(),
        m["goal"][1].get<double>(), m["goal_clearance_m"].get<double>());
  }
  if (s.missions.empty()) std::cout << "  missions    none (give --start and --goal)\n";
  std::cout << fmt::format("  faults      {}{}\n", s.initial_faults.to_string(),
                           s.fault_schedule.empty() ? "" : fmt::format(", {} scheduled", s.fault_schedule.size()));
  std::cout << "ok\n";
  return kExitOk;
}

struct QueryOptions {
  MapOptions map;
  std::string pose;
  bool json = false;
};

int run_query(const QueryOptions& options) {
  const LoadedMap loaded = load_map(options.map);
  const auto v = parse_numbers(options.pose, "--pose", 3, 3);
  const Pose2 pose{v[0], v[1], v[2]};
  const CollisionWorld& world = loaded.world;
  const NearestObstacle nearest = world.nearest(pose);
  const std::string obstacle =
      nearest.is_boundary() ? "boundary"
                            : loaded.scenario.obstacles.at(static_cast<std::size_t>(nearest.obstacle_index)).name;
  const bool valid = world.is_valid(pose);
  nlohmann::json j = {
      {"pose", {pose.x_m, pose.y_m, pose.theta_rad}},
      {"valid", valid},
      {"inside_bounds", world.inside_bounds(pose)},
      {"in_collision", nearest.in_collision},
      {"distance_m", nearest.distance_m},
      {"bearing_rad", nearest.bearing_rad},
      {"bearing_deg", nearest.bearing_rad * 180.0 / std::numbers::pi},
      {"nearest_obstacle", obstacle},
      {"nearest_point_robot", {nearest.point_on_robot.x(), nearest.point_on_robot.y()}},
      {"nearest_point_obstacle", {nearest.point_on_obstacle.x(), nearest.point_on_obstacle.y()}},
      {"footprint_m", {world.footprint().length_m, world.footprint().width_m}},
  };
  if (options.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "pose ({:.6g}, {:.6g}, {:.6g} rad): {}\n  nearest {}: distance {:.6f} m, bearing {:.4f} rad ({:.2f} deg, + = "
        "left)\n"
        "  nearest points: robot ({:.4f}, {:.4f}), obstacle ({:.4f}, {:.4f})\n",
        pose.x_m, pose.y_m, pose.theta_rad, valid ? "valid" : "INVALID", obstacle, nearest.distance_m,
        nearest.bearing_rad, nearest.bearing_rad * 180.0 / std::numbers::pi, nearest.point_on_robot.x(),
        nearest.point_on_robot.y(), nearest.point_on_obstacle.x(), nearest.point_on_obstacle.y());
  }
  return kExitOk;
}

}  // namespace

void add_map_commands(CLI::App& app, CommandRunner& runner) {
  auto check_options = std::make_shared<CheckOptions>();
  auto* check =
      app.add_subcommand("check", "Load and validate a map: obstacles, triangles, bounds, start/goal clearance");
  check_options->map.add_to(*check);
  check->add_flag("--json", check_options->json, "Print JSON");
  check->add_flag("--verbose", check_options->verbose, "List every obstacle (default: the first 20)");
  check->callback([&runner, check_options] { runner = [check_options] { return run_check(*check_options); }; });

  auto query_options = std::make_shared<QueryOptions>();
  auto* query = app.add_subcommand("query", "Validity, nearest-obstacle distance, bearing and points for one pose");
  query_options->map.add_to(*query);
  query->add_option("--pose", query_options->pose, "Pose x,y,theta [m, m, rad]")->required();
  query->add_flag("--json", query_options->json, "Print JSON");
  query->callback([&runner, query_options] { runner = [query_options] { return run_query(*query_options); }; });
}

}  // namespace faultnav::cli
