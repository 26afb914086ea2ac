#include "faultnav/scene/sdf_world.hpp"

#include <fmt/format.h>
#include <sdf/Box.hh>
#include <sdf/Capsule.hh>
#include <sdf/Collision.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Element.hh>
#include <sdf/Ellipsoid.hh>
#include <sdf/Geometry.hh>
#include <sdf/Link.hh>
#include <sdf/Mesh.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Plane.hh>
#include <sdf/Root.hh>
#include <sdf/Sphere.hh>
#include <sdf/World.hh>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "faultnav/robot/error.hpp"
#include "faultnav/scene/mesh_loader.hpp"

namespace faultnav {
namespace {

// Sides of the polyhedra that stand in for curved primitives; their faces are pushed out so
// that the polyhedron contains the shape.
constexpr int kAround = 64;
constexpr int kRings = 16;

Eigen::Isometry3d to_eigen(const ignition::math::Pose3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  t.linear() = Eigen::Quaterniond(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z()).toRotationMatrix();
  return t;
}

std::vector<std::string> split_paths(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) return out;
  std::stringstream in(value);
  for (std::string item; std::getline(in, item, ':');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// Every directory a model:// URI may be under: --model-path first, then the environment.
std::vector<std::filesystem::path> model_search_path(const SdfOptions& options) {
  std::vector<std::filesystem::path> dirs = options.model_paths;
  for (const char* var : {"SDF_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH"}) {
    for (const auto& d : split_paths(std::getenv(var))) dirs.emplace_back(d);
  }
  return dirs;
}

// A mesh URI as a file: model://name/rest under a model directory, file:// or a plain path
// relative to the SDF file that names it.
std::filesystem::path resolve_mesh_uri(const std::string& uri, const std::filesystem::path& sdf_file,
                                       const std::vector<std::filesystem::path>& dirs) {
  const std::string model_scheme = "model://";
  if (uri.rfind(model_scheme, 0) == 0) {
    const std::string rest = uri.substr(model_scheme.size());
    for (const auto& dir : dirs) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(dir / rest, ec)) return dir / rest;
    }
    throw Error(fmt::format("{}: mesh '{}' not found in any model path (--model-path, SDF_PATH, GZ_SIM_RESOURCE_PATH)",
                            sdf_file.string(), uri));
  }
  std::string path = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
  if (uri.find("://") != std::string::npos && uri.rfind("file://", 0) != 0) {
    throw Error(fmt::format("{}: mesh URI '{}' cannot be fetched offline", sdf_file.string(), uri));
  }
  const std::filesystem::path p(path);
  return p.is_relative() ? sdf_file.parent_path() / p : p;
}

TriangleMesh transformed(TriangleMesh mesh, const Eigen::Isometry3d& pose) {
  for (auto& v : mesh.vertices) v = pose * v;
  return mesh;
}

TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    m.vertices.emplace_back((k & 1 ? 0.5 : -0.5) * size.x(), (k & 2 ? 0.5 : -0.5) * size.y(),
                            (k & 4 ? 0.5 : -0.5) * size.z());
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A closed prism over a polygon that circumscribes the circle of radius r, from z0 to z1.
TriangleMesh cylinder_mesh(double r, double length) {
  TriangleMesh m;
  const double outer = r / std::cos(std::numbers::pi / kAround);
  for (int k = 0; k < kAround; ++k) {
    const double a = 2 * std::numbers::pi * k / kAround;
    for (const double z : {-0.5 * length, 0.5 * length})
      m.vertices.emplace_back(outer * std::cos(a), outer * std::sin(a), z);
  }
  m.vertices.emplace_back(0, 0, -0.5 * length);
  m.vertices.emplace_back(0, 0, 0.5 * length);
  const int bottom = 2 * kAround;
  for (int k = 0; k < kAround; ++k) {
    const int a = 2 * k;
    const int b = 2 * ((k + 1) % kAround);
    m.triangles.push_back({a, b, a + 1});
    m.triangles.push_back({b, b + 1, a + 1});
    m.triangles.push_back({bottom, b, a});
    m.triangles.push_back({bottom + 1, a + 1, b + 1});
  }
  return m;
}

// A latitude–longitude polyhedron containing the unit sphere (every face's plane at least 1
// from the centre), its upper half raised and lower half lowered by `half_gap` (a capsule).
TriangleMesh sphere_mesh(const Eigen::Vector3d& radii, double half_gap) {
  const double spread = std::hypot(std::numbers::pi / kAround, std::numbers::pi / (2 * kRings));
  const double outer = 1.0 / std::cos(spread);
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, -outer * radii.z() - half_gap);
  for (int ring = 1; ring < kRings; ++ring) {
    const double polar = std::numbers::pi * ring / kRings;
    const double z = -std::cos(polar) * outer * radii.z() + (ring * 2 < kRings ? -half_gap : half_gap);
    for (int k = 0; k < kAround; ++k) {
      const double a = 2 * std::numbers::pi * k / kAround;
      m.vertices.emplace_back(outer * radii.x() * std::sin(polar) * std::cos(a),
                              outer * radii.y() * std::sin(polar) * std::sin(a), z);
    }
  }
  m.vertices.emplace_back(0, 0, outer * radii.z() + half_gap);
  const auto at = [](int ring, int k) { return 1 + (ring - 1) * kAround + (k % kAround); };
  const int top = static_cast<int>(m.vertices.size()) - 1;
  for (int k = 0; k < kAround; ++k) {
    m.triangles.push_back({0, at(1, k + 1), at(1, k)});
    m.triangles.push_back({top, at(kRings - 1, k), at(kRings - 1, k + 1)});
    for (int ring = 1; ring + 1 < kRings; ++ring) {
      m.triangles.push_back({at(ring, k), at(ring, k + 1), at(ring + 1, k)});
      m.triangles.push_back({at(ring, k + 1), at(ring + 1, k + 1), at(ring + 1, k)});
    }
  }
  return m;
}

