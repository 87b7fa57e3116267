#include "fluid/PressurePoissonSolver.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include <Eigen/LU>

#include "fluid/FluidFailure.hpp"

namespace dlm::fluid {

namespace {

/// FFTW's planner is not thread-safe (FFTW manual, Sec. 5.4): plans are made under one lock.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

/// One direction of the separable operator on the nodes it leaves free: nodes, W, eigenvalues
/// of W^{-1} T, FFTW's transforms, normalisation. Along a walled direction of n cells a side
/// may be fixed (p = 0 there, an outflow side): the free nodes are then [first, first + count)
/// and the restrictions of T and W to them are diagonalised by, with Neumann (N) or fixed (D)
/// ends (FFTW manual, Sec. 4.8.3; eigenvalues 2 - 2 cos theta_k):
///   N-N  cos(pi k j / n),            theta_k = pi k / n,         REDFT00 both ways;
///   N-D  cos(pi (k + 1/2) j / n),    theta_k = pi (k + 1/2) / n, REDFT01 then REDFT10;
///   D-N  sin(pi (k + 1/2) j / n),    theta_k = pi (k + 1/2) / n, RODFT01 then RODFT10;
///   D-D  sin(pi (k + 1) j / n),      theta_k = pi (k + 1) / n,   RODFT00 both ways;
/// each a transform pair with the normalisation 1 / (2 n); periodic: R2HC then HC2R, 1 / n.
struct Axis {
  int nodes = 0;  // 1D nodes of the mesh (cells + 1 walled, cells periodic)
  bool periodic = false;
  int first = 0;               // first free node
  int count = 0;               // free nodes
  std::vector<double> w;       // W on the free nodes (diagonal)
  std::vector<double> lambda;  // eigenvalue at transformed index k
  double scale = 0.0;          // 1 / (2 n) walled, 1 / n periodic
  fftw_r2r_kind forward = FFTW_REDFT00;
  fftw_r2r_kind backward = FFTW_REDFT00;
};

Axis make_axis(int cells, bool periodic, bool fixed_low = false, bool fixed_high = false) {
  const double pi = std::acos(-1.0);
  Axis a;
  a.periodic = periodic;
  a.nodes = periodic ? cells : cells + 1;
  a.first = fixed_low ? 1 : 0;
  a.count = a.nodes - (fixed_low ? 1 : 0) - (fixed_high ? 1 : 0);
  a.w.assign(static_cast<std::size_t>(a.count), 1.0);
  if (!periodic && !fixed_low) a.w.front() = 0.5;  // Neumann rows
  if (!periodic && !fixed_high) a.w.back() = 0.5;
  // The shift of the mode index: 0 (N-N, periodic), 1/2 (one end fixed), 1 (D-D).
  const double shift = (fixed_low ? 0.5 : 0.0) + (fixed_high ? 0.5 : 0.0);
  a.lambda.resize(static_cast<std::size_t>(a.count));
  for (int k = 0; k < a.count; ++k) {
    // periodic: index k of the halfcomplex array holds frequency k or n - k, both with
    // 2 - 2 cos(2 pi k / n).
    const double theta = periodic ? 2.0 * pi * k / cells : pi * (k + shift) / cells;
    a.lambda[static_cast<std::size_t>(k)] = 2.0 - 2.0 * std::cos(theta);
  }
  a.scale = periodic ? 1.0 / cells : 1.0 / (2.0 * cells);
  if (periodic) {
    a.forward = FFTW_R2HC;
    a.backward = FFTW_HC2R;
  } else if (fixed_low && fixed_high) {
    a.forward = a.backward = FFTW_RODFT00;
  } else if (fixed_high) {
    a.forward = FFTW_REDFT01;
    a.backward = FFTW_REDFT10;
  } else if (fixed_low) {
    a.forward = FFTW_RODFT01;
    a.backward = FFTW_RODFT10;
  }
  return a;
}

/// 1D factors of K_p = T_x (x) W_y + W_x (x) T_y (file comment).
double t_entry(const Axis& a, int i, int k) {
  const int n = a.nodes;
  int d = std::abs(i - k);
  if (a.periodic) d = std::min(d, n - d);
  if (d == 0) return a.periodic ? 2.0 : (i == 0 || i == n - 1 ? 1.0 : 2.0);
  return d == 1 ? -1.0 : 0.0;
}

/// True if kp is exactly the separable operator of the two axes (entries to 1e-12 relative).
bool separable(const FluidOperators::Matrix& kp, const Axis& ax, const Axis& ay) {
  if (kp.rows() != static_cast<Eigen::Index>(ax.nodes) * ay.nodes) return false;
  if (ax.nodes < 3 || ay.nodes < 3) return false;
  for (int r = 0; r < kp.outerSize(); ++r) {
    const int i = r % ax.nodes;
    const int j = r / ax.nodes;
    double diag_expected = t_entry(ax, i, i) * ay.w[static_cast<std::size_t>(j)] +
                           ax.w[static_cast<std::size_t>(i)] * t_entry(ay, j, j);
    int matched = 0;
    for (FluidOperators::Matrix::InnerIterator it(kp, r); it; ++it) {
      const int c = static_cast<int>(it.col());
      const int ic = c % ax.nodes;
      const int jc = c / ax.nodes;
      const double e = (jc == j ? t_entry(ax, i, ic) * ay.w[static_cast<std::size_t>(j)] : 0.0) +
                       (ic == i ? ax.w[static_cast<std::size_t>(i)] * t_entry(ay, j, jc) : 0.0);
      if (std::abs(it.value() - e) > 1e-12 * std::max(1.0, std::abs(diag_expected))) return false;
      if (e != 0.0) ++matched;
    }
    // every expected neighbour present (a stored zero would hide a missing one otherwise)
    int expected = 1;
    for (int d : {-1, 1}) {
      if (ax.periodic || (i + d >= 0 && i + d < ax.nodes)) ++expected;
      if (ay.periodic || (j + d >= 0 && j + d < ay.nodes)) ++expected;
    }
    if (matched != expected) return false;
  }
  return true;
}

}  // namespace

struct PressurePoissonSolver::Fft {
  Axis x, y;
  double* buffer = nullptr;  // free rows (y) x free columns (x), node id order
  fftw_plan forward = nullptr;
  fftw_plan backward = nullptr;
  // Capacitance nodes (free in the problem, fixed in the separable one: the ends of an outflow
  // side, whose velocity nodes belong to the walls): K_ss^{-1} K_sc and the Schur complement.
  std::vector<int> cap;                                       // their node ids
  std::vector<Eigen::VectorXd> z;                             // K_ss^{-1} K_{s,c}, per node
  std::vector<std::vector<std::pair<int, double>>> cap_rows;  // K_{c,s}
  Eigen::PartialPivLU<Eigen::MatrixXd> schur;                 // K_cc - K_cs K_ss^{-1} K_sc
  Fft(Axis ax, Axis ay) : x(std::move(ax)), y(std::move(ay)) {
    const std::size_t n = static_cast<std::size_t>(x.count) * static_cast<std::size_t>(y.count);
    std::lock_guard<std::mutex> lock(planner_mutex());
    buffer = static_cast<double*>(fftw_malloc(sizeof(double) * n));
    // FFTW_ESTIMATE: a deterministic plan, so that runs (and restarts) repeat bit for bit.
    forward =
        fftw_plan_r2r_2d(y.count, x.count, buffer, buffer, y.forward, x.forward, FFTW_ESTIMATE);
    backward =
        fftw_plan_r2r_2d(y.count, x.count, buffer, buffer, y.backward, x.backward, FFTW_ESTIMATE);
    if (!buffer || !forward || !backward) {
      release();
      throw FluidFailure("pressure Poisson solver: FFTW could not make its plans");
    }
  }
  /// y = K_ss^{-1} r on the free nodes of the separable problem (r and y full length; y is
  /// written there only).
  void separable_solve(const Eigen::VectorXd& r, Eigen::VectorXd& out) const {
    const int nx = x.nodes;
    const int cx = x.count;
    const int cy = y.count;
    for (int j = 0; j < cy; ++j)  // W^{-1} r
      for (int i = 0; i < cx; ++i)
        buffer[j * cx + i] = r[(y.first + j) * nx + x.first + i] /
                             (x.w[static_cast<std::size_t>(i)] * y.w[static_cast<std::size_t>(j)]);
    fftw_execute(forward);
    const double scale = x.scale * y.scale;
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        const double l =
            x.lambda[static_cast<std::size_t>(i)] + y.lambda[static_cast<std::size_t>(j)];
        buffer[j * cx + i] = l > 0.0 ? buffer[j * cx + i] * scale / l : 0.0;  // constant: dropped
      }
    fftw_execute(backward);
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) out[(y.first + j) * nx + x.first + i] = buffer[j * cx + i];
  }
  void release() {
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
    if (buffer) fftw_free(buffer);
    forward = backward = nullptr;
    buffer = nullptr;
  }
  ~Fft() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    release();
  }
};

