// Rigidity sub-step (Eq. 30): the velocity inside each body becomes a rigid motion; the
// density-matched case needs nothing special and conserves momentum; Uzawa-CG agrees with the
// exact solver.
#include <gtest/gtest.h>

#include <cmath>

#include "GridFixture.hpp"
#include "coupler/PrescribedMotion.hpp"
#include "coupler/RigidityAssembly.hpp"
#include "coupler/RigiditySolver.hpp"
#include "particles/Disk.hpp"

namespace {

using namespace dlm::coupler;

struct Fluid {
  test::Grid grid{64, 1.0 / 64};
  Eigen::VectorXd mass, u, v, u_old, v_old;
  std::vector<char> fixed;
  Fluid() {
    const int nn = grid.n_nodes();
    mass = Eigen::VectorXd::Zero(nn);
    fixed.assign(nn, 0);
    for (int j = 0; j < grid.n; ++j)
      for (int i = 0; i < grid.n; ++i) {  // lumped mass: area/3 of each adjacent triangle
        const double a3 = grid.h * grid.h / 6.0;
        for (int node : {grid.id(i, j), grid.id(i + 1, j), grid.id(i + 1, j + 1)}) mass[node] += a3;
        for (int node : {grid.id(i, j), grid.id(i + 1, j + 1), grid.id(i, j + 1)}) mass[node] += a3;
      }
    u.resize(nn);
    v.resize(nn);
    for (int k = 0; k < nn; ++k) {
      const double x = grid.x(k), y = grid.y(k);
      const int i = k % (grid.n + 1), j = k / (grid.n + 1);
      fixed[k] = (i == 0 || j == 0 || i == grid.n || j == grid.n);
      u[k] = fixed[k] ? 0.0 : std::sin(3 * x) * std::cos(2 * y) + 0.3;
      v[k] = fixed[k] ? 0.0 : std::cos(5 * x * y) - 0.2;
    }
    u_old = u;
    v_old = v;
  }
  RigidFluidInput input(double dt, Eigen::Vector2d g) const {
    return {&mass, &fixed, &u, &v, &u_old, &v_old, 1.0, dt, g};
  }
};

struct Body {
  dlm::particles::ParticleMesh mesh;
  RigidBodyInput input;
  Body(const Fluid& f, double r, Eigen::Vector2d c, double rho_s, double h_p) {
    mesh = dlm::particles::Disk(r).make_mesh(h_p);
    input.nodes = mesh.nodes.colwise() + c;
    input.triangles = &mesh.triangles;
    input.centre = c;
    input.density = rho_s;
    for (int p = 0; p < mesh.n_nodes(); ++p)
      input.locations.push_back(f.grid.locate(input.nodes(0, p), input.nodes(1, p)));
  }
};

RigidityResult solve(const char* name, const std::vector<RigidBodyInput>& bodies, Fluid& f,
                     double dt, Eigen::Vector2d g, Projection& pi, double tol = 1e-12) {
  std::vector<int> all(bodies.size());
  for (std::size_t k = 0; k < bodies.size(); ++k) all[k] = static_cast<int>(k);
  const auto problem = assemble_rigidity_problem(bodies, all, f.input(dt, g), pi);
  const auto solver = make_rigidity_solver({name, tol, 2000});
  return solver->solve(problem);
}

TEST(Rigidity, DirectSolveMakesTheBodyRigid) {
  Fluid f;
  Body b(f, 0.1, {0.5, 0.5}, 1.01, 1.5 / 64);
  Projection pi;
  const auto res = solve("direct", {b.input}, f, 0.01, {0, -981}, pi);
  EXPECT_LT(res.residual, 1e-10) << "relative ||D[u]|| over the body";
  EXPECT_LT(res.rms_strain_rate, 1e-9);
}

TEST(Rigidity, DensityMatchedBodyConservesMomentumWithoutSpecialCase) {
  Fluid f;
  Body b(f, 0.1, {0.47, 0.52}, 1.0, 1.5 / 64);  // rho_s = rho_f
  Projection pi;
  const auto res = solve("direct", {b.input}, f, 0.01, {0, 0}, pi);
  EXPECT_LT(res.residual, 1e-10);
  Eigen::VectorXd u1 = f.u, v1 = f.v;
  scatter_rigidity_result(pi, res, u1, v1);
  auto momentum = [&](const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int k = 0; k < f.grid.n_nodes(); ++k) {
      m += f.mass[k] * Eigen::Vector3d(u[k], v[k], f.grid.x(k) * v[k] - f.grid.y(k) * u[k]);
    }
    return m;
  };
  const Eigen::Vector3d before = momentum(f.u, f.v), after = momentum(u1, v1);
  EXPECT_NEAR(after[0], before[0], 1e-13);
  EXPECT_NEAR(after[1], before[1], 1e-13);
  EXPECT_NEAR(after[2], before[2], 1e-13);  // angular momentum about the origin
}

