#pragma once
/// \file StressLoad.hpp
/// The load of an explicit extra stress in the Stokes sub-step (Eq. 28): f_i -= int tau : grad
/// phi_i over the velocity mesh, tau constant on each h triangle (grad phi_i is), so the integral
/// is |T| tau . grad phi_i exactly. Shared by the rheologies with an explicit stress (Oldroyd-B's
/// polymer stress, the generalised Newtonian remainder).

#include <array>

#include <Eigen/Core>

#include "fluid/StructuredMesh.hpp"

namespace dlm::fluid {

/// `tau_of(tri)` returns (tau_xx, tau_xy, tau_yx, tau_yy) on triangle `tri` (its three node
/// ids), dyn/cm^2, row i of tau acting on component i (f_i -= int tau_ij d_j phi); adds the weak
/// divergence to fx, fy (dyn, all nodes).
template <class TauOfTriangle>
void add_stress_load(const StructuredMesh& mesh, TauOfTriangle&& tau_of, Eigen::VectorXd& fx,
                     Eigen::VectorXd& fy) {
  const double area = 0.5 * mesh.h() * mesh.h();
  for (int t = 0; t < mesh.n_triangles(); ++t) {
    const auto tri = mesh.triangle(t);
    const std::array<double, 4> tau = tau_of(tri);
    const auto g = mesh.hat_gradients(tri);
    for (int k = 0; k < 3; ++k) {
      fx[tri[k]] -= area * (tau[0] * g[k][0] + tau[1] * g[k][1]);
      fy[tri[k]] -= area * (tau[2] * g[k][0] + tau[3] * g[k][1]);
    }
  }
}

}  // namespace dlm::fluid