PressurePoissonSolver::PressurePoissonSolver(const FluidOperators& ops,
                                             const std::vector<char>& fixed) {
  const auto& kp = ops.pressure_stiffness();
  const int n_p = static_cast<int>(kp.rows());
  const bool closed = std::find(fixed.begin(), fixed.end(), 1) == fixed.end();
  if (ops.cells()[0] % 2 == 0 && ops.cells()[1] % 2 == 0) {
    const int cells_x = ops.cells()[0] / 2, cells_y = ops.cells()[1] / 2;
    const bool px = ops.periodicity()[0], py = ops.periodicity()[1];
    if (separable(kp, make_axis(cells_x, px), make_axis(cells_y, py))) {
      if (auto f = fixed_sides_fft(kp, fixed, cells_x, px, cells_y, py)) {
        fft_ = std::move(f);
        return;
      }
    }
  }
  // Cholesky: node 0 pinned in a closed box (its kernel is the constants), else the fixed nodes.
  std::vector<int> reduced(static_cast<std::size_t>(n_p), -1);
  for (int q = 0; q < n_p; ++q) {
    const bool pinned = closed ? q == 0 : fixed[static_cast<std::size_t>(q)] != 0;
    if (pinned) continue;
    reduced[static_cast<std::size_t>(q)] = static_cast<int>(free_.size());
    free_.push_back(q);
  }
  std::vector<Eigen::Triplet<double>> t;
  for (int r = 0; r < n_p; ++r) {
    const int rr = reduced[static_cast<std::size_t>(r)];
    if (rr < 0) continue;
    for (FluidOperators::Matrix::InnerIterator it(kp, r); it; ++it) {
      const int cc = reduced[static_cast<std::size_t>(it.col())];
      if (cc >= 0 && cc <= rr) t.emplace_back(rr, cc, it.value());
    }
  }
  const auto n_free = static_cast<Eigen::Index>(free_.size());
  Eigen::SparseMatrix<double> k(n_free, n_free);
  k.setFromTriplets(t.begin(), t.end());
  llt_.compute(k);
  if (llt_.info() != Eigen::Success) {
    throw FluidFailure("Stokes preconditioner: Cholesky of the pressure Laplacian failed");
  }
}

