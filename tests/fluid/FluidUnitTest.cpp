// Unit tests of the fluid module: mesh, point location, operators, interpolation, registries,
// failures and restart. No particle.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fluid/AdvectionScheme.hpp"
#include "fluid/FluidFailure.hpp"
#include "fluid/FluidOperators.hpp"
#include "fluid/FluidSolver.hpp"
#include "fluid/MemoryEstimate.hpp"
#include "fluid/PressurePoissonSolver.hpp"
#include "fluid/Rheology.hpp"
#include "fluid/StructuredMesh.hpp"
#include "fluid/WallConditions.hpp"

namespace dlm::fluid {
namespace {

TEST(StructuredMesh, CountsAndNumbering) {
  const StructuredMesh m(2.0, 8.0, 0.25);
  EXPECT_EQ(m.nx(), 8);
  EXPECT_EQ(m.ny(), 32);
  EXPECT_EQ(m.n_nodes(), 9 * 33);
  EXPECT_EQ(m.n_triangles(), 2 * 8 * 32);
  const int id = m.node_id(3, 7);
  EXPECT_EQ(id, 7 * 9 + 3);
  EXPECT_EQ(m.node_i(id), 3);
  EXPECT_EQ(m.node_j(id), 7);
  EXPECT_DOUBLE_EQ(m.node_coordinates(id)[0], 0.75);
  EXPECT_DOUBLE_EQ(m.node_coordinates(id)[1], 1.75);
  EXPECT_EQ(m.boundary_flags(m.node_id(0, 0)),
            StructuredMesh::bottom_flag | StructuredMesh::left_flag);
  EXPECT_EQ(m.boundary_flags(m.node_id(8, 5)), StructuredMesh::right_flag);
  EXPECT_FALSE(m.on_boundary(m.node_id(1, 1)));
  const auto tri = m.triangle(2 * (7 * 8 + 3) + 1);  // upper-left of cell (3,7)
  EXPECT_EQ(tri[0], m.node_id(3, 7));
  EXPECT_EQ(tri[1], m.node_id(4, 8));
  EXPECT_EQ(tri[2], m.node_id(3, 8));
  EXPECT_EQ(m.triangle_connectivity().size(), 3u * m.n_triangles());
  EXPECT_THROW(StructuredMesh(2.0, 8.0, 0.3), std::invalid_argument);
}

TEST(StructuredMesh, PressureMeshNestsInVelocityMesh) {
  const StructuredMesh v(1.0, 2.0, 1.0 / 16.0);
  const StructuredMesh p(1.0, 2.0, 1.0 / 8.0);
  EXPECT_EQ(p.nx() * 2, v.nx());
  // Every fine triangle's vertices lie in the closure of the coarse triangle holding its centroid
  // (barycentric weights of the vertices >= 0): each 2h triangle is exactly four h triangles.
  for (int t = 0; t < v.n_triangles(); ++t) {
    const auto tri = v.triangle(t);
    double cx = 0, cy = 0;
    for (int k : tri) {
      cx += v.node_coordinates(k)[0] / 3;
      cy += v.node_coordinates(k)[1] / 3;
    }
    const int coarse = p.locate(cx, cy).triangle;
    for (int k : tri) {
      const auto xy = v.node_coordinates(k);
      const auto loc = p.locate(xy[0], xy[1]);
      if (loc.triangle != coarse) {
        // A vertex on the coarse triangle's boundary may be located in a neighbour; its weights
        // in `coarse` must still be >= 0: check via the point nudged towards the centroid.
        const auto in = p.locate(xy[0] + 1e-9 * (cx - xy[0]), xy[1] + 1e-9 * (cy - xy[1]));
        ASSERT_EQ(in.triangle, coarse);
      }
    }
  }
}

TEST(StructuredMesh, LocateIsExactAndConventional) {
  const StructuredMesh m(2.0, 1.0, 0.125);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> ux(0.0, 2.0), uy(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double x = ux(gen), y = uy(gen);
    const auto loc = m.locate(x, y);
    double sx = 0, sy = 0, sw = 0;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(loc.weights[a], -1e-14);
      sw += loc.weights[a];
      sx += loc.weights[a] * m.node_coordinates(loc.nodes[a])[0];
      sy += loc.weights[a] * m.node_coordinates(loc.nodes[a])[1];
    }
    EXPECT_NEAR(sw, 1.0, 1e-14);
    EXPECT_NEAR(sx, x, 1e-13);
    EXPECT_NEAR(sy, y, 1e-13);
    EXPECT_EQ(m.triangle(loc.triangle), loc.nodes);
  }
  // On a vertical edge shared by cells 2 and 3 of row 0: the larger cell index.
  EXPECT_EQ(m.locate(0.25, 0.01).triangle / 2, 2);
  // On the diagonal: lower-right triangle.
  EXPECT_EQ(m.locate(0.0625, 0.0625).triangle % 2, 0);
  // The right/top corner belongs to the last cell; a node has weight 1.
  const auto c = m.locate(2.0, 1.0);
  EXPECT_EQ(c.triangle / 2, m.nx() * m.ny() - 1);
  EXPECT_THROW(m.locate(2.01, 0.5), std::out_of_range);
  EXPECT_THROW(m.locate(0.5, -1e-3), std::out_of_range);
  EXPECT_NO_THROW(m.locate(2.0 + 1e-13, 0.5));
  EXPECT_EQ(m.locate_clamped(5.0, 0.5).nodes, m.locate(2.0, 0.5).nodes);
}

TEST(FluidOperators, MassStiffnessDivergence) {
  const double lx = 2.0, ly = 1.0, h = 0.125;
  const StructuredMesh v(lx, ly, h), p(lx, ly, 2 * h);
  const FluidOperators ops(v, p);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(v.n_nodes());
  EXPECT_NEAR(one.dot(ops.mass() * one), lx * ly, 1e-13);  // int 1 = area
  EXPECT_NEAR(ops.lumped_mass().sum(), lx * ly, 1e-13);
  EXPECT_NEAR(ops.lumped_mass()[v.node_id(3, 3)], h * h, 1e-15);           // interior hat: 6 h^2/6
  EXPECT_NEAR(ops.lumped_mass()[v.node_id(0, 0)], h * h / 3, 1e-15);       // 2 triangles
  EXPECT_NEAR(ops.lumped_mass()[v.node_id(v.nx(), 0)], h * h / 6, 1e-15);  // 1 triangle
  EXPECT_NEAR(ops.pressure_lumped_mass().sum(), lx * ly, 1e-13);
  Eigen::VectorXd x(v.n_nodes()), y(v.n_nodes());
  for (int n = 0; n < v.n_nodes(); ++n) {
    x[n] = v.node_coordinates(n)[0];
    y[n] = v.node_coordinates(n)[1];
  }
  // int x y = lx^2 ly^2 / 4 is exact for the P1 mass (x, y in the P1 space).
  EXPECT_NEAR(x.dot(ops.mass() * y), lx * lx * ly * ly / 4, 1e-12);
  EXPECT_LT((ops.stiffness() * one).cwiseAbs().maxCoeff(), 1e-13);
  // K x vanishes at interior nodes (linear fields are discrete harmonic).
  const Eigen::VectorXd kx = ops.stiffness() * x;
  for (int n = 0; n < v.n_nodes(); ++n)
    if (!v.on_boundary(n)) {
      EXPECT_NEAR(kx[n], 0.0, 1e-13);
    }
  // B_x x = int psi_q (div of (x, 0) is 1); B_y x = 0.
  EXPECT_LT((ops.divergence_x() * x - ops.pressure_lumped_mass()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((ops.divergence_y() * x).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((ops.divergence_y() * y - ops.pressure_lumped_mass()).cwiseAbs().maxCoeff(), 1e-14);
  // B^T 1 vanishes at interior velocity nodes (ker B0^T = constants).
  const Eigen::VectorXd bt1 = ops.divergence_x().transpose() * Eigen::VectorXd::Ones(p.n_nodes());
  for (int n = 0; n < v.n_nodes(); ++n)
    if (!v.on_boundary(n)) {
      EXPECT_NEAR(bt1[n], 0.0, 1e-14);
    }
}

FluidOptions small_box(double lx = 1.0, double ly = 1.0, double h = 1.0 / 16) {
  FluidOptions o;
  o.lx = lx;
  o.ly = ly;
  o.h = h;
  o.viscosity = 0.01;
  o.gravity = {0.0, 0.0};
  return o;
}

TEST(FluidSolver, SampleReproducesLinearFields) {
  FluidSolver s(small_box(), 0.01);
  auto& u = s.velocity_x();
  auto& v = s.velocity_y();
  for (int n = 0; n < s.mesh().n_nodes(); ++n) {
    const auto xy = s.mesh().node_coordinates(n);
    u[n] = 2.0 + 3.0 * xy[0] - xy[1];
    v[n] = -1.5;
  }
  s.pressure().setConstant(4.0);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double x = d(gen), y = d(gen);
    const auto r = s.sample(x, y);
    EXPECT_NEAR(r.u, 2.0 + 3.0 * x - y, 1e-13);
    EXPECT_NEAR(r.v, -1.5, 1e-14);
    EXPECT_NEAR(r.p, 4.0, 1e-14);
  }
  EXPECT_THROW(s.sample(1.5, 0.5), std::out_of_range);
}

TEST(Advection, TransportIsExactForLinearFieldsAndUniformFlow) {
  const StructuredMesh v(1.0, 1.0, 1.0 / 16), p(1.0, 1.0, 1.0 / 8);
  const double dt = 0.1, c = 0.7;  // Courant 0.7 * 0.1 * 16 = 1.12
  for (const auto& entry : advection_registry().entries()) {
    const std::string& name = entry.name;
    const auto scheme = make_advection_scheme(name, v, p);
    EXPECT_EQ(scheme->name(), name);
    // Transported field f = x + 2 y carried by a uniform velocity: not possible with one field
    // (the velocity transports itself), so transport u = (c, c y') with u_y constant: the foot
    // is x - dt (c, c) and the transported x-component (constant) stays c.
    Eigen::VectorXd ux = Eigen::VectorXd::Constant(v.n_nodes(), c);
    Eigen::VectorXd uy = Eigen::VectorXd::Constant(v.n_nodes(), c);
    Eigen::VectorXd ox, oy;
    scheme->transport(ux, uy, dt, ox, oy);
    EXPECT_LT((ox.array() - c).abs().maxCoeff(), 1e-14) << name;
    // A shear u = (y, 0): the foot of node (x, y) is (x - dt y, y), u there is y: unchanged.
    for (int n = 0; n < v.n_nodes(); ++n) ux[n] = v.node_coordinates(n)[1];
    uy.setZero();
    scheme->transport(ux, uy, dt, ox, oy);
    EXPECT_LT((ox - ux).cwiseAbs().maxCoeff(), 1e-14) << name;
    EXPECT_LT(oy.cwiseAbs().maxCoeff(), 1e-14) << name;
    // u = (x, 0) (compressible, for the kinematics only): midpoint foot x (1 - dt + dt^2/2).
    for (int n = 0; n < v.n_nodes(); ++n) ux[n] = v.node_coordinates(n)[0];
    scheme->transport(ux, uy, dt, ox, oy);
    for (int n = 0; n < v.n_nodes(); ++n)
      EXPECT_NEAR(ox[n], ux[n] * (1.0 - dt + 0.5 * dt * dt), 1e-14) << name;
  }
  EXPECT_THROW(make_advection_scheme("upwind", v, p), std::invalid_argument);
  try {
    make_advection_scheme("upwind", v, p);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("characteristics-p1"), std::string::npos);
  }
}

TEST(Advection, MacroElementInterpolationIsQuadratic) {
  // u = (0.25, x^2): the foot of node (x, y) is (x - 0.25 dt, y - ...), and u_y = x^2 does not
  // depend on y, so the exact transported u_y is (x - 0.25 dt)^2 (x clamped at the wall).
  // The clipped P2 macro-element interpolation reproduces it (x^2 is monotone: no clipping);
  // P1 interpolation does not.
  const StructuredMesh v(1.0, 1.0, 1.0 / 8), p(1.0, 1.0, 1.0 / 4);
  Eigen::VectorXd ux = Eigen::VectorXd::Constant(v.n_nodes(), 0.25);
  Eigen::VectorXd uy(v.n_nodes());
  for (int n = 0; n < v.n_nodes(); ++n) uy[n] = std::pow(v.node_coordinates(n)[0], 2);
  const double dt = 0.3;
  auto max_error = [&](const std::string& name) {
    Eigen::VectorXd ox, oy;
    make_advection_scheme(name, v, p)->transport(ux, uy, dt, ox, oy);
    double e = 0;
    for (int n = 0; n < v.n_nodes(); ++n) {
      const double xf = std::max(0.0, v.node_coordinates(n)[0] - 0.25 * dt);
      e = std::max(e, std::abs(oy[n] - xf * xf));
    }
    return e;
  };
  EXPECT_LT(max_error("characteristics"), 1e-14);
  EXPECT_GT(max_error("characteristics-p1"), 1e-3);  // P1 error h^2/4 = 3.9e-3 at mid-cell
}

TEST(Registries, RheologyAndNamesThrowListingValidOnes) {
  const auto& r = rheology_registry().entries();
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r[0].name, "newtonian");
  FluidOptions o = small_box();
  const auto model = make_rheology(o);
  EXPECT_EQ(model->name(), "newtonian");
  EXPECT_EQ(model->n_state_values(), 0u);  // a Newtonian run allocates no stress field
  EXPECT_DOUBLE_EQ(model->implicit_viscosity(), 0.01);
  o.rheology.name = "herschel-bulkley";
  try {
    make_rheology(o);
    FAIL() << "unknown rheology accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("newtonian"), std::string::npos);
  }
  o = small_box();
  o.walls[0].profile = "cubic";
  EXPECT_THROW(FluidSolver(o, 0.01), std::invalid_argument);
}

TEST(WallConditions, RegularisedLidAndItsSmoothStartUp) {
  // The lid of the viscoelastic cavity (Fattal & Kupferman 2005): u = 8 [1 + tanh(8 (t - 1/2))]
  // x^2 (1 - x)^2 = U 16 x^2 (1 - x)^2 (1 + tanh(8 (t / T - 1/2))) / 2 with U = 1, T = 1 s.
  std::array<WallVelocity, 4> w{};
  w[static_cast<int>(Side::top)] = {1.0, 0.0, "quartic", "velocity", "tanh", 1.0};
  const WallConditions walls(w);
  EXPECT_TRUE(walls.time_dependent());
  const StructuredMesh mesh(1.0, 1.0, 1.0 / 8);
  for (int i = 0; i <= 8; ++i) {
    const int node = mesh.node_id(i, 8);
    const double x = i / 8.0;
    for (double t : {0.0, 0.25, 0.5, 2.0}) {
      const double exact = 8.0 * (1.0 + std::tanh(8.0 * (t - 0.5))) * x * x * (1 - x) * (1 - x);
      EXPECT_NEAR(walls.value(mesh, node, t)[0], exact, 1e-15) << x << " " << t;
      EXPECT_EQ(walls.value(mesh, node, t)[1], 0.0);
    }
  }
  EXPECT_NEAR(walls.value(mesh, mesh.node_id(4, 8), 0.5)[0], 0.5, 1e-15);  // half way at T/2
  EXPECT_EQ(walls.value(mesh, mesh.node_id(0, 8), 2.0)[0], 0.0);           // no jump at the corners
}

TEST(FluidSolver, RejectsBadOptionsAndNetFlux) {
  FluidOptions o = small_box(1.0, 1.0, 1.0 / 15);  // odd cell count: no 2h pressure mesh
  EXPECT_THROW(FluidSolver(o, 0.01), std::invalid_argument);
  o = small_box();
  EXPECT_THROW(FluidSolver(o, -0.01), std::invalid_argument);
  o.walls[static_cast<int>(Side::left)] = {1.0, 0.0, "parabolic"};  // inflow without outflow
  EXPECT_THROW(FluidSolver(o, 0.01), std::invalid_argument);
  o.walls[static_cast<int>(Side::right)] = {1.0, 0.0, "parabolic"};
  EXPECT_NO_THROW(FluidSolver(o, 0.01));
}

TEST(FluidSolver, NumericalFailuresThrowFluidFailure) {
  FluidOptions o = small_box();
  o.walls[static_cast<int>(Side::top)].u = 1.0;
  {
    FluidSolver s(o, 0.01);
    s.velocity_x()[s.mesh().node_id(5, 5)] = std::nan("");
    EXPECT_THROW(s.stokes_step(0.01), FluidFailure);
  }
  {
    o.max_iterations = 1;
    o.solver_tol = 1e-12;
    FluidSolver s(o, 0.01);
    EXPECT_THROW(s.stokes_step(0.01), FluidFailure);
  }
}

void restart_continues_bit_for_bit(const std::string& scheme);

TEST(FluidSolver, RestartContinuesBitForBit) {
  for (const char* scheme : {"splitting", "bdf2"}) restart_continues_bit_for_bit(scheme);
}

void restart_continues_bit_for_bit(const std::string& scheme) {
  SCOPED_TRACE(scheme);
  FluidOptions o = small_box();
  o.walls[static_cast<int>(Side::top)].u = 1.0;
  o.gravity = {0.0, -981.0};
  o.time_scheme = scheme;
  if (scheme == "bdf2") {  // the state carries u^{n-1}
    o.alpha = 1.0;
    o.beta = 0.0;
  }
  const double dt = 0.05;
  FluidSolver a(o, dt);
  FluidState at5;
  for (int n = 1; n <= 10; ++n) {
    a.stokes_step(n * dt);
    a.advection_step(n * dt);
    if (n == 5) at5 = a.state();
  }
  FluidSolver b(o, dt);
  b.set_state(at5);
  for (int n = 6; n <= 10; ++n) {
    b.stokes_step(n * dt);
    b.advection_step(n * dt);
  }
  EXPECT_EQ((a.velocity_x() - b.velocity_x()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.velocity_y() - b.velocity_y()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.pressure() - b.pressure()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(a.velocity_x().cwiseAbs().maxCoeff(), 0.5);  // something did happen
  FluidState wrong = at5;
  wrong.p.resize(3);
  EXPECT_THROW(b.set_state(wrong), std::invalid_argument);
  EXPECT_EQ(at5.prev_ux.size() != 0, scheme == "bdf2");  // u^{n-1} only where it is used
  EXPECT_GE(estimate_memory_bytes(o), a.memory_bytes());
}

TEST(FluidSolver, HydrostaticRestStaysAtRest) {
  // Fluid at rest under gravity in a closed box: the pressure balances rho g exactly
  // (rho g y is in the P1 pressure space), the velocity stays zero to solver tolerance.
  FluidOptions o = small_box(1.0, 2.0, 1.0 / 16);
  o.gravity = {0.0, -981.0};
  o.solver_tol = 1e-12;  // the velocity error is ~ tol * g dt (the zero-pressure velocity)
  FluidSolver s(o, 0.01);
  for (int n = 1; n <= 3; ++n) {
    s.stokes_step(n * 0.01);
    s.advection_step(n * 0.01);
  }
  EXPECT_LT(s.velocity_x().cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(s.velocity_y().cwiseAbs().maxCoeff(), 1e-9);
  // p = -rho g (y - 1) with zero mean over [0,2]: p(y) = 981 (1 - y).
  for (double y : {0.0, 0.5, 1.7}) EXPECT_NEAR(s.sample(0.3, y).p, 981.0 * (1.0 - y), 1e-6);
  EXPECT_GE(estimate_memory_bytes(o), s.memory_bytes());
}

}  // namespace
}  // namespace dlm::fluid

namespace dlm::fluid {
namespace {

/// Runs n steps of a lid-driven box under gravity with the given velocity-block solver.
/// method "cg": "auto" on the structured path with the diagonal-CG threshold raised so that it
/// is taken whatever the block's condition.
FluidState run_box(const std::string& method, double eta, double dt, int n_steps,
                   bool* used_multigrid, std::array<bool, 2> periodic = {false, false},
                   bool* used_cg = nullptr) {
  FluidOptions o = small_box(1.0, 2.0, 1.0 / 32);
  o.periodic = periodic;
  o.viscosity = eta;
  o.gravity = {0.0, -981.0};
  o.walls[static_cast<int>(Side::top)].u = 1.0;
  o.solver_tol = 1e-10;
  o.velocity_solver.name = method == "cg" ? "auto" : method;
  if (method == "cg") {
    o.velocity_solver.parameters.set("multigrid_min_nodes", 0);
    o.velocity_solver.parameters.set("cg_max_condition", 1e12);
  }
  o.n_threads = 1;
  FluidSolver s(o, dt);
  s.set_initial_velocity([](double x, double y) -> std::array<double, 2> {
    const double pi = std::acos(-1.0);  // curl of sin^2(pi x) sin^2(pi y / 2)
    return {0.5 * pi * std::pow(std::sin(pi * x), 2) * std::sin(pi * y),
            -pi * std::sin(2 * pi * x) * std::pow(std::sin(0.5 * pi * y), 2)};
  });
  for (int n = 1; n <= n_steps; ++n) {
    s.stokes_step(n * dt);
    s.advection_step(n * dt);
  }
  *used_multigrid = s.stokes_solver().velocity_block().uses_multigrid() ||
                    s.stokes_solver().velocity_block().uses_petsc();
  if (used_cg) *used_cg = s.stokes_solver().velocity_block().uses_diagonal_cg();
  return s.state();
}

TEST(VelocityBlock, MultigridMatchesCholeskyToSolverTolerance) {
  // Mass-dominated (Case A-like) and viscous-dominated (dt eta / h^2 = 10) blocks: the
  // multigrid-CG path must reproduce the factored one to the solver tolerance, with walls and
  // with the ghost columns/rows of periodic directions (VelocityMultigrid.hpp): x periodic with
  // the lid, y periodic, doubly periodic (no wall at all).
  for (const std::array<bool, 2> periodic :
       {std::array<bool, 2>{false, false}, std::array<bool, 2>{true, false},
        std::array<bool, 2>{false, true}, std::array<bool, 2>{true, true}})
    for (const auto& [eta, dt] : {std::pair{0.01, 0.01}, std::pair{1.0, 0.01}}) {
      bool mg = false;
      bool chol = true;
      bool cg_structured = false;
      bool cg = false;
      bool mg_is_cg = true;
      const FluidState a = run_box("cholesky", eta, dt, 4, &chol, periodic);
      const FluidState b = run_box("multigrid", eta, dt, 4, &mg, periodic, &mg_is_cg);
      const FluidState c = run_box("cg", eta, dt, 4, &cg_structured, periodic, &cg);
      EXPECT_FALSE(chol);
      EXPECT_TRUE(mg);
      EXPECT_FALSE(mg_is_cg);
      EXPECT_TRUE(cg_structured && cg);
      const double u_scale = std::max(a.ux.cwiseAbs().maxCoeff(), a.uy.cwiseAbs().maxCoeff());
      for (const auto& [name, x] : {std::pair<const char*, const FluidState*>{"multigrid", &b},
                                    std::pair<const char*, const FluidState*>{"diagonal CG", &c}}) {
        const double du =
            std::max((a.ux - x->ux).cwiseAbs().maxCoeff(), (a.uy - x->uy).cwiseAbs().maxCoeff());
        const double dp = (a.p - x->p).cwiseAbs().maxCoeff() / a.p.cwiseAbs().maxCoeff();
        std::printf(
            "periodic %d%d eta %.2f dt %.2f: %s vs Cholesky max |du| / |u| %.2e, "
            "|dp| / |p| %.2e\n",
            periodic[0], periodic[1], eta, dt, name, du / u_scale, dp);
        EXPECT_LT(du / u_scale, 1e-8);
        EXPECT_LT(dp, 1e-8);
      }
    }
}

TEST(VelocityBlock, PetscMatchesCholeskyToSolverTolerance) {
  // The distributed backend (PetscVelocityBlock.hpp) on one process: CG with the diagonal for
  // the mass-dominated block, with algebraic multigrid (hypre) for the viscous one (dt eta / h^2 =
  // 10), walled and doubly periodic: the same answer as the factored block to the solver tolerance.
  for (const std::array<bool, 2> periodic :
       {std::array<bool, 2>{false, false}, std::array<bool, 2>{true, true}})
    for (const auto& [eta, dt] : {std::pair{0.01, 0.01}, std::pair{1.0, 0.01}}) {
      bool chol = true;
      bool petsc = false;
      const FluidState a = run_box("cholesky", eta, dt, 4, &chol, periodic);
      const FluidState b = run_box("petsc", eta, dt, 4, &petsc, periodic);
      EXPECT_FALSE(chol);
      EXPECT_TRUE(petsc);
      const double u_scale = std::max(a.ux.cwiseAbs().maxCoeff(), a.uy.cwiseAbs().maxCoeff());
      const double du =
          std::max((a.ux - b.ux).cwiseAbs().maxCoeff(), (a.uy - b.uy).cwiseAbs().maxCoeff());
      const double dp = (a.p - b.p).cwiseAbs().maxCoeff() / a.p.cwiseAbs().maxCoeff();
      std::printf(
          "periodic %d%d eta %.2f dt %.2f: petsc vs Cholesky max |du| / |u| %.2e, "
          "|dp| / |p| %.2e\n",
          periodic[0], periodic[1], eta, dt, du / u_scale, dp);
      EXPECT_LT(du / u_scale, 1e-8);
      EXPECT_LT(dp, 1e-8);
    }
}

TEST(VelocityBlock, HeldUnknownsAreKeptOnEveryPath) {
  // Held unknowns (VelocityBlockSolver::set_held: the fluid inside a body of prescribed
  // motion) on every path, walled and x-periodic, mass-dominated (diagonal CG) and viscous
  // (multigrid-CG): the held values are kept exactly, the free rows meet A_FF x_F = b_F -
  // A_FH x_H to the tolerance, every path gives Cholesky's answer, and on the structured path
  // moving the hole builds nothing (the mask moves).
  using Method = VelocityBlockSolver::Method;
  for (const bool px : {false, true}) {
    const StructuredMesh v(1.0, 1.0, 1.0 / 48, {px, false}), p(1.0, 1.0, 1.0 / 24, {px, false});
    const FluidOperators ops(v, p);
    std::vector<char> dirichlet(static_cast<std::size_t>(v.n_nodes()), 0);
    for (int n = 0; n < v.n_nodes(); ++n) dirichlet[static_cast<std::size_t>(n)] = v.on_boundary(n);
    for (const double c_visc : {0.005, 1.0}) {
      VelocityBlockSolver chol(ops, dirichlet, 100.0, c_visc, Method::cholesky, 1e-12);
      VelocityBlockSolver mg(ops, dirichlet, 100.0, c_visc, Method::structured, 1e-12, 6.0);
      VelocityBlockSolver petsc(ops, dirichlet, 100.0, c_visc, Method::petsc, 1e-12, 6.0);
      ASSERT_TRUE(mg.uses_multigrid());
      EXPECT_EQ(mg.uses_diagonal_cg(), c_visc < 0.1);
      {  // the iterations without a hole, for comparison
        const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(mg.n_interior(), -1.0, 2.0);
        Eigen::VectorXd x, y;
        mg.solve_interior(b, -b, x, y, 1e-12);
        std::printf("periodic %d c_visc %.3f, no hole: %s iterations %lld\n", px, c_visc,
                    mg.uses_diagonal_cg() ? "diag-CG" : "mg-CG", mg.multigrid_iterations());
      }
      for (const double cx : {0.4, 0.97}) {  // the second disk straddles the (periodic) side
        std::vector<char> held(static_cast<std::size_t>(v.n_nodes()), 0);
        Eigen::VectorXd values = Eigen::VectorXd::Zero(v.n_nodes());
        int n_held = 0;
        for (int n = 0; n < v.n_nodes(); ++n) {
          const auto xy = v.node_coordinates(n);
          double dx = xy[0] - cx;
          if (px) dx -= std::round(dx);
          if (dirichlet[static_cast<std::size_t>(n)] || std::hypot(dx, xy[1] - 0.55) >= 0.2)
            continue;
          held[static_cast<std::size_t>(n)] = 1;
          values[n] = 1.0 - 2.0 * (xy[1] - 0.55);  // a rigid motion's x-component
          ++n_held;
        }
        EXPECT_TRUE(chol.set_held(held));
        EXPECT_FALSE(mg.set_held(held));
        EXPECT_TRUE(petsc.set_held(held));
        const Eigen::VectorXd bx = Eigen::VectorXd::LinSpaced(chol.n_interior(), -1.0, 2.0);
        const Eigen::VectorXd by = -bx;
        Eigen::VectorXd ref_x, ref_y;
        chol.hold(values, ref_x);
        chol.hold(-values, ref_y);
        chol.solve_interior(bx, by, ref_x, ref_y, 1e-12);
        for (const VelocityBlockSolver* s : {&chol, &mg, &petsc}) {
          const long long it0 = s->multigrid_iterations();
          Eigen::VectorXd x, y;
          s->hold(values, x);
          s->hold(-values, y);
          s->solve_interior(bx, by, x, y, 1e-12);
          double kept = 0.0;
          for (int k : s->held())
            kept = std::max({kept, std::abs(x[k] - values[s->interior_nodes()[k]]),
                             std::abs(y[k] + values[s->interior_nodes()[k]])});
          Eigen::VectorXd full = Eigen::VectorXd::Zero(s->n_nodes());
          s->extend(x, full);
          Eigen::VectorXd r = s->restrict(Eigen::VectorXd(s->full_matrix() * full)) - bx;
          for (int k : s->held()) r[k] = 0.0;
          const double dx = (x - ref_x).cwiseAbs().maxCoeff() / ref_x.cwiseAbs().maxCoeff();
          std::printf(
              "periodic %d c_visc %.3f disk at %.2f (%d held) %s: kept %.1e, free residual "
              "%.1e, against Cholesky %.1e, iterations %lld\n",
              px, c_visc, cx, n_held,
              s == &chol ? "cholesky"
              : s == &mg ? (mg.uses_diagonal_cg() ? "diag-CG" : "mg-CG")
                         : "petsc",
              kept, r.norm() / bx.norm(), dx, s->multigrid_iterations() - it0);
          EXPECT_GE(n_held, 150);  // pi r^2 / h^2 = 290 nodes, 162 where a wall cuts the disk
          EXPECT_EQ(kept, 0.0);
          EXPECT_LT(r.norm(), 1e-10 * bx.norm());
          EXPECT_LT(dx, 1e-9);
        }
      }
      // No held unknowns again: the plain solve.
      const std::vector<char> none(static_cast<std::size_t>(v.n_nodes()), 0);
      mg.set_held(none);
      EXPECT_TRUE(mg.held().empty());
    }
  }
}

TEST(VelocityBlock, OutflowSideOnTheDiagonalCgPath) {
  // A do-nothing (outflow) side's nodes are unknowns with rows of their own: the structured
  // path applies them apart from the stencil (CG with the diagonal only; a viscous block falls
  // back to Cholesky). Against Cholesky on the same block, with and without held unknowns next
  // to the open side, walled and x-periodic with an open top.
  using Method = VelocityBlockSolver::Method;
  for (const bool px : {false, true}) {
    const StructuredMesh v(2.0, 1.0, 1.0 / 32, {px, false}), p(2.0, 1.0, 1.0 / 16, {px, false});
    const FluidOperators ops(v, p);
    std::vector<char> dirichlet(static_cast<std::size_t>(v.n_nodes()), 0);
    int open = 0;
    for (int n = 0; n < v.n_nodes(); ++n) {
      const auto f = v.boundary_flags(n);
      const bool outflow = px ? f == StructuredMesh::top_flag : f == StructuredMesh::right_flag;
      dirichlet[static_cast<std::size_t>(n)] = f != 0 && !outflow;
      open += f != 0 && outflow;
    }
    EXPECT_EQ(open, px ? 64 : 31);
    VelocityBlockSolver viscous(ops, dirichlet, 100.0, 1.0, Method::structured, 1e-12, 6.0);
    EXPECT_FALSE(viscous.uses_multigrid());  // no hierarchy with open sides
    VelocityBlockSolver chol(ops, dirichlet, 100.0, 0.005, Method::cholesky, 1e-12);
    VelocityBlockSolver cg(ops, dirichlet, 100.0, 0.005, Method::structured, 1e-12, 6.0);
    ASSERT_TRUE(cg.uses_multigrid() && cg.uses_diagonal_cg());
    for (const bool hole : {false, true}) {
      std::vector<char> held(static_cast<std::size_t>(v.n_nodes()), 0);
      Eigen::VectorXd values = Eigen::VectorXd::Zero(v.n_nodes());
      if (hole)
        for (int n = 0; n < v.n_nodes(); ++n) {
          const auto xy = v.node_coordinates(n);
          if (!dirichlet[static_cast<std::size_t>(n)] &&
              std::hypot(xy[0] - (px ? 1.0 : 1.85), xy[1] - (px ? 0.85 : 0.5)) < 0.2) {
            held[static_cast<std::size_t>(n)] = 1;
            values[n] = 0.5;
          }
        }
      chol.set_held(held);
      cg.set_held(held);
      const Eigen::VectorXd bx = Eigen::VectorXd::LinSpaced(chol.n_interior(), -1.0, 2.0);
      const Eigen::VectorXd by = bx.cwiseProduct(bx);
      Eigen::VectorXd rx, ry, x, y;
      chol.hold(values, rx);
      chol.hold(values, ry);
      chol.solve_interior(bx, by, rx, ry, 1e-12);
      cg.hold(values, x);
      cg.hold(values, y);
      const long long it0 = cg.multigrid_iterations();
      cg.solve_interior(bx, by, x, y, 1e-12);
      const double d = std::max((x - rx).cwiseAbs().maxCoeff() / rx.cwiseAbs().maxCoeff(),
                                (y - ry).cwiseAbs().maxCoeff() / ry.cwiseAbs().maxCoeff());
      std::printf("%s open side, hole %d: diagonal CG against Cholesky %.1e (%lld iterations)\n",
                  px ? "x-periodic, top" : "walled, right", hole, d,
                  cg.multigrid_iterations() - it0);
      EXPECT_LT(d, 1e-9);
    }
  }
}

TEST(VelocityBlock, PetscPreconditionerFollowsTheConditionBound) {
  // The diagonal for a mass-dominated block (as the structured path), algebraic multigrid for a
  // viscous one.
  const StructuredMesh v(1.0, 1.0, 1.0 / 32), p(1.0, 1.0, 1.0 / 16);
  const FluidOperators ops(v, p);
  std::vector<char> dirichlet(static_cast<std::size_t>(v.n_nodes()), 0);
  for (int n = 0; n < v.n_nodes(); ++n) dirichlet[static_cast<std::size_t>(n)] = v.on_boundary(n);
  using Method = VelocityBlockSolver::Method;
  const VelocityBlockSolver mass(ops, dirichlet, 100.0, 0.005, Method::petsc, 1e-10, 6.0);
  const VelocityBlockSolver visc(ops, dirichlet, 100.0, 1.0, Method::petsc, 1e-10, 6.0);
  ASSERT_TRUE(mass.uses_petsc() && visc.uses_petsc());
  EXPECT_FALSE(mass.uses_multigrid());
  EXPECT_TRUE(mass.uses_diagonal_cg());
  EXPECT_FALSE(visc.uses_diagonal_cg());
  // A solve of each reproduces A x = b: the residual of the solution below the tolerance.
  for (const VelocityBlockSolver* s : {&mass, &visc}) {
    Eigen::VectorXd bx = Eigen::VectorXd::LinSpaced(s->n_interior(), -1.0, 2.0), by = -bx;
    Eigen::VectorXd x, y;
    s->solve_interior(bx, by, x, y, 1e-10);
    Eigen::VectorXd full = Eigen::VectorXd::Zero(s->n_nodes());
    s->extend(x, full);
    const Eigen::VectorXd r = s->restrict(Eigen::VectorXd(s->full_matrix() * full)) - bx;
    EXPECT_LT(r.norm(), 1e-9 * bx.norm());
    EXPECT_GT(s->multigrid_iterations(), 0);
  }
}

TEST(PressurePoisson, FastSolverIsExactOnClosedAndPeriodicBoxes) {
  // The separable solver (PressurePoissonSolver.hpp) against the assembled K_p: K_p y = r to
  // round-off for a random zero-sum r, and the same solution, up to a constant, as the Cholesky
  // fallback (node 0 pinned), on walled, x-, y- and doubly periodic boxes with nx != ny and cell
  // counts that are not powers of two.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::array<bool, 2> periodic :
       {std::array<bool, 2>{false, false}, std::array<bool, 2>{true, false},
        std::array<bool, 2>{false, true}, std::array<bool, 2>{true, true}}) {
    const StructuredMesh v(1.5, 1.0, 1.0 / 20, periodic), p(1.5, 1.0, 1.0 / 10, periodic);
    const FluidOperators ops(v, p);
    const PressurePoissonSolver fast(ops, {});
    ASSERT_TRUE(fast.fast());
    const auto n = ops.pressure_stiffness().rows();
    Eigen::VectorXd r(n);
    for (Eigen::Index k = 0; k < n; ++k) r[k] = u(rng);
    r.array() -= r.mean();
    Eigen::VectorXd y;
    fast.solve(r, y);
    const double res = (ops.pressure_stiffness() * y - r).cwiseAbs().maxCoeff();
    // The Cholesky path: a fixed node set that is empty but for node 0 gives the pinned solve.
    std::vector<char> pin(static_cast<std::size_t>(n), 0);
    pin[0] = 1;
    const PressurePoissonSolver chol(ops, pin);
    ASSERT_FALSE(chol.fast());
    Eigen::VectorXd yc;
    chol.solve(r, yc);
    const Eigen::VectorXd d = (y.array() - y.mean()) - (yc.array() - yc.mean());
    std::printf("periodic %d%d: |K y - r| %.1e, |y_fast - y_cholesky| / |y| %.1e\n", periodic[0],
                periodic[1], res, d.cwiseAbs().maxCoeff() / yc.cwiseAbs().maxCoeff());
    EXPECT_LT(res, 1e-12);
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-12 * yc.cwiseAbs().maxCoeff());
  }
}

TEST(PressurePoisson, FastSolverWithOutflowSidesSolvesTheFixedProblemExactly) {
  // Outflow sides fix p = 0 at their pressure nodes but the two ends (whose velocity nodes
  // belong to the walls; FluidSolver.cpp): the separable solver with the fixed sides'
  // transforms and the ends by a capacitance matrix (PressurePoissonSolver.hpp). K_p y = r at
  // every free node to round-off and y = 0 at the fixed ones, for one, two opposite and two
  // adjacent outflow sides and an outflow lid on an x-periodic box (no ends there).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  struct Case {
    const char* name;
    bool x_periodic;
    std::array<bool, 4> outflow;  // bottom, right, top, left
  };
  for (const Case& c : {Case{"right", false, {false, true, false, false}},
                        Case{"left", false, {false, false, false, true}},
                        Case{"top", false, {false, false, true, false}},
                        Case{"left and right", false, {false, true, false, true}},
                        Case{"right and top", false, {false, true, true, false}},
                        Case{"top, x periodic", true, {false, false, true, false}}}) {
    SCOPED_TRACE(c.name);
    const std::array<bool, 2> periodic{c.x_periodic, false};
    const StructuredMesh v(1.5, 1.0, 1.0 / 20, periodic), p(1.5, 1.0, 1.0 / 10, periodic);
    const FluidOperators ops(v, p);
    const auto n = ops.pressure_stiffness().rows();
    std::vector<char> fixed(static_cast<std::size_t>(n), 0);
    for (int q = 0; q < n; ++q) {
      const int i = p.node_i(q), j = p.node_j(q);
      const bool on[4] = {j == 0, !c.x_periodic && i == p.nx(), j == p.ny(),
                          !c.x_periodic && i == 0};
      bool wall = false, open = false;  // a corner node belongs to a wall if either side is one
      for (int k = 0; k < 4; ++k) {
        if (!on[k]) continue;
        (c.outflow[static_cast<std::size_t>(k)] ? open : wall) = true;
      }
      fixed[static_cast<std::size_t>(q)] = open && !wall;
    }
    const PressurePoissonSolver solver(ops, fixed);
    ASSERT_TRUE(solver.fast());
    Eigen::VectorXd r(n);
    for (Eigen::Index k = 0; k < n; ++k) r[k] = fixed[static_cast<std::size_t>(k)] ? 0.0 : u(rng);
    Eigen::VectorXd y;
    solver.solve(r, y);
    const Eigen::VectorXd ky = ops.pressure_stiffness() * y;
    double res = 0.0, at_fixed = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      if (fixed[static_cast<std::size_t>(k)])
        at_fixed = std::max(at_fixed, std::abs(y[k]));
      else
        res = std::max(res, std::abs(ky[k] - r[k]));
    }
    std::printf(
        "outflow %s: |K y - r| on the free nodes %.1e (|y| %.2f), |y| at fixed nodes %.1e\n",
        c.name, res, y.cwiseAbs().maxCoeff(), at_fixed);
    EXPECT_LT(res, 1e-12);
    EXPECT_EQ(at_fixed, 0.0);
  }
}

