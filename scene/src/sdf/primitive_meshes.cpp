#include "primitive_meshes.hpp"

#include <cmath>
#include <numbers>

namespace faultnav::sdf_detail {
namespace {

// Sides of the polyhedra that stand in for curved primitives; their faces are pushed out so
// that the polyhedron contains the shape.
constexpr int kAround = 64;
constexpr int kRings = 16;

}  // namespace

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

}  // namespace faultnav::sdf_detail
