// Maps and the collision world: loading every MAP form the CLI takes, vectorised queries.

#include <fmt/format.h>

#include "bindings.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav::python {
namespace {

using PoseArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::tuple pose_tuple(const Pose2& p) {
  return py::make_tuple(p.x_m, p.y_m, p.theta_rad);
}

Pose2 pose_from(const std::vector<double>& v, std::string_view what) {
  if (v.size() != 3) throw Error(fmt::format("{}: a pose is (x, y, theta), got {} numbers", what, v.size()));
  return {v[0], v[1], v[2]};
}

py::dict mission_dict(const Mission& mission) {
  py::list via;
  for (const auto& p : mission.via_m) via.append(py::make_tuple(p.x(), p.y()));
  py::dict d;
  d["name"] = mission.name;
  d["start"] = pose_tuple(mission.start);
  d["goal"] = py::make_tuple(mission.goal.x(), mission.goal.y());
  d["via"] = via;
  return d;
}

// One row per pose, as `faultnav query` computes it; the GIL is released for the loop.
py::dict query(const CollisionWorld& world, const PoseArray& poses) {
  if (poses.ndim() != 2 || poses.shape(1) != 3) {
    throw Error(fmt::format("query: poses must be an (N, 3) array of x, y, theta, got shape ({})",
                            fmt::join(std::vector<py::ssize_t>(poses.shape(), poses.shape() + poses.ndim()), ", ")));
  }
  const py::ssize_t n = poses.shape(0);
  py::array_t<bool> valid(n), in_collision(n), inside_bounds(n);
  py::array_t<double> distance(n), bearing(n);
  py::array_t<double> on_robot({n, py::ssize_t{2}}), on_obstacle({n, py::ssize_t{2}});
  py::array_t<int> obstacle(n);
  {
    auto in = poses.unchecked<2>();
    auto v = valid.mutable_unchecked<1>();
    auto c = in_collision.mutable_unchecked<1>();
    auto b = inside_bounds.mutable_unchecked<1>();
    auto d = distance.mutable_unchecked<1>();
    auto a = bearing.mutable_unchecked<1>();
    auto r = on_robot.mutable_unchecked<2>();
    auto o = on_obstacle.mutable_unchecked<2>();
    auto k = obstacle.mutable_unchecked<1>();
    const py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Pose2 pose{in(i, 0), in(i, 1), in(i, 2)};
      const NearestObstacle nearest = world.nearest(pose);
      v(i) = world.is_valid(pose);
      c(i) = nearest.in_collision;
      b(i) = world.inside_bounds(pose);
      d(i) = nearest.distance_m;
      a(i) = nearest.bearing_rad;
      r(i, 0) = nearest.point_on_robot.x();
      r(i, 1) = nearest.point_on_robot.y();
      o(i, 0) = nearest.point_on_obstacle.x();
      o(i, 1) = nearest.point_on_obstacle.y();
      k(i) = nearest.obstacle_index;
    }
  }
  py::dict out;
  out["valid"] = valid;
  out["in_collision"] = in_collision;
  out["inside_bounds"] = inside_bounds;
  out["distance_m"] = distance;
  out["bearing_rad"] = bearing;
  out["point_on_robot"] = on_robot;
  out["point_on_obstacle"] = on_obstacle;
  out["obstacle_index"] = obstacle;
  return out;
}

py::list obstacle_polygons(const CollisionWorld& w) {
  py::list polygons;
  for (const auto& piece : w.ground_polygons()) {
    py::array_t<double> xy({static_cast<py::ssize_t>(piece.size()), py::ssize_t{2}});
    auto out = xy.mutable_unchecked<2>();
    for (std::size_t i = 0; i < piece.size(); ++i) {
      out(static_cast<py::ssize_t>(i), 0) = piece[i].x();
      out(static_cast<py::ssize_t>(i), 1) = piece[i].y();
    }
    polygons.append(xy);
  }
  return polygons;
}

