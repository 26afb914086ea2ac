#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "mesh_sections.hpp"

namespace faultnav::band_detail {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
namespace cl = ClipperLib;

// Clipper's integer grid: 2^30 steps per metre keeps ±1e6 m scenes far inside its 62-bit range
// and rounds a new vertex by at most 5e-10 m.
constexpr double kClipperScale = 1073741824.0;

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

// Where a plane z = c cuts a shell: one segment per triangle crossing it, between points on two
// of its edges. The points are identified by position (to 1e-8 m), so that a chain goes on where
// faces meet at a T-junction (a vertex on another face's edge) as where they share the edge.
struct SectionSegments {
  std::vector<Vec2> points;
  std::unordered_multimap<std::uint64_t, std::size_t> segments_at;  // point id -> segments
  std::vector<std::array<std::uint64_t, 2>> segments;               // point ids
};

class PointIds {
 public:
  std::uint64_t id(const Vec2& p, std::vector<Vec2>& points) {
    const std::pair<long long, long long> key{std::llround(p.x() / kStep_m), std::llround(p.y() / kStep_m)};
    const auto [it, inserted] = ids_.try_emplace(key, points.size());
    if (inserted) points.push_back(p);
    return it->second;
  }

 private:
  static constexpr double kStep_m = 1e-8;
  struct Hash {
    std::size_t operator()(const std::pair<long long, long long>& k) const {
      return std::hash<long long>()(k.first) * 1000003U ^ std::hash<long long>()(k.second);
    }
  };
  std::unordered_map<std::pair<long long, long long>, std::uint64_t, Hash> ids_;
};

SectionSegments section_segments(const MeshTopology& t, const std::vector<std::size_t>& shell_triangles, double c) {
  SectionSegments out;
  PointIds ids;
  std::unordered_map<std::uint64_t, std::uint64_t> point_of_edge;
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
      const std::uint64_t edge = static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint64_t>(b);
      auto it = point_of_edge.find(edge);
      if (it == point_of_edge.end()) {
        const double s = (c - pa.z()) / (pb.z() - pa.z());
        it = point_of_edge.emplace(edge, ids.id(pa.head<2>() + s * (pb.head<2>() - pa.head<2>()), out.points)).first;
      }
      if (found < 2) ends[static_cast<std::size_t>(found)] = it->second;
      ++found;
    }
    if (found != 2 || ends[0] == ends[1]) continue;
    out.segments_at.emplace(ends[0], out.segments.size());
    out.segments_at.emplace(ends[1], out.segments.size());
    out.segments.push_back(ends);
  }
  return out;
}

// One shell's cross-section at height c, as Clipper paths (even-odd filled: the shell's own
// parity; shells that overlap each other are unioned afterwards): the segments walked into
// loops.
cl::Paths shell_cross_section(const MeshTopology& t, const std::vector<std::size_t>& shell_triangles, double c,
                              SnapTable& snap) {
  const SectionSegments cut = section_segments(t, shell_triangles, c);
  cl::Paths loops;
  std::vector<bool> used(cut.segments.size(), false);
  for (std::size_t first = 0; first < cut.segments.size(); ++first) {
    if (used[first]) continue;
    cl::Path loop;
    std::size_t current = first;
    std::uint64_t at = cut.segments[first][0];
    while (true) {
      used[current] = true;
      const Vec2& p = cut.points[at];
      snap.add(p);
      loop.push_back(to_clipper(p));
      at = cut.segments[current][0] == at ? cut.segments[current][1] : cut.segments[current][0];
      std::size_t next = cut.segments.size();
      const auto [begin, end] = cut.segments_at.equal_range(at);
      for (auto it = begin; it != end; ++it) {
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      }
      if (next == cut.segments.size()) break;  // back at the start (even degree everywhere)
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

}  // namespace

void fill_closed_shells(const MeshTopology& t, const HeightBand& band, std::vector<PlanarPiece>& out) {
  if (std::none_of(t.shell_solid.begin(), t.shell_solid.end(), [](bool solid) { return solid; })) return;
  std::vector<std::vector<std::size_t>> triangles_of(t.shell_closed.size());
  for (std::size_t k = 0; k < t.corners.size(); ++k) {
    const auto shell = static_cast<std::size_t>(t.shell[k]);
    if (t.shell_solid[shell] && !t.twin[k]) triangles_of[shell].push_back(k);  // a face written twice is one face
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

}  // namespace faultnav::band_detail
