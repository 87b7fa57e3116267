#include "fluid/PressurePoissonSolver.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "fluid/FluidFailure.hpp"

namespace dlm::fluid {

namespace {

/// FFTW's planner is not thread-safe (FFTW manual, Sec. 5.4): plans are made under one lock.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

/// One direction of the separable operator: nodes, W, eigenvalues of W^{-1} T, normalisation.
struct Axis {
  int nodes = 0;
  bool periodic = false;
  std::vector<double> w;       // W (diagonal)
  std::vector<double> lambda;  // eigenvalue at transformed index k
  double scale = 0.0;          // 1 / N: 2 n walled (REDFT00), n periodic (R2HC then HC2R)
};

Axis make_axis(int cells, bool periodic) {
  const double pi = std::acos(-1.0);
  Axis a;
  a.periodic = periodic;
  a.nodes = periodic ? cells : cells + 1;
  a.w.assign(static_cast<std::size_t>(a.nodes), 1.0);
  a.lambda.resize(static_cast<std::size_t>(a.nodes));
  if (!periodic) a.w.front() = a.w.back() = 0.5;  // Neumann rows
  for (int k = 0; k < a.nodes; ++k) {
    // walled: cos(pi k j / n), 2 - 2 cos(pi k / n); periodic: index k of the halfcomplex array
    // holds frequency k or n - k, both with 2 - 2 cos(2 pi k / n).
    const double theta = periodic ? 2.0 * pi * k / cells : pi * k / cells;
    a.lambda[static_cast<std::size_t>(k)] = 2.0 - 2.0 * std::cos(theta);
  }
  a.scale = periodic ? 1.0 / cells : 1.0 / (2.0 * cells);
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
  double* buffer = nullptr;  // rows (y) x columns (x), node id order
  fftw_plan forward = nullptr;
  fftw_plan backward = nullptr;
  Fft(Axis ax, Axis ay) : x(std::move(ax)), y(std::move(ay)) {
    const std::size_t n = static_cast<std::size_t>(x.nodes) * static_cast<std::size_t>(y.nodes);
    std::lock_guard<std::mutex> lock(planner_mutex());
    buffer = static_cast<double*>(fftw_malloc(sizeof(double) * n));
    // FFTW_ESTIMATE: a deterministic plan, so that runs (and restarts) repeat bit for bit.
    const auto kind = [](const Axis& a, bool fwd) {
      return a.periodic ? (fwd ? FFTW_R2HC : FFTW_HC2R) : FFTW_REDFT00;
    };
    forward = fftw_plan_r2r_2d(y.nodes, x.nodes, buffer, buffer, kind(y, true), kind(x, true),
                               FFTW_ESTIMATE);
    backward = fftw_plan_r2r_2d(y.nodes, x.nodes, buffer, buffer, kind(y, false), kind(x, false),
                                FFTW_ESTIMATE);
    if (!buffer || !forward || !backward) {
      release();
      throw FluidFailure("pressure Poisson solver: FFTW could not make its plans");
    }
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
  if (closed && ops.cells()[0] % 2 == 0 && ops.cells()[1] % 2 == 0) {
    Axis ax = make_axis(ops.cells()[0] / 2, ops.periodicity()[0]);
    Axis ay = make_axis(ops.cells()[1] / 2, ops.periodicity()[1]);
    if (separable(kp, ax, ay)) {
      fft_ = std::make_unique<Fft>(std::move(ax), std::move(ay));
      return;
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
  const Axis& ax = fft_->x;
  const Axis& ay = fft_->y;
  double* b = fft_->buffer;
  const int nx = ax.nodes;
  const int ny = ay.nodes;
  for (int j = 0; j < ny; ++j)  // W^{-1} r
    for (int i = 0; i < nx; ++i)
      b[j * nx + i] =
          r[j * nx + i] / (ax.w[static_cast<std::size_t>(i)] * ay.w[static_cast<std::size_t>(j)]);
  fftw_execute(fft_->forward);
  const double scale = ax.scale * ay.scale;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double l =
          ax.lambda[static_cast<std::size_t>(i)] + ay.lambda[static_cast<std::size_t>(j)];
      b[j * nx + i] = l > 0.0 ? b[j * nx + i] * scale / l : 0.0;  // the constant mode: dropped
    }
  fftw_execute(fft_->backward);
  for (int k = 0; k < nx * ny; ++k) y[k] = b[k];
}

std::size_t PressurePoissonSolver::memory_bytes() const {
  if (fft_) {
    return sizeof(double) * (static_cast<std::size_t>(fft_->x.nodes) * fft_->y.nodes +
                             2 * (fft_->x.w.size() + fft_->y.w.size()));
  }
  return static_cast<std::size_t>(llt_.matrixL().nestedExpression().nonZeros()) *
             (sizeof(double) + sizeof(int)) +
         sizeof(int) * free_.size();
}

}  // namespace dlm::fluid
