// Periodic directions of the fluid module (issue 16, item 1): the identified numbering, the
// operators across the seam, pressure-driven Poiseuille flow under a body force (exact at the
// nodes), the Taylor-Green vortex (decay rate with second-order spatial error), and the momentum
// of a doubly periodic box. Every assertion is a number that could fail.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "fluid/FluidOperators.hpp"
#include "fluid/FluidSolver.hpp"
#include "fluid/StructuredMesh.hpp"
#include "tests/fluid/FluidTestUtils.hpp"

namespace dlm::fluid {
namespace {

const double pi = std::acos(-1.0);

TEST(PeriodicMesh, NumberingIdentifiesOppositeSides) {
  const StructuredMesh m(1.0, 0.5, 0.125, {true, false});  // 8 x 4 cells
  EXPECT_EQ(m.node_columns(), 8);
  EXPECT_EQ(m.node_rows(), 5);
  EXPECT_EQ(m.n_nodes(), 40);
  EXPECT_EQ(m.n_triangles(), 64);
  EXPECT_EQ(m.node_id(8, 2), m.node_id(0, 2));
  EXPECT_EQ(m.node_id(-1, 2), m.node_id(7, 2));
  // No left/right flags; bottom/top kept.
  EXPECT_EQ(m.boundary_flags(m.node_id(0, 2)), 0);
  EXPECT_EQ(m.boundary_flags(m.node_id(0, 0)), StructuredMesh::bottom_flag);
  // A seam triangle (cell 7, 1): vertices where they are, at x = 7/8 and x = 1.
  const int t = 2 * (1 * 8 + 7);
  const auto tri = m.triangle(t);
  EXPECT_EQ(tri[1], m.node_id(0, 1));
  const auto p = m.vertex_coordinates(tri);
  EXPECT_DOUBLE_EQ(p[0][0], 0.875);
  EXPECT_DOUBLE_EQ(p[1][0], 1.0);
  EXPECT_DOUBLE_EQ(p[2][0], 1.0);
  // Location wraps along x, not along y.
  const auto a = m.locate(0.3, 0.2);
  const auto b = m.locate(2.3, 0.2);
  const auto c = m.locate(-0.7, 0.2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.nodes[k], b.nodes[k]);
    EXPECT_EQ(a.nodes[k], c.nodes[k]);
    EXPECT_NEAR(a.weights[k], b.weights[k], 1e-12);
    EXPECT_NEAR(a.weights[k], c.weights[k], 1e-12);
  }
  EXPECT_TRUE(m.contains(-3.0, 0.2));
  EXPECT_FALSE(m.contains(0.2, -0.1));
  EXPECT_THROW(m.locate(0.2, 0.7), std::out_of_range);
  const auto d = m.minimum_image(0.9, 0.4);
  EXPECT_NEAR(d[0], -0.1, 1e-15);
  EXPECT_DOUBLE_EQ(d[1], 0.4);
  EXPECT_THROW(StructuredMesh(1.0, 1.0, 0.5, {true, false}), std::invalid_argument);  // 2 cells
}

TEST(PeriodicMesh, OperatorsAreThoseOfTheTorus) {
  // On the doubly periodic mesh: int 1 = lx ly, K 1 = 0 and B 1 = 0 at every row (no boundary
  // anywhere), and K is the 5-point Laplacian h^2-scaled, also in the rows at the seam.
  const StructuredMesh v(1.0, 0.75, 1.0 / 8, {true, true});  // 8 x 6 cells, pressure 4 x 3
  const StructuredMesh p(1.0, 0.75, 1.0 / 4, {true, true});
  const FluidOperators ops(v, p);
  EXPECT_NEAR(ops.lumped_mass().sum(), 0.75, 1e-14);
  EXPECT_NEAR(ops.pressure_lumped_mass().sum(), 0.75, 1e-14);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(v.n_nodes());
  EXPECT_LT((ops.stiffness() * one).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((ops.divergence_x() * one).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ops.divergence_y() * one).cwiseAbs().maxCoeff(), 1e-15);
  for (int id : {v.node_id(0, 0), v.node_id(7, 5), v.node_id(3, 0)}) {
    EXPECT_NEAR(ops.stiffness().coeff(id, id), 4.0, 1e-13);
    EXPECT_NEAR(ops.stiffness().coeff(id, v.node_id(v.node_i(id) + 1, v.node_j(id))), -1.0, 1e-13);
    EXPECT_NEAR(ops.stiffness().coeff(id, v.node_id(v.node_i(id), v.node_j(id) - 1)), -1.0, 1e-13);
  }
  // Translation invariance: B_x applied to u(x) = sin(2 pi x) and to its copy shifted by one
  // pressure cell gives the same values shifted by one pressure cell (no seam to be seen).
  Eigen::VectorXd u(v.n_nodes()), us(v.n_nodes());
  for (int id = 0; id < v.n_nodes(); ++id) {
    const double x = v.node_coordinates(id)[0];
    u[id] = std::sin(2 * pi * x);
    us[id] = std::sin(2 * pi * (x - 0.25));
  }
  const Eigen::VectorXd du = ops.divergence_x() * u, dus = ops.divergence_x() * us;
  for (int q = 0; q < p.n_nodes(); ++q)
    EXPECT_NEAR(dus[p.node_id(p.node_i(q) + 1, p.node_j(q))], du[q], 1e-14);
}

/// Periodic channel driven by the body force f along `axis` (0: x periodic, walls at y = 0, H;
/// 1: y periodic, walls at x = 0, H), rho = 1, eta = 0.1, alpha = 1, beta = 0 (the Stokes
/// sub-step carries the whole viscosity, so the steady state is the discrete steady Stokes
/// flow). Returns the max nodal error against u = f y (H - y) / (2 nu) after `steps` steps.
double periodic_poiseuille_error(int axis, int n, int steps) {
  FluidOptions o;
  o.lx = axis == 0 ? 2.0 : 1.0;
  o.ly = axis == 0 ? 1.0 : 2.0;
  o.h = 1.0 / n;
  o.density = 1.0;
  o.viscosity = 0.1;
  o.gravity = {0.0, 0.0};
  o.periodic = {axis == 0, axis == 1};
  o.body_force = {axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0};
  o.alpha = 1.0;
  o.beta = 0.0;
  o.solver_tol = 1e-13;
  o.max_iterations = 500;
  o.n_threads = 1;
  FluidSolver s(o, 1.0);
  for (int k = 1; k <= steps; ++k) {
    s.stokes_step(k * 1.0);
    s.advection_step(k * 1.0);
  }
  const Eigen::VectorXd& along = axis == 0 ? s.velocity_x() : s.velocity_y();
  const Eigen::VectorXd& across = axis == 0 ? s.velocity_y() : s.velocity_x();
  double e = 0.0;
  for (int k = 0; k < s.mesh().n_nodes(); ++k) {
    const double y = s.mesh().node_coordinates(k)[axis == 0 ? 1 : 0];
    e = std::max({e, std::abs(along[k] - 1.0 * y * (1.0 - y) / (2.0 * 0.1)), std::abs(across[k])});
  }
  return e;
}

TEST(PeriodicPoiseuille, BodyForceGivesTheParabolaNodallyExact) {
  // u = f y (H - y) / (2 nu) is x-invariant, the P1 stencil across the channel is exact on
  // quadratics and the load f m_i is the exact int f phi_i: the nodal values are exact to the
  // solver tolerance once the start-up has decayed (slowest mode: factor 1 / (1 + nu pi^2 dt)
  // = 0.50 per step at dt = 1, so 60 steps leave 1e-18 of it). Peak speed 1.25 cm/s.
  for (int axis : {0, 1}) {
    for (int n : {8, 16}) {
      const double e = periodic_poiseuille_error(axis, n, 60);
      std::printf("periodic Poiseuille (%s periodic) h=1/%d: max nodal error %.2e cm/s\n",
                  axis == 0 ? "x" : "y", n, e);
      EXPECT_LT(e, 1e-10);
    }
  }
}

/// The Taylor-Green vortex on the doubly periodic unit square, k = 2 pi:
/// u = U (-cos kx sin ky, sin kx cos ky) exp(-2 nu k^2 t) (an exact Navier-Stokes solution).
struct TaylorGreen {
  double amplitude;
  std::array<double, 2> operator()(double x, double y) const {
    const double k = 2.0 * pi;
    return {-amplitude * std::cos(k * x) * std::sin(k * y),
            amplitude * std::sin(k * x) * std::cos(k * y)};
  }
};

FluidOptions torus(int n, double nu) {
  FluidOptions o;
  o.lx = o.ly = 1.0;
  o.h = 1.0 / n;
  o.density = 1.0;
  o.viscosity = nu;
  o.gravity = {0.0, 0.0};
  o.periodic = {true, true};
  o.solver_tol = 1e-12;
  o.max_iterations = 500;
  o.n_threads = 1;
  return o;
}

double kinetic_energy(const FluidSolver& s) {
  const auto& m = s.operators().mass();
  return 0.5 * (s.velocity_x().dot(m * s.velocity_x()) + s.velocity_y().dot(m * s.velocity_y()));
}

TEST(TaylorGreen, DecayRateHasSecondOrderSpatialError) {
  // Creeping amplitude (U = 1e-6: the advection moves the feet by 1e-8 h) with alpha = 1,
  // beta = 0: a step is backward Euler for the discrete Stokes operator, which the vortex (a
  // Laplacian eigenfunction) nearly diagonalises: its energy falls per step by the factor
  // 1 / (1 + nu lambda_h dt)^2. lambda_h from the measured factor removes the time error
  // exactly; against lambda = 2 k^2 it is the spatial error of the eigenvalue, O(h^2) for P1.
  const double nu = 0.05, dt = 0.01, k2 = 4.0 * pi * pi;
  std::vector<double> err;
  for (int n : {8, 16, 32}) {
    FluidOptions o = torus(n, nu);
    o.alpha = 1.0;
    o.beta = 0.0;
    FluidSolver s(o, dt);
    s.set_initial_velocity(TaylorGreen{1e-6});
    s.stokes_step(dt);  // projects the interpolated field (the first step's factor differs)
    s.advection_step(dt);
    const double e0 = kinetic_energy(s);
    const int steps = 10;
    for (int m = 2; m <= steps + 1; ++m) {
      s.stokes_step(m * dt);
      s.advection_step(m * dt);
    }
    const double factor = std::pow(kinetic_energy(s) / e0, 1.0 / (2.0 * steps));
    const double lambda_h = (1.0 / factor - 1.0) / (nu * dt);
    err.push_back(std::abs(lambda_h - 2.0 * k2) / (2.0 * k2));
    std::printf("Taylor-Green h=1/%d: lambda_h / 2k^2 - 1 = %.3e\n", n,
                lambda_h / (2.0 * k2) - 1.0);
  }
  const double p1 = test::order(err[0], err[1]), p2 = test::order(err[1], err[2]);
  std::printf("Taylor-Green decay rate: observed spatial orders %.2f %.2f\n", p1, p2);
  EXPECT_GT(p1, 1.8);
  EXPECT_GT(p2, 1.9);
  EXPECT_LT(p2, 2.2);
  EXPECT_LT(err[2], 0.02);
}

TEST(TaylorGreen, NavierStokesVortexDecaysAtTheExactRate) {
  // The full split scheme (the seed's alpha = beta = 1/2, characteristics) at Re = U L / nu
  // = 100 (U = 1, nu = 0.01): the nonlinear term is a gradient, which the Stokes sub-step
  // removes, so the vortex keeps its shape and decays as exp(-4 nu k^2 t) in energy. Errors:
  // splitting O(dt), P1 O(h^2), characteristics interpolation O(h^3 / dt) (Pironneau 1982).
  // At a fixed Courant number (dt = 0.32 h) the sum falls at least as h: the observed order of
  // the energy error at t = 0.5 over h = 1/16, 1/32, 1/64 must lie in [0.8, 2.2].
  const double nu = 0.01, k2 = 4.0 * pi * pi, T = 0.5;
  std::vector<double> energy_err, l2;
  for (int n : {16, 32, 64}) {
    const double dt = 0.32 / n;
    FluidSolver s(torus(n, nu), dt);
    s.set_initial_velocity(TaylorGreen{1.0});
    const double e_exact0 = 0.25;  // int |u|^2 / 2 over the unit square at U = 1
    const int steps = static_cast<int>(std::lround(T / dt));
    for (int m = 1; m <= steps; ++m) {
      s.stokes_step(m * dt);
      s.advection_step(m * dt);
    }
    const double decay = std::exp(-2.0 * nu * k2 * T);
    const double ratio = kinetic_energy(s) / (e_exact0 * decay * decay);
    energy_err.push_back(ratio - 1.0);
    const TaylorGreen exact{decay};
    const double eu = test::l2_error(s.mesh(), s.velocity_x(),
                                     [&](double x, double y) { return exact(x, y)[0]; });
    const double ev = test::l2_error(s.mesh(), s.velocity_y(),
                                     [&](double x, double y) { return exact(x, y)[1]; });
    l2.push_back(std::hypot(eu, ev) / std::sqrt(2.0 * e_exact0) / decay);
    std::printf("Taylor-Green Re 100 h=1/%d dt=%.3f: E / E_exact - 1 = %.3e, relative L2 %.3e\n", n,
                dt, ratio - 1.0, l2.back());
  }
  const double o1 = test::order(energy_err[0], energy_err[1]);
  const double o2 = test::order(energy_err[1], energy_err[2]);
  const double o_l2 = test::order(l2[1], l2[2]);
  std::printf(
      "Taylor-Green Re 100 at Courant 0.32: orders of the energy error %.2f %.2f, of L2 %.2f\n", o1,
      o2, o_l2);
  EXPECT_GT(o2, 0.8);
  EXPECT_LT(o2, 2.2);
  EXPECT_GT(o_l2, 0.8);
  EXPECT_LT(l2[2], l2[1]);
  EXPECT_LT(l2[1], l2[0]);
}

/// Stokes' second problem in a gap: the bottom wall of an x-periodic channel (H = 1) moves as
/// u = U sin(omega t), the top is at rest; nu = 0.1, period T = 2 s (penetration depth
/// sqrt(2 nu / omega) = 0.25 H), h = 1/32, alpha = 1, beta = 0. The periodic state is
/// u = Im[U e^{i omega t} sinh(k (H - y)) / sinh(k H)], k = (1 + i) sqrt(omega / (2 nu))
/// (Landau & Lifshitz, Fluid Mechanics, Sec. 24); the start-up from rest has decayed to
/// exp(-nu pi^2 t) = 4e-4 after 4 periods. Returns the largest nodal error over the last
/// period, relative to U.
double oscillating_wall_error(int steps_per_period, const std::string& scheme = "splitting",
                              int cells = 32, bool start_periodic = false) {
  const double nu = 0.1, period = 2.0, omega = 2.0 * pi / period;
  FluidOptions o;
  o.lx = 0.5;
  o.ly = 1.0;
  o.h = 1.0 / cells;
  o.density = 1.0;
  o.viscosity = nu;
  o.gravity = {0.0, 0.0};
  o.periodic = {true, false};
  o.time_scheme = scheme;
  o.walls[static_cast<int>(Side::bottom)] = {1.0, 0.0, "uniform", "velocity", "sine", period};
  o.alpha = 1.0;
  o.beta = 0.0;
  o.solver_tol = 1e-12;
  o.n_threads = 1;
  const double dt = period / steps_per_period;
  FluidSolver s(o, dt);
  const std::complex<double> k = std::complex<double>(1.0, 1.0) * std::sqrt(omega / (2.0 * nu));
  // start_periodic: from the periodic state at t = 0 (no start-up transient), error over the
  // second period; else from rest, error over the fourth.
  if (start_periodic)
    s.set_initial_velocity([&](double, double y) -> std::array<double, 2> {
      return {std::imag(std::sinh(k * (1.0 - y)) / std::sinh(k)), 0.0};
    });
  const int periods = start_periodic ? 2 : 4;
  double e = 0.0;
  for (int n = 1; n <= periods * steps_per_period; ++n) {
    const double t = n * dt;
    s.stokes_step(t);
    s.advection_step(t);
    if (n <= (periods - 1) * steps_per_period) continue;
    for (int id = 0; id < s.mesh().n_nodes(); ++id) {
      const double y = s.mesh().node_coordinates(id)[1];
      const double exact = std::imag(std::exp(std::complex<double>(0.0, omega * t)) *
                                     std::sinh(k * (1.0 - y)) / std::sinh(k));
      e = std::max(e, std::abs(s.velocity_x()[id] - exact));
    }
  }
  return e;
}

TEST(OscillatingWall, SineModulatedWallGivesStokesSecondProblem) {
  // Backward Euler in time: the error falls as dt (observed order in [0.8, 1.3]) and is a
  // few per cent of U at 100 steps per period (omega dt = 0.063).
  const double e1 = oscillating_wall_error(100), e2 = oscillating_wall_error(200);
  std::printf(
      "oscillating wall: max nodal error / U over a period %.3e (T/dt = 100), %.3e (200), "
      "order %.2f\n",
      e1, e2, test::order(e1, e2));
  EXPECT_LT(e2, 0.03);
  EXPECT_GT(test::order(e1, e2), 0.8);
  EXPECT_LT(test::order(e1, e2), 1.3);
}

TEST(OscillatingWall, Bdf2IsSecondOrderInTime) {
  // The same problem with fluid.time_scheme = "bdf2" (BDF2, Boukir et al. 1997; the transport
  // is exact here: u depends on y only and v = 0), started from the periodic state (from rest
  // the start-up transient, 4e-4 after four periods, would be the floor): the error falls as
  // dt^2.
  std::vector<double> e;
  for (int steps : {20, 40, 80}) e.push_back(oscillating_wall_error(steps, "bdf2", 64, true));
  const double o1 = test::order(e[0], e[1]), o2 = test::order(e[1], e[2]);
  std::printf(
      "oscillating wall, bdf2, h = 1/64: max nodal error / U %.3e (T/dt = 20), %.3e (40), "
      "%.3e (80); orders %.2f %.2f\n",
      e[0], e[1], e[2], o1, o2);
  const double e_split = oscillating_wall_error(80, "splitting", 64, true);
  std::printf("oscillating wall, splitting, h = 1/64, T/dt = 80: %.3e\n", e_split);
  EXPECT_GT(o1, 1.8);
  EXPECT_GT(o2, 1.7);
  EXPECT_LT(o1, 2.3);
  EXPECT_LT(e[2], 0.1 * e_split);
}

TEST(TaylorGreen, Bdf2CharacteristicsAreSecondOrderInTime) {
  // The Re 100 vortex of the previous test on a fixed mesh (h = 1/64), to t = 0.5 with dt
  // halved from 0.04 to 0.005: the time error alone is the difference of successive runs on the
  // same mesh, ||u_dt - u_dt/2|| (the spatial error, 4e-3 of the exact solution here,
  // cancels). bdf2 (Boukir et al. 1997) against the seed's splitting (alpha = beta = 1/2).
  const double nu = 0.01, k2 = 4.0 * pi * pi, T = 0.5;
  const int n = 64;
  const std::vector<double> dts{0.04, 0.02, 0.01, 0.005};
  std::vector<double> orders[2], to_exact[2];
  for (int scheme = 0; scheme < 2; ++scheme) {
    std::vector<Eigen::VectorXd> ux, uy;
    for (double dt : dts) {
      FluidOptions o = torus(n, nu);
      o.time_scheme = scheme == 0 ? "splitting" : "bdf2";
      o.alpha = scheme == 0 ? 0.5 : 1.0;
      o.beta = 1.0 - o.alpha;
      FluidSolver s(o, dt);
      s.set_initial_velocity(TaylorGreen{1.0});
      const int steps = static_cast<int>(std::lround(T / dt));
      for (int m = 1; m <= steps; ++m) {
        s.stokes_step(m * dt);
        s.advection_step(m * dt);
      }
      const double decay = std::exp(-nu * k2 * 2.0 * T);
      const TaylorGreen exact{decay};
      const double eu = test::l2_error(s.mesh(), s.velocity_x(),
                                       [&](double x, double y) { return exact(x, y)[0]; });
      const double ev = test::l2_error(s.mesh(), s.velocity_y(),
                                       [&](double x, double y) { return exact(x, y)[1]; });
      to_exact[scheme].push_back(std::hypot(eu, ev) / std::sqrt(0.5) / decay);
      ux.push_back(s.velocity_x());
      uy.push_back(s.velocity_y());
    }
    std::vector<double> d;
    for (std::size_t i = 0; i + 1 < dts.size(); ++i)
      d.push_back(std::hypot((ux[i] - ux[i + 1]).norm(), (uy[i] - uy[i + 1]).norm()));
    for (std::size_t i = 0; i + 1 < d.size(); ++i)
      orders[scheme].push_back(test::order(d[i], d[i + 1]));
    std::printf(
        "Taylor-Green Re 100, %s, h = 1/%d: relative L2 error to the exact vortex %.3e %.3e "
        "%.3e %.3e (dt = 0.04 ... 0.005); observed orders in dt %.2f %.2f\n",
        scheme == 0 ? "splitting" : "bdf2", n, to_exact[scheme][0], to_exact[scheme][1],
        to_exact[scheme][2], to_exact[scheme][3], orders[scheme][0], orders[scheme][1]);
  }
  EXPECT_GT(orders[0][1], 0.8);  // splitting: first order
  EXPECT_LT(orders[0][1], 1.3);
  EXPECT_GT(orders[1][0], 1.7);  // bdf2: second order
  EXPECT_GT(orders[1][1], 1.7);
  EXPECT_LT(to_exact[1][1], 0.2 * to_exact[0][1]);  // dt = 0.02
}

TEST(PeriodicBox, StokesSubStepConservesMomentum) {
  // Doubly periodic, no gravity: 1^T K = 0 and 1^T B^T = 0 (no boundary), so the Stokes
  // sub-step (Eq. 28) keeps int rho u = 1^T M u to round-off. The characteristics sub-step is
  // not conservative (semi-Lagrangian interpolation), so the whole step keeps it only to the
  // interpolation error: measured below and reported, not asserted at round-off.
  FluidOptions o = torus(16, 0.02);
  o.alpha = 1.0;
  o.beta = 0.0;
  FluidSolver s(o, 0.01);
  // A shear wave plus a mean flow (1, 0.5): momentum (1, 0.5) per unit area.
  s.set_initial_velocity([](double x, double y) -> std::array<double, 2> {
    return {1.0 + 0.3 * std::sin(2 * pi * y), 0.5 + 0.2 * std::sin(2 * pi * x)};
  });
  const auto& m = s.operators().lumped_mass();
  const double px0 = m.dot(s.velocity_x()), py0 = m.dot(s.velocity_y());
  double drift_stokes = 0.0, drift_step = 0.0;
  for (int k = 1; k <= 20; ++k) {
    const double bx = m.dot(s.velocity_x()), by = m.dot(s.velocity_y());
    s.stokes_step(k * 0.01);
    drift_stokes = std::max(
        {drift_stokes, std::abs(m.dot(s.velocity_x()) - bx), std::abs(m.dot(s.velocity_y()) - by)});
    s.advection_step(k * 0.01);
    drift_step = std::max(
        {drift_step, std::abs(m.dot(s.velocity_x()) - px0), std::abs(m.dot(s.velocity_y()) - py0)});
  }
  std::printf("periodic box momentum: Stokes sub-step drift %.2e, whole step %.2e (of 1)\n",
              drift_stokes, drift_step);
  EXPECT_NEAR(px0, 1.0, 1e-12);
  EXPECT_LT(drift_stokes, 1e-12);
}

/// The viscous-regime torus of the held tests (nu dt / h^2 = 10, alpha = 1) carrying a shear
/// wave, and the nodes strictly inside the disk r < 0.2 at its centre.
FluidOptions held_torus() {
  FluidOptions o = torus(32, 1.0);
  o.alpha = 1.0;
  o.beta = 0.0;
  return o;
}

void shear_wave(FluidSolver& f) {
  f.set_initial_velocity([](double x, double y) -> std::array<double, 2> {
    return {0.3 * std::sin(2 * pi * y), 0.2 * std::sin(2 * pi * x)};
  });
}

std::vector<int> centre_disk_nodes(const StructuredMesh& mesh) {
  std::vector<int> nodes;
  for (int n = 0; n < mesh.n_nodes(); ++n) {
    const auto xy = mesh.node_coordinates(n);
    if (std::hypot(xy[0] - 0.5, xy[1] - 0.5) < 0.2) nodes.push_back(n);
  }
  return nodes;
}

TEST(PeriodicBox, HeldNodesKeepTheirValuesAndTheirForceIsTheMomentumTheyGive) {
  // The fluid nodes inside a disk (r = 0.2) held at a rigid motion (1, 0) cm/s + 2 rad/s
  // (FluidSolver::set_held_velocity: how the coupler holds a body of prescribed motion), in
  // the doubly periodic box of the test above, viscous regime (nu dt / h^2 = 10). Without
  // walls the only force on the fluid is the held nodes', so the Stokes sub-step's momentum
  // change is their force times dt to round-off. The hole-aware preconditioner
  // (StokesSolver.hpp) keeps the Uzawa iterations near those of the box without the hole.
  FluidSolver plain(held_torus(), 0.01);
  FluidSolver s(held_torus(), 0.01);
  shear_wave(plain);
  shear_wave(s);
  const auto& mesh = s.mesh();
  const std::vector<int> nodes = centre_disk_nodes(mesh);
  std::vector<double> vx, vy;
  for (int n : nodes) {
    const auto xy = mesh.node_coordinates(n);
    vx.push_back(1.0 - 2.0 * (xy[1] - 0.5));
    vy.push_back(2.0 * (xy[0] - 0.5));
  }
  const Eigen::VectorXd hx = Eigen::Map<Eigen::VectorXd>(vx.data(), vx.size());
  const Eigen::VectorXd hy = Eigen::Map<Eigen::VectorXd>(vy.data(), vy.size());
  EXPECT_THROW(
      s.set_held_velocity({nodes[0], nodes[0]}, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)),
      std::invalid_argument);
  EXPECT_EQ(s.held_force_x().size(), 0);
  const auto& m = s.operators().lumped_mass();
  double held_error = 0.0, balance = 0.0, scale = 0.0;
  int iterations = 0, plain_iterations = 0;
  for (int k = 1; k <= 3; ++k) {
    s.set_held_velocity(nodes, hx, hy);
    const double bx = m.dot(s.velocity_x()), by = m.dot(s.velocity_y());
    s.stokes_step(k * 0.01);
    plain.stokes_step(k * 0.01);
    iterations = std::max(iterations, s.statistics().stokes_iterations);
    plain_iterations = std::max(plain_iterations, plain.statistics().stokes_iterations);
    const double fx = s.held_force_x().sum(), fy = s.held_force_y().sum();
    balance = std::max({balance, std::abs((m.dot(s.velocity_x()) - bx) / 0.01 - fx),
                        std::abs((m.dot(s.velocity_y()) - by) / 0.01 - fy)});
    scale = std::max({scale, std::abs(fx), std::abs(fy)});
    s.advection_step(k * 0.01);
    plain.advection_step(k * 0.01);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      held_error = std::max({held_error, std::abs(s.velocity_x()[nodes[i]] - vx[i]),
                             std::abs(s.velocity_y()[nodes[i]] - vy[i])});
  }
  std::printf(
      "held disk: |u - held| %.1e, momentum balance %.2e of %.3e dyn/cm; Uzawa "
      "iterations %d (box without the hole %d); velocity blocks built again %lld time(s)\n",
      held_error, balance, scale, iterations, plain_iterations,
      s.statistics().velocity_block_builds);
  EXPECT_EQ(held_error, 0.0);
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(balance, 1e-10 * scale);
  EXPECT_LE(iterations, 2 * plain_iterations);
  EXPECT_EQ(s.statistics().velocity_block_builds, 1);  // the same nodes: built once
}

