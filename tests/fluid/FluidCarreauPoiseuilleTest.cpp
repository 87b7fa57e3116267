// Generalised Newtonian fluid (fluid/GeneralizedNewtonianRheology.hpp) on steady plane
// Poiseuille flow: channel 0 < y < H, no-slip at y = 0 and H, driven by a body force G = rho g_x.
// The flow is unidirectional, u = (u(y), 0); momentum gives the shear stress exactly,
//   tau_xy(y) = G (H/2 - y),   eta(|u'|) u' = tau_xy,                       // Bird et al. 1987
// so u' follows from eta(gamma_dot) gamma_dot = |tau_xy| at each y (monotone in gamma_dot for a
// Carreau-Yasuda fluid with n > 0: solved by bisection to round-off) and u(y) = int_0^y u'
// (composite Simpson on 20000 intervals: error < 1e-12 of the centre speed).
// The 2D run: the rectangle [0, 4H] x [0, H] from rest; the side walls carry the exact steady
// u(y), so the exact solution is x-independent; the error is measured on the column x = 2H at
// t = 2 s (steady to 1e-9: the slowest mode decays like exp(-pi^2 eta t / (rho H^2))).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fluid/CarreauYasudaRheology.hpp"
#include "fluid/FluidSolver.hpp"

namespace dlm::fluid {
namespace {

struct Carreau {  // eta_0 = 1, eta_inf = 0, lambda = 1 s, n = 0.5, a = 2 (Carreau)
  double eta_0 = 1.0, eta_inf = 0.0, lambda = 1.0, n = 0.5, a = 2.0;
  double eta(double g) const {
    return eta_inf + (eta_0 - eta_inf) * std::pow(1.0 + std::pow(lambda * g, a), (n - 1.0) / a);
  }
};

constexpr double kH = 1.0, kRho = 1.0, kG = 8.0;  // Newtonian wall shear rate G H / (2 eta_0) = 4

/// The exact steady profile u(y) of the Carreau fluid (see the file comment).
class ExactProfile {
 public:
  explicit ExactProfile(const Carreau& c) : c_(c) {}
  double shear_rate(double y) const {  // |u'| from eta(g) g = |tau|
    const double tau = std::abs(kRho * kG * (0.5 * kH - y));
    double lo = 0.0, hi = 1.0;
    while (c_.eta(hi) * hi < tau) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (c_.eta(mid) * mid < tau ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  double velocity(double y) const {         // int_0^y u', u' > 0 below the centre line
    const double ys = std::min(y, kH - y);  // symmetric about H/2
    const int m = 20000;
    const double h = ys / m;
    double s = shear_rate(0.0) + shear_rate(ys);
    for (int k = 1; k < m; ++k) s += (k % 2 ? 4.0 : 2.0) * shear_rate(k * h);
    return s * h / 3.0;  // Simpson
  }

 private:
  Carreau c_;
};

FluidOptions channel(int n, const std::string& rheology, const Carreau& c) {
  FluidOptions o;
  o.lx = 4.0 * kH;
  o.ly = kH;
  o.h = kH / n;
  o.density = kRho;
  o.viscosity = c.eta_0;
  o.gravity = {kG, 0.0};
  o.rheology.name = rheology;
  if (rheology == "carreau-yasuda")
    o.rheology.parameters.set("infinite_shear_viscosity", c.eta_inf)
        .set("time_constant", c.lambda)
        .set("power_index", c.n)
        .set("yasuda_exponent", c.a);
  // All of the viscosity in Eq. 28, where the explicit remainder is: the steady state of the
  // split scheme is then exact in time (with beta > 0 the viscous solve of Eq. 29 leaves an
  // O(dt beta eta / rho) splitting error on a non-parabolic profile: 13 % here at dt = 0.02).
  o.alpha = 1.0;
  o.beta = 0.0;
  o.solver_tol = 1e-12;
  o.n_threads = 1;
  return o;
}

/// Max nodal error on the column x = 2H at t = 2 s over the exact centre speed.
double steady_error(int n, const Carreau& c) {
  const FluidOptions o = channel(n, "carreau-yasuda", c);
  const double dt = 0.02;
  FluidSolver s(o, dt);
  const ExactProfile exact(c);
  std::vector<double> wall(n + 1);
  for (int j = 0; j <= n; ++j) wall[j] = exact.velocity(j * o.h);
  s.set_wall_data([&](double x, double y, double) -> std::array<double, 2> {
    const bool side = x < 1e-12 || x > o.lx - 1e-12;
    return {side ? wall[static_cast<std::size_t>(std::lround(y / o.h))] : 0.0, 0.0};
  });
  for (int k = 1; k <= 100; ++k) {
    s.stokes_step(k * dt);
    s.advection_step(k * dt);
  }
  const double u_max = exact.velocity(0.5 * kH);
  double e = 0.0;
  for (int j = 1; j < n; ++j) {
    const int node = s.mesh().node_id(s.mesh().nx() / 2, j);
    e = std::max(e, std::abs(s.velocity_x()[node] - wall[j]) / u_max);
  }
  return e;
}

TEST(CarreauYasuda, ViscosityLawAndRegistry) {
  const Carreau c;
  FluidOptions o = channel(8, "carreau-yasuda", c);
  const auto model = make_rheology(o);
  const auto& gn = dynamic_cast<const GeneralizedNewtonianRheology&>(*model);
  EXPECT_TRUE(gn.variable_viscosity());
  EXPECT_DOUBLE_EQ(gn.implicit_viscosity(), 1.0);  // eta_0
  EXPECT_DOUBLE_EQ(gn.viscosity(0.0), 1.0);
  EXPECT_NEAR(gn.viscosity(4.0), std::pow(17.0, -0.25), 1e-15);  // (1 + 16)^((0.5 - 1) / 2)
  EXPECT_EQ(model->n_state_values(), 0u);                        // no stored field
  o.rheology.parameters.set("infinite_shear_viscosity", 2.0);    // above eta_0
  EXPECT_THROW(make_rheology(o), std::invalid_argument);
  o.rheology.parameters.set("infinite_shear_viscosity", 0.0).set("power_index", 1.5);
  EXPECT_THROW(make_rheology(o), std::invalid_argument);  // (0, 1]: shear-thinning or Newtonian
}

/// Lid-driven box, n = 1 Carreau-Yasuda against newtonian: max nodal velocity difference.
double newtonian_limit_difference(int n) {
  Carreau c;
  c.n = 1.0;
  FluidOptions oa = channel(n, "carreau-yasuda", c), ob = channel(n, "newtonian", c);
  oa.walls[static_cast<int>(Side::top)].u = ob.walls[static_cast<int>(Side::top)].u = 1.0;
  oa.alpha = ob.alpha = 0.5;  // the seed's shares: the advection sub-step's viscous solve too
  oa.beta = ob.beta = 0.5;
  FluidSolver a(oa, 0.05), b(ob, 0.05);
  for (int k = 1; k <= 5; ++k) {
    a.stokes_step(k * 0.05);
    a.advection_step(k * 0.05);
    b.stokes_step(k * 0.05);
    b.advection_step(k * 0.05);
  }
  EXPECT_GT(a.velocity_x().cwiseAbs().maxCoeff(), 0.1);
  return std::max((a.velocity_x() - b.velocity_x()).cwiseAbs().maxCoeff(),
                  (a.velocity_y() - b.velocity_y()).cwiseAbs().maxCoeff());
}

TEST(CarreauYasuda, PowerIndexOneConvergesToTheNewtonianRun) {
  // n = 1: eta = eta_0 everywhere; the explicit remainder is then eta_0 (grad u)^T, weakly
  // eta_0 (div u)(div v), which the Newtonian operator drops (it assumes div u = 0): the runs
  // differ by the local divergence of the P1-iso-P2 velocity, which vanishes as h -> 0. Measured
  // 4.9e-3 of the lid speed at h = 1/8 (lid corners); the bounds were set after that measurement.
  const double d8 = newtonian_limit_difference(8), d16 = newtonian_limit_difference(16);
  std::printf("n = 1 against newtonian: max nodal difference %.3e (h = 1/8), %.3e (1/16)\n", d8,
              d16);
  EXPECT_LT(d8, 1e-2);
  EXPECT_LT(d16, 0.6 * d8);  // at least first order
}

TEST(CarreauYasuda, SteadyPoiseuilleMatchesTheExactProfileAtSecondOrder) {
  const Carreau c;
  const ExactProfile exact(c);
  // The thinning is strong: the wall viscosity is 0.39 eta_0, the centre speed 2.2 x Newtonian.
  EXPECT_LT(c.eta(exact.shear_rate(0.0)), 0.5);
  EXPECT_GT(exact.velocity(0.5 * kH), 1.8);
  const double e8 = steady_error(8, c), e16 = steady_error(16, c), e32 = steady_error(32, c);
  const double p1 = std::log2(e8 / e16), p2 = std::log2(e16 / e32);
  std::printf("Carreau Poiseuille max rel. error: %.3e %.3e %.3e, orders %.2f %.2f\n", e8, e16, e32,
              p1, p2);
  EXPECT_LT(e32, 2e-3);
  EXPECT_GT(p1, 1.7);
  EXPECT_GT(p2, 1.7);
}

}  // namespace
}  // namespace dlm::fluid
