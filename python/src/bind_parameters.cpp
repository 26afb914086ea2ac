// The parameter structs as Python classes whose attributes, keyword arguments and checks come
// from their tables: one attribute per table entry, refused outside its range as validate()
// refuses it.

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "bindings.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/ompl/hybrid_planner.hpp"
#include "faultnav/planner/closed_loop.hpp"

namespace faultnav::python {
namespace {

// The attribute of a table entry: its path below the struct ("safety.margin_m" of
// SafetyParameters is margin_m, "tree.samples" of RouteParameters is tree_samples).
std::string attribute_name(std::string_view path, std::string_view prefix) {
  if (!prefix.empty() && path.substr(0, prefix.size()) == prefix) path.remove_prefix(prefix.size());
  std::string name(path);
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

py::object value_object(UnitKind kind, double value) {
  if (kind == UnitKind::flag) return py::bool_(value != 0.0);
  if (kind == UnitKind::count || kind == UnitKind::periods) return py::int_(static_cast<long long>(value));
  return py::float_(value);
}

template <typename Struct>
struct StructTable {
  std::string class_name;
  std::string prefix;
  span<const Parameter<Struct>> table;

  // The entry behind `attribute`, or null.
  [[nodiscard]] const Parameter<Struct>* find(const std::string& attribute) const {
    for (const Parameter<Struct>& e : table) {
      if (attribute_name(e.name, prefix) == attribute) return &e;
    }
    return nullptr;
  }
  void set(Struct& s, const Parameter<Struct>& e, const py::handle& value) const {
    const std::string field = fmt::format("{}.{}", class_name, attribute_name(e.name, prefix));
    double v = 0.0;
    try {
      v = value.cast<double>();
    } catch (const py::cast_error&) {
      throw Error(fmt::format("{}: expected a number, got {}", field, py::cast<std::string>(py::repr(value))));
    }
    check_parameter(e.kind, e.range, v, class_name, attribute_name(e.name, prefix));
    e.set(s, v);
  }
  [[nodiscard]] py::dict to_dict(const Struct& s) const {
    py::dict d;
    for (const Parameter<Struct>& e : table)
      d[py::str(attribute_name(e.name, prefix))] = value_object(e.kind, e.get(s));
    return d;
  }
  [[nodiscard]] py::list describe() const {
    py::list rows;
    for (const Parameter<Struct>& e : table) {
      py::dict row;
      row["name"] = attribute_name(e.name, prefix);
      row["ompl_name"] = std::string(e.ompl_name);
      row["kind"] = std::string(to_string(e.kind));
      row["range"] = e.range.to_string();
      row["scales_with_robot"] = e.scales_with_robot;
      row["doc"] = std::string(e.doc);
      rows.append(row);
    }
    return rows;
  }
};

template <typename Struct>
py::class_<Struct> bind_table_struct(py::module_& m, const StructTable<Struct>& t, const char* doc) {
  py::class_<Struct> c(m, t.class_name.c_str(), doc);
  c.def(py::init([t](const py::kwargs& kwargs) -> Struct {
          Struct s;
          for (const auto& [key, value] : kwargs) {
            const auto name = py::cast<std::string>(key);
            const Parameter<Struct>* e = t.find(name);
            if (e == nullptr) throw py::type_error(fmt::format("{}: no parameter '{}'", t.class_name, name));
            t.set(s, *e, value);
          }
          return s;
        }),
        "The defaults (tuned on the omniRob), with the keyword arguments set; parameters() lists them")
      .def(
          "to_dict", [t](const Struct& s) -> py::dict { return t.to_dict(s); }, "Every table value, by attribute name")
      .def_static(
          "parameters", [t]() -> py::list { return t.describe(); },
          "Each attribute's name, OMPL name, unit kind, range, scaling and meaning (docs/parameters.md)")
      .def(
          "validate", [t](const Struct& s) -> void { validate(s, t.class_name); },
          "Raises faultnav.Error naming the field when one is out of range or two disagree")
      .def("copy", [](const Struct& s) -> Struct { return s; })
      .def("__copy__", [](const Struct& s) -> Struct { return s; })
      .def(
          "__deepcopy__", [](const Struct& s, const py::dict&) -> Struct { return s; }, py::arg("memo"))
      .def("__eq__", [t](const Struct& a, const Struct& b) -> bool { return t.to_dict(a).equal(t.to_dict(b)); })
      .def("__repr__", [t](const Struct& s) -> std::string {
        return fmt::format("{}({})", t.class_name, py::cast<std::string>(py::repr(t.to_dict(s))));
      });
  for (const Parameter<Struct>& e : t.table) {
    const std::string name = attribute_name(e.name, t.prefix);
    const std::string help = fmt::format("{} [{}, {}]", e.doc, to_string(e.kind), e.range.to_string());
    c.def_property(
        name.c_str(), [e](const Struct& s) -> py::object { return value_object(e.kind, e.get(s)); },
        [t, e](Struct& s, const py::object& v) -> void { t.set(s, e, v); }, help.c_str());
  }
  return c;
}

void bind_run_options(py::module_& m) {
  bind_table_struct<FdiParameters>(m, {"FdiParameters", "fdi.", fdi_parameter_table()},
                                   "The FDI's sensor noise, residual threshold r* and debounce");
  bind_table_struct<ControllerParameters>(m, {"ControllerParameters", "", controller_parameter_table()},
                                          "The fuzzy controller's tuning: d_o, alpha, speed caps, look-ahead, ...");
  bind_table_struct<SafetyParameters>(m, {"SafetyParameters", "safety.", safety_parameter_table()},
                                      "The safety layer: the margin a coast to rest keeps, and its prediction");
  bind_table_struct<RunOptions>(m, {"RunOptions", "", run_parameter_table()},
                                "A closed-loop run's settings; RunOptions.for_scene(scene) gives the robot's")
      .def_readwrite("controller", &RunOptions::controller)
      .def_readwrite("fdi", &RunOptions::fdi)
      .def_readwrite("safety", &RunOptions::safety)
      .def_readwrite("seed", &RunOptions::seed, "sensor-noise seed")
      .def_static(
          "for_scene",
          [](const Scene& scene) { return run_options_for(scene.scenario, default_run_options(scene.robot)); },
          py::arg("scene"),
          "The scene's robot's defaults (default_run_options), with its goal tolerance and time limit");
  m.def("default_run_options", &default_run_options, py::arg("robot"),
        "RunOptions() scaled to the robot: the controller's distances and times, the FDI sized to its motors");
  m.def(
      "run_options_for",
      [](const Scene& scene, const RunOptions& options) { return run_options_for(scene.scenario, options); },
      py::arg("scene"), py::arg("options"), "options with the scene's goal tolerance and time limit");
}

void bind_hybrid_options(py::module_& m) {
  bind_table_struct<RouteTracking>(m, {"RouteTracking", "tracking.", route_tracking_table()},
                                   "How the hybrid planner follows its route: look-ahead, tolerances, braking");
  bind_table_struct<RouteParameters>(m, {"RouteParameters", "", route_parameter_table()},
                                     "The route search: margins, guide, passages, pivot tree, shuffle lattice");
  bind_table_struct<HybridOptions>(m, {"HybridOptions", "", hybrid_parameter_table()},
                                   "The hybrid planner's settings; hybrid_options_for(robot) gives the robot's")
      .def_readwrite("route", &HybridOptions::route)
      .def_readwrite("tracking", &HybridOptions::tracking)
      .def_readwrite("track_route", &HybridOptions::track_route,
                     "True: track the route; False: hand its via points to the fuzzy controller")
      .def_static(
          "for_scene", [](const Scene& scene) { return hybrid_options_for(scene.robot); }, py::arg("scene"),
          "The scene's robot's defaults (hybrid_options_for)");
  m.def("hybrid_options_for", &hybrid_options_for, py::arg("robot"), "HybridOptions() scaled to the robot");
}

}  // namespace

void bind_parameters(py::module_& m) {
  bind_run_options(m);
  bind_hybrid_options(m);
}

}  // namespace faultnav::python
