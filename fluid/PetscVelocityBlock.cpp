#include "fluid/PetscVelocityBlock.hpp"

#include <cstdlib>
#include <string>
#include <vector>

#include <petscksp.h>

#include "core/Parallel.hpp"
#include "fluid/FluidFailure.hpp"

namespace dlm::fluid {

namespace {

/// Throws FluidFailure naming the PETSc call if it failed (every return code is checked).
void check(PetscErrorCode code, const char* call) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw FluidFailure(std::string("velocity block (petsc): ") + call +
                     " failed: " + (text ? text : "error " + std::to_string(code)));
}

void finalize_petsc() {
  PetscBool finalized = PETSC_FALSE;
  PetscFinalized(&finalized);
  if (!finalized) PetscFinalize();
}

/// PETSc on MPI_COMM_WORLD, started once; finalised at exit, before MPI (atexit is LIFO and
/// core::parallel registered MPI's finalisation first).
void ensure_petsc() {
  PetscBool up = PETSC_FALSE;
  PetscInitialized(&up);
  if (up) return;
  core::parallel::ensure_mpi();
  check(PetscInitializeNoArguments(), "PetscInitialize");
  // PETSc's own error handler prints a traceback and may abort; ours throws instead.
  check(PetscPushErrorHandler(PetscIgnoreErrorHandler, nullptr), "PetscPushErrorHandler");
  std::atexit(finalize_petsc);
}

}  // namespace

struct PetscVelocityBlock::Impl {
  Mat a = nullptr;
  KSP ksp = nullptr;
  Vec b = nullptr, x = nullptr, x_all = nullptr;
  VecScatter to_all = nullptr;
  PetscInt n = 0, row_begin = 0, row_end = 0;
  bool jacobi = false;
  ~Impl() {
    if (to_all) VecScatterDestroy(&to_all);
    if (x_all) VecDestroy(&x_all);
    if (x) VecDestroy(&x);
    if (b) VecDestroy(&b);
    if (ksp) KSPDestroy(&ksp);
    if (a) MatDestroy(&a);
  }
};

