#pragma once
// Internal to the height band: which of a set of a mesh's faces a vertical line crosses above a
// height, through a grid over the faces' shadows. Vertical faces have no shadow.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mesh_sections.hpp"

namespace faultnav::band_detail {

struct Crossings {
  bool any_above = false;     // a face is crossed above the height
  bool marked_above = false;  // a marked face is
};

class VerticalLine {
 public:
  //! `marked[i]`: a flag per triangle of `triangles`, reported by crossings().
  VerticalLine(const MeshTopology& t, const std::vector<std::size_t>& triangles, const std::vector<bool>& marked);

  //! The faces crossed above height c at p; nullopt when p lies on the edge of a face's shadow
  //! (the answer would depend on rounding).
  [[nodiscard]] std::optional<Crossings> crossings(const Eigen::Vector2d& p, double c) const;

 private:
  struct Face {
    std::array<Eigen::Vector3d, 3> corner;
    double doubled_area = 0.0;
    bool marked = false;
  };
  void build_grid();
  [[nodiscard]] std::pair<int, int> cell_of(const Eigen::Vector2d& p) const;
  [[nodiscard]] std::size_t cell_index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(side_) + static_cast<std::size_t>(x);
  }

  std::vector<Face> faces_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d scale_ = Eigen::Vector2d::Ones();
  int side_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace faultnav::band_detail
