#pragma once
/// \file Disk.hpp
/// A disk of radius R centred at the body-frame origin.
/// Area pi R^2, polar moment pi R^4 / 2 (so I_p = M R^2 / 2).

#include "core/Registry.hpp"
#include "particles/Shape.hpp"

namespace dlm::particles {

class Disk final : public Shape {
 public:
  /// \param radius R > 0, cm.
  explicit Disk(double radius);

  double radius() const { return radius_; }

  ShapeKind kind() const final { return ShapeKind::disk; }
  std::string name() const final { return "disk"; }
  double area() const final;
  double polar_moment() const final;
  double signed_distance(const Eigen::Vector2d& p) const final;
  Eigen::Vector2d closest_boundary_point(const Eigen::Vector2d& p) const final;
  Eigen::Vector2d outward_normal(const Eigen::Vector2d& q) const final;
  Eigen::Vector2d support_point(const Eigen::Vector2d& d) const final;
  Eigen::Vector2d boundary_point(double s) const final;
  double bounding_radius() const final { return radius_; }
  /// Ring mesh (RingMesh.hpp) with n = max(1, round(R / h)) rings.
  ParticleMesh make_mesh(double h) const final;

 private:
  double radius_;
};

/// Registry entry "disk": parameter radius.
core::Registry<Shape>::Entry disk_shape_entry();

}  // namespace dlm::particles