PetscVelocityBlock::PetscVelocityBlock(const Eigen::SparseMatrix<double, Eigen::RowMajor>& a,
                                       bool jacobi)
    : impl_(std::make_unique<Impl>()) {
  ensure_petsc();
  Impl& m = *impl_;
  m.n = static_cast<PetscInt>(a.rows());
  PetscInt local = PETSC_DECIDE;
  check(PetscSplitOwnership(PETSC_COMM_WORLD, &local, &m.n), "PetscSplitOwnership");
  check(MPI_Scan(&local, &m.row_end, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD), "MPI_Scan");
  m.row_begin = m.row_end - local;

  // Exact preallocation: per owned row, the non-zeros inside and outside the diagonal block.
  std::vector<PetscInt> d_nnz(static_cast<std::size_t>(local)), o_nnz(d_nnz.size());
  for (PetscInt r = m.row_begin; r < m.row_end; ++r) {
    PetscInt in = 0, out = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(a, r); it; ++it)
      (it.col() >= m.row_begin && it.col() < m.row_end ? in : out)++;
    d_nnz[static_cast<std::size_t>(r - m.row_begin)] = in;
    o_nnz[static_cast<std::size_t>(r - m.row_begin)] = out;
  }
  check(MatCreateAIJ(PETSC_COMM_WORLD, local, local, m.n, m.n, 0, d_nnz.data(), 0, o_nnz.data(),
                     &m.a),
        "MatCreateAIJ");
  for (PetscInt r = m.row_begin; r < m.row_end; ++r) {
    const auto begin = a.outerIndexPtr()[r], end = a.outerIndexPtr()[r + 1];
    std::vector<PetscInt> cols(a.innerIndexPtr() + begin, a.innerIndexPtr() + end);
    check(MatSetValues(m.a, 1, &r, static_cast<PetscInt>(cols.size()), cols.data(),
                       a.valuePtr() + begin, INSERT_VALUES),
          "MatSetValues");
  }
  check(MatAssemblyBegin(m.a, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(m.a, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  check(MatSetOption(m.a, MAT_SPD, PETSC_TRUE), "MatSetOption");

  check(KSPCreate(PETSC_COMM_WORLD, &m.ksp), "KSPCreate");
  check(KSPSetOperators(m.ksp, m.a, m.a), "KSPSetOperators");
  check(KSPSetType(m.ksp, KSPCG), "KSPSetType");
  check(KSPSetNormType(m.ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  PC pc = nullptr;
  check(KSPGetPC(m.ksp, &pc), "KSPGetPC");
  m.jacobi = jacobi;
  if (m.jacobi) {
    check(PCSetType(pc, PCJACOBI), "PCSetType");
  } else if (PCSetType(pc, PCHYPRE) != 0) {  // BoomerAMG where PETSc has hypre (Debian's does)
    check(PCSetType(pc, PCGAMG), "PCSetType");
  }
  check(KSPSetOptionsPrefix(m.ksp, "dlmfd_velocity_"), "KSPSetOptionsPrefix");
  check(KSPSetFromOptions(m.ksp), "KSPSetFromOptions");
  check(KSPSetUp(m.ksp), "KSPSetUp");
  check(MatCreateVecs(m.a, &m.x, &m.b), "MatCreateVecs");
  check(VecScatterCreateToAll(m.x, &m.to_all, &m.x_all), "VecScatterCreateToAll");
}

PetscVelocityBlock::~PetscVelocityBlock() = default;

int PetscVelocityBlock::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tol,
                              int max_iterations) const {
  Impl& m = *impl_;
  const bool guess = x.size() == m.n;
  PetscScalar* pb = nullptr;
  PetscScalar* px = nullptr;
  check(VecGetArray(m.b, &pb), "VecGetArray");
  check(VecGetArray(m.x, &px), "VecGetArray");
  for (PetscInt r = m.row_begin; r < m.row_end; ++r) {
    pb[r - m.row_begin] = b[r];
    px[r - m.row_begin] = guess ? x[r] : 0.0;
  }
  check(VecRestoreArray(m.b, &pb), "VecRestoreArray");
  check(VecRestoreArray(m.x, &px), "VecRestoreArray");
  check(KSPSetInitialGuessNonzero(m.ksp, guess ? PETSC_TRUE : PETSC_FALSE),
        "KSPSetInitialGuessNonzero");
  check(KSPSetTolerances(m.ksp, tol, 0.0, PETSC_DEFAULT, max_iterations), "KSPSetTolerances");
  check(KSPSolve(m.ksp, m.b, m.x), "KSPSolve");
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  PetscInt iterations = 0;
  check(KSPGetConvergedReason(m.ksp, &reason), "KSPGetConvergedReason");
  check(KSPGetIterationNumber(m.ksp, &iterations), "KSPGetIterationNumber");
  if (reason < 0) {
    PetscReal rnorm = 0.0;
    KSPGetResidualNorm(m.ksp, &rnorm);
    throw FluidFailure("velocity block (petsc): CG did not converge (" +
                       std::string(KSPConvergedReasons[reason]) + " after " +
                       std::to_string(iterations) + " iterations, residual " +
                       std::to_string(rnorm) + ")");
  }
  // Every process gets the whole solution.
  check(VecScatterBegin(m.to_all, m.x, m.x_all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  check(VecScatterEnd(m.to_all, m.x, m.x_all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  const PetscScalar* pa = nullptr;
  check(VecGetArrayRead(m.x_all, &pa), "VecGetArrayRead");
  x = Eigen::Map<const Eigen::VectorXd>(pa, m.n);
  check(VecRestoreArrayRead(m.x_all, &pa), "VecRestoreArrayRead");
  return static_cast<int>(iterations);
}

bool PetscVelocityBlock::jacobi() const {
  return impl_->jacobi;
}

std::size_t PetscVelocityBlock::memory_bytes() const {
  MatInfo info;
  if (MatGetInfo(impl_->a, MAT_LOCAL, &info) != 0) return 0;
  // The matrix, about as much again for GAMG's coarse operators and prolongators, and the
  // gathered solution.
  return static_cast<std::size_t>(2.0 * info.nz_allocated *
                                  (sizeof(PetscScalar) + sizeof(PetscInt))) +
         static_cast<std::size_t>(impl_->n) * sizeof(PetscScalar);
}

}  // namespace dlm::fluid
