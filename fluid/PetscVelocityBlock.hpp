#pragma once
/// \file PetscVelocityBlock.hpp
/// The velocity block A_II of Eqs. 28-29 (VelocityBlockSolver.hpp) solved with PETSc 3.18
/// across the processes of the run (core/Parallel.hpp; issue 18, first stage): A_II as a
/// distributed AIJ matrix, its rows split into contiguous blocks (PetscSplitOwnership), solved
/// by CG to a relative residual ||b - A x|| <= tol ||b||, preconditioned by the diagonal for a
/// mass-dominated block (the caller decides: VelocityBlockSolver.hpp) and else by algebraic
/// multigrid: hypre's BoomerAMG (Henson & Yang 2002) where PETSc was built with hypre (Debian's
/// is), else PETSc's smoothed aggregation GAMG (Adams, Brezina, Hu & Tuminaro 2003). BoomerAMG
/// was measured 1.6x faster than GAMG's defaults on the Stokes-settling block (3.9 against 11
/// CG iterations per solve; docs/validation.md, several processes); the solution
/// gathered to every process (VecScatterCreateToAll), each of which holds the whole fluid state:
/// only this solve is distributed so far. The same operator on every process count, so the
/// answers differ between counts only by the solver tolerance (the preconditioner's
/// aggregates, and so the iterates, depend on the split).
/// PETSc options with the prefix `dlmfd_velocity_` override these choices from the
/// environment, e.g. PETSC_OPTIONS="-dlmfd_velocity_pc_type hypre".

#include <cstddef>
#include <memory>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace dlm::fluid {

class PetscVelocityBlock {
 public:
  /// `a`: the whole n x n symmetric positive definite block, the same on every process (each
  /// copies its own rows); `jacobi`: precondition by the diagonal (else GAMG). Starts MPI and
  /// PETSc if they are not running. Throws FluidFailure if PETSc refuses the matrix.
  PetscVelocityBlock(const Eigen::SparseMatrix<double, Eigen::RowMajor>& a, bool jacobi);
  ~PetscVelocityBlock();
  PetscVelocityBlock(const PetscVelocityBlock&) = delete;
  PetscVelocityBlock& operator=(const PetscVelocityBlock&) = delete;

  /// Solves A x = b (whole vectors, the same on every process) to the relative residual `tol`;
  /// x on entry is the initial guess if it has size n (else zero). Returns the CG iterations.
  /// Throws FluidFailure if CG does not converge in `max_iterations` or breaks down.
  int solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tol, int max_iterations) const;

  /// True if the preconditioner is the diagonal (false: algebraic multigrid).
  bool jacobi() const;

  /// This process's share of the matrix and of the preconditioner's operators, bytes (an
  /// estimate: the AIJ non-zeros of every level).
  std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dlm::fluid
