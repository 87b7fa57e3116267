#include "fluid/VelocityMultigrid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "fluid/FluidFailure.hpp"

namespace dlm::fluid {

namespace {

constexpr double kOmega = 2.0 / 3.0;  // damped Jacobi weight (see the header)
constexpr int kCoarseNodes = 1024;    // stop coarsening at or below this many interior nodes

/// Stencil position of a neighbour offset (di, dj), -1 if not in the stencil.
int stencil_slot(int di, int dj) {
  if (dj == 0) return di == 0 ? 0 : di == -1 ? 1 : di == 1 ? 2 : -1;
  if (di == 0) return dj == -1 ? 3 : dj == 1 ? 4 : -1;
  if (di == dj) return di == -1 ? 5 : di == 1 ? 6 : -1;
  return -1;
}

/// The node grid of the fine mesh: node id = j columns + i (StructuredMesh numbering).
struct Grid {
  int nx, ny, columns;
  bool px, py;
  /// Offset of node b from node a along one direction, wrapped to the nearest image.
  static int offset(int a, int b, int n, bool periodic) {
    int d = b - a;
    if (periodic) {
      if (d > n / 2) d -= n;
      if (d < -n / 2) d += n;
    }
    return d;
  }
  int slot(int row, int col) const {
    return stencil_slot(offset(row % columns, col % columns, nx, px),
                        offset(row / columns, col / columns, ny, py));
  }
};

/// Reads the 7-point stencil of row r0 of m and checks that every row in `rows` has it (to
/// 1e-12 relative). Returns false if not.
bool uniform_stencil(const FluidOperators::Matrix& m, const Grid& grid, int r0,
                     const std::vector<int>& rows, std::array<double, 7>& c) {
  auto row_stencil = [&](int r, std::array<double, 7>& v) {
    v.fill(0.0);
    for (FluidOperators::Matrix::InnerIterator it(m, r); it; ++it) {
      const int k = grid.slot(r, static_cast<int>(it.col()));
      if (k < 0) return false;
      v[k] += it.value();
    }
    return true;
  };
  if (!row_stencil(r0, c)) return false;
  double scale = 0.0;
  for (double v : c) scale = std::max(scale, std::abs(v));
  std::array<double, 7> v{};
  for (int r : rows) {
    if (!row_stencil(r, v)) return false;
    for (int k = 0; k < 7; ++k)
      if (std::abs(v[k] - c[k]) > 1e-12 * scale) return false;
  }
  return true;
}

double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.dot(b);
}

/// The failure of an iteration that did not reach its tolerance.
FluidFailure not_converged(const char* method, int iterations, double ratio, double tol) {
  return FluidFailure(std::string("velocity block (Eqs. 28/29): ") + method +
                      " did not converge in " + std::to_string(iterations) +
                      " iterations (residual ratio " + std::to_string(ratio) + ", tolerance " +
                      std::to_string(tol) + ")");
}

/// Dot products over [begin, end) accumulated in four interleaved partial sums each, so that the
/// additions do not form one chain of dependent floating-point operations (the loop then runs
/// at the adder's throughput, not its latency). N = 1: a . b; N = 2: a . b and b . c.
template <int N>
struct PartialSums {
  std::array<std::array<double, 4>, N> acc{};
  template <class A, class B>
  void add(const A* a, const B* b, Eigen::Index begin, Eigen::Index end) {
    static_assert(N == 1);
    Eigen::Index k = begin;
    for (; k + 4 <= end; k += 4)
      for (int q = 0; q < 4; ++q) acc[0][q] += double(a[k + q]) * double(b[k + q]);
    for (; k < end; ++k) acc[0][0] += double(a[k]) * double(b[k]);
  }
  template <class A, class B, class C>
  void add(const A* a, const B* b, const C* c, Eigen::Index begin, Eigen::Index end) {
    static_assert(N == 2);
    Eigen::Index k = begin;
    for (; k + 4 <= end; k += 4)
      for (int q = 0; q < 4; ++q) {
        acc[0][q] += double(a[k + q]) * double(b[k + q]);
        acc[1][q] += double(b[k + q]) * double(c[k + q]);
      }
    for (; k < end; ++k) {
      acc[0][0] += double(a[k]) * double(b[k]);
      acc[1][0] += double(b[k]) * double(c[k]);
    }
  }
  double sum(int i) const {
    const auto& v = acc[static_cast<std::size_t>(i)];
    return (v[0] + v[1]) + (v[2] + v[3]);
  }
};

/// Upper bound of the condition number of a symmetric 7-point stencil (centre, +-x, +-y,
/// +-(x+y)): the ratio of the largest to the smallest value of its symbol
/// f(a, b) = c0 + 2 c1 cos a + 2 c3 cos b + 2 c5 cos(a + b), sampled on a 129 x 257 grid of
/// [0, pi] x [-pi, pi] (f(-a, -b) = f(a, b)). The eigenvalues of the operator with walls or
/// periodic sides lie within the symbol's range (Boettcher & Grudsky 2005, Spectral Properties
/// of Banded Toeplitz Matrices, Ch. 1), so this is their spread up to the sampling. Infinite
/// if the symbol is not positive.
double condition_bound(const std::array<double, 7>& c) {
  const double pi = std::acos(-1.0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (int i = 0; i <= 128; ++i)
    for (int j = -128; j <= 128; ++j) {
      const double a = pi * i / 128.0;
      const double b = pi * j / 128.0;
      const double f =
          c[0] + 2.0 * c[1] * std::cos(a) + 2.0 * c[3] * std::cos(b) + 2.0 * c[5] * std::cos(a + b);
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace

VelocityMultigrid::Level VelocityMultigrid::make_level(int nx, int ny, bool px, bool py) {
  Level l;
  l.nx = nx;
  l.ny = ny;
  l.px = px;
  l.py = py;
  l.ox = px ? 1 : 0;
  l.oy = py ? 1 : 0;
  l.s = px ? nx + 2 : nx + 1;
  l.rows = py ? ny + 2 : ny + 1;
  l.i_hi = px ? nx : nx - 1;
  l.j_hi = py ? ny : ny - 1;
  return l;
}

template <class V>
void VelocityMultigrid::fill_ghosts(const Level& l, V& v) {
  // Periodic x: column 0 is node nx - 1 (storage nx), column nx + 1 is node 0 (storage 1);
  // then periodic y copies whole rows, ghost columns included (the corners of x and y).
  if (l.px)
    for (int r = 0; r < l.rows; ++r) {
      v[r * l.s] = v[r * l.s + l.nx];
      v[r * l.s + l.nx + 1] = v[r * l.s + 1];
    }
  if (l.py)
    for (int c = 0; c < l.s; ++c) {
      v[c] = v[l.ny * l.s + c];
      v[(l.ny + 1) * l.s + c] = v[l.s + c];
    }
}

std::unique_ptr<VelocityMultigrid> VelocityMultigrid::try_build(const FluidOperators& ops,
                                                                const std::vector<char>& dirichlet,
                                                                double c_mass, double c_visc,
                                                                double cg_max_condition) {
  const int n = static_cast<int>(dirichlet.size());
  const auto [nx, ny] = ops.cells();
  const auto [px, py] = ops.periodicity();
  const Grid grid{nx, ny, px ? nx : nx + 1, px, py};
  if (nx < 2 || ny < 2 || ops.mass().rows() != n || n != grid.columns * (py ? ny : ny + 1))
    return nullptr;
  std::unique_ptr<VelocityMultigrid> mg(new VelocityMultigrid());
  const Level fine = make_level(nx, ny, px, py);
  std::vector<int> interior_nodes;
  std::vector<int> free_boundary;  // boundary nodes that are unknowns (outflow sides)
  for (int node = 0; node < n; ++node) {
    const int i = node % grid.columns;
    const int j = node / grid.columns;
    const bool boundary = (!px && (i == 0 || i == nx)) || (!py && (j == 0 || j == ny));
    if (!boundary && dirichlet[node]) return nullptr;  // Dirichlet nodes only on the walls
    if (dirichlet[node]) continue;
    mg->interior_.push_back(fine.index(i, j));
    (boundary ? free_boundary : interior_nodes).push_back(node);
  }
  if (interior_nodes.empty()) return nullptr;
  std::array<double, 7> cm{};
  std::array<double, 7> ck{};
  if (!uniform_stencil(ops.mass(), grid, interior_nodes.front(), interior_nodes, cm) ||
      !uniform_stencil(ops.stiffness(), grid, interior_nodes.front(), interior_nodes, ck)) {
    return nullptr;
  }
  // A well-conditioned block (mass-dominated at the mesh scale): CG with the diagonal, no
  // hierarchy beyond the fine level (header).
  {
    std::array<double, 7> c{};
    for (int k = 0; k < 7; ++k) c[k] = c_mass * cm[k] + c_visc * ck[k];
    mg->condition_ = condition_bound(c);
    mg->diagonal_only_ = mg->condition_ <= cg_max_condition;
  }
  // Boundary unknowns (the do-nothing sides' nodes): their rows, read from M and K, are applied
  // apart from the stencil; on the CG-with-the-diagonal path only (the hierarchy has none).
  if (!free_boundary.empty()) {
    if (!mg->diagonal_only_) return nullptr;
    for (int node : free_boundary) {
      BoundaryRow row;
      row.k = fine.index(node % grid.columns, node / grid.columns);
      for (const auto* m : {&ops.mass(), &ops.stiffness()}) {
        const double w = m == &ops.mass() ? c_mass : c_visc;
        for (FluidOperators::Matrix::InnerIterator it(*m, node); it; ++it) {
          const int col = static_cast<int>(it.col());
          if (dirichlet[static_cast<std::size_t>(col)]) continue;  // zero in the vectors
          const int kc = fine.index(col % grid.columns, col / grid.columns);
          int e = 0;
          while (e < row.n && row.col[static_cast<std::size_t>(e)] != kc) ++e;
          if (e == row.n) {
            if (row.n == static_cast<int>(row.col.size())) return nullptr;  // not a 7-point row
            row.col[static_cast<std::size_t>(row.n)] = kc;
            row.val[static_cast<std::size_t>(row.n++)] = 0.0;
          }
          row.val[static_cast<std::size_t>(e)] += w * it.value();
        }
      }
      mg->boundary_rows_.push_back(row);
    }
  }
  // Levels: Galerkin coarse stencils = rediscretised ones, mass x 4 per coarsening (header).
  double mass_scale = 1.0;
  int lx = nx;
  int ly = ny;
  while (true) {
    Level l = make_level(lx, ly, px, py);
    for (int k = 0; k < 7; ++k) l.c[k] = c_mass * mass_scale * cm[k] + c_visc * ck[k];
    if (!(l.c[0] > 0.0)) return nullptr;
    l.inv_diag = 1.0 / l.c[0];
    for (int k = 0; k < 7; ++k) l.cf[k] = static_cast<float>(l.c[k]);
    mg->levels_.push_back(l);
    if (mg->diagonal_only_) break;
    // A periodic direction keeps >= 4 cells (distinct -1 and +1 neighbours on the next level).
    const bool can_coarsen = lx % 2 == 0 && ly % 2 == 0 && lx >= (px ? 8 : 4) && ly >= (py ? 8 : 4);
    const double unknowns = static_cast<double>(l.i_hi) * l.j_hi;
    if (!can_coarsen || unknowns <= kCoarseNodes) break;
    lx /= 2;
    ly /= 2;
    mass_scale *= 4.0;
  }
  if (mg->diagonal_only_) {
    const Eigen::Index m0 = static_cast<Eigen::Index>(fine.s) * fine.rows;
    for (Workspace& w : mg->work_)
      for (Eigen::VectorXd* v : {&w.r, &w.p, &w.q, &w.u}) *v = Eigen::VectorXd::Zero(m0);
    return mg;
  }
  if (mg->levels_.size() < 2) return nullptr;
  // Coarsest level: sparse Cholesky of its interior matrix (assembled from the stencil, the
  // neighbours wrapped along a periodic direction).
  const Level& lc = mg->levels_.back();
  std::vector<int> index(static_cast<std::size_t>(lc.s * lc.rows), -1);
  for (int j = 0; j <= lc.ny; ++j)
    for (int i = 0; i <= lc.nx; ++i) {
      if ((lc.px && i == lc.nx) || (lc.py && j == lc.ny)) continue;  // the same node as 0
      if ((!lc.px && (i == 0 || i == lc.nx)) || (!lc.py && (j == 0 || j == lc.ny))) continue;
      index[lc.index(i, j)] = static_cast<int>(mg->coarse_interior_.size());
      mg->coarse_interior_.push_back(lc.index(i, j));
    }
  const int di[7] = {0, -1, 1, 0, 0, -1, 1};
  const int dj[7] = {0, 0, 0, -1, 1, -1, 1};
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j <= lc.ny; ++j)
    for (int i = 0; i <= lc.nx; ++i) {
      const int row = index[lc.index(i, j)];
      if ((lc.px && i == lc.nx) || (lc.py && j == lc.ny) || row < 0) continue;
      for (int k = 0; k < 7; ++k) {
        int ni = i + di[k], nj = j + dj[k];
        if (lc.px) ni = (ni + lc.nx) % lc.nx;
        if (lc.py) nj = (nj + lc.ny) % lc.ny;
        const int col = index[lc.index(ni, nj)];
        if (col >= 0 && col <= row && lc.c[k] != 0.0) t.emplace_back(row, col, lc.c[k]);
      }
    }
  const int nc = static_cast<int>(mg->coarse_interior_.size());
  Eigen::SparseMatrix<double> a(nc, nc);
  a.setFromTriplets(t.begin(), t.end());
  mg->coarse_llt_.compute(a);
  if (mg->coarse_llt_.info() != Eigen::Success) {
    throw FluidFailure("velocity multigrid: Cholesky of the coarsest level failed");
  }
  for (Workspace& w : mg->work_) {
    for (const Level& l : mg->levels_) {
      const Eigen::Index m = static_cast<Eigen::Index>(l.s) * l.rows;
      w.x.push_back(Eigen::VectorXf::Zero(m));
      w.b.push_back(Eigen::VectorXf::Zero(m));
      w.t.push_back(Eigen::VectorXf::Zero(m));
    }
    const Eigen::Index m0 = static_cast<Eigen::Index>(fine.s) * fine.rows;
    for (Eigen::VectorXd* v : {&w.r, &w.z, &w.p, &w.q, &w.u}) *v = Eigen::VectorXd::Zero(m0);
  }
  return mg;
}

void VelocityMultigrid::jacobi(const Level& l, Eigen::VectorXf& xv, const Eigen::VectorXf& bv,
                               Eigen::VectorXf& yv) {
  // y = x + omega D^-1 (b - A x)
  fill_ghosts(l, xv);
  const int s = l.s;
  const float* __restrict x = xv.data();
  const float* __restrict b = bv.data();
  float* __restrict y = yv.data();
  const std::array<float, 7> c = l.cf;
  const float w = static_cast<float>(kOmega * l.inv_diag);
  for (int j = 1; j <= l.j_hi; ++j) {
    const int e = j * s + l.i_hi + 1;
    for (int k = j * s + 1; k < e; ++k) {
      const float ax = c[0] * x[k] + c[1] * x[k - 1] + c[2] * x[k + 1] + c[3] * x[k - s] +
                       c[4] * x[k + s] + c[5] * x[k - s - 1] + c[6] * x[k + s + 1];
      y[k] = x[k] + w * (b[k] - ax);
    }
  }
}

void VelocityMultigrid::first_sweep(const Level& l, Eigen::VectorXf& bv, Eigen::VectorXf& xv,
                                    Eigen::VectorXf& rv) {
  // Jacobi from x = 0: x = omega D^-1 b, and the residual r = b - A x, in one pass.
  fill_ghosts(l, bv);
  const int s = l.s;
  const float* __restrict b = bv.data();
  float* __restrict x = xv.data();
  float* __restrict r = rv.data();
  const std::array<float, 7> c = l.cf;
  const float w = static_cast<float>(kOmega * l.inv_diag);
  for (int j = 1; j <= l.j_hi; ++j) {
    const int e = j * s + l.i_hi + 1;
    for (int k = j * s + 1; k < e; ++k) {
      const float ab = c[0] * b[k] + c[1] * b[k - 1] + c[2] * b[k + 1] + c[3] * b[k - s] +
                       c[4] * b[k + s] + c[5] * b[k - s - 1] + c[6] * b[k + s + 1];
      x[k] = w * b[k];
      r[k] = b[k] - w * ab;
    }
  }
}

void VelocityMultigrid::stencil_row(const Level& l, const double* __restrict x,
                                    double* __restrict y, int j) {
  // y = A x on the unknowns of padded row j (7-point stencil; neighbours read in rows j +- 1).
  const int s = l.s;
  const auto& c = l.c;
  const int e = j * s + l.i_hi + 1;
  for (int k = j * s + 1; k < e; ++k) {
    y[k] = c[0] * x[k] + c[1] * x[k - 1] + c[2] * x[k + 1] + c[3] * x[k - s] + c[4] * x[k + s] +
           c[5] * x[k - s - 1] + c[6] * x[k + s + 1];
  }
}

double VelocityMultigrid::apply_dot(const Level& l, Eigen::VectorXd& xv,
                                    Eigen::VectorXd& yv) const {
  // y = A x and x . y in one pass.
  fill_ghosts(l, xv);
  const int s = l.s;
  const double* __restrict x = xv.data();
  double* __restrict y = yv.data();
  // Four partial sums: the reduction is not one chain of dependent additions (PartialSums).
  PartialSums<1> d;
  for (int j = 1; j <= l.j_hi; ++j) {
    stencil_row(l, x, y, j);
    d.add(x, y, j * s + 1, j * s + l.i_hi + 1);
  }
  return d.sum(0) + boundary_apply_dot(x, y);
}

double VelocityMultigrid::boundary_apply_dot(const double* x, double* y) const {
  double d = 0.0;
  for (const BoundaryRow& b : boundary_rows_) {
    double v = 0.0;
    for (int e = 0; e < b.n; ++e)
      v += b.val[static_cast<std::size_t>(e)] * x[b.col[static_cast<std::size_t>(e)]];
    y[b.k] = v;
    d += x[b.k] * v;
  }
  return d;
}

double VelocityMultigrid::direction_apply_dot(const Level& l, const Eigen::VectorXd& rv,
                                              double beta, Eigen::VectorXd& pv,
                                              Eigen::VectorXd& qv) const {
  // p = r + beta p (beta < 0: p = r), then q = A p and p . q. With walls in one pass: p is
  // updated one row ahead of the stencil, which reads rows j - 1, j, j + 1 (the boundary rows
  // and columns stay zero). Periodic: two passes (the ghosts need the whole updated vector).
  const int s = l.s;
  const double* __restrict r = rv.data();
  double* __restrict p = pv.data();
  auto update = [&](Eigen::Index begin, Eigen::Index end) {
    if (beta < 0.0) {
      for (Eigen::Index k = begin; k < end; ++k) p[k] = r[k];
    } else {
      for (Eigen::Index k = begin; k < end; ++k) p[k] = r[k] + beta * p[k];
    }
  };
  if (l.px || l.py || !boundary_rows_.empty()) {
    update(0, pv.size());
    return apply_dot(l, pv, qv);
  }
  double* __restrict y = qv.data();
  PartialSums<1> d;
  update(s + 1, s + l.i_hi + 1);
  for (int j = 1; j <= l.j_hi; ++j) {
    if (j < l.j_hi) update((j + 1) * s + 1, (j + 1) * s + l.i_hi + 1);
    stencil_row(l, p, y, j);
    d.add(p, y, j * s + 1, j * s + l.i_hi + 1);
  }
  return d.sum(0);
}

void VelocityMultigrid::residual(const Level& l, Eigen::VectorXd& xv, const Eigen::VectorXd& bv,
                                 Eigen::VectorXd& rv) const {
  fill_ghosts(l, xv);
  const int s = l.s;
  const double* __restrict x = xv.data();
  const double* __restrict b = bv.data();
  double* __restrict r = rv.data();
  const auto c = l.c;
  for (int j = 1; j <= l.j_hi; ++j) {
    const int e = j * s + l.i_hi + 1;
    for (int k = j * s + 1; k < e; ++k) {
      r[k] = b[k] - (c[0] * x[k] + c[1] * x[k - 1] + c[2] * x[k + 1] + c[3] * x[k - s] +
                     c[4] * x[k + s] + c[5] * x[k - s - 1] + c[6] * x[k + s + 1]);
    }
  }
  if (boundary_rows_.empty() || &l != &levels_.front()) return;
  boundary_apply_dot(x, r);  // r = A x at the boundary rows, then b - A x
  for (const BoundaryRow& e : boundary_rows_) r[e.k] = b[e.k] - r[e.k];
}

void VelocityMultigrid::restrict_to(const Level& fine, Eigen::VectorXf& rf, const Level& coarse,
                                    Eigen::VectorXf& rc) {
  // R = P^T: a coarse node gathers its fine twin and half of each of the 6 fine edge midpoints.
  fill_ghosts(fine, rf);
  const int sf = fine.s;
  const float* __restrict f = rf.data();
  for (int jc = 1; jc <= coarse.j_hi; ++jc)
    for (int ic = 1; ic <= coarse.i_hi; ++ic) {
      // coarse node (I, J) = storage (ic, jc) minus its offsets; its fine twin is node (2I, 2J)
      const int k = fine.index(2 * (ic - coarse.ox), 2 * (jc - coarse.oy));
      rc[jc * coarse.s + ic] = f[k] + 0.5f * (f[k - 1] + f[k + 1] + f[k - sf] + f[k + sf] +
                                              f[k - sf - 1] + f[k + sf + 1]);
    }
}

void VelocityMultigrid::prolong_add(const Level& coarse, Eigen::VectorXf& xcv, const Level& fine,
                                    Eigen::VectorXf& xfv) {
  // P: P1 interpolation; the coarse boundary values are zero (Dirichlet), the ghosts copies.
  fill_ghosts(coarse, xcv);
  const int sc = coarse.s;
  const float* __restrict xc = xcv.data();
  float* __restrict xf = xfv.data();
  const int nxc = coarse.nx;
  const int ic0 = fine.px ? 0 : 1;  // first coarse column whose fine twin is an unknown
  const int j0 = fine.py ? 0 : 1, j1 = fine.ny - 1;
  for (int j = j0; j <= j1; ++j) {
    float* __restrict f = xf + fine.index(0, j);              // fine row j, f[i] = node i
    const float* __restrict a = xc + coarse.index(0, j / 2);  // coarse row j/2
    if (j % 2 == 0) {
      // Coarse row: fine (2I) = coarse I, fine (2I+1) = mean of coarse I, I+1.
      for (int ic = ic0; ic < nxc; ++ic) f[2 * ic] += a[ic];
      for (int ic = 0; ic < nxc; ++ic) f[2 * ic + 1] += 0.5f * (a[ic] + a[ic + 1]);
    } else {
      // Between coarse rows J, J+1: fine (2I) = mean of (I,J), (I,J+1) (vertical edge);
      // fine (2I+1) = mean of (I,J), (I+1,J+1) (the coarse SW-NE diagonal).
      const float* __restrict b = a + sc;
      for (int ic = ic0; ic < nxc; ++ic) f[2 * ic] += 0.5f * (a[ic] + b[ic]);
      for (int ic = 0; ic < nxc; ++ic) f[2 * ic + 1] += 0.5f * (a[ic] + b[ic + 1]);
    }
  }
}

void VelocityMultigrid::vcycle(Workspace& w, int level, Eigen::VectorXf& b) const {
  // V(1,1): one Jacobi sweep before and after the coarse correction; result in w.x[level].
  const auto lv = static_cast<std::size_t>(level);
  const Level& l = levels_[lv];
  Eigen::VectorXf& x = w.x[lv];
  Eigen::VectorXf& t = w.t[lv];
  // Held unknowns (set_held) are zero in b, in every correction and residual of each level.
  auto mask = [&l](Eigen::VectorXf& v) {
    for (int k : l.held) v[k] = 0.0f;
  };
  if (level + 1 == n_levels()) {
    Eigen::VectorXd rc(static_cast<Eigen::Index>(coarse_interior_.size()));
    for (std::size_t k = 0; k < coarse_interior_.size(); ++k) rc[k] = b[coarse_interior_[k]];
    rc = coarse_llt_.solve(rc);
    for (std::size_t k = 0; k < coarse_interior_.size(); ++k)
      x[coarse_interior_[k]] = static_cast<float>(rc[k]);
    mask(x);
    return;
  }
  first_sweep(l, b, x, t);
  mask(t);
  restrict_to(l, t, levels_[lv + 1], w.b[lv + 1]);
  for (int k : levels_[lv + 1].held) w.b[lv + 1][k] = 0.0f;
  vcycle(w, level + 1, w.b[lv + 1]);
  prolong_add(levels_[lv + 1], w.x[lv + 1], l, x);
  mask(x);
  jacobi(l, x, b, t);
  mask(t);
  x.swap(t);
}

int VelocityMultigrid::solve(int c, const Eigen::VectorXd& bi, Eigen::VectorXd& xi, double tol,
                             int max_iterations) const {
  assert(c == 0 || c == 1);
  const Eigen::Index n_i = static_cast<Eigen::Index>(interior_.size());
  assert(bi.size() == n_i);
  Workspace& w = work_[static_cast<std::size_t>(c)];
  const Level& l = levels_.front();
  Eigen::VectorXd& r = w.r;
  Eigen::VectorXd& u = w.u;
  Eigen::VectorXd& p = w.p;
  Eigen::VectorXd& q = w.q;
  // Padded b (in w.b[0] as the V-cycle input later: keep b in q first).
  q.setZero();
  for (Eigen::Index k = 0; k < n_i; ++k) q[interior_[k]] = bi[k];
  u.setZero();
  if (xi.size() == n_i) {
    for (Eigen::Index k = 0; k < n_i; ++k) u[interior_[k]] = xi[k];
  } else {  // no guess: every entry is written at the end; the held ones are 0
    xi.resize(n_i);
    for (int k : held_interior_) xi[k] = 0.0;
  }
  // Held nodes (set_held): the solve is A_FF x_F = b_F - A_FH x_H. Their values are lifted
  // into b (one residual pass, only if one is not zero) and their entries of u, b and every
  // residual stay 0, so the directions and corrections vanish there (masked iteration).
  bool lift = false;
  for (int k : held_) {
    q[k] = 0.0;
    lift = lift || u[k] != 0.0;
  }
  if (lift) {
    p.setZero();
    for (int k : held_) std::swap(p[k], u[k]);
    residual(l, p, q, r);  // b_F - A_FH x_H (p: the held values only)
    q.swap(r);
    for (int k : held_) q[k] = 0.0;
  }
  const double b_norm = std::sqrt(dot(q, q));
  // The held values back into x (xi keeps them: its entries at held nodes are not changed).
  auto finish = [&](int iterations) {
    std::vector<double> kept;
    kept.reserve(held_interior_.size());
    for (int k : held_interior_) kept.push_back(xi[k]);
    for (Eigen::Index k = 0; k < n_i; ++k) xi[k] = u[interior_[k]];
    for (std::size_t k = 0; k < held_interior_.size(); ++k) xi[held_interior_[k]] = kept[k];
    return iterations;
  };
  if (b_norm == 0.0) {
    u.setZero();
    return finish(0);
  }
  residual(l, u, q, r);  // r = b - A u (boundary entries 0)
  for (int k : held_) r[k] = 0.0;
  double r_norm = std::sqrt(dot(r, r));
  if (diagonal_only_) {
    // CG; the diagonal is a constant, so the preconditioned iteration is plain CG (Hestenes &
    // Stiefel 1952) on A: iterations ~ sqrt(condition) / 2 ln(2 / tol).
    const int cap = std::max(max_iterations,
                             static_cast<int>(std::sqrt(condition_) * std::log(2.0 / tol)) + 10);
    const Eigen::Index m = r.size();
    double rr = r_norm * r_norm;
    int it = 0;
    double beta = -1.0;  // first iteration: p = r
    while (r_norm > tol * b_norm) {
      if (it >= cap || !std::isfinite(r_norm)) {
        throw not_converged("CG", it, r_norm / b_norm, tol);
      }
      const double pq = direction_apply_dot(l, r, beta, p, q);  // p = r + beta p; q = A p
      for (int k : held_) q[k] = 0.0;  // p is 0 there (r is), so p.q is unchanged
      if (!(pq > 0.0)) {
        throw FluidFailure(
            "velocity block (Eqs. 28/29): CG breakdown (p.Ap = " + std::to_string(pq) + ")");
      }
      const double a = rr / pq;
      double* __restrict uu = u.data();
      double* __restrict rw = r.data();
      const double* __restrict pp = p.data();
      const double* __restrict qq = q.data();
      std::array<double, 4> acc{};  // ||r||^2 in four partial sums (PartialSums)
      Eigen::Index k = 0;
      for (; k + 4 <= m; k += 4)
        for (int q4 = 0; q4 < 4; ++q4) {
          uu[k + q4] += a * pp[k + q4];
          rw[k + q4] -= a * qq[k + q4];
          acc[q4] += rw[k + q4] * rw[k + q4];
        }
      for (; k < m; ++k) {
        uu[k] += a * pp[k];
        rw[k] -= a * qq[k];
        acc[0] += rw[k] * rw[k];
      }
      const double rr_new = (acc[0] + acc[1]) + (acc[2] + acc[3]);
      beta = rr_new / rr;
      rr = rr_new;
      r_norm = std::sqrt(rr);
      ++it;
    }
    return finish(it);
  }
  int it = 0;
  double rz = 0.0;
  double a_prev = 0.0;
  const Eigen::Index m = r.size();
  while (r_norm > tol * b_norm) {
    if (it >= max_iterations || !std::isfinite(r_norm)) {
      throw not_converged("multigrid-CG", it, r_norm / b_norm, tol);
    }
    // z = V(r) in single precision (a preconditioner: its rounding only perturbs it, which
    // the flexible beta below absorbs).
    float* __restrict rf = w.b[0].data();
    const double* __restrict rr = r.data();
    for (Eigen::Index k = 0; k < m; ++k) rf[k] = static_cast<float>(rr[k]);
    vcycle(w, 0, w.b[0]);
    for (int k : held_) w.x[0][k] = 0.0f;  // Z V Z: SPD on the free nodes
    const float* __restrict z = w.x[0].data();
    double* __restrict pp = p.data();
    const double* __restrict qq0 = q.data();
    PartialSums<2> dots;
    dots.add(rr, z, qq0, 0, m);
    const double rz_new = dots.sum(0);
    const double zq = dots.sum(1);
    // Flexible (Polak-Ribiere) beta = z_{k+1}.(r_{k+1} - r_k) / (z_k.r_k), with
    // r_k - r_{k+1} = a_k A p_k (Notay 2000, SIAM J. Sci. Comput. 22, Eq. 2.3).
    const double beta = it == 0 ? 0.0 : -a_prev * zq / rz;
    for (Eigen::Index k = 0; k < m; ++k) pp[k] = z[k] + beta * pp[k];
    rz = rz_new;
    const double pq = apply_dot(l, p, q);
    for (int k : held_) q[k] = 0.0;
    if (!(pq > 0.0) || !(rz > 0.0)) {
      throw FluidFailure("velocity block (Eqs. 28/29): multigrid-CG breakdown (p.Ap = " +
                         std::to_string(pq) + ", r.z = " + std::to_string(rz) + ")");
    }
    const double a = rz / pq;
    a_prev = a;
    double* __restrict uu = u.data();
    double* __restrict rw = r.data();
    const double* __restrict qq = q.data();
    for (Eigen::Index k = 0; k < m; ++k) {
      uu[k] += a * pp[k];
      rw[k] -= a * qq[k];
    }
    PartialSums<1> rr2;
    rr2.add(rw, rw, 0, m);
    r_norm = std::sqrt(rr2.sum(0));
    ++it;
  }
  return finish(it);
}

void VelocityMultigrid::set_held(const std::vector<int>& interior_indices) {
  held_interior_ = interior_indices;
  held_.clear();
  held_.reserve(interior_indices.size());
  for (int k : interior_indices) held_.push_back(interior_[static_cast<std::size_t>(k)]);
  // The hole on each level: a coarse unknown is held where its fine twin (2I, 2J) is, so the
  // smoothing and the residuals of every level see it (a rediscretised hole, not Galerkin).
  for (Level& l : levels_) l.held.clear();
  if (levels_.empty() || diagonal_only_) return;
  levels_.front().held = held_;
  for (std::size_t lv = 0; lv + 1 < levels_.size(); ++lv) {
    const Level& f = levels_[lv];
    Level& c = levels_[lv + 1];
    for (int k : f.held) {
      const int i = k % f.s - f.ox, j = k / f.s - f.oy;  // node (i, j) of the fine level
      if (i % 2 || j % 2) continue;
      const int ic = i / 2, jc = j / 2;
      const bool unknown_x = c.px ? ic < c.nx : ic >= 1 && ic < c.nx;
      const bool unknown_y = c.py ? jc < c.ny : jc >= 1 && jc < c.ny;
      if (unknown_x && unknown_y) c.held.push_back(c.index(ic, jc));
    }
  }
}

std::size_t VelocityMultigrid::memory_bytes() const {
  std::size_t b = sizeof(int) * (interior_.size() + coarse_interior_.size() + 2 * held_.size());
  for (const Workspace& w : work_) {
    for (const auto* vs : {&w.x, &w.b, &w.t})
      for (const Eigen::VectorXf& v : *vs) b += sizeof(float) * static_cast<std::size_t>(v.size());
    b += 5 * sizeof(double) * static_cast<std::size_t>(w.r.size());
  }
  if (!diagonal_only_)
    b += static_cast<std::size_t>(coarse_llt_.matrixL().nestedExpression().nonZeros()) *
         (sizeof(double) + sizeof(int));
  return b;
}

}  // namespace dlm::fluid