void bind_motion_check(py::module_& m) {
  py::class_<MotionCheck>(m, "MotionCheck", "Result of World.check_motion")
      .def_readonly("free", &MotionCheck::free)
      .def_readonly("last_free_fraction", &MotionCheck::last_free_fraction)
      .def("__bool__", [](const MotionCheck& c) { return c.free; })
      .def("__repr__", [](const MotionCheck& c) {
        return fmt::format("MotionCheck(free={}, last_free_fraction={})", c.free ? "True" : "False",
                           c.last_free_fraction);
      });
}

void bind_world(py::module_& m) {
  using World = std::shared_ptr<CollisionWorld>;
  bind_motion_check(m);
  py::class_<CollisionWorld, World>(m, "World", "The obstacles read through the robot's height band, with the bounds")
      .def("query", &query, py::arg("poses"),
           "For an (N, 3) array of poses x, y, theta [m, m, rad], as `faultnav query` computes each: a dict "
           "of NumPy arrays valid, in_collision, inside_bounds (N,), distance_m (footprint to the nearest "
           "obstacle or the boundary; 0 in collision), bearing_rad (of that obstacle from the heading, left "
           "positive), point_on_robot, point_on_obstacle (N, 2) and obstacle_index (N,; -1: the boundary; "
           "see obstacle_names). Runs without the GIL. A non-finite pose is invalid and in collision.")
      .def(
          "check_motion",
          [](const CollisionWorld& w, const std::vector<double>& a, const std::vector<double>& b,
             double min_clearance_m) {
            const Pose2 from = pose_from(a, "check_motion: a");
            const Pose2 to = pose_from(b, "check_motion: b");
            const py::gil_scoped_release release;
            return check_motion(w, from, to, min_clearance_m);
          },
          py::arg("a"), py::arg("b"), py::arg("min_clearance_m") = 1e-4,
          "Whether the straight motion from pose a to pose b (x, y, theta; heading along the shorter turn) is "
          "free, checked by conservative advancement so that no wall, however thin, is crossed unseen; "
          "closer than min_clearance_m counts as contact. MotionCheck is truthy when free.")
      .def(
          "is_valid",
          [](const CollisionWorld& w, const std::vector<double>& p) { return w.is_valid(pose_from(p, "is_valid")); },
          py::arg("pose"), "Whether the footprint at pose (x, y, theta) is inside the bounds and touches no obstacle")
      .def_property_readonly("bounds",
                             [](const CollisionWorld& w) {
                               const Bounds2& b = w.bounds();
                               return py::make_tuple(b.x_min_m, b.y_min_m, b.x_max_m, b.y_max_m);
                             })
      .def_property_readonly(
          "footprint_m",
          [](const CollisionWorld& w) { return py::make_tuple(w.footprint().length_m, w.footprint().width_m); })
      .def_property_readonly("band_m",
                             [](const CollisionWorld& w) {
                               return py::make_tuple(w.band().min_obstacle_height_m, w.band().max_obstacle_height_m);
                             })
      .def("obstacle_polygons", &obstacle_polygons,
           "The obstacles' slices through the height band as convex (k, 2) vertex arrays (k = 2: a wall "
           "face seen edge-on), the pieces the queries use: what to draw")
      .def_property_readonly("obstacle_names", [](const CollisionWorld& w) {
        std::vector<std::string> names;
        for (const auto& o : w.obstacles()) names.push_back(o.name);
        return names;
      });
}

Scene load(const std::string& path, const ScenarioOverrides& overrides, const std::string& robot_file) {
  faultnav::Scene loaded = [&] {
    const py::gil_scoped_release release;
    return load_scene(path, overrides, robot_file);
  }();
  return {std::move(loaded.scenario), std::move(loaded.robot),
          std::make_shared<CollisionWorld>(std::move(loaded.world))};
}

using Numbers = std::optional<std::vector<double>>;

std::vector<double> counted(const std::vector<double>& v, std::string_view what, std::size_t lowest,
                            std::size_t highest, std::string_view form) {
  if (v.size() < lowest || v.size() > highest) {
    throw Error(fmt::format("{}: expected {}, got {} numbers", what, form, v.size()));
  }
  return v;
}

