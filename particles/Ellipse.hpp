#pragma once
/// \file Ellipse.hpp
/// An ellipse (x/a)^2 + (y/b)^2 <= 1 in the body frame (a along the body x axis).
/// Area pi a b, polar moment pi a b (a^2 + b^2) / 4 (so I_p = M (a^2 + b^2) / 4).
/// The signed distance and closest point use Eberly's robust bisection for the point-ellipse
/// distance (D. Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid",
/// Geometric Tools, 2013): the closest point x = (r0 y0/(s + r0), y1/(s + 1)) with s the unique
/// root of (r0 z0/(s + r0))^2 + (z1/(s + 1))^2 = 1, r0 = (a/b)^2, z = (y0/a, y1/b).

#include "core/Registry.hpp"
#include "particles/Shape.hpp"

namespace dlm::particles {

class Ellipse final : public Shape {
 public:
  /// \param semi_major a > 0 (body x), \param semi_minor b > 0 (body y), cm. a < b is allowed.
  Ellipse(double semi_major, double semi_minor);

  double semi_major() const { return a_; }
  double semi_minor() const { return b_; }

  ShapeKind kind() const final { return ShapeKind::ellipse; }
  std::string name() const final { return "ellipse"; }
  double area() const final;
  double polar_moment() const final;
  double signed_distance(const Eigen::Vector2d& p) const final;
  Eigen::Vector2d closest_boundary_point(const Eigen::Vector2d& p) const final;
  Eigen::Vector2d outward_normal(const Eigen::Vector2d& q) const final;
  Eigen::Vector2d support_point(const Eigen::Vector2d& d) const final;
  Eigen::Vector2d boundary_point(double s) const final;
  double bounding_radius() const final;
  /// The unit-disk ring mesh mapped by diag(a, b) (RingMesh.hpp), with
  /// n = max(1, round(max(a, b) / h)) rings: spacing about h along the longer axis,
  /// h min(a,b)/max(a,b) along the shorter.
  ParticleMesh make_mesh(double h) const final;

 private:
  double a_;
  double b_;
};

/// Registry entry "ellipse": parameters semi_major (body x) and semi_minor (body y).
core::Registry<Shape>::Entry ellipse_shape_entry();

}  // namespace dlm::particles
