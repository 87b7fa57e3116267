// Oldroyd-B rheology (fluid/OldroydBRheology.hpp) on start-up of plane Couette flow: walls
// y = 0 at rest and y = H moving at U, side walls with the linear profile u = U y / H, so the
// imposed shear rate is gamma = U / H. Every assertion is a number that could fail.
//
// Homogeneous start-up of simple shear for Oldroyd-B (UCM polymer part), Bird et al. 1987:
//   tau_xy(t) = eta_p gamma (1 - exp(-t/lambda)),
//   N1(t)     = 2 eta_p lambda gamma^2 [1 - exp(-t/lambda)(1 + t/lambda)].

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "fluid/ConformationRheology.hpp"
#include "fluid/FluidSolver.hpp"
#include "fluid/OldroydBRheology.hpp"
#include "fluid/Rheology.hpp"
#include "tests/fluid/ConformationTestUtils.hpp"

namespace dlm::fluid {
namespace {

constexpr double H = 1.0;

FluidOptions couette(double lambda, double u_top, int n, double eta, double rho, double lx = 1.0) {
  FluidOptions o;
  o.lx = lx;
  o.ly = H;
  o.h = H / n;
  o.density = rho;
  o.viscosity = eta;
  o.gravity = {0.0, 0.0};
  o.solver_tol = 1e-12;
  o.n_threads = 1;  // small mesh
  o.rheology.name = "oldroyd-b";
  o.rheology.parameters.set("relaxation_time", lambda);
  o.walls[static_cast<int>(Side::top)] = {u_top, 0.0, "uniform"};
  o.walls[static_cast<int>(Side::left)] = {u_top, 0.0, "linear"};
  o.walls[static_cast<int>(Side::right)] = {u_top, 0.0, "linear"};
  return o;
}

const OldroydBRheology& model(const FluidSolver& s) {
  return dynamic_cast<const OldroydBRheology&>(s.rheology());
}

int centre_node(const FluidSolver& s) {
  return s.mesh().node_id(s.mesh().nx() / 2, s.mesh().ny() / 2);
}

double tau_xy_exact(double eta_p, double lambda, double gamma, double t) {
  return eta_p * gamma * (1.0 - std::exp(-t / lambda));  // Bird et al. 1987
}
double n1_exact(double eta_p, double lambda, double gamma, double t) {
  return 2.0 * eta_p * lambda * gamma * gamma *
         (1.0 - std::exp(-t / lambda) * (1.0 + t / lambda));  // Bird et al. 1987
}

struct StartUp {
  double max_err_tau = 0;                // max |tau_xy - exact| / (eta_p gamma) over t >= t_check
  double max_err_n1 = 0;                 // max |N1 - exact| / (2 eta_p lambda gamma^2)
  double tau = 0, n1 = 0, u_centre = 0;  // final values at the centre
  double min_eig = 1e300;                // smallest eigenvalue of C, all nodes, all steps
  Eigen::VectorXd column_tau, column_n1, column_u;  // final values on the column x = lx/2
};

StartUp run(const FluidOptions& o, double dt, double t_end, double t_check, double bump = 0.0) {
  FluidSolver s(o, dt);
  const double pi = std::acos(-1.0);
  if (bump != 0.0) {  // smooth start: u0 = gamma y + bump sin(pi y / H)
    const double g = o.walls[static_cast<int>(Side::top)].u / H;
    s.set_initial_velocity([&](double, double y) -> std::array<double, 2> {
      return {g * y + bump * std::sin(pi * y / H), 0.0};
    });
  }
  const auto& m = model(s);
  const double gamma = o.walls[static_cast<int>(Side::top)].u / H;
  const double lambda = o.rheology.parameters.number("relaxation_time");
  const int c = centre_node(s);
  StartUp r;
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int n = 1; n <= steps; ++n) {
    const double t = n * dt;
    s.stokes_step(t);
    s.advection_step(t);
    r.min_eig = std::min(r.min_eig, m.min_eigenvalue());
    const auto tau = m.polymer_stress(c);
    r.tau = tau[1];
    r.n1 = tau[0] - tau[2];
    if (t >= t_check - 1e-12) {
      r.max_err_tau = std::max(
          r.max_err_tau, std::abs(r.tau - tau_xy_exact(m.polymer_viscosity(), lambda, gamma, t)) /
                             (m.polymer_viscosity() * gamma));
      r.max_err_n1 = std::max(r.max_err_n1,
                              std::abs(r.n1 - n1_exact(m.polymer_viscosity(), lambda, gamma, t)) /
                                  (2 * m.polymer_viscosity() * lambda * gamma * gamma));
    }
  }
  r.u_centre = s.velocity_x()[c];
  const int ny = s.mesh().ny();
  r.column_tau.resize(ny + 1);
  r.column_n1.resize(ny + 1);
  r.column_u.resize(ny + 1);
  for (int j = 0; j <= ny; ++j) {
    const int k = s.mesh().node_id(s.mesh().nx() / 2, j);
    const auto tau = m.polymer_stress(k);
    r.column_tau[j] = tau[1];
    r.column_n1[j] = tau[0] - tau[2];
    r.column_u[j] = s.velocity_x()[k];
  }
  return r;
}

TEST(ConformationUpdate, ExponentialsAtTheGaussTimesAgreeWithTheClosedForm) {
  // expm_gauss_times (addition formulas) against expm() at each of its four times, for real
  // (hyperbolic), complex (circular) and nearly repeated eigenvalues, a large and a tiny dt.
  using CR = ConformationRheology;
  const double x2 = CR::gauss_nodes()[2];
  for (const CR::Mat2& m : {CR::Mat2{0.3, 2.0, 0.5, -0.7}, CR::Mat2{-0.2, 3.0, -1.5, 0.4},
                            CR::Mat2{1.0, 1e-6, 0.0, 1.0}, CR::Mat2{-40.0, 15.0, -8.0, 25.0}}) {
    for (double dt : {1e-3, 0.05, 0.7}) {
      const auto e = CR::expm_gauss_times(m, dt);
      const double t[4] = {0.5 * dt * (1.0 - x2), 0.5 * dt, 0.5 * dt * (1.0 + x2), dt};
      for (int k = 0; k < 4; ++k) {
        const CR::Mat2 ref = CR::expm({m[0] * t[k], m[1] * t[k], m[2] * t[k], m[3] * t[k]});
        double scale = 0.0, err = 0.0;
        for (int i = 0; i < 4; ++i) {
          scale = std::max(scale, std::abs(ref[i]));
          err = std::max(err, std::abs(e[static_cast<std::size_t>(k)][i] - ref[i]));
        }
        EXPECT_LT(err, 1e-13 * scale) << "m = (" << m[0] << ", " << m[1] << ", " << m[2] << ", "
                                      << m[3] << "), dt = " << dt << ", time " << k;
      }
    }
  }
}

TEST(OldroydBCouette, StartUpMatchesHomogeneousShearAndSteadyValues) {
  // lambda = 3 s (default), beta_r = 0.5, eta = 1 -> eta_p = 0.5; rho = 0.01: the velocity
  // diffuses over rho H^2 / eta_s = 0.02 s << lambda, so the centre sees the imposed gamma = 1.
  const double lambda = 3.0, gamma = 1.0, eta_p = 0.5;
  const FluidOptions o = couette(lambda, gamma * H, 16, 1.0, 0.01);
  for (double dt : {0.1, 0.05}) {
    const double t_end = 15 * lambda;
    const StartUp r = run(o, dt, t_end, 0.5);
    std::printf(
        "Oldroyd-B Couette Wi=%.0f dt=%.3f: max rel err (t>=0.5 s) tau_xy %.2e N1 %.2e; at t=%.0f "
        "s tau_xy %.6f (steady %.6f) N1 %.6f (steady %.6f) u(0.5)=%.8f\n",
        lambda * gamma, dt, r.max_err_tau, r.max_err_n1, t_end, r.tau, eta_p * gamma, r.n1,
        2 * eta_p * lambda * gamma * gamma, r.u_centre);
    EXPECT_LT(r.max_err_tau, 1e-4);
    EXPECT_LT(r.max_err_n1, 1e-4);
    // Steady values: exp(-15) (1 + 15) = 5e-6 is the remaining transient.
    EXPECT_NEAR(r.tau, eta_p * gamma, 1e-3 * eta_p * gamma);
    EXPECT_NEAR(r.n1, 2 * eta_p * lambda * gamma * gamma, 1e-3 * 2 * eta_p * lambda * gamma);
    EXPECT_NEAR(r.u_centre, 0.5 * gamma * H, 1e-8);
    EXPECT_GT(r.min_eig, 0.0);
  }
}

TEST(OldroydBCouette, SelfConvergenceInDtIsFirstOrder) {
  // A coupled transient: rho = 10, eta = 1 (eta_s = eta_p = 0.5), lambda = 3 s, gamma = 1, and
  // a smooth start u0 = gamma y + 0.5 sin(pi y / H): the velocity relaxes over
  // H^2 / (pi^2 eta_s / rho) = 2 s while the polymer stress builds up and feeds back through the
  // Stokes step (elasticity number lambda eta / (rho H^2) = 0.3). lx = 8 H keeps the side walls'
  // 2D disturbance away from the column x = lx/2 (with lx = 4 H it pollutes the upper rows by
  // ~1e-4 within T). Self-convergence at T = 1.5 s on that column:
  // e_k = max_j |q_dt(y_j) - q_dt/2(y_j)|, q = tau_xy, N1, u, over the rows H/4 <= y <= 3H/4.
  // (Next to the walls, y = 2h, the error is still pre-asymptotic: observed orders 0.2-0.6 over
  // this dt range; printed below, not asserted.)
  const FluidOptions o = couette(3.0, 1.0, 16, 1.0, 10.0, 8.0);
  const std::vector<double> dts = {0.1, 0.05, 0.025, 0.0125};
  std::vector<StartUp> r;
  for (double dt : dts) r.push_back(run(o, dt, 1.5, 1e9, 0.5));
  const int ny = static_cast<int>(r[0].column_tau.size()) - 1;
  const int j0 = ny / 4, len = ny / 2 + 1;
  std::vector<double> et, en, eu, ew;
  for (std::size_t k = 0; k + 1 < r.size(); ++k) {
    et.push_back((r[k].column_tau - r[k + 1].column_tau).segment(j0, len).cwiseAbs().maxCoeff());
    en.push_back((r[k].column_n1 - r[k + 1].column_n1).segment(j0, len).cwiseAbs().maxCoeff());
    eu.push_back((r[k].column_u - r[k + 1].column_u).segment(j0, len).cwiseAbs().maxCoeff());
    ew.push_back(std::abs(r[k].column_tau[2] - r[k + 1].column_tau[2]));
  }
  for (std::size_t k = 0; k + 1 < et.size(); ++k) {
    const double ot = std::log2(et[k] / et[k + 1]), on = std::log2(en[k] / en[k + 1]),
                 ou = std::log2(eu[k] / eu[k + 1]);
    std::printf(
        "Oldroyd-B dt %.4f -> %.4f: e_tau %.3e -> %.3e (order %.2f), e_N1 %.3e -> %.3e (order "
        "%.2f), e_u %.3e -> %.3e (order %.2f); near wall y=2h e_tau %.3e -> %.3e (order %.2f)\n",
        dts[k], dts[k + 1], et[k], et[k + 1], ot, en[k], en[k + 1], on, eu[k], eu[k + 1], ou, ew[k],
        ew[k + 1], std::log2(ew[k] / ew[k + 1]));
    EXPECT_GT(ot, 0.9);
    EXPECT_GT(on, 0.9);
    EXPECT_GT(ou, 0.9);
  }
}

/// Smallest eigenvalue over t in [0, t_end] of the exact homogeneous start-up conformation
/// C = [[1 + 2 Wi^2 (1 - e^{-s}(1 + s)), Wi (1 - e^{-s})], [., 1]], s = t / lambda (scan).
double exact_min_eigenvalue(double wi, double s_end) {
  double m = 1e300;
  for (int i = 0; i <= 200000; ++i) {
    const double s = s_end * i / 200000.0;
    const double cxy = wi * (1.0 - std::exp(-s));
    const double cxx = 1.0 + 2.0 * wi * wi * (1.0 - std::exp(-s) * (1.0 + s));
    const double mean = 0.5 * (cxx + 1.0), rad = std::hypot(0.5 * (cxx - 1.0), cxy);
    m = std::min(m, (cxx - cxy * cxy) / (mean + rad));
  }
  return m;
}

TEST(OldroydBCouette, ConformationStaysPositiveDefiniteAtHighWeissenberg) {
  // Wi = lambda gamma = 30 and 50 (gamma = U/H = 10, lambda = 3 and 5), dt = 0.05 (Courant 8):
  // C must stay SPD at every node and step. The start-up itself drives the smallest eigenvalue
  // down to 0.088 (Wi 30) and 0.064 (Wi 50) at t ~ 0.15 lambda before it recovers to ~0.5:
  // the minimum over all nodes and steps must match that exact minimum, and the centre the
  // exact start-up stresses.
  for (double lambda : {3.0, 5.0}) {
    const double gamma = 10.0, eta_p = 0.5, wi = lambda * gamma;
    const FluidOptions o = couette(lambda, gamma * H, 16, 1.0, 0.01);
    const double t_end = 6 * lambda;
    const StartUp r = run(o, 0.05, t_end, 0.5);
    const double exact_min = exact_min_eigenvalue(wi, 6.0);
    std::printf(
        "Oldroyd-B Wi=%.0f: min eigenvalue of C over nodes and steps %.5f (exact start-up minimum "
        "%.5f), max rel err (t>=0.5 s) tau_xy %.2e N1 %.2e\n",
        wi, r.min_eig, exact_min, r.max_err_tau, r.max_err_n1);
    EXPECT_GT(r.min_eig, 0.0);
    EXPECT_NEAR(r.min_eig, exact_min, 0.02 * exact_min);
    EXPECT_LT(r.max_err_tau, 1e-2);
    EXPECT_LT(r.max_err_n1, 1e-2);
    EXPECT_NEAR(r.tau, tau_xy_exact(eta_p, lambda, gamma, t_end), 1e-2 * eta_p * gamma);
  }
}

TEST(OldroydB, NewtonianAllocatesNoStressField) {
  FluidOptions o;
  o.lx = o.ly = 1.0;
  o.h = 1.0 / 8;
  FluidSolver s(o, 0.01);
  EXPECT_EQ(s.rheology().name(), "newtonian");
  EXPECT_EQ(s.rheology().n_state_values(), 0u);
  EXPECT_TRUE(s.state().rheology.empty());
  EXPECT_EQ(s.rheology().memory_bytes(), 0u);
  o.rheology.name = "oldroyd-b";
  FluidSolver v(o, 0.01);
  EXPECT_EQ(v.rheology().n_state_values(), 3u * v.mesh().n_nodes());
  // the conformation field is counted in the solver's memory and in the estimate
  EXPECT_EQ(v.memory_bytes() - s.memory_bytes(), v.rheology().memory_bytes());
  EXPECT_GE(v.rheology().memory_bytes(), 6 * sizeof(double) * v.mesh().n_nodes());
  EXPECT_DOUBLE_EQ(v.rheology().implicit_viscosity(), 0.5 * o.viscosity);
}

TEST(OldroydB, RegistryAndOptionChecks) {
  bool found = false;
  for (const auto& e : rheology_registry().entries()) found = found || e.name == "oldroyd-b";
  EXPECT_TRUE(found);
  FluidOptions o;
  o.rheology.name = "oldroyd-b";
  o.rheology.parameters.set("relaxation_time", 0.0);
  EXPECT_THROW(make_rheology(o), std::invalid_argument);
  o.rheology.parameters.set("relaxation_time", 3.0);
  o.rheology.parameters.set("viscosity_ratio", 0.0);
  EXPECT_THROW(make_rheology(o), std::invalid_argument);
  o.rheology.parameters.set("viscosity_ratio", 1.5);
  EXPECT_THROW(make_rheology(o), std::invalid_argument);
  o.rheology.parameters.set("viscosity_ratio", 1.0);  // pure solvent is allowed: eta_p = 0
  EXPECT_NO_THROW(make_rheology(o));
}

TEST(OldroydB, SolidFractionRemovesPolymerStressAndRestartsExactly) {
  FluidOptions o = couette(3.0, 1.0, 8, 1.0, 0.01);
  FluidSolver s(o, 0.1);
  for (int n = 1; n <= 5; ++n) {
    s.stokes_step(n * 0.1);
    s.advection_step(n * 0.1);
  }
  auto& m = const_cast<OldroydBRheology&>(model(s));
  const int c = centre_node(s);
  EXPECT_GT(m.polymer_stress(c)[1], 0.0);
  // restart: the state round-trips bit for bit
  const FluidState st = s.state();
  FluidSolver r(o, 0.1);
  r.set_state(st);
  EXPECT_EQ(r.state().rheology, st.rheology);
  conformation_test::expect_solid_clears_polymer(m, s, c);
}

}  // namespace
}  // namespace dlm::fluid
