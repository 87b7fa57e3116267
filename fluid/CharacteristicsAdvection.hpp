#pragma once
/// \file CharacteristicsAdvection.hpp
/// Backward characteristics (semi-Lagrangian) transport for Eq. 29 (Pironneau 1982; Robert
/// 1981): u~(x_i) = u^{n+1/3}(X_i), X_i the foot at t_n of the trajectory through node x_i at
/// t_{n+1}, found by the midpoint rule (RK2) in the frozen field u^{n+1/3}:
///   X* = x_i - (dt/2) u(x_i),   X_i = x_i - dt u(X*),
/// feet outside the rectangle being projected onto it (the wall values are Dirichlet data).
/// Why this method: it is unconditionally stable (no CFL limit: seed Case A has Courant ~5),
/// explicit and local (one point location and interpolation per node, O(1) each on the
/// structured mesh), and parallel over nodes. Its error is the interpolation error over the
/// number of steps, O(h^{k+1}/dt) for degree-k interpolation, plus O(dt) from the frozen field.
/// Two interpolations:
///   "characteristics"    quadratic on the 2h macro element: the six velocity nodes of each
///                        pressure triangle are P2 nodes, so the P1-iso-P2 field is read as P2
///                        (error O(h^3/dt)); clipped to the six nodal values (Bermejo &
///                        Staniforth 1992) so that it adds no new extrema;
///   "characteristics-p1" linear on the h triangle: monotone, more diffusive (O(h^2/dt)).

#include "fluid/AdvectionScheme.hpp"

namespace dlm::fluid {

class CharacteristicsAdvection final : public AdvectionScheme {
 public:
  enum class Interpolation { linear, quadratic_macro };
  CharacteristicsAdvection(const StructuredMesh& mesh, const StructuredMesh& pressure_mesh,
                           Interpolation interpolation);
  std::string name() const final;

 protected:
  void do_transport(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy, double dt,
                    const Eigen::VectorXd& fx, const Eigen::VectorXd& fy, Eigen::VectorXd& out_x,
                    Eigen::VectorXd& out_y) const final;

 private:
  /// (u, v) at (x, y) (projected onto the rectangle).
  std::array<double, 2> interpolate(const Eigen::VectorXd& ux, const Eigen::VectorXd& uy, double x,
                                    double y) const;
  const StructuredMesh& pressure_mesh_;
  Interpolation interpolation_;
};

/// Registry entries "characteristics" (quadratic macro-element interpolation, the default) and
/// "characteristics-p1" (linear interpolation).
AdvectionRegistry::Entry characteristics_advection_entry();
AdvectionRegistry::Entry characteristics_p1_advection_entry();

}  // namespace dlm::fluid
