// The solids of real exporters' meshes, which are seldom closed shells: faces meet at
// T-junctions (a vertex on another face's edge), solids are left open at the bottom, and parts
// touch only along edges. A shell that is not a closed solid is filled where its cross-section
// encloses a region (even-odd, in horizontal strips) that the faces of its group cap from
// above, as a footprint box spanning the mesh's height would meet the cap there; or where a cap
// whose rim stands over the section's outline covers it, whatever the even-odd count says.
// Faces below do not count: a box without a top is a room with a floor.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <unordered_map>

#include <Eigen/Geometry>

#include "mesh_sections.hpp"
#include "vertical_line.hpp"

namespace faultnav::band_detail {

namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

struct Segment {
  Vec2 a;  // the lower end (a.y <= b.y)
  Vec2 b;
  bool of_wall = false;  // cut from a vertical face
};

// A set of faces cut by the plane z = c: one segment per face crossing it.
std::vector<Segment> section(const MeshTopology& t, const std::vector<std::size_t>& triangles, double c) {
  std::vector<Segment> out;
  for (const std::size_t k : triangles) {
    std::array<Vec2, 2> ends;
    int found = 0;
    for (int e = 0; e < 3; ++e) {
      int i = t.corners[k][e];
      int j = t.corners[k][(e + 1) % 3];
      if (i > j) std::swap(i, j);  // the same point for both faces on an edge
      const Vec3& p = t.points[static_cast<std::size_t>(i)];
      const Vec3& q = t.points[static_cast<std::size_t>(j)];
      if ((p.z() < c) == (q.z() < c)) continue;
      if (found < 2)
        ends[static_cast<std::size_t>(found)] = p.head<2>() + (c - p.z()) / (q.z() - p.z()) * (q - p).head<2>();
      ++found;
    }
    if (found != 2) continue;
    if (ends[0].y() > ends[1].y()) std::swap(ends[0], ends[1]);
    const Vec3& p0 = t.points[static_cast<std::size_t>(t.corners[k][0])];
    const Vec3 normal = (t.points[static_cast<std::size_t>(t.corners[k][1])] - p0)
                            .cross(t.points[static_cast<std::size_t>(t.corners[k][2])] - p0);
    out.push_back({ends[0], ends[1], std::abs(normal.z()) <= 1e-9 * normal.norm()});
  }
  return out;
}

double x_at(const Segment& s, double y) {
  if (s.b.y() <= s.a.y()) return s.a.x();
  const double f = std::clamp((y - s.a.y()) / (s.b.y() - s.a.y()), 0.0, 1.0);
  return s.a.x() + f * (s.b.x() - s.a.x());
}

// Where the strips break: at every end point, and where two segments cross (parts of a
// component that meet), so that no two segments cross inside a strip.
std::vector<double> strip_heights(std::vector<Segment> segments) {
  std::vector<double> ys;
  std::sort(segments.begin(), segments.end(), [](const Segment& l, const Segment& r) { return l.a.y() < r.a.y(); });
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    ys.push_back(s.a.y());
    ys.push_back(s.b.y());
    for (std::size_t j = i + 1; j < segments.size() && segments[j].a.y() <= s.b.y(); ++j) {
      const Segment& r = segments[j];
      const Vec2 d = s.b - s.a;
      const Vec2 e = r.b - r.a;
      const double denominator = d.x() * e.y() - d.y() * e.x();
      if (denominator == 0.0) continue;
      const Vec2 w = r.a - s.a;
      const double u = (w.x() * e.y() - w.y() * e.x()) / denominator;
      const double v = (w.x() * d.y() - w.y() * d.x()) / denominator;
      if (u > 0.0 && u < 1.0 && v > 0.0 && v < 1.0) ys.push_back(s.a.y() + u * d.y());
    }
  }
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  return ys;
}

// Which faces a vertical line through a convex piece of a section at height c crosses above it:
// at a point inside the piece, off every face's edge.
std::optional<Crossings> crossings_in(const VerticalLine& line, const PlanarPiece& piece, double c) {
  const Vec2 centre =
      std::accumulate(piece.begin(), piece.end(), Vec2(Vec2::Zero())) / static_cast<double>(piece.size());
  for (std::size_t attempt = 0; attempt <= piece.size(); ++attempt) {
    const Vec2 p = attempt == 0 ? centre : Vec2(0.7 * centre + 0.3 * piece[attempt - 1]);
    if (auto n = line.crossings(p, c)) return n;
  }
  return std::nullopt;
}

// The region between two segments that span the strip [y0, y1], as a convex piece.
PlanarPiece trapezoid(const Segment& left, const Segment& right, double y0, double y1) {
  PlanarPiece out;
  for (const Vec2& p :
       {Vec2(x_at(left, y0), y0), Vec2(x_at(right, y0), y0), Vec2(x_at(right, y1), y1), Vec2(x_at(left, y1), y1)}) {
    if (out.empty() || (out.back() - p).squaredNorm() > 0.0) out.push_back(p);
  }
  if (out.size() > 1 && (out.front() - out.back()).squaredNorm() == 0.0) out.pop_back();
  return out;
}