TEST(PeriodicBox, HeldResponsesSuperposeToTheStepOfOtherHeldValues) {
  // The Stokes sub-step is linear in the held values (FluidSolver::solve_held_response: how
  // the held coupling moves a free body's held velocity, coupler/Scene.hpp): a step with the
  // disk of the test above held at v0, plus the response to v1 - v0, is the step held at v1,
  // in velocity, pressure and the held nodes' forces, to the solver's tolerance; and the
  // advection sub-step then keeps v1 at the held nodes.
  FluidSolver a(held_torus(), 0.01);
  FluidSolver b(held_torus(), 0.01);
  shear_wave(a);
  shear_wave(b);
  const auto& mesh = a.mesh();
  const std::vector<int> nodes = centre_disk_nodes(mesh);
  std::vector<double> v0x(nodes.size(), 0.1), v0y(nodes.size(), -0.2), v1x, v1y;
  for (int n : nodes) {
    const auto xy = mesh.node_coordinates(n);
    v1x.push_back(1.0 - 2.0 * (xy[1] - 0.5));
    v1y.push_back(2.0 * (xy[0] - 0.5));
  }
  auto vec = [](std::vector<double>& v) { return Eigen::Map<Eigen::VectorXd>(v.data(), v.size()); };
  a.set_held_velocity(nodes, vec(v0x), vec(v0y));
  b.set_held_velocity(nodes, vec(v1x), vec(v1y));
  a.stokes_step(0.01);
  b.stokes_step(0.01);
  FluidSolver::HeldResponse r;
  const int iterations = a.solve_held_response(vec(v1x) - vec(v0x), vec(v1y) - vec(v0y), r);
  a.add_held_response(r, 1.0);
  const double du = std::max((a.velocity_x() - b.velocity_x()).cwiseAbs().maxCoeff(),
                             (a.velocity_y() - b.velocity_y()).cwiseAbs().maxCoeff());
  const double dp = (a.pressure() - b.pressure()).cwiseAbs().maxCoeff();
  const double df = std::max((a.held_force_x() - b.held_force_x()).cwiseAbs().maxCoeff(),
                             (a.held_force_y() - b.held_force_y()).cwiseAbs().maxCoeff());
  const double fs =
      std::max(b.held_force_x().cwiseAbs().maxCoeff(), b.held_force_y().cwiseAbs().maxCoeff());
  const double ps = b.pressure().cwiseAbs().maxCoeff();
  a.advection_step(0.01);
  double kept = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    kept = std::max({kept, std::abs(a.velocity_x()[nodes[i]] - v1x[i]),
                     std::abs(a.velocity_y()[nodes[i]] - v1y[i])});
  std::printf(
      "held response (%d Uzawa iterations): superposed - direct: velocity %.1e cm/s, "
      "pressure %.1e of %.2e, held force %.1e of %.2e; held values after transport %.1e\n",
      iterations, du, dp, ps, df, fs, kept);
  EXPECT_GT(iterations, 0);
  EXPECT_LT(du, 1e-6);  // solver_tol 1e-8 relative (FluidOptions), speeds O(1)
  EXPECT_LT(dp, 1e-6 * ps);
  EXPECT_LT(df, 1e-6 * fs);
  EXPECT_LT(kept, 1e-14);
  FluidSolver::HeldResponse wrong;
  EXPECT_THROW(a.solve_held_response(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), wrong),
               std::invalid_argument);
  EXPECT_THROW(a.add_held_response(wrong, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dlm::fluid
