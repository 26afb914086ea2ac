#pragma once
// Internal to the height band (height_band.cpp): a mesh's shells and the filled cross-sections
// of its solids, as convex planar pieces.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "faultnav/collision/height_band.hpp"

namespace faultnav::band_detail {

// Vertices identified by their exact coordinates (STL repeats every vertex per triangle), and the
// mesh's edges with the triangles on them.
struct MeshTopology {
  std::vector<std::array<int, 3>> corners;  // per triangle: vertex ids
  std::vector<Eigen::Vector3d> points;      // per vertex id
  std::vector<int> shell;                   // per triangle: its shell (connected by shared edges)
  std::vector<bool> shell_closed;           // per shell: every edge on an even number of faces
  std::vector<bool> shell_solid;            // per shell: closed and enclosing a volume
  // Per triangle: the same three vertices as an earlier triangle (exporters write each face once
  // per side, with opposite winding): one side of a surface, counted once.
  std::vector<bool> twin;
};

MeshTopology topology_of(const TriangleMesh& mesh);

// Union-find: the root of i, halving the path on the way.
int find_root(std::vector<int>& parent, int i);

// A height strictly between the band's edges, off every vertex height, close to `edge`.
double cut_height(const MeshTopology& t, double edge, double toward);

// The filled cross-sections of the solid (closed, enclosing) shells just inside both band edges.
void fill_closed_shells(const MeshTopology& t, const HeightBand& band, std::vector<PlanarPiece>& out);

// The same for the other shells, where the mesh caps the section both above and below: the
// solids of real exporters, whose shells stay open at T-junctions (a face's vertex on another
// face's edge) and where faces meet only along edges. A region inside a section is material when
// a vertical line through it crosses the mesh's surfaces (each face once, whichever way it faces)
// an odd number of times both above and below the section; a room drawn with single-sheet walls
// over a floor (nothing above) stays open.
void fill_capped_sections(const MeshTopology& t, const HeightBand& band, std::vector<PlanarPiece>& out);

}  // namespace faultnav::band_detail