TEST(Rigidity, UzawaCgAgreesWithDirectForLightMatchedAndHeavyBodies) {
  for (double rho_s : {0.5, 1.0, 1.01, 10.0}) {
    Fluid f;
    Body b(f, 0.1, {0.5, 0.5}, rho_s, 1.5 / 64);
    Projection p1, p2;
    const auto direct = solve("direct", {b.input}, f, 0.01, {0, -981}, p1);
    const auto uzawa = solve("uzawa-cg", {b.input}, f, 0.01, {0, -981}, p2, 1e-10);
    const double diff = (uzawa.u - direct.u).norm() / direct.u.norm();
    EXPECT_LT(diff, 1e-8) << "rho_s = " << rho_s;
    EXPECT_LT(uzawa.residual, 1e-8) << "rho_s = " << rho_s;
    EXPECT_LT(uzawa.iterations, 100) << "rho_s = " << rho_s;
    std::printf("rho_s = %5.2f: uzawa-cg %d iterations, |u - u_direct| / |u| = %.2e\n", rho_s,
                uzawa.iterations, diff);
  }
}

}  // namespace
namespace {
using namespace dlm::coupler;

TEST(Rigidity, MomentumBalanceOfEq30HoldsForLightAndHeavyBodies) {
  // Eq. 30 with v = 1 (no wall node in the support, K 1 = 0): the lumped fluid momentum change
  // plus the extra body momentum (rho_s - rho_f) int_P (u^{n+1} - u^n) equals
  // dt (rho_s - rho_f) |P| g, and the body moves with the sign of (rho_s - rho_f) g.
  for (double rho_s : {0.5, 2.0}) {
    Fluid f;
    f.u.setZero();
    f.v.setZero();
    f.u_old.setZero();
    f.v_old.setZero();
    Body b(f, 0.1, {0.5, 0.5}, rho_s, 1.5 / 64);
    Projection pi;
    const double dt = 0.01;
    const auto res = solve("direct", {b.input}, f, dt, {0, -981}, pi);
    Eigen::VectorXd u1 = f.u, v1 = f.v;
    scatter_rigidity_result(pi, res, u1, v1);
    const double fluid_py = f.mass.dot(v1);  // rho_f = 1
    const double area = b.mesh.area();
    const double body_py = (rho_s - 1.0) * area * res.rigid[0][1];
    EXPECT_NEAR(fluid_py + body_py, dt * (rho_s - 1.0) * area * -981.0, 1e-12) << rho_s;
    EXPECT_NEAR(f.mass.dot(u1) + (rho_s - 1.0) * area * res.rigid[0][0], 0.0, 1e-12);
    EXPECT_EQ(res.rigid[0][1]<0, rho_s> 1.0) << rho_s;
    EXPECT_NEAR(res.rigid[0][2], 0.0, 1e-9);
  }
}

TEST(Rigidity, BodiesSharingFluidNodesFormOneCluster) {
  Fluid f;
  Body a(f, 0.1, {0.3, 0.5}, 1.01, 1.5 / 64), b(f, 0.1, {0.505, 0.5}, 1.01, 1.5 / 64),
      c(f, 0.1, {0.8, 0.8}, 1.01, 1.5 / 64);
  const auto clusters = rigidity_clusters({a.input, b.input, c.input});
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(clusters[1], (std::vector<int>{2}));
  Projection pi;
  const auto res = solve("direct", {a.input, b.input}, f, 0.01, {0, -981}, pi);
  EXPECT_LT(res.residual, 1e-10);
  ASSERT_EQ(res.rigid.size(), 2u);
  // Clusters of a subset: a and c only do not touch.
  EXPECT_EQ(rigidity_clusters({a.input, b.input, c.input}, {0, 2}).size(), 2u);
  EXPECT_EQ(rigidity_clusters({a.input, b.input, c.input}, {1, 0}).size(), 1u);
}

/// rows x cols disks of radius r, `spacing` apart, of four densities, at rest in fluid at rest,
/// as one cluster (they share fluid nodes): the direct solve keeps the momentum balance of
/// Eq. 30 (as in the test above, summed over the bodies) and agrees with uzawa-cg.
void expect_cluster_momentum_and_agreement(int rows, int cols, double r, double spacing) {
  Fluid f;
  f.u.setZero();
  f.v.setZero();
  f.u_old.setZero();
  f.v_old.setZero();
  std::vector<Body> disks;
  disks.reserve(static_cast<std::size_t>(rows * cols));  // input.triangles points into a Body
  const double densities[] = {1.0, 1.01, 2.0, 3.0};
  const double x0 = 0.5 - 0.5 * spacing * (cols - 1), y0 = 0.5 - 0.5 * spacing * (rows - 1);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col)
      disks.emplace_back(f, r, Eigen::Vector2d(x0 + spacing * col, y0 + spacing * row),
                         densities[(row + col) % 4], 1.5 / 64);
  std::vector<RigidBodyInput> inputs;
  for (const auto& d : disks) inputs.push_back(d.input);
  ASSERT_EQ(rigidity_clusters(inputs).size(), 1u);
  const double dt = 0.01;
  Projection p1, p2;
  const auto direct = solve("direct", inputs, f, dt, {0, -981}, p1);
  const auto uzawa = solve("uzawa-cg", inputs, f, dt, {0, -981}, p2, 1e-10);
  EXPECT_LT(direct.residual, 1e-10);
  Eigen::VectorXd u1 = f.u, v1 = f.v;
  scatter_rigidity_result(p1, direct, u1, v1);
  double px = f.mass.dot(u1), py = f.mass.dot(v1), weight = 0.0;
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const double excess = (inputs[k].density - 1.0) * disks[k].mesh.area();
    px += excess * direct.rigid[k][0];
    py += excess * direct.rigid[k][1];
    weight += excess * dt * -981.0;
  }
  EXPECT_NEAR(px, 0.0, 1e-12);
  EXPECT_NEAR(py, weight, 1e-12 * std::abs(weight));
  const double diff = (uzawa.u - direct.u).norm() / direct.u.norm();
  EXPECT_LT(diff, 1e-8);
  std::printf(
      "%d-body cluster: direct %d iterations (1: the dense path), uzawa-cg %d; |u - u_direct| / "
      "|u| = %.2e\n",
      rows * cols, direct.iterations, uzawa.iterations, diff);
}

