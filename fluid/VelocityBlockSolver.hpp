#pragma once
/// \file VelocityBlockSolver.hpp
/// Solver of the scalar velocity block A = c_mass M + c_visc K of Eqs. 28 and 29 with Dirichlet
/// nodes eliminated: A_II u_I = f_I - A_ID u_D. A_II is SPD and fixed for fixed dt. Methods,
/// chosen by name (FluidOptions::velocity_solver, velocity_solver_registry() below, each name
/// with its parameters), the two components in parallel (OpenMP, one thread each):
///  - "cholesky": factored once by sparse Cholesky (Eigen::SimplicialLLT, AMD ordering); each
///    solve is two triangular sweeps per component, exact to rounding. The sweeps are memory-
///    bandwidth bound (6.6M factor non-zeros at h = 1/96 on the seed channel, 60-100 ms per
///    two-component solve on the shared 2-core box) and the factor grows like N log N.
///  - "multigrid": CG preconditioned by a geometric multigrid V-cycle on the nested structured
///    meshes, matrix-free (VelocityMultigrid): h-independent iteration count, O(N) work and
///    memory, solves to a relative residual `tol` from an initial guess (3-8 iterations per
///    solve, each ~8 bandwidth-bound passes over the fine vectors; bench/fluid). Needs a uniform
///    mesh with Dirichlet nodes on the walls only; with a do-nothing (outflow) side, whose nodes
///    are unknowns, only CG with the diagonal (below) applies.
///  - "auto": the structured path when it applies, c_mass > 0 and n_interior >=
///    multigrid_min_nodes (below that the Cholesky factor is small and cheap); else Cholesky.
///    On the structured path a block whose condition bound is at most cg_max_condition (a
///    mass-dominated block, c_visc / (c_mass h^2) small) is solved by CG with the diagonal
///    instead of multigrid-CG (VelocityMultigrid.hpp), the rest by multigrid-CG.
///  - "petsc": CG with PETSc's algebraic multigrid, the matrix and the solve distributed over the
///    processes of an mpirun (PetscVelocityBlock.hpp; issue 18, first stage), to the relative
///    residual `tol` from an initial guess; one process works too. Any mesh and boundaries.
/// Parameters: multigrid_min_nodes, cg_max_condition ("auto"), inner_tol_ratio ("auto",
/// "multigrid": the iterative solves stop at inner_tol_ratio x the fluid's solver_tol, floored
/// at 1e-14).

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "core/Registry.hpp"
#include "fluid/FluidOperators.hpp"
#include "fluid/VelocityMultigrid.hpp"

namespace dlm::fluid {

class PetscVelocityBlock;

class VelocityBlockSolver {
 public:
  /// cholesky; structured: the multigrid or, below `cg_max_condition`, diagonal-CG path where
  /// the mesh allows it (else Cholesky); petsc: PetscVelocityBlock.
  enum class Method { cholesky, structured, petsc };
  /// `dirichlet[n]` != 0 marks prescribed velocity nodes; `tol`: relative residual of the
  /// iterative solves.
  /// Throws FluidFailure if a factorisation fails (c_mass, c_visc must be >= 0 and not both 0;
  /// checked by the caller). Scenes build it by name: make_velocity_block_solver().
  VelocityBlockSolver(const FluidOperators& ops, const std::vector<char>& dirichlet, double c_mass,
                      double c_visc, Method method, double tol, double cg_max_condition = 0.0);
  ~VelocityBlockSolver();
  VelocityBlockSolver(const VelocityBlockSolver&) = delete;
  VelocityBlockSolver& operator=(const VelocityBlockSolver&) = delete;

  int n_nodes() const { return static_cast<int>(to_interior_.size()); }
  int n_interior() const { return static_cast<int>(interior_.size()); }
  /// interior index -> node id, node id -> interior index (-1 for Dirichlet nodes).
  const std::vector<int>& interior_nodes() const { return interior_; }
  const std::vector<int>& interior_index() const { return to_interior_; }
  double c_mass() const { return c_mass_; }
  double c_visc() const { return c_visc_; }

  /// The full (all nodes) A, for the Dirichlet lifting A_ID u_D.
  const FluidOperators::Matrix& full_matrix() const { return a_full_; }
  /// Dirichlet node ids (ascending), and the values of a full vector at them.
  const std::vector<int>& dirichlet_nodes() const { return dirichlet_nodes_; }
  Eigen::VectorXd dirichlet_values(const Eigen::VectorXd& full) const;
  /// Lifted right-hand side f_I - A_ID u_D (interior vector) from full vectors f and u_D, in
  /// O(interior + boundary) work (A_ID stored apart: only rows next to the boundary).
  Eigen::VectorXd lifted_rhs(const Eigen::VectorXd& f, const Eigen::VectorXd& ud) const;
  /// Restriction of a full nodal vector to interior nodes, and the extension back.
  Eigen::VectorXd restrict(const Eigen::VectorXd& full) const;
  void extend(const Eigen::VectorXd& interior, Eigen::VectorXd& full) const;

  /// True if the structured iterative path is in use.
  bool uses_multigrid() const { return mg_ != nullptr; }
  /// True if PETSc solves the block (PetscVelocityBlock.hpp).
  bool uses_petsc() const { return petsc_ != nullptr; }
  /// True if the solves are iterative (structured or PETSc; false: Cholesky, exact).
  bool iterative() const { return mg_ || petsc_; }
  /// True if the structured or the PETSc path solves by CG with the diagonal (a
  /// well-conditioned block).
  bool uses_diagonal_cg() const;
  /// Relative tolerance of the multigrid solves.
  double tolerance() const { return tol_; }