std::unique_ptr<PressurePoissonSolver::Fft> PressurePoissonSolver::fixed_sides_fft(
    const FluidOperators::Matrix& kp, const std::vector<char>& fixed, int cells_x, bool px,
    int cells_y, bool py) {
  const int nx = px ? cells_x : cells_x + 1;
  const int ny = py ? cells_y : cells_y + 1;
  const auto is_fixed = [&](int i, int j) {
    return !fixed.empty() && fixed[static_cast<std::size_t>(j * nx + i)] != 0;
  };
  // A walled side is fixed in the separable problem if its nodes but the two ends all are;
  // partly fixed sides have no separable form.
  enum class Side { open, pinned, partial };
  const auto side = [&](bool along_x, int at) {
    const int n = along_x ? nx : ny;
    int count = 0;
    for (int k = 1; k + 1 < n; ++k) count += along_x ? is_fixed(k, at) : is_fixed(at, k);
    return count == 0 ? Side::open : count == n - 2 ? Side::pinned : Side::partial;
  };
  bool low_x = false, high_x = false, low_y = false, high_y = false;
  if (!px) {
    const Side l = side(false, 0), r = side(false, nx - 1);
    if (l == Side::partial || r == Side::partial) return nullptr;
    low_x = l == Side::pinned;
    high_x = r == Side::pinned;
  }
  if (!py) {
    const Side b = side(true, 0), t = side(true, ny - 1);
    if (b == Side::partial || t == Side::partial) return nullptr;
    low_y = b == Side::pinned;
    high_y = t == Side::pinned;
  }
  const auto on_fixed_side = [&](int i, int j) {
    return (low_x && i == 0) || (high_x && i == nx - 1) || (low_y && j == 0) ||
           (high_y && j == ny - 1);
  };
  std::vector<int> cap;  // free nodes on the fixed sides: the capacitance set
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (is_fixed(i, j) && !on_fixed_side(i, j)) return nullptr;  // fixed elsewhere
      if (!is_fixed(i, j) && on_fixed_side(i, j)) cap.push_back(j * nx + i);
    }
  if (cap.size() > 8) return nullptr;
  auto f = std::make_unique<Fft>(make_axis(cells_x, px, low_x, high_x),
                                 make_axis(cells_y, py, low_y, high_y));
  if (cap.empty()) return f;
  // Capacitance matrix (Buzbee, Dorr, George & Golub 1971): the problem on the separable free
  // set s plus the nodes c is [K_ss K_sc; K_cs K_cc]; with Z = K_ss^{-1} K_sc and
  // S = K_cc - K_cs Z, y_c = S^{-1} (r_c - K_cs K_ss^{-1} r_s), y_s = K_ss^{-1} r_s - Z y_c.
  const auto separable_free = [&](int q) { return !on_fixed_side(q % nx, q / nx); };
  const auto m = static_cast<Eigen::Index>(cap.size());
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(m, m);
  f->cap = cap;
  for (Eigen::Index a = 0; a < m; ++a) {
    Eigen::VectorXd column = Eigen::VectorXd::Zero(kp.rows());
    std::vector<std::pair<int, double>> row;
    for (FluidOperators::Matrix::InnerIterator it(kp, cap[static_cast<std::size_t>(a)]); it;
         ++it) {  // K_p is symmetric: row c is column c
      const int q = static_cast<int>(it.col());
      if (separable_free(q)) {
        column[q] = it.value();
        row.emplace_back(q, it.value());
      } else {
        const auto b = std::find(cap.begin(), cap.end(), q);
        if (b != cap.end()) s(a, b - cap.begin()) = it.value();  // K_cc
      }
    }
    Eigen::VectorXd z = Eigen::VectorXd::Zero(kp.rows());
    f->separable_solve(column, z);
    f->z.push_back(std::move(z));
    f->cap_rows.push_back(std::move(row));
  }
  for (Eigen::Index a = 0; a < m; ++a)
    for (Eigen::Index b = 0; b < m; ++b)
      for (const auto& [q, v] : f->cap_rows[static_cast<std::size_t>(a)])
        s(a, b) -= v * f->z[static_cast<std::size_t>(b)][q];
  f->schur.compute(s);
  return f;
}

