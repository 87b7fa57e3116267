#pragma once
/// \file StokesSolver.hpp
/// Generalised Stokes problem of the Stokes sub-step (Eq. 28), on the P1-iso-P2/P1 spaces:
///
///   c_mass M u + c_visc K u - B^T p = f     at interior velocity nodes (each component),
///   B u = 0,  u = u_D at Dirichlet nodes,   int p = 0 (closed box),
/// where the rows of the nodes of an outflow side are kept (the do-nothing condition
/// eta du/dn - p n = 0 is the natural one of this weak form; Heywood, Rannacher & Turek 1996)
/// and then p has no kernel and no zero-mean condition,
///
/// with c_mass = rho_f/dt and c_visc = alpha eta in Eq. 28 (c_mass = 0 gives steady Stokes).
/// Linear solver: Uzawa / preconditioned conjugate gradient on the pressure Schur complement
/// S = B A^{-1} B^T (Glowinski 2003, Handbook of Numer. Anal. IX, Sec. 21), preconditioned by
/// Cahouet & Chabard (1988): P^{-1} = c_mass K_p^{-1} + c_visc M_p^{-1} (K_p the Neumann
/// Laplacian on the pressure mesh: a separable fast solver in closed boxes and with outflow
/// sides, else factored once; PressurePoissonSolver.hpp; M_p lumped). Its iteration count is
/// independent of h and of dt. Each iteration applies A^{-1} once
/// (VelocityBlockSolver: sparse Cholesky factored once, or multigrid-CG to the relative
/// residual inner_tol_ratio * tol: an inexact Uzawa whose outer iteration stays consistent
/// because the inner error is 100x below the outer tolerance). The iteration starts from the
/// pressure passed in (warm start from the previous step), with u_0 = A^{-1}(b + B0^T p_0) in one
/// solve, and stops when ||r||_P <= tol ||r_0||_P, r_0 the residual of the zero pressure
/// (scale-free; with multigrid that reference needs only 1e-3 accuracy and is computed so).
///
/// Held nodes (set_held: velocity unknowns inside the domain whose values are given, the fluid
/// inside a body of prescribed motion, FluidSolver::set_held_velocity) are a hole in the
/// fluid; the velocity block keeps them in place (VelocityBlockSolver::set_held). The
/// pressure nodes whose divergence rows see only held nodes are then in the kernel of S, and
/// next to the hole a pressure node's Schur row sees only the fluid part of its support. The
/// preconditioner follows: its lumped mass M_p is weighted by the fluid share w_q of row q of
/// B (sum of B_qj^2 over the velocity nodes j not held, over the sum over all j: the share of
/// the diagonal of B diag(A)^-1 B^T on a uniform mesh), and both of its terms are zero where
/// w_q = 0. Measured round a held disk in the viscous regime (nu dt / h^2 = 41): 20 Uzawa
/// iterations, against 17 for the same box with a free body and 82 with the plain
/// preconditioner (29 with |B_qj| shares).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "fluid/FluidOperators.hpp"
#include "fluid/PressurePoissonSolver.hpp"
#include "fluid/VelocityBlockSolver.hpp"

namespace dlm::fluid {

class StokesSolver {
 public:
  struct Result {
    int iterations = 0;     ///< Uzawa-CG iterations
    double residual = 0.0;  ///< final ||r||_P / ||r_0||_P
  };

  /// Throws std::invalid_argument for c_mass < 0, c_visc <= 0, tol outside (0,1) or
  /// max_iterations < 1; FluidFailure if a factorisation fails. ops and dirichlet must outlive
  /// the solver.
  /// velocity_solver: the block solver by name with its parameters (VelocityBlockSolver.hpp;
  /// the multigrid inner solves stop at inner_tolerance(velocity_solver, tol)).
  /// pressure_outflow: per pressure node, 1 on a side with the do-nothing (outflow) condition;
  /// empty or all 0 for a closed box (then int p = 0 and the data must have zero net flux).
  StokesSolver(const FluidOperators& ops, const std::vector<char>& dirichlet, double c_mass,
               double c_visc, double tol, int max_iterations,
               const core::ModelChoice& velocity_solver = {"auto", {}},
               const std::vector<char>& pressure_outflow = {});

