#include "fluid/GeneralizedNewtonianRheology.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fluid/StressLoad.hpp"

namespace dlm::fluid {

namespace {

/// The P1 velocity gradient (du/dx, du/dy, dv/dx, dv/dy) on triangle `tri`, 1/s.
std::array<double, 4> velocity_gradient(const RheologyContext& ctx, const std::array<int, 3>& tri) {
  const auto g = ctx.mesh.hat_gradients(tri);
  std::array<double, 4> l{0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    l[0] += ctx.ux[tri[k]] * g[k][0];
    l[1] += ctx.ux[tri[k]] * g[k][1];
    l[2] += ctx.uy[tri[k]] * g[k][0];
    l[3] += ctx.uy[tri[k]] * g[k][1];
  }
  return l;
}

/// gamma_dot = sqrt(2 D:D) (Bird et al. 1987, Eq. 4.2-3 with the rate of strain 2 D).
double shear_rate(const std::array<double, 4>& l) {
  const double dxy = 0.5 * (l[1] + l[2]);
  return std::sqrt(2.0 * (l[0] * l[0] + 2.0 * dxy * dxy + l[3] * l[3]));
}

}  // namespace

GeneralizedNewtonianRheology::GeneralizedNewtonianRheology(double eta_ref) : eta_ref_(eta_ref) {
  if (!(eta_ref > 0.0))
    throw std::invalid_argument("fluid.viscosity (the reference viscosity) must be > 0 (got " +
                                std::to_string(eta_ref) + ")");
}

void GeneralizedNewtonianRheology::viscosity_field(const RheologyContext& ctx,
                                                   Eigen::VectorXd& eta) const {
  eta.resize(ctx.mesh.n_triangles());
  for (int t = 0; t < ctx.mesh.n_triangles(); ++t)
    eta[t] = viscosity(shear_rate(velocity_gradient(ctx, ctx.mesh.triangle(t))));
}

void GeneralizedNewtonianRheology::add_stokes_rhs(const RheologyContext& ctx, Eigen::VectorXd& fx,
                                                  Eigen::VectorXd& fy) const {
  add_stress_load(
      ctx.mesh,
      [&](const std::array<int, 3>& tri) {
        // The full stress 2 eta D[u^n] less what the implicit operator carries, eta_ref grad u.
        const auto l = velocity_gradient(ctx, tri);
        const double eta = viscosity(shear_rate(l));
        const double dxy = eta * (l[1] + l[2]);  // 2 eta D_xy
        return std::array<double, 4>{(2.0 * eta - eta_ref_) * l[0], dxy - eta_ref_ * l[1],
                                     dxy - eta_ref_ * l[2], (2.0 * eta - eta_ref_) * l[3]};
      },
      fx, fy);
}

}  // namespace dlm::fluid
