#include "model_library.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace faultnav::sdf_detail {
namespace fs = std::filesystem;
namespace {

std::string child_text(const tinyxml2::XMLElement& parent, const char* name) {
  const auto* c = parent.FirstChildElement(name);
  return c == nullptr ? std::string() : XmlSource::text(*c);
}

// A number that only feeds a warning: unreadable is the fallback.
double lenient_number(const tinyxml2::XMLElement* parent, const char* name, double fallback) {
  const auto* c = parent != nullptr ? parent->FirstChildElement(name) : nullptr;
  if (c == nullptr || c->GetText() == nullptr) return fallback;
  char* end = nullptr;
  const double v = std::strtod(c->GetText(), &end);
  return end == c->GetText() ? fallback : v;
}

}  // namespace

std::shared_ptr<ModelSpec> ground_plane_model_spec() {
  auto spec = std::make_shared<ModelSpec>();
  spec->name = "ground_plane";
  CollisionSpec plane;
  plane.name = "collision";
  plane.shape.kind = ShapeKind::plane;
  plane.shape.dims = Eigen::Vector3d::UnitZ();
  plane.where = "model://ground_plane (Gazebo's built-in)";
  spec->links.push_back({"link", Eigen::Isometry3d::Identity(), {plane}});
  spec->frames.emplace("link", Eigen::Isometry3d::Identity());
  return spec;
}

bool is_reserved_name(const std::string& name) {
  return name == "world" || (name.size() >= 4 && name.rfind("__", 0) == 0 && name.substr(name.size() - 2) == "__");
}

ModelLibrary::ModelLibrary(SearchPaths paths, const SdfOptions& options, Diagnostics& diagnostics)
    : paths_(std::move(paths)), options_(options), diagnostics_(diagnostics) {}

void ModelLibrary::check_name(const XmlSource& source, const tinyxml2::XMLElement& e, const std::string& name) {
  if (is_reserved_name(name)) {
    diagnostics_.warn("reserved_name", fmt::format("{}: the name '{}' is reserved in SDFormat", source.where(e), name));
  }
}

// SDFormat refuses a link whose mass matrix is not physical; Gazebo Classic loads it, and
// faultnav reads no inertia: a warning.
void ModelLibrary::check_link(const XmlSource& source, const tinyxml2::XMLElement& link, const std::string& name) {
  check_name(source, link, name);
  const auto* inertial = link.FirstChildElement("inertial");
  if (inertial == nullptr) return;
  const double mass = lenient_number(inertial, "mass", 1.0);
  const auto* i = inertial->FirstChildElement("inertia");
  Eigen::Matrix3d inertia;
  inertia << lenient_number(i, "ixx", 1.0), lenient_number(i, "ixy", 0.0), lenient_number(i, "ixz", 0.0),
      lenient_number(i, "ixy", 0.0), lenient_number(i, "iyy", 1.0), lenient_number(i, "iyz", 0.0),
      lenient_number(i, "ixz", 0.0), lenient_number(i, "iyz", 0.0), lenient_number(i, "izz", 1.0);
  bool valid = std::isfinite(mass) && mass > 0.0 && inertia.allFinite();
  if (valid) {
    const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
    const double tol = 1e-9 * std::max(1.0, m.cwiseAbs().maxCoeff());
    valid = m.minCoeff() > tol && m(0) + m(1) >= m(2) - tol;
  }
  if (!valid) {
    diagnostics_.warn("link_inertia", fmt::format("{}: link '{}' has invalid inertia (mass {}); its collisions are read",
                                                  source.where(link), name, mass));
  }
}