double distance_to(const Segment& s, const Vec2& p) {
  const Vec2 d = s.b - s.a;
  const double f = d.squaredNorm() > 0.0 ? std::clamp((p - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (s.a + f * d - p).norm();
}

bool over_outline(const std::vector<Segment>& segments, const Vec2& p, double tolerance_m = 1e-7) {
  return std::any_of(segments.begin(), segments.end(),
                     [&](const Segment& s) { return distance_to(s, p) <= tolerance_m; });
}

double doubled_shadow_area(const MeshTopology& t, std::size_t k) {
  const Vec3& a = t.points[static_cast<std::size_t>(t.corners[k][0])];
  const Vec2 u = (t.points[static_cast<std::size_t>(t.corners[k][1])] - a).head<2>();
  const Vec2 w = (t.points[static_cast<std::size_t>(t.corners[k][2])] - a).head<2>();
  return u.x() * w.y() - u.y() * w.x();
}

bool has_shadow(const MeshTopology& t, std::size_t k) {
  const Vec3& a = t.points[static_cast<std::size_t>(t.corners[k][0])];
  const double longest2 = std::max((t.points[static_cast<std::size_t>(t.corners[k][1])] - a).head<2>().squaredNorm(),
                                   (t.points[static_cast<std::size_t>(t.corners[k][2])] - a).head<2>().squaredNorm());
  return std::abs(doubled_shadow_area(t, k)) > 1e-12 * longest2;
}

// Whether p lies in the shadow of face k or on its rim (to 1e-7 m).
bool shadow_contains(const MeshTopology& t, std::size_t k, const Vec2& p) {
  constexpr double kOnRim_m = 1e-7;
  std::array<Vec2, 3> c;
  for (std::size_t i = 0; i < 3; ++i) c[i] = t.points[static_cast<std::size_t>(t.corners[k][i])].head<2>();
  const double area2 = doubled_shadow_area(t, k);
  if (area2 == 0.0) return false;
  for (std::size_t e = 0; e < 3; ++e) {
    const Vec2 edge = c[(e + 1) % 3] - c[e];
    const Vec2 to_p = p - c[e];
    // Signed distance of p from the edge's line, positive inside.
    const double inside_m = (edge.x() * to_p.y() - edge.y() * to_p.x()) / edge.norm() * (area2 > 0 ? 1.0 : -1.0);
    if (inside_m < -kOnRim_m) return false;
  }
  return true;
}

// The faces above height c (with a shadow), grouped into surfaces by shared vertex.
std::vector<std::vector<std::size_t>> surfaces_above(const MeshTopology& t, const std::vector<std::size_t>& triangles,
                                                     double c) {
  std::vector<int> parent(t.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::size_t> above;  // indices into `triangles`
  for (std::size_t n = 0; n < triangles.size(); ++n) {
    const auto& v = t.corners[triangles[n]];
    const auto z = [&](int i) { return t.points[static_cast<std::size_t>(v[static_cast<std::size_t>(i)])].z(); };
    if (std::min({z(0), z(1), z(2)}) <= c || !has_shadow(t, triangles[n])) continue;
    above.push_back(n);
    for (int e = 1; e < 3; ++e) parent[static_cast<std::size_t>(find_root(parent, v[e]))] = find_root(parent, v[0]);
  }
  std::vector<std::vector<std::size_t>> out;
  std::vector<int> surface_of_root(t.points.size(), -1);
  for (const std::size_t n : above) {
    const auto root = static_cast<std::size_t>(find_root(parent, t.corners[triangles[n]][0]));
    if (surface_of_root[root] < 0) {
      surface_of_root[root] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[static_cast<std::size_t>(surface_of_root[root])].push_back(n);
  }
  return out;
}

// Whether a surface's rim (its edges that lie on no other face of it) stands over the
// section's outline: the surface caps what the outline encloses.
bool rim_over_outline(const MeshTopology& t, const std::vector<std::size_t>& triangles,
                      const std::vector<std::size_t>& surface, const std::vector<Segment>& segments) {
  const auto edge_key = [](int a, int b) {
    return static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint64_t>(std::max(a, b));
  };
  std::unordered_map<std::uint64_t, int> faces_on_edge;  // a shared edge is inside the surface
  for (const std::size_t n : surface) {
    const auto& v = t.corners[triangles[n]];
    for (int e = 0; e < 3; ++e) ++faces_on_edge[edge_key(v[e], v[(e + 1) % 3])];
  }
  for (const std::size_t n : surface) {
    const auto& v = t.corners[triangles[n]];
    for (int e = 0; e < 3; ++e) {
      if (faces_on_edge[edge_key(v[e], v[(e + 1) % 3])] > 1) continue;
      const Vec2 a = t.points[static_cast<std::size_t>(v[e])].head<2>();
      const Vec2 b = t.points[static_cast<std::size_t>(v[(e + 1) % 3])].head<2>();
      const Vec2 middle = 0.5 * (a + b);
      // Exporters leave a cap edge off the wall under it by up to about 1 % of its length.
      if (over_outline(segments, middle, 1e-7 + 1e-2 * (b - a).norm())) continue;
      // Along another face of the surface: a T-junction inside it, not its rim.
      const bool inner = std::any_of(surface.begin(), surface.end(),
                                     [&](std::size_t m) { return m != n && shadow_contains(t, triangles[m], middle); });
      if (!inner) return false;
    }
  }
  return true;
}

// Per face: whether it belongs to a cap over the section, a surface above it whose rim stands
// over the section's outline. The top of a wall, column or extruded solid is such a cap (one
// that some exporters leave without a bottom, or cut through with faces that spoil the
// even-odd count); a table top is not, even where its corners stand on legs: its rim spans
// open air.
std::vector<bool> caps_over(const MeshTopology& t, const std::vector<std::size_t>& triangles,
                            const std::vector<Segment>& segments, double c) {
  std::vector<bool> cap(triangles.size(), false);
  for (const auto& surface : surfaces_above(t, triangles, c)) {
    if (!rim_over_outline(t, triangles, surface, segments)) continue;
    for (const std::size_t n : surface) cap[n] = true;
  }
  return cap;
}

void fill_component(const MeshTopology& t, const std::vector<std::size_t>& triangles, double c,
                    std::vector<PlanarPiece>& out) {
  const std::vector<Segment> segments = section(t, triangles, c);
  if (segments.empty()) return;
  const VerticalLine line(t, triangles, caps_over(t, triangles, segments, c));
  const std::vector<double> ys = strip_heights(segments);
  std::vector<std::pair<double, const Segment*>> crossing;
  for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
    const double y0 = ys[k];
    const double y1 = ys[k + 1];
    crossing.clear();
    for (const Segment& s : segments) {
      if (s.a.y() <= y0 && s.b.y() >= y1) crossing.emplace_back(x_at(s, 0.5 * (y0 + y1)), &s);
    }
    std::sort(crossing.begin(), crossing.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    int walls_left = 0;  // crossings of vertical faces left of the cell
    for (std::size_t i = 0; i + 1 < crossing.size(); ++i) {
      walls_left += crossing[i].second->of_wall ? 1 : 0;
      PlanarPiece piece = trapezoid(*crossing[i].second, *crossing[i + 1].second, y0, y1);
      if (piece.size() < 3) continue;
      const auto n = crossings_in(line, piece, c);
      if (!n) continue;
      // Inside the section by even-odd, counting every face or only the vertical ones (slanted
      // faces that cut through a solid, which some exporters write, flip the first count).
      const bool inside = i % 2 == 0 || walls_left % 2 == 1;
      const bool material = inside ? n->any_above : n->marked_above;
      if (material) out.push_back(std::move(piece));
    }
  }
}

// The faces of the shells that are not closed solids (twins once), grouped by shared vertex:
// the pieces of one solid that T-junctions split into several shells stay together.
std::vector<std::vector<std::size_t>> open_components(const MeshTopology& t) {
  std::vector<int> parent(t.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::size_t> faces;
  for (std::size_t k = 0; k < t.corners.size(); ++k) {
    if (t.twin[k] || t.shell_solid[static_cast<std::size_t>(t.shell[k])]) continue;
    faces.push_back(k);
    for (int e = 1; e < 3; ++e) {
      parent[static_cast<std::size_t>(find_root(parent, t.corners[k][e]))] = find_root(parent, t.corners[k][0]);
    }
  }
  std::vector<std::vector<std::size_t>> out;
  std::vector<int> component_of_root(t.points.size(), -1);
  for (const std::size_t k : faces) {
    const auto root = static_cast<std::size_t>(find_root(parent, t.corners[k][0]));
    if (component_of_root[root] < 0) {
      component_of_root[root] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[static_cast<std::size_t>(component_of_root[root])].push_back(k);
  }
  return out;
}

}  // namespace

void fill_capped_sections(const MeshTopology& t, const HeightBand& band, std::vector<PlanarPiece>& out) {
  const std::vector<std::vector<std::size_t>> components = open_components(t);
  if (components.empty()) return;
  const std::array<double, 2> cuts{cut_height(t, band.min_obstacle_height_m, band.max_obstacle_height_m),
                                   cut_height(t, band.max_obstacle_height_m, band.min_obstacle_height_m)};
  for (const auto& triangles : components) {
    for (const double c : cuts) fill_component(t, triangles, c, out);
  }
}

}  // namespace faultnav::band_detail
