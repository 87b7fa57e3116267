#pragma once
/// \file PressurePoissonSolver.hpp
/// Solves K_p y = r for the P1 Laplacian K_p of the pressure mesh (side 2h), the K_p^{-1} of the
/// Cahouet & Chabard (1988) preconditioner of the Stokes sub-step (Eq. 28; StokesSolver.hpp).
///
/// Two ways, chosen at construction:
///  - fast (every side a wall, periodic or an outflow side): on the uniform
///    mesh with SW-NE diagonals the P1 stiffness has no diagonal coupling (the hypotenuse faces
///    the right angle, cot 90 deg = 0), so K_p = T_x (x) W_y + W_x (x) T_y exactly, with, along a
///    walled direction of n cells, T = tridiag(-1, 2, -1) with end entries 1 and W = diag(1/2,
///    1, ..., 1, 1/2) (the Neumann rows), and along a periodic one T circulant and W = I.
///    W^{-1} T is diagonalised by the cosine modes cos(pi k j / n), eigenvalue 2 - 2 cos(pi k / n)
///    (a DCT-I, FFTW's REDFT00), and a circulant T by the Fourier modes, 2 - 2 cos(2 pi k / n)
///    (FFTW's R2HC / HC2R): y = (1 / N) F^T Lambda^{-1} F (W^{-1} r) with N = 2n per walled and n
///    per periodic direction (the separable fast Poisson solver; Swarztrauber 1977, SIAM Rev. 19;
///    Frigo & Johnson 2005, Proc. IEEE 93). The constant mode (the kernel) is dropped, so r must
///    sum to zero and y is one of the solutions (the caller fixes the constant). O(N log N) and
///    exact to round-off; the stencil is checked against the assembled K_p entry by entry.
///    With outflow sides (p = 0 at the nodes of a side but its two ends, whose velocity nodes
///    belong to the walls) the same with the fixed sides' transforms (N-D, D-N, D-D along that
///    direction; PressurePoissonSolver.cpp) and the free end nodes by a capacitance matrix
///    (Buzbee, Dorr, George & Golub 1971, SIAM J. Numer. Anal. 8): at most 8 nodes, each one
///    fast solve at construction and a dense Schur complement; no kernel then.
///  - Cholesky otherwise (fixed nodes that do not form whole sides, more than 8 free ends, or a
///    stencil that does not match): sparse Cholesky of K_p with the fixed nodes removed (node 0
///    pinned in a closed box), factored once; y = 0 at the fixed nodes.
/// A solve uses one internal buffer: not re-entrant (one solver per thread).

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "fluid/FluidOperators.hpp"

namespace dlm::fluid {

class PressurePoissonSolver {
 public:
  /// ops: the operators (K_p and the pressure mesh's periodicity); fixed: per pressure node, 1
  /// where p = 0 is imposed (outflow sides); empty or all 0 for a closed box. Throws FluidFailure
  /// if the Cholesky factorisation fails.
  PressurePoissonSolver(const FluidOperators& ops, const std::vector<char>& fixed);
  ~PressurePoissonSolver();
  PressurePoissonSolver(const PressurePoissonSolver&) = delete;
  PressurePoissonSolver& operator=(const PressurePoissonSolver&) = delete;

  /// y = K_p^{-1} r (closed box: r summing to zero, y up to a constant). Sizes: pressure nodes.
  void solve(const Eigen::VectorXd& r, Eigen::VectorXd& y) const;
  /// True if the separable fast solver is used.
  bool fast() const { return fft_ != nullptr; }
  std::size_t memory_bytes() const;

 private:
  struct Fft;  // FFTW plans and buffer (PressurePoissonSolver.cpp)
  /// The fast solver for these fixed nodes, or nullptr where they have no separable form.
  static std::unique_ptr<Fft> fixed_sides_fft(const FluidOperators::Matrix& kp,
                                              const std::vector<char>& fixed, int cells_x, bool px,
                                              int cells_y, bool py);
  std::unique_ptr<Fft> fft_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt_;
  std::vector<int> free_;  // Cholesky: the nodes of its rows
};

}  // namespace dlm::fluid