std::optional<Shape> ModelLibrary::read_shape(const XmlSource& source, const tinyxml2::XMLElement& geometry,
                                              const std::string& where) {
  const auto* g = geometry.FirstChildElement();
  if (g == nullptr || std::strcmp(g->Name(), "empty") == 0) return std::nullopt;
  const std::string kind = g->Name();
  Shape s;
  const auto positive = [&](const char* name) { return source.child_number(*g, name, 1.0, true); };
  if (kind == "box") {
    s.kind = ShapeKind::box;
    const auto* size = g->FirstChildElement("size");
    const auto v = size != nullptr ? source.numbers(*size, 3) : std::vector<double>{1, 1, 1};
    if (std::any_of(v.begin(), v.end(), [](double x) { return !(x > 0.0); })) {
      source.fail(*size, fmt::format("a box size must be > 0 in x, y and z, got '{}'", XmlSource::text(*size)));
    }
    s.dims = Eigen::Vector3d(v[0], v[1], v[2]);
  } else if (kind == "cylinder" || kind == "capsule") {
    s.kind = kind == "cylinder" ? ShapeKind::cylinder : ShapeKind::capsule;
    s.dims = Eigen::Vector3d(positive("radius"), positive("length"), 0.0);
  } else if (kind == "sphere") {
    s.kind = ShapeKind::sphere;
    s.dims = Eigen::Vector3d::Constant(positive("radius"));
  } else if (kind == "ellipsoid") {
    s.kind = ShapeKind::ellipsoid;
    const auto* radii = g->FirstChildElement("radii");
    const auto v = radii != nullptr ? source.numbers(*radii, 3) : std::vector<double>{1, 1, 1};
    if (std::any_of(v.begin(), v.end(), [](double x) { return !(x > 0.0); })) source.fail(*radii, "radii must be > 0");
    s.dims = Eigen::Vector3d(v[0], v[1], v[2]);
  } else if (kind == "plane") {
    s.kind = ShapeKind::plane;
    const auto* normal = g->FirstChildElement("normal");
    const auto v = normal != nullptr ? source.numbers(*normal, 3) : std::vector<double>{0, 0, 1};
    s.dims = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!(s.dims.norm() > 0.0)) source.fail(*normal, "the plane's normal is zero");
  } else if (kind == "mesh") {
    return read_mesh_shape(source, *g, where);
  } else if (kind == "heightmap") {
    source.fail(*g, fmt::format("{}: <heightmap> terrain is not supported (export it as a mesh)", where));
  } else {
    source.fail(*g, fmt::format("{}: <{}> geometry is not supported{}", where, kind,
                                kind == "polyline" ? " (give it as a mesh)" : ""));
  }
  return s;
}

// A mesh geometry: its file found as Gazebo finds it, or skipped with a warning where asked.
std::optional<Shape> ModelLibrary::read_mesh_shape(const XmlSource& source, const tinyxml2::XMLElement& g,
                                                   const std::string& where) {
  Shape s;
  const auto* uri = g.FirstChildElement("uri");
  if (uri == nullptr) source.fail(g, "has no <uri>");
  const std::string text = XmlSource::text(*uri);
  const Lookup found = is_remote_uri(text) ? Lookup{} : find_file(text, source.path(), paths_);
  if (!found.found) {
    const std::string miss = is_remote_uri(text) ? fmt::format("'{}' cannot be fetched offline", text)
                                                 : found.describe_miss(text);
    if (!options_.skip_missing_models) source.fail(*uri, fmt::format("mesh of {}: {}", where, miss));
    diagnostics_.warn("missing_mesh", fmt::format("{}: mesh of {} skipped: {}", source.where(*uri), where, miss));
    diagnostics_.skipped(text);
    return std::nullopt;
  }
  s.kind = ShapeKind::mesh;
  s.mesh.file = *found.found;
  if (const auto* scale = g.FirstChildElement("scale")) {
    const auto v = source.numbers(*scale, 3);
    if (std::any_of(v.begin(), v.end(), [](double x) { return !(x > 0.0); })) source.fail(*scale, "scale must be > 0");
    s.mesh.scale = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (const auto* submesh = g.FirstChildElement("submesh")) {
    s.mesh.submesh = child_text(*submesh, "name");
    s.mesh.center_submesh = source.child_bool(*submesh, "center", false);
  }
  return s;
}

std::optional<CollisionSpec> ModelLibrary::read_collision(const XmlSource& source,
                                                          const tinyxml2::XMLElement& collision,
                                                          const std::string& prefix) {
  CollisionSpec c;
  c.name = source.name_of(collision);
  c.where = fmt::format("collision '{}::{}'", prefix, c.name);
  const auto* geometry = collision.FirstChildElement("geometry");
  if (geometry == nullptr) source.fail(collision, fmt::format("{} has no <geometry>", c.where));
  auto shape = read_shape(source, *geometry, c.where);
  if (!shape) return std::nullopt;
  c.shape = std::move(*shape);
  c.where = fmt::format("{} {}", source.where(collision), c.where);
  return c;
}

}  // namespace faultnav::sdf_detail
