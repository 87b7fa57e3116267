#pragma once
/// \file VelocityMultigrid.hpp
/// Iterative solver of the scalar velocity block A = c_mass M + c_visc K of Eqs. 28/29 (Dirichlet
/// nodes eliminated) on the structured mesh: conjugate gradient preconditioned by one geometric
/// multigrid V-cycle on the nested meshes h, 2h, 4h, ... (Hackbusch 1985, Multi-Grid Methods and
/// Applications; Trottenberg, Oosterlee & Schueller 2001, Multigrid, Sec. 2 and 7.8).
///
/// Algorithm:
///  - Every level is matrix-free: on a uniform mesh with SW-NE diagonals, P1 mass and stiffness
///    are the same 7-point stencil (centre, +-x, +-y, +-(x+y)) at every interior node. The fine
///    stencils are read from the assembled M and K and checked row by row (try_build returns
///    null if any row differs, e.g. a non-uniform mesh: the caller then factors).
///  - Periodic directions (StructuredMesh.hpp): the level's grid carries one ghost column (row)
///    on each side, refilled from the opposite side before every stencil, restriction or
///    prolongation reads a vector, so the same loops run across the seam; coarsening keeps at
///    least 4 cells along a periodic direction. Ghost entries are copies and take no part in
///    the inner products (they are zero in r and A p, the vectors every product involves).
///  - Coarse operators: Galerkin A_2h = P^T A_h P with P the P1 interpolation of the nested
///    meshes, which for conforming nested P1 spaces is the rediscretised operator:
///    c_mass M_2h + c_visc K_2h, i.e. mass stencil x 4, stiffness stencil unchanged.
///  - P: linear interpolation (a fine node at the middle of a coarse edge, including the coarse
///    diagonal, takes the mean of its two ends); restriction R = P^T.
///  - Smoother: damped Jacobi, omega = 2/3 (D^-1 A has spectrum in (0, 2] for these diagonally
///    dominated stencils, so omega < 1 keeps the V-cycle SPD), one pre- and one post-sweep: a
///    symmetric V(1,1)-cycle, valid as a CG preconditioner. Coarsest level: sparse Cholesky.
///    The passes are fused (first sweep + residual, A p + p.Ap, CG updates + ||r||): the solve is
///    bandwidth-bound, ~8 passes over the fine vectors per iteration.
///  - The V-cycle runs in single precision (half the memory traffic of the bandwidth-bound
///    passes); the outer iteration, residuals and solution stay double, so the attainable
///    accuracy is that of double. The rounding makes the preconditioner slightly variable:
///    flexible (Polak-Ribiere) CG, Notay (2000), SIAM J. Sci. Comput. 22.
///  - Outer: PCG, stop when ||b - A x||_2 <= tol ||b||_2 (recursive residual), from the initial
///    guess passed in. Rate per iteration ~0.05-0.1, independent of h, dt and eta.
///  - Well-conditioned blocks: where c_visc / (c_mass h^2) is small (the seed's DKT fluid:
///    eta dt / h^2 ~ 1) the block is mass-dominated at the mesh scale and its condition number
///    is a few units, bounded from the stencil's symbol (condition()); the coarse levels then
///    add little, and below `cg_max_condition` no hierarchy is built: the solve is CG with the
///    (constant) diagonal, in double: each iteration is one fused pass (direction update,
///    stencil, p.Ap) and one update pass (u, r, ||r||), about 0.4 of a multigrid iteration,
///    at a rate (sqrt(k) - 1) / (sqrt(k) + 1) per iteration. At k = 4 (Case A's block) it takes
///    1.9x the multigrid iterations for 0.8x the time (bench_fluid solvers); the iterations grow
///    like sqrt(k), so the two break even near k = 6, the default threshold.
///  - Open sides: the nodes of a do-nothing (outflow) side are unknowns whose rows are not the
///    stencil; they are kept as a list of rows read from M and K and applied after the stencil
///    (BoundaryRow), on the CG-with-the-diagonal path only (the hierarchy has no coarse rows
///    for them: a viscous block with an open side is refused and factored by the caller). Their
///    diagonal differs from the stencil's, so the iteration is CG on A, not exactly PCG with
///    the diagonal; the condition bound ignores them.
/// Vectors inside are padded to all mesh nodes (zero at the Dirichlet nodes), so the stencil
/// needs no boundary test. Two independent workspaces let the two velocity components run in
/// parallel (one thread each); each solve is serial, so results do not depend on thread count.

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "fluid/FluidOperators.hpp"

namespace dlm::fluid {

class VelocityMultigrid {
 public:
  /// Builds the hierarchy, or returns null if the mesh is not a uniform structured grid with
  /// Dirichlet nodes on its walls only, if it cannot be coarsened at least once, or if a
  /// boundary node is an unknown (an outflow side) and the block is not solved by CG with the
  /// diagonal.
  /// c_mass >= 0, c_visc >= 0, not both zero (checked by the caller).
  /// cg_max_condition: if the block's condition bound (condition()) is at most this, no
  /// hierarchy is built and the solves are CG with the diagonal (0: always multigrid).
  static std::unique_ptr<VelocityMultigrid> try_build(const FluidOperators& ops,
                                                      const std::vector<char>& dirichlet,
                                                      double c_mass, double c_visc,
                                                      double cg_max_condition = 0.0);

