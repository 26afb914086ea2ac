#include "vertical_line.hpp"

#include <algorithm>
#include <cmath>

namespace faultnav::band_detail {

namespace {

using Vec2 = Eigen::Vector2d;

// Barycentric coordinates closer to 0 than this put a point on a shadow's edge.
constexpr double kOnEdge = 1e-9;

}  // namespace

VerticalLine::VerticalLine(const MeshTopology& t, const std::vector<std::size_t>& triangles,
                           const std::vector<bool>& marked) {
  for (std::size_t n = 0; n < triangles.size(); ++n) {
    const std::size_t k = triangles[n];
    Face f;
    f.marked = marked[n];
    for (std::size_t i = 0; i < 3; ++i) f.corner[i] = t.points[static_cast<std::size_t>(t.corners[k][i])];
    const Vec2 u = (f.corner[1] - f.corner[0]).head<2>();
    const Vec2 w = (f.corner[2] - f.corner[0]).head<2>();
    f.doubled_area = u.x() * w.y() - u.y() * w.x();
    if (std::abs(f.doubled_area) <= 1e-12 * std::max(u.squaredNorm(), w.squaredNorm())) continue;
    faces_.push_back(f);
  }
  build_grid();
}

void VerticalLine::build_grid() {
  if (faces_.empty()) return;
  lo_ = hi_ = faces_[0].corner[0].head<2>();
  for (const Face& f : faces_) {
    for (const auto& v : f.corner) {
      lo_ = lo_.cwiseMin(v.head<2>());
      hi_ = hi_.cwiseMax(v.head<2>());
    }
  }
  // About two faces per cell, at most 256 x 256 cells.
  side_ = static_cast<int>(std::clamp(std::ceil(std::sqrt(0.5 * static_cast<double>(faces_.size()))), 1.0, 256.0));
  const Vec2 extent = (hi_ - lo_).cwiseMax(Vec2::Constant(1e-9));
  scale_ = Vec2(side_ / extent.x(), side_ / extent.y());
  cells_.assign(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_), {});
  for (std::uint32_t i = 0; i < faces_.size(); ++i) {
    Vec2 face_lo = faces_[i].corner[0].head<2>();
    Vec2 face_hi = face_lo;
    for (const auto& v : faces_[i].corner) {
      face_lo = face_lo.cwiseMin(v.head<2>());
      face_hi = face_hi.cwiseMax(v.head<2>());
    }
    const auto [x0, y0] = cell_of(face_lo);
    const auto [x1, y1] = cell_of(face_hi);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) cells_[cell_index(x, y)].push_back(i);
    }
  }
}

std::pair<int, int> VerticalLine::cell_of(const Vec2& p) const {
  const auto index = [this](double v) { return std::clamp(static_cast<int>(std::floor(v)), 0, side_ - 1); };
  return {index((p.x() - lo_.x()) * scale_.x()), index((p.y() - lo_.y()) * scale_.y())};
}

std::optional<Crossings> VerticalLine::crossings(const Vec2& p, double c) const {
  if (faces_.empty() || (p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return Crossings{};
  const auto [cx, cy] = cell_of(p);
  Crossings out;
  for (const std::uint32_t i : cells_[cell_index(cx, cy)]) {
    const Face& f = faces_[i];
    std::array<double, 3> b{};  // barycentric coordinates of p in the face's shadow
    for (std::size_t e = 0; e < 3; ++e) {
      const Vec2 u = f.corner[(e + 1) % 3].head<2>() - p;
      const Vec2 w = f.corner[(e + 2) % 3].head<2>() - p;
      b[e] = (u.x() * w.y() - u.y() * w.x()) / f.doubled_area;
    }
    const double least = std::min({b[0], b[1], b[2]});
    if (least < -kOnEdge) continue;
    if (least <= kOnEdge) return std::nullopt;
    const double z = b[0] * f.corner[0].z() + b[1] * f.corner[1].z() + b[2] * f.corner[2].z();
    if (z <= c) continue;
    out.any_above = true;
    out.marked_above = out.marked_above || f.marked;
  }
  return out;
}

}  // namespace faultnav::band_detail