  /// Holds the velocity unknowns flagged in `held` (per node, not Dirichlet nodes) at the values
  /// solve() reads from udx, udy there, and adapts the preconditioner to the hole (above). An
  /// empty or all-zero vector holds none. Returns true if the velocity block built a factor
  /// (VelocityBlockSolver::set_held; the structured path builds nothing).
  bool set_held(const std::vector<char>& held);

  /// Solves the problem above. fx, fy: load vectors (int f . phi_i, all nodes; Dirichlet and
  /// held rows ignored); udx, udy: full vectors read at Dirichlet and held nodes only; p:
  /// initial guess in, zero-mean
  /// solution out; ux, uy: solution out (with multigrid, an initial guess in if of mesh size). The
  /// Dirichlet data must have zero net flux (the caller checks). Throws FluidFailure if Uzawa-CG
  /// does not converge within max_iterations or produces a non-finite value.
  Result solve(const Eigen::VectorXd& fx, const Eigen::VectorXd& fy, const Eigen::VectorXd& udx,
               const Eigen::VectorXd& udy, Eigen::VectorXd& ux, Eigen::VectorXd& uy,
               Eigen::VectorXd& p) const;

  /// Rebuilds the velocity block for another c_mass (the bdf2 scheme after its backward Euler
  /// first step, FluidSolver.hpp); nothing if c_mass is unchanged. The divergence and the pressure
  /// solver are independent of it. The old block is freed first, so that the peak memory stays that
  /// of one block. Throws like the constructor.
  void set_mass_coefficient(double c_mass);

  const VelocityBlockSolver& velocity_block() const { return *block_; }
  std::size_t memory_bytes() const;

 private:
  /// z = P^{-1} r on the zero-sum subspace (Cahouet & Chabard 1988).
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
  /// q = B0 (wx, wy): discrete divergence of interior velocities.
  void divergence(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy, Eigen::VectorXd& q) const;
  /// (wx, wy) = B0^T p.
  void gradient(const Eigen::VectorXd& p, Eigen::VectorXd& wx, Eigen::VectorXd& wy) const;

  const FluidOperators& ops_;
  const std::vector<char>& dirichlet_;  // outlives the solver (FluidSolver's)
  core::ModelChoice velocity_solver_;   // the block solver, for set_mass_coefficient
  std::unique_ptr<VelocityBlockSolver> block_;
  double c_mass_;
  double c_visc_;
  double tol_;
  double inner_tol_;
  int max_iterations_;
  FluidOperators::Matrix b0x_;  // divergence on interior velocity nodes, n_p x n_I
  FluidOperators::Matrix b0y_;
  FluidOperators::Matrix bdx_;  // divergence on Dirichlet velocity nodes, n_p x n_D (lifting)
  FluidOperators::Matrix bdy_;
  FluidOperators::Matrix b0xt_;  // transposes, n_I x n_p (row-major for parallel products)
  FluidOperators::Matrix b0yt_;
  PressurePoissonSolver poisson_;  // K_p^{-1} of the preconditioner
  bool open_ = false;              // an outflow side: p has no kernel, no zero mean
  std::vector<char> held_;         // set_held's flags (for set_mass_coefficient)
  Eigen::VectorXd weighted_mass_;  // w_q M_p with held nodes (empty: none)
  std::vector<int> dead_;          // pressure nodes with w_q = 0
  /// Removes the constants in a closed box (the kernel of B0^T); nothing in an open one.
  void gauge(Eigen::VectorXd& v) const;
};

}  // namespace dlm::fluid
