#pragma once
// An independent, analytic planar geometry reference for collision tests: convex polygon
// overlap by separating axes and distance by vertex–edge projections.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "faultnav/collision/geometry.hpp"
#include "test_support.hpp"

namespace faultnav::test {

using Polygon = std::vector<Eigen::Vector2d>;  // convex, counter-clockwise

inline Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

inline bool overlap(const Polygon& p, const Polygon& q) {
  for (const Polygon* poly : {&p, &q}) {
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double pmin = 1e300, pmax = -1e300, qmin = 1e300, qmax = -1e300;
      for (const auto& v : p) { pmin = std::min(pmin, n.dot(v)); pmax = std::max(pmax, n.dot(v)); }
      for (const auto& v : q) { qmin = std::min(qmin, n.dot(v)); qmax = std::max(qmax, n.dot(v)); }
      if (pmax < qmin || qmax < pmin) return false;
    }
  }
  return true;
}

struct PlanarDistance {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector2d on_p = Eigen::Vector2d::Zero();
  Eigen::Vector2d on_q = Eigen::Vector2d::Zero();
};

// Distance between disjoint convex polygons: attained between a vertex of one and an edge of the other.
inline PlanarDistance distance(const Polygon& p, const Polygon& q) {
  PlanarDistance best;
  const auto scan = [&best](const Polygon& verts, const Polygon& edges, bool verts_are_p) {
    for (const auto& v : verts) {
      for (std::size_t i = 0; i < edges.size(); ++i) {
        const Eigen::Vector2d c = closest_on_segment(v, edges[i], edges[(i + 1) % edges.size()]);
        const double d = (c - v).norm();
        if (d < best.distance) {
          best.distance = d;
          best.on_p = verts_are_p ? v : c;
          best.on_q = verts_are_p ? c : v;
        }
      }
    }
  };
  scan(p, q, true);
  scan(q, p, false);
  return best;
}

// Where the random boxes of a property test may lie, and how large and turned they may be.
struct BoxRanges {
  double x_lo_m = 2, x_hi_m = 28, y_lo_m = 2, y_hi_m = 18;
  double length_lo_m = 0.1, length_hi_m = 4, width_lo_m = 0.1, width_hi_m = 2;
  double yaw_limit_rad = 3.2;
};

inline BoxObstacle random_box(Random& rnd, const BoxRanges& r = {}) {
  BoxObstacle b;
  b.center_x_m = rnd.uniform(r.x_lo_m, r.x_hi_m);
  b.center_y_m = rnd.uniform(r.y_lo_m, r.y_hi_m);
  b.length_m = rnd.uniform(r.length_lo_m, r.length_hi_m);
  b.width_m = rnd.uniform(r.width_lo_m, r.width_hi_m);
  b.yaw_rad = rnd.uniform(-r.yaw_limit_rad, r.yaw_limit_rad);
  return b;
}

}  // namespace faultnav::test
