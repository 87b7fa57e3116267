#include "coupler/DirectRigiditySolver.hpp"

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

namespace dlm::coupler {

namespace {

/// Clusters of more bodies than this solve their rigid motions by conjugate gradients.
constexpr Eigen::Index kDenseClusterBodies = 8;

/// M xi = rhs, M = R^T G^{-1} R + R^T E R (3 n_b, SPD for E >= 0), by conjugate gradients, each
/// iteration one solve with G; preconditioned per body by the inverse of its 3 x 3 block built
/// from G's own block of that body's nodes (exact for a lone body). Stops at 1e-13 of ||rhs||
/// (the rigidity of u does not depend on xi: Pi u = R xi for any xi; the error is in the
/// bodies' momentum balance). Returns an empty vector if M or a body's block is not positive
/// definite (light bodies without virtual mass) or after 3 n_b iterations: the caller then
/// takes the dense path.
template <class GInv, class RtTimes, class RTimes>
Eigen::VectorXd solve_motions_by_cg(const RigidityProblem& p, const Eigen::SparseMatrix<double>& g,
                                    const Eigen::VectorXd& rhs,
                                    const std::vector<Eigen::Matrix3d>& rer,
                                    const GInv& apply_g_inv, const RtTimes& rt_times,
                                    const RTimes& r_times, int& iterations) {
  const Eigen::Index nb = static_cast<Eigen::Index>(p.bodies.size());
  std::vector<Eigen::Matrix3d> block_inv(static_cast<std::size_t>(nb));
  for (Eigen::Index k = 0; k < nb; ++k) {
    const auto& b = p.bodies[k];
    const Eigen::Index n = b.n_nodes;
    const Eigen::SparseMatrix<double> gk = g.block(b.offset, b.offset, n, n);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> gk_inv(gk);
    if (gk_inv.info() != Eigen::Success) return {};
    const Eigen::MatrixXd rx = gk_inv.solve(Eigen::MatrixXd(b.r.topRows(n)));
    const Eigen::MatrixXd ry = gk_inv.solve(Eigen::MatrixXd(b.r.bottomRows(n)));
    const Eigen::Matrix3d mk = b.r.topRows(n).transpose() * rx +
                               b.r.bottomRows(n).transpose() * ry +
                               rer[static_cast<std::size_t>(k)];
    if (mk.llt().info() != Eigen::Success) return {};  // the preconditioner must be SPD
    block_inv[static_cast<std::size_t>(k)] = mk.inverse();
  }
  auto precondition = [&](const Eigen::VectorXd& r) {
    Eigen::VectorXd z(r.size());
    for (Eigen::Index k = 0; k < nb; ++k)
      z.segment<3>(3 * k) = block_inv[static_cast<std::size_t>(k)] * r.segment<3>(3 * k);
    return z;
  };
  auto apply_m = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out = rt_times(apply_g_inv(r_times(v)));
    for (Eigen::Index k = 0; k < nb; ++k)
      out.segment<3>(3 * k) += rer[static_cast<std::size_t>(k)] * v.segment<3>(3 * k);
    return out;
  };
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(rhs.size()), r = rhs, z = precondition(r), d = z;
  double rz = r.dot(z);
  const double stop = 1e-13 * rhs.norm();
  for (iterations = 0; iterations < 3 * nb; ++iterations) {
    if (r.norm() <= stop) return xi;
    const Eigen::VectorXd md = apply_m(d);
    const double dmd = d.dot(md);
    if (!(dmd > 0.0)) return {};
    const double alpha = rz / dmd;
    xi += alpha * d;
    r -= alpha * md;
    z = precondition(r);
    const double rz_next = r.dot(z);
    d = z + (rz_next / rz) * d;
    rz = rz_next;
  }
  return r.norm() <= stop ? xi : Eigen::VectorXd();
}

}  // namespace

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

  // R^T x body by body (R is block-diagonal by body; a dense R^T product costs
  // 2 n_p (3 n_b)^2, minutes for a 500-body cluster), and R xi likewise.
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
  auto r_times = [&](const Eigen::VectorXd& xi) {  // R xi, 2 n_p
    Eigen::VectorXd out(2 * np);
    for (Eigen::Index k = 0; k < nb; ++k) {
      const auto& b = p.bodies[k];
      const Eigen::Index n = b.n_nodes;
      out.segment(b.offset, n) = b.r.topRows(n) * xi.segment<3>(3 * k);
      out.segment(np + b.offset, n) = b.r.bottomRows(n) * xi.segment<3>(3 * k);
    }
    return out;
  };
  // R^T E R per body (3 x 3).
  std::vector<Eigen::Matrix3d> rer(static_cast<std::size_t>(nb));
  for (Eigen::Index k = 0; k < nb; ++k) {
    const auto& b = p.bodies[k];
    const Eigen::Index n = b.n_nodes;
    const Eigen::MatrixXd er_x = b.w * b.r.topRows(n), er_y = b.w * b.r.bottomRows(n);
    rer[static_cast<std::size_t>(k)] = b.delta_rho_over_dt * (b.r.topRows(n).transpose() * er_x +
                                                              b.r.bottomRows(n).transpose() * er_y);
  }
  const Eigen::VectorXd g_inv_g = apply_g_inv(g);
  const Eigen::VectorXd rhs = rt_times(g_inv_g);
  Eigen::VectorXd xi, f;  // f = G^{-1} (g - R xi)
  if (nb > kDenseClusterBodies)
    xi = solve_motions_by_cg(p, g_mat, rhs, rer, apply_g_inv, rt_times, r_times, res.iterations);
  if (xi.size() > 0) {
    f = g_inv_g - apply_g_inv(r_times(xi));
  } else {  // the dense Schur complement: 3 n_b solves with G, one dense LU
    const Eigen::MatrixXd r = p.cluster_rigid_modes();  // 2 np x 3 nb
    Eigen::MatrixXd g_inv_r(2 * np, 3 * nb);
    for (Eigen::Index c = 0; c < 3 * nb; ++c) g_inv_r.col(c) = apply_g_inv(r.col(c));
    Eigen::MatrixXd m = rt_times(g_inv_r);
    for (Eigen::Index k = 0; k < nb; ++k)
      m.block(3 * k, 3 * k, 3, 3) += rer[static_cast<std::size_t>(k)];
    xi = m.partialPivLu().solve(rhs);
    f = g_inv_g - g_inv_r * xi;
    res.iterations = 1;
  }
  if (!xi.allFinite()) throw CouplingFailure("rigidity (direct): singular rigid-motion system");

  // u = u0 - D^{-1} Pi^T f
  res.u = u0;
  res.u.head(nl) -= d_inv.cwiseProduct(p.pi.transpose() * f.head(np));
  res.u.tail(nl) -= d_inv.cwiseProduct(p.pi.transpose() * f.tail(np));
}

RigiditySolverRegistry::Entry direct_rigidity_solver_entry() {
  return {"direct",
          "exact: sparse Cholesky of Pi D^-1 Pi^T, then the bodies' rigid motions (3 per body; "
          "by conjugate gradients above 8 bodies in a cluster)",
          {},
          [](const core::Parameters&, const RigidityOptions& o) {
            return std::make_unique<DirectRigiditySolver>(o);
          }};
}

}  // namespace dlm::coupler