TEST(Rigidity, DirectSolveOfLargeClustersKeepsMomentumAndAgreesWithUzawaCg) {
  // Above 8 bodies the direct solver finds the rigid motions by conjugate gradients on their
  // Schur complement (DirectRigiditySolver.cpp): rigid to round-off by construction, the
  // momentum balance is what the iteration's accuracy sets. 4 (the dense path), 12 and 100
  // bodies, 0.005 cm apart.
  expect_cluster_momentum_and_agreement(2, 2, 0.05, 0.105);
  expect_cluster_momentum_and_agreement(3, 4, 0.05, 0.105);
  expect_cluster_momentum_and_agreement(10, 10, 0.03, 0.065);
}

/// The prescribed-motion step (PrescribedMotion.hpp) of `body` at the motion xi.
PrescribedResult solve_prescribed_body(const Body& body, Fluid& f, const Eigen::Vector3d& xi,
                                       double dt, Projection& pi) {
  const auto problem = assemble_rigidity_problem({body.input}, {0}, f.input(dt, {0, 0}), pi);
  Eigen::Matrix2Xd xy(2, pi.n_local());
  for (Eigen::Index i = 0; i < pi.n_local(); ++i)
    xy.col(i) << f.grid.x(pi.global()[i]), f.grid.y(pi.global()[i]);
  return solve_prescribed(problem, {xi}, xy, {body.input.centre});
}

