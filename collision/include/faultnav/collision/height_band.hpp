#pragma once
//! Reads 3-D obstacles through the robot's height band (HeightBand) into the convex planar
//! pieces the collision world queries, exactly (no rasterising):
//! - every triangle that reaches into the band is clipped to it and projected; a sloped or
//!   horizontal piece keeps its area, a vertical one becomes the segment it stands on (a wall
//!   drawn as one sheet blocks along that segment, with no invented thickness);
//! - a face written twice (once per side, or twice over, as exporters do) counts once;
//! - every closed shell of a mesh (each edge shared by an even number of faces) that encloses a
//!   volume is a solid: its cross-sections just inside the band's edges are filled, so a
//!   footprint inside a column or a thick wall is in collision. Together with the clipped
//!   surface these cover the projection of the solid within the band exactly;
//! - the solids of real exporters are seldom closed (faces meet at T-junctions, bottoms are left
//!   out, faces cut through the solid): for the other faces, grouped by shared vertex, a region
//!   of the cross-section is filled where the group's own faces cap it from above, as a box
//!   spanning the mesh's height would meet them there: inside the section (even-odd) under a
//!   face of the group, or under a cap whose corners all stand over the section's outline (the
//!   top of a wall or extruded solid, where faces cutting through it spoil the even-odd count).
//!   Open surfaces (a floor quad, a ceiling sheet, a table top on its legs, a room with a floor
//!   and no ceiling) block with their surface only;
//! - a mesh with no vertical extent at all is a planar drawing (walls drawn in the plane, as
//!   OMPL.app's 2-D scenes and some users have them): it blocks wherever it is, whatever the band.
//! Cross-sections are unioned with Clipper 6.4 (integer coordinates, 2^-30 m) and split into
//! convex trapezoids; vertices that are input vertices keep their exact coordinates.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "faultnav/collision/geometry.hpp"

namespace faultnav {

//! How an obstacle's triangles (or a box, counted as one) fared against the band.
struct BandCounts {
  std::size_t kept = 0;              //!< reach into the band
  std::size_t dropped_ground = 0;    //!< entirely at or below min_obstacle_height_m
  std::size_t dropped_overhead = 0;  //!< entirely at or above max_obstacle_height_m
  BandCounts& operator+=(const BandCounts& other);
  bool operator==(const BandCounts& o) const {
    return kept == o.kept && dropped_ground == o.dropped_ground && dropped_overhead == o.dropped_overhead;
  }
  bool operator!=(const BandCounts& o) const { return !(*this == o); }
};

//! A convex planar piece: 1 vertex (a point), 2 (a segment) or 3–6 in either order.
using PlanarPiece = std::vector<Eigen::Vector2d>;

struct SlicedObstacle {
  std::vector<PlanarPiece> pieces;  //!< empty: nothing of it reaches into the band
  BandCounts counts;
};

//! The most vertices a piece has: a triangle clipped by the band's two planes has at most 5.
inline constexpr std::size_t kMaxPieceVertices = 6;

//! Slices a mesh (world frame, z up) through the band; the band must be valid.
[[nodiscard]] SlicedObstacle slice_mesh(const TriangleMesh& mesh, const HeightBand& band);
//! A box blocks with its rectangle when [z_min, z_min + height] reaches into the band.
[[nodiscard]] SlicedObstacle slice_box(const BoxObstacle& box, const HeightBand& band);

}  // namespace faultnav