// The typed overrides of load_map's keyword arguments (checked by faultnav::validate on load).
ScenarioOverrides make_overrides(const Numbers& start, const Numbers& goal, const Numbers& bounds,
                                 std::optional<double> min_height_m, std::optional<double> max_height_m,
                                 const std::vector<std::string>& model_paths,
                                 const std::vector<std::string>& exclude_models, bool skip_missing_models) {
  ScenarioOverrides o;
  if (start) {
    const auto v = counted(*start, "start", 2, 3, "(x, y) or (x, y, theta)");
    o.start = Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
  }
  if (goal) {
    const auto v = counted(*goal, "goal", 2, 2, "(x, y)");
    o.goal = Eigen::Vector2d(v[0], v[1]);
  }
  if (bounds) {
    const auto v = counted(*bounds, "bounds", 4, 4, "(x_min, y_min, x_max, y_max)");
    o.bounds = Bounds2{v[0], v[1], v[2], v[3]};
  }
  o.min_obstacle_height_m = min_height_m;
  o.max_obstacle_height_m = max_height_m;
  for (const auto& dir : model_paths) o.sdf.model_paths.emplace_back(dir);
  o.sdf.exclude_models = exclude_models;
  o.sdf.skip_missing_models = skip_missing_models;
  return o;
}

void bind_overrides(py::module_& m) {
  py::class_<ScenarioOverrides>(m, "_Overrides", "What load_map's keyword arguments put over a map's own")
      .def(py::init(&make_overrides), py::arg("start"), py::arg("goal"), py::arg("bounds"),
           py::arg("min_obstacle_height"), py::arg("max_obstacle_height"), py::arg("model_paths"),
           py::arg("exclude_models"), py::arg("skip_missing_models"));
}

void bind_scene_class(py::module_& m) {
  py::class_<Scene>(m, "Scene", "A loaded map: its world, robot, missions and bounds")
      .def_property_readonly("world", [](const Scene& s) { return s.world; })
      .def_property_readonly("robot", [](const Scene& s) { return s.robot; })
      .def_property_readonly("name", [](const Scene& s) { return s.scenario.name; })
      .def_property_readonly("source", [](const Scene& s) { return s.scenario.source.string(); })
      .def_property_readonly("missions",
                             [](const Scene& s) {
                               py::list l;
                               for (const auto& mission : s.scenario.missions) l.append(mission_dict(mission));
                               return l;
                             })
      .def_property_readonly("bounds",
                             [](const Scene& s) {
                               const Bounds2& b = s.scenario.bounds;
                               return py::make_tuple(b.x_min_m, b.y_min_m, b.x_max_m, b.y_max_m);
                             })
      .def_property_readonly("goal_tolerance_m", [](const Scene& s) { return s.scenario.goal_tolerance_m; })
      .def_property_readonly("time_limit_s", [](const Scene& s) { return s.scenario.time_limit_s; })
      .def_property_readonly("faults", [](const Scene& s) { return s.scenario.initial_faults.to_string(); })
      .def_property_readonly("fault_schedule",
                             [](const Scene& s) {
                               py::list l;
                               for (const auto& e : s.scenario.fault_schedule)
                                 l.append(py::make_tuple(e.time_s, e.wheels.to_string()));
                               return l;
                             })
      .def_property_readonly("warnings", [](const Scene& s) { return s.scenario.warnings; });
}

}  // namespace

void bind_scene(py::module_& m) {
  bind_world(m);
  bind_scene_class(m);
  bind_overrides(m);
  m.def(
      "load_map",
      [](const std::string& path, const ScenarioOverrides& overrides, const std::string& robot) {
        return load(path, overrides, robot);
      },
      py::arg("path"), py::arg("overrides"), py::arg("robot"),
      "A map as load_scene loads it: the overrides put over its own, its robot (robot, the map's, or the "
      "shipped one), its missions checked against the world");
}

}  // namespace faultnav::python
