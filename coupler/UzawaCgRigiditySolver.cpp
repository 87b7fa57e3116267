#include "coupler/UzawaCgRigiditySolver.hpp"

#include <cmath>
#include <string>

#include <Eigen/SparseCholesky>

namespace dlm::coupler {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

/// Places each body's component-blocked 2n x 2n block (or n x n scalar block, both components)
/// into the cluster's component-blocked 2 np x 2 np numbering.
Sparse cluster_block(const RigidityProblem& p, bool vector_block) {
  const Eigen::Index np = p.n_particle_nodes();
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& b : p.bodies) {
    const Eigen::Index n = b.n_nodes;
    auto map = [&](Eigen::Index i) { return i < n ? b.offset + i : np + b.offset + (i - n); };
    if (vector_block) {
      for (Eigen::Index c = 0; c < b.k.outerSize(); ++c)
        for (Sparse::InnerIterator it(b.k, c); it; ++it)
          t.emplace_back(map(it.row()), map(it.col()), it.value());
    } else {
      for (Eigen::Index c = 0; c < b.w.outerSize(); ++c)
        for (Sparse::InnerIterator it(b.w, c); it; ++it) {
          t.emplace_back(b.offset + it.row(), b.offset + it.col(), it.value());
          t.emplace_back(np + b.offset + it.row(), np + b.offset + it.col(), it.value());
        }
    }
  }
  Sparse m(2 * np, 2 * np);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

}  // namespace