struct SdfReader {
  const std::filesystem::path& file;
  const SdfOptions& options;
  std::vector<std::filesystem::path> dirs;
  SdfWorld out;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw Error(fmt::format("{}: {}: {}", file.string(), where, what));
  }

  TriangleMesh mesh_of(const sdf::Mesh& mesh, const Eigen::Isometry3d& pose, const std::string& where) const {
    const std::filesystem::path defined_in = mesh.FilePath().empty() ? file : std::filesystem::path(mesh.FilePath());
    const auto path = resolve_mesh_uri(mesh.Uri(), defined_in, dirs);
    MeshPlacement placement;
    placement.scale = Eigen::Vector3d(mesh.Scale().X(), mesh.Scale().Y(), mesh.Scale().Z());
    placement.up_axis = path.extension() == ".dae" || path.extension() == ".DAE" ? 'y' : 'z';
    placement.rotation = pose.linear();
    placement.x_m = pose.translation().x();
    placement.y_m = pose.translation().y();
    placement.z_m = pose.translation().z();
    placement.submesh = mesh.Submesh();
    try {
      return load_mesh(path, placement);
    } catch (const Error& e) {
      fail(where + " <mesh>", e.what());
    }
  }

  // A horizontal ground plane at or below the band's bottom is dropped; anything else is refused.
  void ground_plane(const sdf::Plane& plane, const Eigen::Isometry3d& pose, const std::string& where) {
    const Eigen::Vector3d normal =
        pose.linear() * Eigen::Vector3d(plane.Normal().X(), plane.Normal().Y(), plane.Normal().Z()).normalized();
    if (std::abs(std::abs(normal.z()) - 1.0) > 1e-9)
      fail(where + " <plane>", "a tilted plane reaches into the height band");
    if (pose.translation().z() > options.min_obstacle_height_m) {
      fail(where + " <plane>",
           fmt::format("a plane at z = {} m is above the ground band's bottom", pose.translation().z()));
    }
    ++out.dropped_planes;
  }

  void collision(const sdf::Collision& c, const Eigen::Isometry3d& link_pose, const std::string& link_name) {
    ignition::math::Pose3d local;
    const sdf::Errors errors = c.SemanticPose().Resolve(local);
    const std::string where = fmt::format("collision '{}::{}'", link_name, c.Name());
    if (!errors.empty()) fail(where, errors.front().Message());
    const Eigen::Isometry3d pose = link_pose * to_eigen(local);
    const sdf::Geometry& g = *c.Geom();
    TriangleMesh mesh;
    switch (g.Type()) {
      case sdf::GeometryType::BOX: {
        const auto s = g.BoxShape()->Size();
        mesh = transformed(box_mesh({s.X(), s.Y(), s.Z()}), pose);
        break;
      }
      case sdf::GeometryType::CYLINDER:
        mesh = transformed(cylinder_mesh(g.CylinderShape()->Radius(), g.CylinderShape()->Length()), pose);
        break;
      case sdf::GeometryType::SPHERE: {
        const double r = g.SphereShape()->Radius();
        mesh = transformed(sphere_mesh({r, r, r}, 0.0), pose);
        break;
      }
      case sdf::GeometryType::CAPSULE: {
        const double r = g.CapsuleShape()->Radius();
        mesh = transformed(sphere_mesh({r, r, r}, 0.5 * g.CapsuleShape()->Length()), pose);
        break;
      }
      case sdf::GeometryType::ELLIPSOID: {
        const auto r = g.EllipsoidShape()->Radii();
        mesh = transformed(sphere_mesh({r.X(), r.Y(), r.Z()}, 0.0), pose);
        break;
      }
      case sdf::GeometryType::MESH: mesh = mesh_of(*g.MeshShape(), pose, where); break;
      case sdf::GeometryType::PLANE: ground_plane(*g.PlaneShape(), pose, where); return;
      case sdf::GeometryType::HEIGHTMAP: fail(where, "<heightmap> terrain is not supported (export it as a mesh)");
      default: {
        // SDFormat 12 has no type for <polyline>: name what the element holds.
        const sdf::ElementPtr element = g.Element();
        const sdf::ElementPtr child = element ? element->GetFirstElement() : nullptr;
        const std::string kind = child ? child->GetName() : "nothing";
        fail(where,
             fmt::format("<{}> geometry is not supported{}", kind, kind == "polyline" ? " (give it as a mesh)" : ""));
      }
    }
    if (!mesh.vertices.empty() &&
        std::any_of(mesh.vertices.begin(), mesh.vertices.end(), [](const auto& v) { return !v.allFinite(); })) {
      fail(where, "has non-finite coordinates");
    }
    mesh.source = mesh.source.empty() ? file.string() : mesh.source;
    out.obstacles.emplace_back(link_name + "::" + c.Name(), std::move(mesh));
  }

  void model(const sdf::Model& m, const Eigen::Isometry3d& parent, const std::string& prefix) {
    if (std::find(options.exclude_models.begin(), options.exclude_models.end(), m.Name()) !=
        options.exclude_models.end()) {
      return;
    }
    ignition::math::Pose3d local;
    const sdf::Errors errors = m.SemanticPose().Resolve(local);
    const std::string name = prefix.empty() ? m.Name() : prefix + "::" + m.Name();
    if (!errors.empty()) fail(fmt::format("model '{}'", name), errors.front().Message());
    const Eigen::Isometry3d pose = parent * to_eigen(local);
    for (std::uint64_t i = 0; i < m.LinkCount(); ++i) {
      const sdf::Link& link = *m.LinkByIndex(i);
      ignition::math::Pose3d link_local;
      const sdf::Errors link_errors = link.SemanticPose().Resolve(link_local);
      if (!link_errors.empty()) fail(fmt::format("link '{}::{}'", name, link.Name()), link_errors.front().Message());
      const Eigen::Isometry3d link_pose = pose * to_eigen(link_local);
      for (std::uint64_t k = 0; k < link.CollisionCount(); ++k) {
        collision(*link.CollisionByIndex(k), link_pose, name + "::" + link.Name());
      }
    }
    for (std::uint64_t i = 0; i < m.ModelCount(); ++i) model(*m.ModelByIndex(i), pose, name);
  }
};

