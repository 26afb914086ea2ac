#include "faultnav/collision/height_band.hpp"

#include <polyclipping/clipper.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <optional>
#include <set>
#include <unordered_map>
#include <utility>

namespace faultnav {

BandCounts& BandCounts::operator+=(const BandCounts& other) {
  kept += other.kept;
  dropped_ground += other.dropped_ground;
  dropped_overhead += other.dropped_overhead;
  return *this;
}

namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
namespace cl = ClipperLib;

// Clipper's integer grid: 2^30 steps per metre keeps ±1e6 m scenes far inside its 62-bit range
// and rounds a new vertex by at most 5e-10 m.
constexpr double kClipperScale = 1073741824.0;
// Below this doubled area (or 1e-12 of its squared length) a projected piece is a segment.
constexpr double kSegmentArea2_m2 = 1e-18;

cl::IntPoint to_clipper(const Vec2& p) {
  return {static_cast<cl::cInt>(std::llround(p.x() * kClipperScale)),
          static_cast<cl::cInt>(std::llround(p.y() * kClipperScale))};
}

// Exact coordinates of the points handed to Clipper, by their integer image: an output vertex
// that is an input vertex gets its exact coordinates back.
class SnapTable {
 public:
  void add(const Vec2& p) { table_.emplace(key(to_clipper(p)), p); }
  [[nodiscard]] Vec2 restore(const cl::IntPoint& q) const {
    const auto it = table_.find(key(q));
    if (it != table_.end()) return it->second;
    return {static_cast<double>(q.X) / kClipperScale, static_cast<double>(q.Y) / kClipperScale};
  }

 private:
  struct Hash {
    std::size_t operator()(const std::pair<cl::cInt, cl::cInt>& k) const {
      return std::hash<cl::cInt>()(k.first) * 1000003U ^ std::hash<cl::cInt>()(k.second);
    }
  };
  static std::pair<cl::cInt, cl::cInt> key(const cl::IntPoint& q) { return {q.X, q.Y}; }
  std::unordered_map<std::pair<cl::cInt, cl::cInt>, Vec2, Hash> table_;
};

// Relative to the first vertex: far from the origin, absolute coordinates would cancel.
double doubled_area(const PlanarPiece& polygon) {
  double a = 0.0;
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    const Vec2 p = polygon[i] - polygon[0];
    const Vec2 q = polygon[i + 1] - polygon[0];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return a;
}

// Keeps the part of a convex polygon with sign·(z − plane) ≥ 0 (one Sutherland–Hodgman pass).
std::vector<Vec3> clip_half_space(const std::vector<Vec3>& polygon, double plane, double sign) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    const double da = sign * (a.z() - plane);
    const double db = sign * (b.z() - plane);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

// The ground shadow of a convex 3-D polygon: the polygon, or the segment (or point) it stands on.
PlanarPiece shadow(const std::vector<Vec3>& polygon) {
  PlanarPiece out;
  for (const Vec3& v : polygon) {
    const Vec2 p = v.head<2>();
    const bool repeated =
        std::any_of(out.begin(), out.end(), [&p](const Vec2& q) { return (q - p).squaredNorm() < 1e-24; });
    if (!repeated) out.push_back(p);
  }
  // A vertical face clipped to the band gets points interpolated along its slanted diagonal:
  // off its line by rounding only. Thinner than 1e-12 of its length, a shadow is its segment.
  double longest2 = 0.0;
  for (const Vec2& p : out) {
    for (const Vec2& q : out) longest2 = std::max(longest2, (p - q).squaredNorm());
  }
  if (out.size() < 3 || std::abs(doubled_area(out)) >= std::max(kSegmentArea2_m2, 1e-12 * longest2)) return out;
  // Collinear: keep the two ends.
  std::size_t best_i = 0;
  std::size_t best_j = 1;
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t j = i + 1; j < out.size(); ++j) {
      if ((out[i] - out[j]).squaredNorm() > (out[best_i] - out[best_j]).squaredNorm()) {
        best_i = i;
        best_j = j;
      }
    }
  }
  return {out[best_i], out[best_j]};
}