void UzawaCgRigiditySolver::solve_cluster(const RigidityProblem& p, RigidityResult& res) const {
  const Eigen::Index nl = p.n_local(), np = p.n_particle_nodes();

  // A = D + Pi^T E Pi (scalar, both components), E = blockdiag((rho_s - rho_f)/dt W_k).
  std::vector<Eigen::Triplet<double>> et;
  for (const auto& b : p.bodies)
    for (Eigen::Index c = 0; c < b.w.outerSize(); ++c)
      for (Sparse::InnerIterator it(b.w, c); it; ++it)
        et.emplace_back(b.offset + it.row(), b.offset + it.col(), b.delta_rho_over_dt * it.value());
  Sparse e(np, np);
  e.setFromTriplets(et.begin(), et.end());
  const Sparse a_full = Sparse(p.d.asDiagonal()) + Sparse(p.pi.transpose() * e * p.pi);
  // Symmetric elimination of the fixed (Dirichlet) nodes.
  Eigen::VectorXd rhs = p.b;
  std::vector<Eigen::Triplet<double>> at;
  for (Eigen::Index c = 0; c < a_full.outerSize(); ++c)
    for (Sparse::InnerIterator it(a_full, c); it; ++it) {
      const auto i = it.row(), j = it.col();
      if (p.fixed[i] || p.fixed[j]) {
        if (p.fixed[j] && !p.fixed[i]) {
          rhs[i] -= it.value() * p.u_fixed[j];
          rhs[nl + i] -= it.value() * p.u_fixed[nl + j];
        }
        continue;
      }
      at.emplace_back(i, j, it.value());
    }
  for (Eigen::Index i = 0; i < nl; ++i)
    if (p.fixed[i]) {
      at.emplace_back(i, i, 1.0);
      rhs[i] = p.u_fixed[i];
      rhs[nl + i] = p.u_fixed[nl + i];
    }
  Sparse a(nl, nl);
  a.setFromTriplets(at.begin(), at.end());
  Eigen::SimplicialLLT<Sparse> a_inv(a);
  if (a_inv.info() != Eigen::Success)
    throw CouplingFailure(
        "rigidity (uzawa-cg): the velocity matrix is not positive definite "
        "(body much lighter than the fluid?)");
  auto solve_a = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(2 * nl);
    out << a_inv.solve(v.head(nl)), a_inv.solve(v.tail(nl));
    return out;
  };

  // B = K Pi and B^T (test functions vanish at fixed nodes).
  const Sparse k = cluster_block(p, true);
  auto apply_b = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd pu(2 * np);
    pu << p.pi * u.head(nl), p.pi * u.tail(nl);
    return Eigen::VectorXd(k * pu);
  };
  auto apply_bt = [&](const Eigen::VectorXd& l) {
    const Eigen::VectorXd kl = k * l;
    Eigen::VectorXd out(2 * nl);
    out << p.pi.transpose() * kl.head(np), p.pi.transpose() * kl.tail(np);
    for (Eigen::Index i = 0; i < nl; ++i)
      if (p.fixed[i]) out[i] = out[nl + i] = 0.0;
    return out;
  };

  // Preconditioner P = K^+ diag(H)^{-1} K^+ (see header).
  const Sparse w2 = cluster_block(p, false);
  const double s = 1e-6 * k.diagonal().mean() / w2.diagonal().mean();
  Eigen::SimplicialLDLT<Sparse> k_reg(Sparse(k + s * w2));
  if (k_reg.info() != Eigen::Success)
    throw CouplingFailure("rigidity (uzawa-cg): K + sW is singular");
  const Eigen::MatrixXd r = p.cluster_rigid_modes();  // 2 np x 3 nb
  const Eigen::LDLT<Eigen::MatrixXd> rtr(r.transpose() * r);
  auto remove_rigid = [&](Eigen::VectorXd v) {
    v -= r * rtr.solve(r.transpose() * v);
    return v;
  };
  Eigen::VectorXd h_inv(2 * np);
  {
    Eigen::VectorXd a_diag_inv(nl);
    for (Eigen::Index i = 0; i < nl; ++i) a_diag_inv[i] = p.fixed[i] ? 0.0 : 1.0 / a.coeff(i, i);
    const Eigen::VectorXd h = p.pi.cwiseAbs2() * a_diag_inv;
    for (Eigen::Index i = 0; i < np; ++i) h_inv[i] = h_inv[np + i] = h[i] > 0.0 ? 1.0 / h[i] : 0.0;
  }
  auto precondition = [&](const Eigen::VectorXd& g) {
    const Eigen::VectorXd y = remove_rigid(k_reg.solve(remove_rigid(g)));
    return remove_rigid(k_reg.solve(remove_rigid(y.cwiseProduct(h_inv))));
  };

  // Uzawa / preconditioned CG on lambda.
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(2 * np);
  Eigen::VectorXd u = solve_a(rhs);
  Eigen::VectorXd g = apply_b(u);
  const double g0 = g.norm();
  // Round-off floor of ||K Pi u||: a body starting at rest has a tiny g0, below which a purely
  // relative tolerance cannot be reached.
  const double k_scale = k.diagonal().cwiseAbs().maxCoeff();
  auto floor = [&](const Eigen::VectorXd& uu) {
    Eigen::VectorXd pu(2 * np);
    pu << p.pi * uu.head(nl), p.pi * uu.tail(nl);
    return 1e-14 * k_scale * pu.norm();
  };
  int it = 0;
  if (g0 > floor(u)) {
    Eigen::VectorXd z = precondition(g), w = z;
    double gz = g.dot(z);
    for (it = 1; it <= options_.max_iter; ++it) {
      const Eigen::VectorXd q = solve_a(apply_bt(w));
      const Eigen::VectorXd bq = apply_b(q);
      const double wbq = w.dot(bq);
      if (!(wbq > 0.0)) break;  // no descent left: at round-off
      const double alpha = gz / wbq;
      lambda += alpha * w;
      u -= alpha * q;
      g -= alpha * bq;
      // Converged when ||K Pi u|| is down by tol and the logged residual (measure) is below
      // tol too; past 1e-3 tol on ||K Pi u|| or at round-off, stop and let the log show it.
      const double gn = g.norm();
      if (gn <= std::max(options_.tol * g0, floor(u)) &&
          (gn <= std::max(1e-3 * options_.tol * g0, floor(u)) || measure(p, u) <= options_.tol))
        break;
      z = precondition(g);
      const double gz_new = g.dot(z);
      w = z + (gz_new / gz) * w;
      gz = gz_new;
    }
    if (it > options_.max_iter)
      throw CouplingFailure("rigidity (uzawa-cg): no convergence in " +
                            std::to_string(options_.max_iter) +
                            " iterations (||K Pi u|| / initial = " + std::to_string(g.norm() / g0) +
                            "); raise rigidity.max_iter or use rigidity.solver = \"direct\"");
  }
  res.u = u;
  res.lambda = lambda;
  res.iterations = it;
}

RigiditySolverRegistry::Entry uzawa_cg_rigidity_solver_entry() {
  return {"uzawa-cg",
          "Uzawa conjugate gradient on the multiplier (seed Section 3)",
          {},
          [](const core::Parameters&, const RigidityOptions& o) {
            return std::make_unique<UzawaCgRigiditySolver>(o);
          }};
}

}  // namespace dlm::coupler