std::string describe(const sdf::Error& e) {
  std::string where = e.FilePath() ? *e.FilePath() : std::string();
  if (e.LineNumber()) where += fmt::format(":{}", *e.LineNumber());
  return where.empty() ? e.Message() : fmt::format("{}: {}", where, e.Message());
}

bool is_missing_model(const sdf::Error& e) {
  return e.Code() == sdf::ErrorCode::URI_LOOKUP || e.Message().find("Unable to find uri") != std::string::npos;
}

}  // namespace

bool is_sdf_file(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".world" || ext == ".sdf";
}

SdfWorld load_sdf_world(const std::filesystem::path& path, const SdfOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("{}: SDF file not found", path.string()));
  SdfReader reader{path, options, model_search_path(options), {}};
  sdf::ParserConfig config;
  for (const auto& dir : reader.dirs) config.AddURIPath("model://", dir.string());
  // Never fetch: a URI no model path resolves (a Fuel URL offline, a missing model) is reported.
  config.SetFindCallback([](const std::string&) { return std::string(); });
  sdf::Root root;
  const sdf::Errors errors = root.Load(path.string(), config);
  for (const sdf::Error& e : errors) {
    if (options.skip_missing_models && is_missing_model(e)) {
      reader.out.warnings.push_back(describe(e));
      continue;
    }
    if (e.Code() == sdf::ErrorCode::FILE_READ) {
      // SDFormat prints the XML parser's own line to its console and returns only this.
      throw Error(fmt::format("{}: not a readable SDF file (malformed XML, or no <sdf> element): {}", path.string(),
                              e.Message()));
    }
    throw Error(fmt::format("{}: {}", path.string(), describe(e)));
  }
  const Eigen::Isometry3d world = Eigen::Isometry3d::Identity();
  if (root.WorldCount() > 0) {
    for (std::uint64_t w = 0; w < root.WorldCount(); ++w) {
      const sdf::World& sdf_world = *root.WorldByIndex(w);
      for (std::uint64_t i = 0; i < sdf_world.ModelCount(); ++i) reader.model(*sdf_world.ModelByIndex(i), world, "");
    }
  } else if (root.Model() != nullptr) {
    reader.model(*root.Model(), world, "");
  } else {
    throw Error(fmt::format("{}: no <world> or <model> in the file", path.string()));
  }
  return std::move(reader.out);
}

}  // namespace faultnav