// Drops pieces that cast the same shadow (the top and bottom face of a flat slab, both halves
// of a wall's side face).
class PieceSet {
 public:
  void add(PlanarPiece piece, std::vector<PlanarPiece>& out) {
    std::vector<std::pair<double, double>> key;
    key.reserve(piece.size());
    for (const Vec2& v : piece) key.emplace_back(v.x(), v.y());
    std::sort(key.begin(), key.end());
    if (seen_.insert(std::move(key)).second) out.push_back(std::move(piece));
  }

 private:
  std::set<std::vector<std::pair<double, double>>> seen_;
};

// Vertices identified by their exact coordinates (STL repeats every vertex per triangle), and the
// mesh's edges with the triangles on them.
struct MeshTopology {
  std::vector<std::array<int, 3>> corners;  // per triangle: vertex ids
  std::vector<Vec3> points;                 // per vertex id
  std::vector<int> shell;                   // per triangle: its shell (connected by shared edges)
  std::vector<bool> shell_closed;           // per shell: every edge on an even number of triangles
  std::vector<bool> shell_solid;            // per shell: closed and enclosing a volume
};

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

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

MeshTopology topology_of(const TriangleMesh& mesh) {
  MeshTopology t;
  std::unordered_map<std::array<double, 3>, int, Vec3Hash> ids;
  std::vector<int> id_of(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    const auto [it, inserted] =
        ids.try_emplace({v.x(), v.y(), v.z() == 0.0 ? 0.0 : v.z()}, static_cast<int>(t.points.size()));
    if (inserted) t.points.push_back(v);
    id_of[i] = it->second;
  }
  const auto n = static_cast<int>(mesh.triangles.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  struct EdgeUse {
    int count = 0;
    int triangle = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  t.corners.reserve(mesh.triangles.size());
  for (int k = 0; k < n; ++k) {
    const auto& tri = mesh.triangles[static_cast<std::size_t>(k)];
    const std::array<int, 3> c{id_of[static_cast<std::size_t>(tri[0])], id_of[static_cast<std::size_t>(tri[1])],
                               id_of[static_cast<std::size_t>(tri[2])]};
    t.corners.push_back(c);
    for (int e = 0; e < 3; ++e) {
      const auto lo = static_cast<std::uint64_t>(std::min(c[e], c[(e + 1) % 3]));
      const auto hi = static_cast<std::uint64_t>(std::max(c[e], c[(e + 1) % 3]));
      EdgeUse& use = edges[lo << 32 | hi];
      if (use.count++ == 0) {
        use.triangle = k;
      } else {
        parent[static_cast<std::size_t>(find_root(parent, k))] = find_root(parent, use.triangle);
      }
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
  // A closed shell with no volume (a double-sided sheet) is a surface, not a solid.
  std::vector<double> volume(t.shell_closed.size(), 0.0);
  const Vec3 origin = t.points.empty() ? Vec3::Zero() : t.points[0];
  for (std::size_t k = 0; k < t.corners.size(); ++k) {
    const Vec3 a = t.points[static_cast<std::size_t>(t.corners[k][0])] - origin;
    const Vec3 b = t.points[static_cast<std::size_t>(t.corners[k][1])] - origin;
    const Vec3 c = t.points[static_cast<std::size_t>(t.corners[k][2])] - origin;
    volume[static_cast<std::size_t>(t.shell[k])] += a.dot(b.cross(c)) / 6.0;
  }
  t.shell_solid.resize(volume.size());
  for (std::size_t i = 0; i < volume.size(); ++i) t.shell_solid[i] = t.shell_closed[i] && std::abs(volume[i]) > 1e-12;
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

// One closed shell's cross-section at height c, as Clipper paths (even-odd filled: the shell's
// own parity; shells that overlap each other are unioned afterwards): every triangle crossing c
// gives a segment between points on two of its edges, keyed by the edge so that neighbours share
// them exactly, and the segments are walked into closed loops.
cl::Paths shell_cross_section(const MeshTopology& t, const std::vector<std::size_t>& shell_triangles, double c,
                              SnapTable& snap) {
  std::unordered_map<std::uint64_t, Vec2> point_on_edge;
  std::unordered_multimap<std::uint64_t, std::size_t> segments_at;
  std::vector<std::array<std::uint64_t, 2>> segments;
  for (const std::size_t k : shell_triangles) {
    std::array<std::uint64_t, 2> ends{};
    int found = 0;
    for (int e = 0; e < 3; ++e) {
      int a = t.corners[k][e];
      int b = t.corners[k][(e + 1) % 3];
      if (a > b) std::swap(a, b);  // one interpolation per edge, whichever triangle asks
      const Vec3& pa = t.points[static_cast<std::size_t>(a)];
      const Vec3& pb = t.points[static_cast<std::size_t>(b)];
      if ((pa.z() < c) == (pb.z() < c)) continue;
      const std::uint64_t key = static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint64_t>(b);
      if (!point_on_edge.contains(key)) {
        const double s = (c - pa.z()) / (pb.z() - pa.z());
        point_on_edge.emplace(key, Vec2(pa.head<2>() + s * (pb.head<2>() - pa.head<2>())));
      }
      if (found < 2) ends[static_cast<std::size_t>(found)] = key;
      ++found;
    }
    if (found != 2) continue;
    segments_at.emplace(ends[0], segments.size());
    segments_at.emplace(ends[1], segments.size());
    segments.push_back(ends);
  }
  cl::Paths loops;
  std::vector<bool> used(segments.size(), false);
  for (std::size_t first = 0; first < segments.size(); ++first) {
    if (used[first]) continue;
    cl::Path loop;
    std::size_t current = first;
    std::uint64_t at = segments[first][0];
    while (true) {
      used[current] = true;
      const Vec2& p = point_on_edge.at(at);
      snap.add(p);
      loop.push_back(to_clipper(p));
      at = segments[current][0] == at ? segments[current][1] : segments[current][0];
      std::size_t next = segments.size();
      const auto [begin, end] = segments_at.equal_range(at);
      for (auto it = begin; it != end; ++it) {
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      }
      if (next == segments.size()) break;  // back at the start (even degree everywhere)
      current = next;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  // A plane cuts a side face's two triangles at its diagonal too: that point lies on the
  // straight side up to rounding, and would make every cross-section a polygon of many
  // near-collinear vertices. Within a grid step (1.3e-9 m) they are dropped.
  cl::CleanPolygons(loops);
  cl::Clipper clipper;
  clipper.AddPaths(loops, cl::ptSubject, true);
  cl::Paths filled;
  clipper.Execute(cl::ctUnion, filled, cl::pftEvenOdd, cl::pftEvenOdd);
  return filled;
}

bool is_convex(const PlanarPiece& polygon) {
  if (polygon.size() < 3) return true;
  double sign = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 u = polygon[(i + 1) % polygon.size()] - polygon[i];
    const Vec2 w = polygon[(i + 2) % polygon.size()] - polygon[(i + 1) % polygon.size()];
    const double cross = u.x() * w.y() - u.y() * w.x();
    if (cross == 0.0) continue;
    if (sign != 0.0 && (cross > 0.0) != (sign > 0.0)) return false;
    sign = cross;
  }
  return true;
}

PlanarPiece restored(const cl::Path& path, const SnapTable& snap) {
  PlanarPiece piece;
  piece.reserve(path.size());
  for (const cl::IntPoint& q : path) piece.push_back(snap.restore(q));
  return piece;
}

// Convex pieces of one polygon with holes: itself when it is convex and small, else its
// horizontal strips between consecutive vertex heights. No vertex lies strictly inside a strip,
// so the edges that cross its middle line span it and do not cross each other there: sorted by
// x, consecutive pairs bound the trapezoids inside (even-odd, as the union's rings are disjoint).
void convex_pieces(const cl::Paths& polygon_with_holes, const SnapTable& snap, std::vector<PlanarPiece>& out) {
  if (polygon_with_holes.size() == 1 && polygon_with_holes[0].size() <= kMaxPieceVertices) {
    PlanarPiece piece = restored(polygon_with_holes[0], snap);
    if (is_convex(piece)) {
      out.push_back(std::move(piece));
      return;
    }
  }
  struct Edge {
    cl::IntPoint a, b;
  };
  std::vector<Edge> edges;
  std::vector<cl::cInt> ys;
  std::unordered_map<cl::cInt, double> exact_y;  // the strip lines at the vertices' own heights
  for (const cl::Path& ring : polygon_with_holes) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
      ys.push_back(ring[i].Y);
      exact_y.emplace(ring[i].Y, snap.restore(ring[i]).y());
    }
  }
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  // x of an edge at height y, from its exact end points.
  const auto x_at = [&snap, &exact_y](const Edge& e, cl::cInt y) {
    if (y == e.a.Y) return snap.restore(e.a).x();
    if (y == e.b.Y) return snap.restore(e.b).x();
    const Vec2 a = snap.restore(e.a);
    const Vec2 b = snap.restore(e.b);
    const double t = (exact_y.at(y) - a.y()) / (b.y() - a.y());
    return a.x() + t * (b.x() - a.x());
  };
  for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
    const cl::cInt y0 = ys[k];
    const cl::cInt y1 = ys[k + 1];
    std::vector<std::pair<double, const Edge*>> crossing;  // by x at the middle line
    for (const Edge& e : edges) {
      if (std::min(e.a.Y, e.b.Y) <= y0 && std::max(e.a.Y, e.b.Y) >= y1) {
        crossing.emplace_back(0.5 * (x_at(e, y0) + x_at(e, y1)), &e);
      }
    }
    std::sort(crossing.begin(), crossing.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    const double y0_m = exact_y.at(y0);
    const double y1_m = exact_y.at(y1);
    for (std::size_t i = 0; i + 1 < crossing.size(); i += 2) {
      const Edge& left = *crossing[i].second;
      const Edge& right = *crossing[i + 1].second;
      PlanarPiece trapezoid;
      for (const Vec2& p : {Vec2(x_at(left, y0), y0_m), Vec2(x_at(right, y0), y0_m), Vec2(x_at(right, y1), y1_m),
                            Vec2(x_at(left, y1), y1_m)}) {
        if (trapezoid.empty() || (trapezoid.back() - p).squaredNorm() > 0.0) trapezoid.push_back(p);
      }
      if (trapezoid.size() > 1 && (trapezoid.front() - trapezoid.back()).squaredNorm() == 0.0) trapezoid.pop_back();
      if (trapezoid.size() >= 3) out.push_back(std::move(trapezoid));
    }
  }
}

void collect_polygons(const cl::PolyNode& node, const SnapTable& snap, std::vector<PlanarPiece>& out) {
  // The union may still join the two cross-sections' copies of a side through a vertex off it
  // by a grid step: such vertices go too (within 4 steps, 4e-9 m).
  const auto clean = [](const cl::Path& ring) {
    cl::Path out;
    cl::CleanPolygon(ring, out, 4.0);
    return out;
  };
  for (const cl::PolyNode* outer : node.Childs) {
    cl::Paths polygon{clean(outer->Contour)};
    for (const cl::PolyNode* hole : outer->Childs) polygon.push_back(clean(hole->Contour));
    polygon.erase(std::remove_if(polygon.begin(), polygon.end(), [](const cl::Path& r) { return r.size() < 3; }),
                  polygon.end());
    if (polygon.empty()) continue;
    convex_pieces(polygon, snap, out);
    for (const cl::PolyNode* hole : outer->Childs) collect_polygons(*hole, snap, out);  // islands
  }
}

// The filled cross-sections of the closed shells just inside both band edges, as convex pieces.
void fill_closed_shells(const MeshTopology& t, const HeightBand& band, std::vector<PlanarPiece>& out) {
  if (std::none_of(t.shell_solid.begin(), t.shell_solid.end(), [](bool solid) { return solid; })) return;
  std::vector<std::vector<std::size_t>> triangles_of(t.shell_closed.size());
  for (std::size_t k = 0; k < t.corners.size(); ++k) {
    const auto shell = static_cast<std::size_t>(t.shell[k]);
    if (t.shell_solid[shell]) triangles_of[shell].push_back(k);
  }
  SnapTable snap;
  cl::Paths sections;
  for (const double c : {cut_height(t, band.min_obstacle_height_m, band.max_obstacle_height_m),
                         cut_height(t, band.max_obstacle_height_m, band.min_obstacle_height_m)}) {
    for (const auto& shell_triangles : triangles_of) {
      if (shell_triangles.empty()) continue;
      const cl::Paths section = shell_cross_section(t, shell_triangles, c, snap);
      sections.insert(sections.end(), section.begin(), section.end());
    }
  }
  if (sections.empty()) return;
  cl::Clipper clipper;
  clipper.AddPaths(sections, cl::ptSubject, true);
  cl::PolyTree tree;
  clipper.Execute(cl::ctUnion, tree, cl::pftNonZero, cl::pftNonZero);
  collect_polygons(tree, snap, out);
}

SlicedObstacle flat_drawing(const TriangleMesh& mesh) {
  SlicedObstacle out;
  PieceSet seen;
  for (const auto& tri : mesh.triangles) {
    std::vector<Vec3> corners;
    for (const int k : tri) corners.push_back(mesh.vertices.at(static_cast<std::size_t>(k)));
    seen.add(shadow(corners), out.pieces);
  }
  out.counts.kept = mesh.triangles.size();
  return out;
}

}  // namespace

SlicedObstacle slice_mesh(const TriangleMesh& mesh, const HeightBand& band) {
  double z_lo = std::numeric_limits<double>::infinity();
  double z_hi = -z_lo;
  for (const Vec3& v : mesh.vertices) {
    z_lo = std::min(z_lo, v.z());
    z_hi = std::max(z_hi, v.z());
  }
  if (!(z_hi > z_lo)) return flat_drawing(mesh);
  const double lo = band.min_obstacle_height_m;
  const double hi = band.max_obstacle_height_m;
  SlicedObstacle out;
  PieceSet seen;
  std::optional<MeshTopology> topology;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    std::vector<Vec3> corners;
    for (const int v : mesh.triangles[k]) corners.push_back(mesh.vertices.at(static_cast<std::size_t>(v)));
    const auto [low, high] = std::minmax({corners[0].z(), corners[1].z(), corners[2].z()});
    if (high <= lo) {
      ++out.counts.dropped_ground;
      continue;
    }
    if (low >= hi) {
      ++out.counts.dropped_overhead;
      continue;
    }
    ++out.counts.kept;
    if (!topology) topology = topology_of(mesh);
    PlanarPiece piece = shadow(clip_half_space(clip_half_space(corners, lo, 1.0), hi, -1.0));
    // A solid's vertical faces stand on the rim of its area pieces and cross-sections, which
    // already contain them: leaving them out keeps the broadphase lean.
    const bool solid = topology->shell_solid[static_cast<std::size_t>(topology->shell[k])];
    if (!piece.empty() && !(solid && piece.size() <= 2)) seen.add(std::move(piece), out.pieces);
  }
  if (topology) {
    std::vector<PlanarPiece> fill;
    fill_closed_shells(*topology, band, fill);
    for (PlanarPiece& piece : fill) seen.add(std::move(piece), out.pieces);
  }
  return out;
}

SlicedObstacle slice_box(const BoxObstacle& box, const HeightBand& band) {
  SlicedObstacle out;
  if (box.z_min_m + box.height_m <= band.min_obstacle_height_m) {
    out.counts.dropped_ground = 1;
  } else if (box.z_min_m >= band.max_obstacle_height_m) {
    out.counts.dropped_overhead = 1;
  } else {
    out.counts.kept = 1;
    const auto c = corners(box);
    out.pieces.emplace_back(c.begin(), c.end());
  }
  return out;
}

}  // namespace faultnav
