#include "coupler/DirectRigiditySolver.hpp"

#include <Eigen/SparseCholesky>

namespace dlm::coupler {

void DirectRigiditySolver::solve_cluster(const RigidityProblem& p, RigidityResult& res) const {
  const Eigen::Index nl = p.n_local(), np = p.n_particle_nodes();
  const Eigen::Index nb = static_cast<Eigen::Index>(p.bodies.size());
  Eigen::VectorXd d_inv(nl);
  for (Eigen::Index i = 0; i < nl; ++i) d_inv[i] = p.fixed[i] ? 0.0 : 1.0 / p.d[i];

  // G = Pi D^{-1} Pi^T, the same for both components; a relative 1e-13 shift keeps the
  // factorisation defined if two particle nodes see the same fluid values.
  Eigen::SparseMatrix<double> g_mat = p.pi * d_inv.asDiagonal() * p.pi.transpose();
  const double shift = 1e-13 * g_mat.diagonal().maxCoeff();
  for (Eigen::Index i = 0; i < np; ++i) g_mat.coeffRef(i, i) += shift;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> g_inv(g_mat);
  if (g_inv.info() != Eigen::Success)
    throw CouplingFailure(
        "rigidity (direct): Pi D^-1 Pi^T is not positive definite; is a body "
        "over fixed (wall) nodes only?");

  // u0 = u_fixed + D^{-1} b; g = Pi u0 (component-blocked).
  Eigen::VectorXd u0 = p.u_fixed;
  u0.head(nl) += d_inv.cwiseProduct(p.b.head(nl));
  u0.tail(nl) += d_inv.cwiseProduct(p.b.tail(nl));
  Eigen::VectorXd g(2 * np);
  g << p.pi * u0.head(nl), p.pi * u0.tail(nl);
  auto apply_g_inv = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(2 * np);
    out << g_inv.solve(v.head(np)), g_inv.solve(v.tail(np));
    return out;
  };

  const Eigen::MatrixXd r = p.cluster_rigid_modes();  // 2 np x 3 nb
  Eigen::MatrixXd g_inv_r(2 * np, 3 * nb);
  for (Eigen::Index c = 0; c < 3 * nb; ++c) g_inv_r.col(c) = apply_g_inv(r.col(c));
  // (R^T G^{-1} R + R^T E R) xi = R^T G^{-1} g. R is block-diagonal by body: R^T x is taken
  // body by body (a dense R^T product costs 2 n_p (3 n_b)^2, minutes for a 500-body cluster).
  auto rt_times = [&](const auto& x) {  // R^T x for x with 2 n_p rows
    Eigen::MatrixXd out(3 * nb, x.cols());
    for (Eigen::Index k = 0; k < nb; ++k) {
      const auto& b = p.bodies[k];
      const Eigen::Index n = b.n_nodes;
      out.middleRows(3 * k, 3) = b.r.topRows(n).transpose() * x.middleRows(b.offset, n) +
                                 b.r.bottomRows(n).transpose() * x.middleRows(np + b.offset, n);
    }
    return out;
  };
  Eigen::MatrixXd m = rt_times(g_inv_r);
  for (Eigen::Index k = 0; k < nb; ++k) {
    const auto& b = p.bodies[k];
    const Eigen::Index n = b.n_nodes;
    const Eigen::MatrixXd er_x = b.w * b.r.topRows(n), er_y = b.w * b.r.bottomRows(n);
    m.block(3 * k, 3 * k, 3, 3) += b.delta_rho_over_dt * (b.r.topRows(n).transpose() * er_x +
                                                          b.r.bottomRows(n).transpose() * er_y);
  }
  const Eigen::VectorXd g_inv_g = apply_g_inv(g);
  const Eigen::VectorXd xi = m.partialPivLu().solve(Eigen::VectorXd(rt_times(g_inv_g)));
  if (!xi.allFinite()) throw CouplingFailure("rigidity (direct): singular rigid-motion system");

  // u = u0 - D^{-1} Pi^T G^{-1} (g - R xi)
  const Eigen::VectorXd f = g_inv_g - g_inv_r * xi;
  res.u = u0;
  res.u.head(nl) -= d_inv.cwiseProduct(p.pi.transpose() * f.head(np));
  res.u.tail(nl) -= d_inv.cwiseProduct(p.pi.transpose() * f.tail(np));
  res.iterations = 1;
}

RigiditySolverRegistry::Entry direct_rigidity_solver_entry() {
  return {"direct",
          "exact: sparse Cholesky of Pi D^-1 Pi^T and a 3x3 system per body",
          {},
          [](const core::Parameters&, const RigidityOptions& o) {
            return std::make_unique<DirectRigiditySolver>(o);
          }};
}

}  // namespace dlm::coupler
