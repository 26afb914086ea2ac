#pragma once
// Closed polyhedra for SDF's primitive shapes, centred at the origin as SDFormat places them.
// Curved shapes are circumscribed (their faces pushed out) so that the polyhedron contains them.

#include <Eigen/Core>

#include "faultnav/collision/geometry.hpp"

namespace faultnav::sdf_detail {

[[nodiscard]] TriangleMesh box_mesh(const Eigen::Vector3d& size);
//! Axis along z, from -length/2 to length/2.
[[nodiscard]] TriangleMesh cylinder_mesh(double radius, double length);
//! An ellipsoid of these radii; its upper half raised and lower half lowered by `half_gap` (a capsule).
[[nodiscard]] TriangleMesh sphere_mesh(const Eigen::Vector3d& radii, double half_gap);

}  // namespace faultnav::sdf_detail
