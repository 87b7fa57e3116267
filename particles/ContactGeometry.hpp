#pragma once
/// \file ContactGeometry.hpp
/// Collision geometry, apart from collision response (Box2D's split): pure functions
/// (shape, pose, shape, pose) -> Contact, chosen by a dispatch table indexed by ShapeKind. Every
/// pair has a row: the generic closest-point routine (collide_generic) unless a specialised one
/// exists, so a new shape needs no new row. Specialised rows: disk-disk (centre distance),
/// disk-anything and anything-disk (the signed distance of the disk centre to the other shape),
/// polygon-polygon (exact: separating axes and closest features; where two faces are parallel
/// the contact points lie at the middle of the stretch where they overlap). Walls: every shape
/// through its support point.
///
/// The generic routine (ellipse-ellipse, ellipse-polygon, polygon-ellipse) uses the true
/// closest-point distance (not the centre distance): the boundary of i is parametrised by s,
/// the signed distance of x_i(s) to j is minimised over s (48 samples, then golden-section
/// refinement to |ds| < 1e-10; a corner of i is a kink of the distance, which the bracketing
/// search converges to as well); the closest point on j comes from j's closest_boundary_point
/// (Eberly's point-ellipse routine, the nearest edge of a polygon). For overlapping bodies the
/// same minimum is the deepest penetration of i's boundary into j, taken symmetrically (the
/// deeper of i-in-j and j-in-i). The normal runs along the closest points (the true contact
/// direction also at a corner), or along j's outward normal where they coincide.

#include "particles/Contact.hpp"
#include "particles/Shape.hpp"

namespace dlm::particles {

/// Contact of body i (shape_i at pose_i) with body j. Pure; thread-safe.
Contact collide(const Shape& shape_i, const Pose& pose_i, const Shape& shape_j, const Pose& pose_j);

/// The generic closest-point routine (above) for any pair of convex shapes; collide() uses it for
/// every pair without a specialised row. Pure; thread-safe.
Contact collide_generic(const Shape& shape_i, const Pose& pose_i, const Shape& shape_j,
                        const Pose& pose_j);

/// Contact of body i with one wall of the box [0, lx] x [0, ly]: normal = the wall's outward
/// normal (from the body into the wall), gap = distance from the support point to the wall.
Contact collide_wall(const Shape& shape_i, const Pose& pose_i, Wall wall, double lx, double ly);

/// Rotation by theta.
Eigen::Matrix2d rotation(double theta);

}  // namespace dlm::particles