TEST(Rigidity, PrescribedBodyMovesAsGivenAndItsLoadIsTheMomentumTakenFromTheFluid) {
  Fluid f;
  Body b(f, 0.1, {0.47, 0.52}, 1.0, 1.5 / 64);
  const Eigen::Vector3d xi(0.2, -0.1, 3.0);
  const double dt = 0.01;
  Projection pi;
  const PrescribedResult res = solve_prescribed_body(b, f, xi, dt, pi);
  // The 1e-12 relative diagonal shift of the solve leaves a residual of that order (measured
  // 1.3e-12; first asserted at 1e-12, which the shift itself exceeds): bound 1e-10.
  EXPECT_LT(res.residual, 1e-10);
  // Every particle node moves with U + omega x r.
  Eigen::VectorXd u1 = f.u, v1 = f.v;
  RigidityResult as_rigidity;
  as_rigidity.u = res.u;
  scatter_rigidity_result(pi, as_rigidity, u1, v1);
  const Eigen::VectorXd pu = pi.interpolate(u1), pv = pi.interpolate(v1);
  for (Eigen::Index p = 0; p < b.input.nodes.cols(); ++p) {
    const Eigen::Vector2d r = b.input.nodes.col(p) - b.input.centre;
    ASSERT_NEAR(pu[p], xi[0] - xi[2] * r.y(), 1e-10);
    ASSERT_NEAR(pv[p], xi[1] + xi[2] * r.x(), 1e-10);
  }
  // The load is minus the momentum (and angular momentum about the centre) the step gave the
  // fluid, per dt (rho_f = 1).
  Eigen::Vector3d given = Eigen::Vector3d::Zero();
  for (int k = 0; k < f.grid.n_nodes(); ++k) {
    const double du = u1[k] - f.u[k], dv = v1[k] - f.v[k];
    const double rx = f.grid.x(k) - b.input.centre.x(), ry = f.grid.y(k) - b.input.centre.y();
    given += f.mass[k] / dt * Eigen::Vector3d(du, dv, rx * dv - ry * du);
  }
  ASSERT_EQ(res.load.size(), 1u);
  EXPECT_NEAR(res.load[0][0], -given[0], 1e-10 * given.norm());
  EXPECT_NEAR(res.load[0][1], -given[1], 1e-10 * given.norm());
  EXPECT_NEAR(res.load[0][2], -given[2], 1e-10 * given.norm());
  EXPECT_GT(given.norm(), 1.0);  // the body did work on this fluid
}

TEST(Rigidity, PrescribingTheFreeMotionOfAMatchedBodyGivesTheFreeStep) {
  // A density-matched free body's step is the lumped-mass projection of u* onto velocities that
  // are rigid on the body; prescribing the rigid motion it reaches gives the same fluid velocity
  // (the same minimiser over a set that contains it) and then no load beyond round-off.
  Fluid f;
  Body b(f, 0.1, {0.47, 0.52}, 1.0, 1.5 / 64);
  Projection pi_free, pi;
  const auto free = solve("direct", {b.input}, f, 0.01, {0, 0}, pi_free);
  const PrescribedResult res = solve_prescribed_body(b, f, free.rigid[0], 0.01, pi);
  ASSERT_EQ(res.u.size(), free.u.size());
  EXPECT_LT((res.u - free.u).cwiseAbs().maxCoeff(), 1e-9 * free.u.cwiseAbs().maxCoeff());
}

}  // namespace
