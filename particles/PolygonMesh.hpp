#pragma once
/// \file PolygonMesh.hpp
/// Particle mesh of a convex polygon, node spacing about h, for any shape of polygon (a thin
/// rectangle as well as a square: the node set is isotropic, unlike a ring mesh mapped onto the
/// shape, and the triangles are the Delaunay triangles of the nodes, so no angle is small unless
/// the polygon has a small corner or a short edge).
///
/// Nodes: node 0 starts at the centroid (the origin); then the interior nodes, a triangular
/// lattice of spacing h along the longest edge, centred on the centroid, keeping the points
/// deeper than h/2 inside; then the boundary nodes, counter-clockwise from vertex 0: every edge
/// split into max(1, round(length / h)) equal segments (spacing in [h/2, 3h/2) for edges of at
/// least h/2; a shorter edge is one mesh edge), vertices included.
/// Triangles: incremental Delaunay insertion with Lawson flips (de Berg, Cheong, van Kreveld,
/// Overmars, "Computational Geometry", 3rd ed., 2008, Ch. 9), started from the fan of node 0 to
/// the boundary ring, so that the triangulation is valid at every step (a flip is only made
/// in a strictly convex quadrilateral). Then n sweeps of Laplacian smoothing of the interior
/// nodes (each moves to the mean of its neighbours; the boundary nodes are fixed), each followed
/// by a new Delaunay triangulation (the smoothing and retriangulation loop of DistMesh, Persson &
/// Strang, SIAM Review 46, 2004).
/// The boundary nodes lie on the polygon and include its vertices, so the mesh area equals the
/// polygon area to round-off at any h.

#include "particles/ParticleMesh.hpp"

#include <vector>

namespace dlm::particles {

/// \param vertices  a strictly convex polygon, counter-clockwise, centroid at the origin (cm)
/// (as Polygon stores it), \param h > 0 target node spacing (cm). Triangles counter-clockwise.
ParticleMesh make_polygon_mesh(const std::vector<Eigen::Vector2d>& vertices, double h);

}  // namespace dlm::particles
