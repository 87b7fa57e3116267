#include "fluid/StokesSolver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fluid/FluidFailure.hpp"
#include "fluid/VectorKernels.hpp"

namespace dlm::fluid {

namespace {

/// Removes the l2 mean: projection onto the complement of ker B0^T = constants.
void remove_mean(Eigen::VectorXd& v) {
  v.array() -= v.sum() / static_cast<double>(v.size());
}

}  // namespace

void StokesSolver::gauge(Eigen::VectorXd& v) const {
  if (!open_) remove_mean(v);  // open: no kernel, p is fixed by the outflow (do-nothing) sides
}

StokesSolver::StokesSolver(const FluidOperators& ops, const std::vector<char>& dirichlet,
                           double c_mass, double c_visc, double tol, int max_iterations,
                           const core::ModelChoice& velocity_solver,
                           const std::vector<char>& pressure_outflow)
    : ops_(ops),
      dirichlet_(dirichlet),
      velocity_solver_(velocity_solver),
      block_(make_velocity_block_solver(velocity_solver, ops, dirichlet, c_mass, c_visc, tol)),
      c_mass_(c_mass),
      c_visc_(c_visc),
      tol_(tol),
      inner_tol_(inner_tolerance(velocity_solver, tol)),
      max_iterations_(max_iterations),
      // The pressure Laplacian of the preconditioner: Neumann in a closed box (kernel: the
      // constants); p = 0 at the outflow sides' pressure nodes in an open one (Cahouet &
      // Chabard 1988 with the do-nothing condition).
      poisson_(ops, pressure_outflow) {
  if (!(c_mass >= 0.0) || !(c_visc > 0.0)) {
    throw std::invalid_argument("StokesSolver: need c_mass >= 0 and c_visc > 0 (got " +
                                std::to_string(c_mass) + ", " + std::to_string(c_visc) + ")");
  }
  if (!(tol > 0.0 && tol < 1.0) || max_iterations < 1) {
    throw std::invalid_argument("StokesSolver: need 0 < tol < 1 and max_iterations >= 1");
  }
  open_ = std::find(pressure_outflow.begin(), pressure_outflow.end(), 1) != pressure_outflow.end();
  // B0: columns of interior velocity nodes only.
  const auto& index = block_->interior_index();
  auto restrict_columns = [&](const FluidOperators::Matrix& b) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(b.nonZeros()));
    for (int r = 0; r < b.outerSize(); ++r)
      for (FluidOperators::Matrix::InnerIterator it(b, r); it; ++it)
        if (index[it.col()] >= 0) t.emplace_back(r, index[it.col()], it.value());
    FluidOperators::Matrix m(b.rows(), block_->n_interior());
    m.setFromTriplets(t.begin(), t.end());
    return m;
  };
  auto dirichlet_columns = [&](const FluidOperators::Matrix& b) {
    std::vector<int> local(index.size(), -1);
    const auto& nodes = block_->dirichlet_nodes();
    for (std::size_t k = 0; k < nodes.size(); ++k) local[nodes[k]] = static_cast<int>(k);
    std::vector<Eigen::Triplet<double>> t;
    for (int r = 0; r < b.outerSize(); ++r)
      for (FluidOperators::Matrix::InnerIterator it(b, r); it; ++it)
        if (local[it.col()] >= 0) t.emplace_back(r, local[it.col()], it.value());
    FluidOperators::Matrix m(b.rows(), static_cast<Eigen::Index>(nodes.size()));
    m.setFromTriplets(t.begin(), t.end());
    return m;
  };
  bdx_ = dirichlet_columns(ops.divergence_x());
  bdy_ = dirichlet_columns(ops.divergence_y());
  b0x_ = restrict_columns(ops.divergence_x());
  b0y_ = restrict_columns(ops.divergence_y());
  b0xt_ = b0x_.transpose();
  b0yt_ = b0y_.transpose();
}

bool StokesSolver::set_held(const std::vector<char>& held) {
  const bool built = block_->set_held(held);
  held_ = held;
  weighted_mass_.resize(0);
  dead_.clear();
  if (block_->held().empty()) return built;
  const auto& ops = ops_;
  Eigen::VectorXd all = Eigen::VectorXd::Zero(ops.divergence_x().rows());
  Eigen::VectorXd fluid = all;
  for (const auto* b : {&ops.divergence_x(), &ops.divergence_y()})
    for (int r = 0; r < b->outerSize(); ++r)
      for (FluidOperators::Matrix::InnerIterator it(*b, r); it; ++it) {
        all[it.row()] += it.value() * it.value();
        if (!held[static_cast<std::size_t>(it.col())]) fluid[it.row()] += it.value() * it.value();
      }
  // The preconditioner's mass w_q M_p; a pressure node without fluid gets none (dead_).
  weighted_mass_ = ops.pressure_lumped_mass();
  for (Eigen::Index q = 0; q < all.size(); ++q) {
    const double w = all[q] > 0.0 ? fluid[q] / all[q] : 1.0;
    if (w == 0.0) dead_.push_back(static_cast<int>(q));
    weighted_mass_[q] *= w;
  }
  return built;
}

