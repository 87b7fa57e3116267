#pragma once
/// \file Polygon.hpp
/// A convex polygon given by its vertices. The body frame origin is the centroid: the constructor
/// takes the vertices relative to any origin and shifts them so that the centroid (centre of
/// mass of the uniform body) is at (0, 0); vertices() returns them after the shift, and
/// input_centroid() is the shift (the centroid in the input coordinates), so a caller that places
/// the polygon by its input coordinates puts the body centre at X + R(theta) input_centroid().
///
/// Area: shoelace formula; centroid and polar moment: the polygon moment formulas (Bourke 1988,
/// "Calculating the area and centroid of a polygon"; Steger 1996, "On the calculation of
/// arbitrary moments of polygons"): exact for any simple polygon.
/// The boundary is parametrised by arc length: s in [0, 2 pi) (the Shape contract) runs the
/// perimeter counter-clockwise from vertex 0, periodic in s.

#include "core/Registry.hpp"
#include "particles/Shape.hpp"

#include <vector>

namespace dlm::particles {

class Polygon final : public Shape {
 public:
  /// \param vertices  >= 3 finite, pairwise distinct points (cm, any origin), in order along the
  /// boundary, forming a strictly convex polygon of positive area. Clockwise input is reversed
  /// (vertex 0 stays first). Throws std::invalid_argument naming the broken rule: fewer than 3
  /// vertices, a non-finite value, a repeated vertex, zero area, a reflex or collinear vertex
  /// (strict convexity: remove collinear vertices), or a list that winds more than once.
  explicit Polygon(std::vector<Eigen::Vector2d> vertices);

  /// The vertices, counter-clockwise, centroid at the origin (body frame), cm.
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  /// The centroid in the coordinates the vertices were given in (the shift applied), cm.
  const Eigen::Vector2d& input_centroid() const { return input_centroid_; }
  int n_vertices() const { return static_cast<int>(vertices_.size()); }
  /// Perimeter, cm.
  double perimeter() const { return arc_.back(); }

  ShapeKind kind() const final { return ShapeKind::polygon; }
  std::string name() const final { return "polygon"; }
  double area() const final { return area_; }
  double polar_moment() const final { return polar_moment_; }
  /// Exact: the distance to the nearest edge, negative inside.
  double signed_distance(const Eigen::Vector2d& p) const final;
  Eigen::Vector2d closest_boundary_point(const Eigen::Vector2d& p) const final;
  /// The normal of the edge nearest to q; at a vertex (within 1e-12 of the bounding radius) the
  /// normalised sum of the two edge normals.
  Eigen::Vector2d outward_normal(const Eigen::Vector2d& q) const final;
  /// The vertex maximising d.x; when an edge is normal to d (its two vertices tie within
  /// 1e-12 of the bounding radius) the edge's midpoint, which is as extreme: a box resting flat
  /// on a wall or a box then touches at the middle of its face, not at a corner (a corner would
  /// give the normal force a spurious torque).
  Eigen::Vector2d support_point(const Eigen::Vector2d& d) const final;
  Eigen::Vector2d boundary_point(double s) const final;
  double bounding_radius() const final { return bounding_radius_; }
  /// Delaunay mesh of node spacing about h (PolygonMesh.hpp): every edge split into
  /// max(1, round(length / h)) equal segments, a triangular lattice of spacing h inside.
  ParticleMesh make_mesh(double h) const final;

 private:
  /// The point of edge k (vertex k to k + 1) nearest to p.
  Eigen::Vector2d closest_on_edge(int k, const Eigen::Vector2d& p) const;
  /// The edge whose closest point to p is nearest (the first on a tie).
  int nearest_edge(const Eigen::Vector2d& p) const;

  std::vector<Eigen::Vector2d> vertices_;
  std::vector<Eigen::Vector2d> normals_;  ///< unit outward normal of edge k (vertex k to k + 1)
  std::vector<double> arc_;               ///< arc length at vertex k; arc_[n] = perimeter
  Eigen::Vector2d input_centroid_;
  double area_ = 0.0;
  double polar_moment_ = 0.0;
  double bounding_radius_ = 0.0;
};

/// Registry entry "polygon": parameter vertices [x0, y0, x1, y1, ...] (cm, >= 3 vertices, any
/// origin: the body centre (x, y) of the scene is the centroid).
core::Registry<Shape>::Entry polygon_shape_entry();

}  // namespace dlm::particles
