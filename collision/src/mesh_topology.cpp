#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

#include "mesh_sections.hpp"

namespace faultnav::band_detail {

namespace {

using Vec3 = Eigen::Vector3d;

struct Vec3Hash {
  std::size_t operator()(const std::array<double, 3>& v) const {
    std::size_t h = 0;
    for (double c : v) {
      std::uint64_t bits = 0;
      const double normal = c == 0.0 ? 0.0 : c;  // −0 and +0 are one point
      std::memcpy(&bits, &normal, sizeof bits);
      h = h * 0x9E3779B97F4A7C15ULL ^ std::hash<std::uint64_t>()(bits);
    }
    return h;
  }
};

std::vector<int> weld_exact(const TriangleMesh& mesh, MeshTopology& t) {
  std::unordered_map<std::array<double, 3>, int, Vec3Hash> ids;
  std::vector<int> id_of(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    const auto [it, inserted] =
        ids.try_emplace({v.x(), v.y(), v.z() == 0.0 ? 0.0 : v.z()}, static_cast<int>(t.points.size()));
    if (inserted) t.points.push_back(v);
    id_of[i] = it->second;
  }
  return id_of;
}

// Shells (triangles joined by shared edges) and whether each is closed (twins counted once).
void find_shells(MeshTopology& t) {
  const auto n = static_cast<int>(t.corners.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  struct EdgeUse {
    int count = 0;  // twins left out: a face written once per side is one face
    int triangle = -1;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  for (int k = 0; k < n; ++k) {
    const std::array<int, 3>& c = t.corners[static_cast<std::size_t>(k)];
    for (int e = 0; e < 3; ++e) {
      const auto lo = static_cast<std::uint64_t>(std::min(c[e], c[(e + 1) % 3]));
      const auto hi = static_cast<std::uint64_t>(std::max(c[e], c[(e + 1) % 3]));
      EdgeUse& use = edges[lo << 32 | hi];
      if (use.triangle < 0) {
        use.triangle = k;
      } else {
        parent[static_cast<std::size_t>(find_root(parent, k))] = find_root(parent, use.triangle);
      }
      if (!t.twin[static_cast<std::size_t>(k)]) ++use.count;
    }
  }
  t.shell.resize(static_cast<std::size_t>(n));
  std::unordered_map<int, int> shell_of_root;
  for (int k = 0; k < n; ++k) {
    const int root = find_root(parent, k);
    const auto [it, inserted] = shell_of_root.try_emplace(root, static_cast<int>(t.shell_closed.size()));
    if (inserted) t.shell_closed.push_back(true);
    t.shell[static_cast<std::size_t>(k)] = it->second;
  }
  for (const auto& [key, use] : edges) {
    if (use.count % 2 != 0)
      t.shell_closed[static_cast<std::size_t>(t.shell[static_cast<std::size_t>(use.triangle)])] = false;
  }
}

// A closed shell with no volume (a double-sided sheet) is a surface, not a solid.
void find_solids(MeshTopology& t) {
  std::vector<double> volume(t.shell_closed.size(), 0.0);
  const Vec3 origin = t.points.empty() ? Vec3::Zero() : t.points[0];
  for (std::size_t k = 0; k < t.corners.size(); ++k) {
    if (t.twin[k]) continue;
    const Vec3 a = t.points[static_cast<std::size_t>(t.corners[k][0])] - origin;
    const Vec3 b = t.points[static_cast<std::size_t>(t.corners[k][1])] - origin;
    const Vec3 c = t.points[static_cast<std::size_t>(t.corners[k][2])] - origin;
    volume[static_cast<std::size_t>(t.shell[k])] += a.dot(b.cross(c)) / 6.0;
  }
  t.shell_solid.resize(volume.size());
  for (std::size_t i = 0; i < volume.size(); ++i) t.shell_solid[i] = t.shell_closed[i] && std::abs(volume[i]) > 1e-12;
}

struct CornerSetHash {
  std::size_t operator()(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[0]) * 73856093U) ^ (static_cast<std::size_t>(c[1]) * 19349663U) ^
           (static_cast<std::size_t>(c[2]) * 83492791U);
  }
};

void find_twins(MeshTopology& t) {
  std::unordered_set<std::array<int, 3>, CornerSetHash> seen;
  t.twin.resize(t.corners.size());
  for (std::size_t k = 0; k < t.corners.size(); ++k) {
    std::array<int, 3> key = t.corners[k];
    std::sort(key.begin(), key.end());
    t.twin[k] = !seen.insert(key).second;
  }
}

}  // namespace

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  }
  return i;
}

MeshTopology topology_of(const TriangleMesh& mesh) {
  MeshTopology t;
  const std::vector<int> id_of = weld_exact(mesh, t);
  t.corners.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    t.corners.push_back({id_of[static_cast<std::size_t>(tri[0])], id_of[static_cast<std::size_t>(tri[1])],
                         id_of[static_cast<std::size_t>(tri[2])]});
  }
  find_twins(t);
  find_shells(t);
  find_solids(t);
  return t;
}

// A height strictly between the band's edges, off every vertex height, close to `edge`.
double cut_height(const MeshTopology& t, double edge, double toward) {
  const double step = 0.25 * std::min(1e-6, std::abs(toward - edge));
  double c = edge + (toward > edge ? step : -step);
  for (int attempt = 0; attempt < 8; ++attempt) {
    const bool on_vertex = std::any_of(t.points.begin(), t.points.end(), [c](const Vec3& v) {
      return std::abs(v.z() - c) <= 1e-12 * std::max(1.0, std::abs(c));
    });
    if (!on_vertex) break;
    c += (toward > edge ? step : -step) / 7.0;
  }
  return c;
}

}  // namespace faultnav::band_detail