void StokesSolver::set_mass_coefficient(double c_mass) {
  if (!(c_mass >= 0.0))
    throw std::invalid_argument("StokesSolver: need c_mass >= 0 (got " + std::to_string(c_mass) +
                                ")");
  if (c_mass == c_mass_) return;
  block_.reset();
  block_ = make_velocity_block_solver(velocity_solver_, ops_, dirichlet_, c_mass, c_visc_, tol_);
  if (!held_.empty()) block_->set_held(held_);
  c_mass_ = c_mass;
}

void StokesSolver::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  Eigen::VectorXd rr = r;
  gauge(rr);
  // Cahouet & Chabard 1988: z = c_mass K_p^{-1} r + c_visc M_p^{-1} r; with held nodes M_p is
  // weighted and both terms are zero at the pressure nodes without fluid (StokesSolver.hpp).
  const bool hole = weighted_mass_.size() > 0;
  for (int q : dead_) rr[q] = 0.0;
  z = rr.cwiseQuotient(hole ? weighted_mass_ : ops_.pressure_lumped_mass());
  for (int q : dead_) z[q] = 0.0;  // 0 / 0 there
  z *= c_visc_;
  if (c_mass_ > 0.0) {
    Eigen::VectorXd y;
    poisson_.solve(rr, y);
    for (int q : dead_) y[q] = 0.0;
    z += c_mass_ * y;
  }
  gauge(z);
}

void StokesSolver::divergence(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy,
                              Eigen::VectorXd& q) const {
  q = b0x_ * wx;
  q.noalias() += b0y_ * wy;
}

void StokesSolver::gradient(const Eigen::VectorXd& p, Eigen::VectorXd& wx,
                            Eigen::VectorXd& wy) const {
  wx = b0xt_ * p;
  wy = b0yt_ * p;
}

