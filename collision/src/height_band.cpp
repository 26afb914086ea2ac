#include "faultnav/collision/height_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>

#include "mesh_sections.hpp"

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
using band_detail::MeshTopology;

// Below this doubled area (or 1e-12 of its squared length) a projected piece is a segment.
constexpr double kSegmentArea2_m2 = 1e-18;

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
    if (!topology) topology = band_detail::topology_of(mesh);
    PlanarPiece piece = shadow(clip_half_space(clip_half_space(corners, lo, 1.0), hi, -1.0));
    // A solid's vertical faces stand on the rim of its area pieces and cross-sections, which
    // already contain them: leaving them out keeps the broadphase lean.
    const bool solid = topology->shell_solid[static_cast<std::size_t>(topology->shell[k])];
    if (!piece.empty() && !(solid && piece.size() <= 2)) seen.add(std::move(piece), out.pieces);
  }
  if (topology) {
    std::vector<PlanarPiece> fill;
    band_detail::fill_closed_shells(*topology, band, fill);
    band_detail::fill_capped_sections(*topology, band, fill);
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
