#pragma once
/// \file Shape.hpp
/// The geometry of one rigid body in its body frame (origin = centre of mass, x axis = the
/// body's reference direction). Pure geometry: no pose, no state; a body's pose (X, theta) lives
/// in ParticleSystem. A new shape is one new file deriving from Shape plus its ShapeKind below;
/// ContactGeometry handles it with its generic closest-point routine unless it adds a
/// specialised row.
///
/// Units CGS: lengths cm, areas cm^2, density g/cm^3 (2D bodies: per unit depth, as the seed).

#include "particles/ParticleMesh.hpp"

#include <Eigen/Dense>
#include <string>

namespace dlm::particles {

/// Shape kinds, used only to index the contact dispatch table (never stored in configs).
enum class ShapeKind { disk = 0, ellipse = 1, polygon = 2 };
inline constexpr int n_shape_kinds = 3;

class Shape {
 public:
  virtual ~Shape() = default;

  virtual ShapeKind kind() const = 0;
  virtual std::string name() const = 0;
  /// Area, cm^2.
  virtual double area() const = 0;
  /// Polar second moment of area about the centre, int |r|^2 dA, cm^4.
  virtual double polar_moment() const = 0;
  /// Mass M = rho_s |P|, g (per unit depth).
  double mass(double density) const { return density * area(); }
  /// Moment of inertia I_p = rho_s int |r|^2 dA, g cm^2 (Eq. 24b's I_p).
  double moment_of_inertia(double density) const { return density * polar_moment(); }

  /// Signed Euclidean distance from p (body frame, cm) to the boundary: < 0 inside, cm.
  virtual double signed_distance(const Eigen::Vector2d& p) const = 0;
  bool contains(const Eigen::Vector2d& p) const { return signed_distance(p) <= 0.0; }
  /// The boundary point nearest to p (p inside or outside), body frame.
  virtual Eigen::Vector2d closest_boundary_point(const Eigen::Vector2d& p) const = 0;
  /// Unit outward normal at a boundary point q, body frame.
  virtual Eigen::Vector2d outward_normal(const Eigen::Vector2d& q) const = 0;
  /// The boundary point extreme in the unit direction d (support mapping), body frame.
  virtual Eigen::Vector2d support_point(const Eigen::Vector2d& d) const = 0;
  /// A parametrisation of the boundary, s in [0, 2 pi), counter-clockwise, body frame; periodic
  /// in s (the generic contact routine evaluates it slightly outside [0, 2 pi)).
  virtual Eigen::Vector2d boundary_point(double s) const = 0;
  /// Radius of the smallest centred disk holding the shape, cm.
  virtual double bounding_radius() const = 0;
  /// Particle mesh of node spacing about h (cm), body frame; boundary nodes lie on the shape.
  virtual ParticleMesh make_mesh(double h) const = 0;
};

}  // namespace dlm::particles