  int n_levels() const { return static_cast<int>(levels_.size()); }
  /// True if the solves are CG with the diagonal (a well-conditioned block), false: multigrid.
  bool diagonal_only() const { return diagonal_only_; }
  /// Upper bound of the fine block's condition number, from its stencil's symbol.
  double condition() const { return condition_; }
  /// Solves A_II x = b for component slot `c` (0 or 1: the workspace; slots may run
  /// concurrently). b, x are interior vectors (Dirichlet nodes dropped, node order); x holds the
  /// initial guess on entry if it has the right size (else zero). Returns the PCG iterations.
  /// Throws FluidFailure if it does not reach tol within max_iterations or breaks down.
  int solve(int c, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tol,
            int max_iterations) const;
  /// Holds the interior unknowns `interior_indices` (sorted, distinct) at the values their
  /// entries of x have on entry to each solve (0 without an initial guess): the solve is then
  /// A_FF x_F = b_F - A_FH x_H on the free unknowns F (b's held entries are ignored), by the
  /// same iteration masked (the residual, the directions and the preconditioned residual are
  /// zeroed at the held unknowns, O(held) per iteration; the preconditioner Z V Z is SPD on
  /// the free unknowns). No hierarchy is built again: each coarse level holds the unknowns
  /// whose fine twin is held (its smoothing and residuals masked the same way; the coarsest
  /// direct solve is not, its result is masked). Diagonal CG loses nothing: the eigenvalues of
  /// a principal submatrix lie within those of the block. Empty: no held unknowns.
  void set_held(const std::vector<int>& interior_indices);
  std::size_t memory_bytes() const;

 private:
  /// One mesh level: 7-point stencil on the padded node grid, row stride s: nx + 1 columns
  /// (node i at column i) with walls in x, nx + 2 (node i at column i + 1, ghosts at 0 and
  /// nx + 1) periodic in x; rows likewise. Offsets: 0, -1, +1, -s, +s, -s-1, +s+1.
  struct Level {
    int nx = 0;
    int ny = 0;
    bool px = false, py = false;  ///< periodic in x, y
    int s = 0;                    ///< row stride (padded columns)
    int rows = 0;                 ///< padded rows
    int i_hi = 0, j_hi = 0;       ///< last unknown column, row (the first is 1)
    int ox = 0, oy = 0;           ///< storage offset of node (0, 0): 1 along a periodic direction
    int index(int i, int j) const { return (j + oy) * s + (i + ox); }
    std::array<double, 7> c{};
    std::array<float, 7> cf{};  // single-precision copy for the V-cycle
    double inv_diag = 0.0;
    std::vector<int> held;  ///< padded indices of the held unknowns on this level (set_held)
  };
  /// Per-component scratch vectors (padded, per level) and the PCG vectors of the fine level.
  struct Workspace {
    std::vector<Eigen::VectorXf> x, b, t;  // V-cycle vectors, single precision
    Eigen::VectorXd r, z, p, q, u;
  };

  VelocityMultigrid() = default;
  static Level make_level(int nx, int ny, bool px, bool py);
  /// Copies the opposite sides into the ghost columns/rows of v (no-op without periodicity).
  template <class V>
  static void fill_ghosts(const Level& l, V& v);
  /// y = x + omega D^-1 (b - A x) on the interior nodes.
  /// (The vectors read at neighbours are non-const: their ghosts are refilled first.)
  static void jacobi(const Level& l, Eigen::VectorXf& x, const Eigen::VectorXf& b,
                     Eigen::VectorXf& y);
  /// From x = 0: x = omega D^-1 b and r = b - A x (one fused pass).
  static void first_sweep(const Level& l, Eigen::VectorXf& b, Eigen::VectorXf& x,
                          Eigen::VectorXf& r);
  /// y = A x on the unknowns of padded row j (x's ghosts filled by the caller).
  static void stencil_row(const Level& l, const double* x, double* y, int j);
  /// y = A x, returns x . y (the boundary rows included on the fine level).
  double apply_dot(const Level& l, Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  /// p = r + beta p (beta < 0: p = r), y = A p; returns p . q (fused with walls).
  double direction_apply_dot(const Level& l, const Eigen::VectorXd& r, double beta,
                             Eigen::VectorXd& p, Eigen::VectorXd& q) const;
  void residual(const Level& l, Eigen::VectorXd& x, const Eigen::VectorXd& b,
                Eigen::VectorXd& r) const;
  /// y = A x at the boundary rows only (padded fine vectors); returns their part of x . y.
  double boundary_apply_dot(const double* x, double* y) const;
  static void restrict_to(const Level& fine, Eigen::VectorXf& rf, const Level& coarse,
                          Eigen::VectorXf& rc);
  static void prolong_add(const Level& coarse, Eigen::VectorXf& xc, const Level& fine,
                          Eigen::VectorXf& xf);
  /// z = V(b) into w.x[level]; b must not alias w.x/w.t of that level.
  void vcycle(Workspace& w, int level, Eigen::VectorXf& b) const;

  /// The row of a boundary unknown (a node of a do-nothing side): padded index k, its non-zeros
  /// (padded columns, values of c_mass M + c_visc K; Dirichlet columns left out).
  struct BoundaryRow {
    int k = 0;
    int n = 0;
    std::array<int, 7> col{};
    std::array<double, 7> val{};
  };
  std::vector<BoundaryRow> boundary_rows_;  // empty unless a side is open (diagonal CG only)
  std::vector<int> interior_;               // fine interior index -> padded (node) index
  std::vector<int> held_;                   // padded indices of the held unknowns (set_held)
  std::vector<int> held_interior_;          // their interior indices
  std::vector<Level> levels_;
  std::vector<int> coarse_interior_;  // coarsest interior index -> padded index
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>
      coarse_llt_;
  mutable std::array<Workspace, 2> work_;
  bool diagonal_only_ = false;
  double condition_ = 0.0;
};

}  // namespace dlm::fluid
