#include "world_builder.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "faultnav/core/error.hpp"
#include "faultnav/scene/mesh_loader.hpp"
#include "primitive_meshes.hpp"

namespace faultnav::sdf_detail {
namespace {

StateNode read_state_model(const XmlSource& source, const tinyxml2::XMLElement& model) {
  StateNode node;
  node.where = source.where(model);
  if (model.FirstChildElement("pose") != nullptr) node.pose = source.pose_of(model).transform;
  for_each_child(model, "link", [&](const tinyxml2::XMLElement& link) {
    if (link.FirstChildElement("pose") != nullptr) node.links[source.name_of(link)] = source.pose_of(link).transform;
  });
  for_each_child(model, "model", [&](const tinyxml2::XMLElement& nested) {
    node.models[source.name_of(nested)] = read_state_model(source, nested);
  });
  return node;
}

TriangleMesh transformed(TriangleMesh mesh, const Eigen::Isometry3d& pose) {
  for (auto& v : mesh.vertices) v = pose * v;
  return mesh;
}

}  // namespace

std::map<std::string, StateNode> read_state(const XmlSource& source, const tinyxml2::XMLElement& world) {
  std::map<std::string, StateNode> out;
  for_each_child(world, "state", [&](const tinyxml2::XMLElement& state) {
    for_each_child(state, "model", [&](const tinyxml2::XMLElement& model) {
      out[source.name_of(model)] = read_state_model(source, model);
    });
  });
  return out;
}

WorldBuilder::WorldBuilder(const SdfOptions& options, Diagnostics& diagnostics, std::string primitive_source)
    : options_(options), diagnostics_(diagnostics), primitive_source_(std::move(primitive_source)) {}

void WorldBuilder::place(const ModelSpec& model, const std::string& name, Eigen::Isometry3d pose, StateNode* state) {
  const std::string leaf = name.substr(name.rfind("::") == std::string::npos ? 0 : name.rfind("::") + 2);
  const auto& excluded = options_.exclude_models;
  if (std::find(excluded.begin(), excluded.end(), leaf) != excluded.end()) return;
  if (state != nullptr) {
    state->used = true;
    if (state->pose) {
      pose = *state->pose;
      ++out_.report.state_model_poses;
    }
  }
  for (const LinkSpec& link : model.links) {
    Eigen::Isometry3d link_pose = pose * link.pose_in_model;
    if (state != nullptr) {
      if (const auto it = state->links.find(link.name); it != state->links.end()) {
        link_pose = it->second;
        state->used_links.insert(link.name);
        ++out_.report.state_link_poses;
      }
    }
    for (const CollisionSpec& c : link.collisions) {
      emit(name + "::" + link.name + "::" + c.name, link_pose * c.pose_in_link, c);
    }
  }
  for (const NestedSpec& nested : model.nested) {
    StateNode* nested_state = nullptr;
    if (state != nullptr) {
      if (const auto it = state->models.find(nested.name); it != state->models.end()) nested_state = &it->second;
    }
    place(*nested.model, name + "::" + nested.name, pose * nested.pose_in_parent, nested_state);
  }
}

void WorldBuilder::report_unused(const std::map<std::string, StateNode>& state, const std::string& prefix) {
  for (const auto& [name, node] : state) {
    const std::string full = prefix.empty() ? name : prefix + "::" + name;
    if (!node.used) {
      diagnostics_.warn("state_unknown_model",
                        fmt::format("{}: <state> names model '{}', which the world does not have", node.where, full));
      continue;
    }
    for (const auto& [link, pose] : node.links) {
      if (node.used_links.count(link) == 0) {
        diagnostics_.warn("state_unknown_link",
                          fmt::format("{}: <state> names link '{}::{}', which the model does not have", node.where,
                                      full, link));
      }
    }
    report_unused(node.models, full);
  }
}

const TriangleMesh& WorldBuilder::mesh(const MeshRef& ref, const std::string& where) {
  const auto key = std::make_tuple(ref.file.string(), ref.submesh, ref.center_submesh);
  if (const auto it = meshes_.find(key); it != meshes_.end()) return it->second;
  MeshPlacement placement;
  const std::string ext = ref.file.extension().string();
  placement.up_axis = ext == ".dae" || ext == ".DAE" ? 'y' : 'z';
  placement.submesh = ref.submesh;
  TriangleMesh loaded;
  try {
    loaded = load_mesh(ref.file, placement);
  } catch (const Error& e) {
    throw Error(fmt::format("{} <mesh>: {}", where, e.what()));
  }
  if (ref.center_submesh && !loaded.vertices.empty()) {
    Eigen::Vector3d lo = loaded.vertices.front();
    Eigen::Vector3d hi = lo;
    for (const auto& v : loaded.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    for (auto& v : loaded.vertices) v -= centre;
  }
  ++out_.report.mesh_files_read;
  return meshes_.emplace(key, std::move(loaded)).first->second;
}

void WorldBuilder::emit(const std::string& name, const Eigen::Isometry3d& pose, const CollisionSpec& c) {
  const Shape& s = c.shape;
  TriangleMesh m;
  switch (s.kind) {
    case ShapeKind::box: m = transformed(box_mesh(s.dims), pose); break;
    case ShapeKind::cylinder: m = transformed(cylinder_mesh(s.dims.x(), s.dims.y()), pose); break;
    case ShapeKind::sphere:
    case ShapeKind::ellipsoid: m = transformed(sphere_mesh(s.dims, 0.0), pose); break;
    case ShapeKind::capsule:
      m = transformed(sphere_mesh(Eigen::Vector3d::Constant(s.dims.x()), 0.5 * s.dims.y()), pose);
      break;
    case ShapeKind::mesh: {
      const TriangleMesh& local = mesh(s.mesh, c.where);
      m.triangles = local.triangles;
      m.source = local.source;
      m.vertices.reserve(local.vertices.size());
      for (const auto& v : local.vertices) m.vertices.push_back(pose * s.mesh.scale.cwiseProduct(v));
      break;
    }
    case ShapeKind::plane: {
      const Eigen::Vector3d normal = pose.linear() * s.dims.normalized();
      if (std::abs(std::abs(normal.z()) - 1.0) > 1e-9) {
        throw Error(fmt::format("{} <plane>: a tilted plane reaches into the height band", c.where));
      }
      if (pose.translation().z() > options_.min_obstacle_height_m) {
        throw Error(fmt::format("{} <plane>: a plane at z = {} m is above the ground band's bottom", c.where,
                                pose.translation().z()));
      }
      ++out_.report.dropped_planes;
      return;
    }
  }
  const auto beyond = [](const Eigen::Vector3d& v) {
    return !v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxMagnitude;
  };
  if (std::any_of(m.vertices.begin(), m.vertices.end(), beyond)) {
    throw Error(fmt::format("{}: placed at poses beyond the accepted range (|coordinate| <= {:g} m)", c.where,
                            kMaxMagnitude));
  }
  if (m.source.empty()) m.source = primitive_source_;
  out_.obstacles.emplace_back(name, std::move(m));
}

SdfWorld WorldBuilder::take() {
  out_.report.warnings = diagnostics_.take_warnings();
  out_.report.skipped = diagnostics_.take_skipped();
  return std::move(out_);
}

}  // namespace faultnav::sdf_detail