TEST(VelocityBlock, AutoChoosesAndRejectsUnknownMethod) {
  FluidOptions o = small_box(1.0, 1.0, 1.0 / 64);
  o.velocity_solver.name = "lu";
  EXPECT_THROW(FluidSolver(o, 0.01), std::invalid_argument);
  o.velocity_solver.name = "auto";  // 63 x 63 unknowns per component: below multigrid_min_nodes
  EXPECT_FALSE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_multigrid());
  o.velocity_solver.parameters.set("multigrid_min_nodes", 0);
  EXPECT_TRUE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_multigrid());
  o.lx = 1.5;  // 96 x 64 cells
  EXPECT_TRUE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_multigrid());
  // The diagonal-CG rule at h = 1/64, dt = 0.01: eta = 0.01 gives alpha eta / (rho h^2 / dt) =
  // 0.2 and a condition bound of 2.1, below the default 6; eta = 1 gives 20 and about 160.
  o.viscosity = 0.01;
  EXPECT_TRUE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_diagonal_cg());
  o.viscosity = 1.0;
  EXPECT_FALSE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_diagonal_cg());
  EXPECT_TRUE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_multigrid());
  o.h = 1.0 / 16;  // too small to coarsen below 1024 unknowns: Cholesky even if asked
  o.velocity_solver = {"multigrid", {}};
  EXPECT_FALSE(FluidSolver(o, 0.01).stokes_solver().velocity_block().uses_multigrid());
}

}  // namespace
}  // namespace dlm::fluid