StokesSolver::Result StokesSolver::solve(const Eigen::VectorXd& fx, const Eigen::VectorXd& fy,
                                         const Eigen::VectorXd& udx, const Eigen::VectorXd& udy,
                                         Eigen::VectorXd& ux, Eigen::VectorXd& uy,
                                         Eigen::VectorXd& p) const {
  const int n_nodes = block_->n_nodes();
  const Eigen::Index n_p = b0x_.rows();
  if (fx.size() != n_nodes || fy.size() != n_nodes || udx.size() != n_nodes ||
      udy.size() != n_nodes) {
    throw std::invalid_argument("StokesSolver::solve: vector sizes differ from the mesh");
  }
  if (p.size() != n_p) p = Eigen::VectorXd::Zero(n_p);

  // Dirichlet lifting: b = f_I - A_ID u_D and g = -B u_D (boundary columns only).
  const Eigen::VectorXd bx = block_->lifted_rhs(fx, udx);
  const Eigen::VectorXd by = block_->lifted_rhs(fy, udy);
  Eigen::VectorXd g = -(bdx_ * block_->dirichlet_values(udx));
  g.noalias() -= bdy_ * block_->dirichlet_values(udy);

  // Warm start p_0, u_0 = A^{-1}(b + B0^T p_0) in one solve (guess: the incoming velocity).
  gauge(p);
  const bool warm = p.squaredNorm() > 0.0;
  Eigen::VectorXd wx;
  Eigen::VectorXd wy;
  Eigen::VectorXd vx;
  Eigen::VectorXd vy;
  if (block_->iterative() && ux.size() == n_nodes && uy.size() == n_nodes) {
    vx = block_->restrict(ux);
    vy = block_->restrict(uy);
  }
  block_->hold(udx, vx);  // the held unknowns' values (set_held)
  block_->hold(udy, vy);
  if (warm) {
    gradient(p, wx, wy);
    wx += bx;
    wy += by;
    block_->solve_interior(wx, wy, vx, vy, inner_tol_);
  } else {
    block_->solve_interior(bx, by, vx, vy, inner_tol_);
  }
  Eigen::VectorXd r;
  divergence(vx, vy, r);
  r = g - r;
  gauge(r);
  Eigen::VectorXd z;
  precondition(r, z);
  // Reference residual r_ref = g - B0 A^{-1} b (zero pressure), a scale for the stopping test:
  // with multigrid 1e-3 relative accuracy is plenty (2-3 V-cycles).
  double ref = std::sqrt(std::max(kernels::dot(r, z), 0.0));
  if (warm) {
    Eigen::VectorXd sx;
    Eigen::VectorXd sy;
    block_->hold(udx, sx);
    block_->hold(udy, sy);
    block_->solve_interior(bx, by, sx, sy, 1e-3);
    Eigen::VectorXd r_ref;
    divergence(sx, sy, r_ref);
    r_ref = g - r_ref;
    gauge(r_ref);
    Eigen::VectorXd z_ref;
    precondition(r_ref, z_ref);
    ref = std::sqrt(std::max(kernels::dot(r_ref, z_ref), 0.0));
  }
  Result result;
  double rz = kernels::dot(r, z);
  result.residual = ref > 0.0 ? std::sqrt(std::max(rz, 0.0)) / ref : 0.0;
  Eigen::VectorXd d = z;
  Eigen::VectorXd q;
  // Uzawa-CG on S p = g - B0 A^{-1} b (Glowinski 2003, Sec. 21).
  while (result.residual > tol_ && ref > 0.0) {
    if (result.iterations >= max_iterations_) {
      throw FluidFailure("Stokes sub-step (Eq. 28): Uzawa-CG did not converge in " +
                         std::to_string(max_iterations_) + " iterations (residual ratio " +
                         std::to_string(result.residual) + ", tolerance " + std::to_string(tol_) +
                         ")");
    }
    gradient(d, wx, wy);
    // w = A^{-1} B0^T d. Multigrid: relaxed inner tolerance inner_tol / (||r_k||_P / ||r_0||_P),
    // in [inner_tol, 1e-4] (Simoncini & Szyld 2003, SIAM J. Sci. Comput. 25, Sec. 4: inexact
    // Krylov products may loosen as the residual falls; the accumulated gap stays
    // ~ k inner_tol ||r_0||, below tol).
    const double eta = std::clamp(inner_tol_ / std::max(result.residual, 1e-300), inner_tol_,
                                  std::max(inner_tol_, 1e-4));
    Eigen::VectorXd sx;  // zero initial guess
    Eigen::VectorXd sy;
    block_->solve_interior(wx, wy, sx, sy, eta);
    wx.swap(sx);
    wy.swap(sy);
    divergence(wx, wy, q);  // q = S d
    const double dq = kernels::dot(d, q);
    if (!(dq > 0.0)) {
      throw FluidFailure(
          "Stokes sub-step (Eq. 28): Uzawa-CG breakdown (d.Sd = " + std::to_string(dq) +
          " at iteration " + std::to_string(result.iterations) + ")");
    }
    const double a = rz / dq;
    p += a * d;
    vx += a * wx;  // u = A^{-1}(b + B0^T p) follows p
    vy += a * wy;
    r -= a * q;
    gauge(r);
    precondition(r, z);
    const double rz_new = kernels::dot(r, z);
    d = z + (rz_new / rz) * d;
    rz = rz_new;
    ++result.iterations;
    result.residual = std::sqrt(std::max(rz, 0.0)) / ref;
  }
  // Zero mean in L2: int p = m_p . p (lumped mass rows = int psi_q); an open box has its level.
  if (!open_) p.array() -= ops_.pressure_lumped_mass().dot(p) / ops_.pressure_lumped_mass().sum();
  if (ux.size() != n_nodes) ux.resize(n_nodes);
  if (uy.size() != n_nodes) uy.resize(n_nodes);
  for (int n : block_->dirichlet_nodes()) {
    ux[n] = udx[n];
    uy[n] = udy[n];
  }
  block_->extend(vx, ux);
  block_->extend(vy, uy);
  const auto bad = kernels::first_non_finite(p);
  if (bad >= 0 || kernels::first_non_finite(ux) >= 0 || kernels::first_non_finite(uy) >= 0) {
    throw FluidFailure("Stokes sub-step (Eq. 28): non-finite velocity or pressure after " +
                       std::to_string(result.iterations) + " Uzawa-CG iterations");
  }
  return result;
}

std::size_t StokesSolver::memory_bytes() const {
  const auto bytes = [](const FluidOperators::Matrix& m) {
    return static_cast<std::size_t>(m.nonZeros()) * (sizeof(double) + sizeof(int));
  };
  return block_->memory_bytes() + bytes(b0x_) + bytes(b0y_) + bytes(b0xt_) + bytes(b0yt_) +
         bytes(bdx_) + bytes(bdy_) + poisson_.memory_bytes();
}

}  // namespace dlm::fluid