PressurePoissonSolver::~PressurePoissonSolver() = default;

void PressurePoissonSolver::solve(const Eigen::VectorXd& r, Eigen::VectorXd& y) const {
  y.resize(r.size());
  if (!fft_) {
    const auto n_free = static_cast<Eigen::Index>(free_.size());
    Eigen::VectorXd rf(n_free);
    for (Eigen::Index k = 0; k < n_free; ++k) rf[k] = r[free_[static_cast<std::size_t>(k)]];
    const Eigen::VectorXd yf = llt_.solve(rf);
    y.setZero();
    for (Eigen::Index k = 0; k < n_free; ++k) y[free_[static_cast<std::size_t>(k)]] = yf[k];
    return;
  }
  y.setZero();
  fft_->separable_solve(r, y);
  if (fft_->cap.empty()) return;
  const auto m = static_cast<Eigen::Index>(fft_->cap.size());
  Eigen::VectorXd t(m);
  for (Eigen::Index a = 0; a < m; ++a) {
    t[a] = r[fft_->cap[static_cast<std::size_t>(a)]];
    for (const auto& [q, v] : fft_->cap_rows[static_cast<std::size_t>(a)]) t[a] -= v * y[q];
  }
  const Eigen::VectorXd yc = fft_->schur.solve(t);
  for (Eigen::Index a = 0; a < m; ++a) {
    y -= yc[a] * fft_->z[static_cast<std::size_t>(a)];
    y[fft_->cap[static_cast<std::size_t>(a)]] = yc[a];
  }
}

std::size_t PressurePoissonSolver::memory_bytes() const {
  if (fft_) {
    std::size_t z = 0;
    for (const auto& v : fft_->z) z += static_cast<std::size_t>(v.size());
    return sizeof(double) * (static_cast<std::size_t>(fft_->x.count) * fft_->y.count +
                             2 * (fft_->x.w.size() + fft_->y.w.size()) + z);
  }
  return static_cast<std::size_t>(llt_.matrixL().nestedExpression().nonZeros()) *
             (sizeof(double) + sizeof(int)) +
         sizeof(int) * free_.size();
}

}  // namespace dlm::fluid