  /// Held unknowns (the fluid inside bodies of prescribed motion, FluidSolver::set_held_velocity):
  /// `held` per mesh node, 1 for an unknown of the block (not a wall node) whose value the
  /// solves keep: they solve A_FF x_F = b_F - A_FH x_H on the free unknowns F, x_H given (the
  /// entries of the solution vector on entry, 0 without one) and left unchanged. The structured
  /// path masks its iteration (VelocityMultigrid::set_held: O(held) work, nothing rebuilt, so a
  /// moving body costs no factorisation); Cholesky and PETSc factor / build A_FF again. Returns
  /// true if it built a factor. Throws std::invalid_argument for a held wall node.
  bool set_held(const std::vector<char>& held);
  /// The held unknowns (interior indices, ascending).
  const std::vector<int>& held() const { return held_; }
  /// Sets the held entries of the interior vector x from the full vector `full` (x is made of
  /// size n_interior(), zero, if it is not); nothing without held unknowns.
  void hold(const Eigen::VectorXd& full, Eigen::VectorXd& x) const;

  /// Solves A_II x_c = rhs_c in place for the two components c = x, y (interior vectors; held
  /// unknowns 0).
  void solve_interior(Eigen::VectorXd& rx, Eigen::VectorXd& ry) const;
  /// Solves A_II (x, y) = (bx, by) (interior vectors); x, y hold an initial guess on entry if
  /// they have size n_interior() (iterative paths; all paths read the held values there).
  /// `tol`: relative residual for the iterative paths (Cholesky is exact and ignores it).
  void solve_interior(const Eigen::VectorXd& bx, const Eigen::VectorXd& by, Eigen::VectorXd& x,
                      Eigen::VectorXd& y, double tol) const;
  /// Full solve: rows of interior nodes A u = f, u = u_D at Dirichlet nodes (u_D read only there)
  /// and at held nodes (set_held). With an iterative path, ux and uy on entry (if of size
  /// n_nodes()) are the initial guess.
  void solve_full(const Eigen::VectorXd& fx, const Eigen::VectorXd& fy, const Eigen::VectorXd& udx,
                  const Eigen::VectorXd& udy, Eigen::VectorXd& ux, Eigen::VectorXd& uy) const;

  /// Non-zeros of the Cholesky factor L (0 with multigrid; for the memory estimate and the
  /// benchmark).
  std::size_t factor_nonzeros() const;
  /// Iterations of the iterative solves (multigrid-CG or PETSc's CG) summed over all solves
  /// and both components so far (benchmark).
  long long multigrid_iterations() const { return mg_iterations_[0] + mg_iterations_[1]; }
  std::size_t memory_bytes() const;

 private:
  double c_mass_;
  double c_visc_;
  std::vector<int> interior_;
  std::vector<int> to_interior_;
  std::vector<int> dirichlet_nodes_;
  double tol_;
  FluidOperators::Matrix a_full_;
  FluidOperators::Matrix a_id_;  // n_I x n_D coupling of interior rows to Dirichlet columns
  std::unique_ptr<VelocityMultigrid> mg_;
  std::unique_ptr<PetscVelocityBlock> petsc_;
  bool petsc_wanted_ = false;  // the PETSc method (petsc_ is rebuilt by factor())
  bool petsc_jacobi_ = false;  // its preconditioner: the diagonal (else algebraic multigrid)
  std::vector<int> held_;      // held unknowns (interior indices; set_held)
  std::vector<int> free_;      // free interior indices (empty: no held unknowns)
  std::vector<int> to_free_;   // interior index -> free index, -1 held (empty: none held)
  mutable std::array<long long, 2> mg_iterations_{0, 0};
  /// Factors (Cholesky) or builds (PETSc) A_FF.
  void factor();
  /// b_F - A_FH x_H on the free unknowns (b itself without held unknowns).
  Eigen::VectorXd free_rhs(const Eigen::VectorXd& b, const Eigen::VectorXd& x) const;
  /// x_F = f, x_H kept (0 if x is not of size n_interior()).
  void scatter_free(const Eigen::VectorXd& f, Eigen::VectorXd& x) const;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt_;
};

/// What the memory estimate needs of a method without building it.
struct VelocitySolverInfo {
  /// True if the method asks for the multigrid path for a block of `n_interior` unknowns per
  /// component and mass coefficient `c_mass` (the mesh must still allow it).
  std::function<bool(const core::Parameters&, double n_interior, double c_mass)> wants_multigrid;
};

/// Methods are built on (operators, Dirichlet flags, c_mass, c_visc, the fluid's solver_tol).
using VelocitySolverRegistry =
    core::Registry<VelocityBlockSolver, VelocitySolverInfo, const FluidOperators&,
                   const std::vector<char>&, double, double, double>;

/// "auto", "cholesky", "multigrid".
const VelocitySolverRegistry& velocity_solver_registry();

/// The block solver `choice` names (fluid.velocity_solver with its parameters).
std::unique_ptr<VelocityBlockSolver> make_velocity_block_solver(const core::ModelChoice& choice,
                                                                const FluidOperators& ops,
                                                                const std::vector<char>& dirichlet,
                                                                double c_mass, double c_visc,
                                                                double solver_tol);

/// The relative tolerance of the inexact inner solves: inner_tol_ratio x solver_tol, floored at
/// 1e-14 (the ratio's default where the method has none: Cholesky is exact anyway).
double inner_tolerance(const core::ModelChoice& choice, double solver_tol);

}  // namespace dlm::fluid
