// Weighs the "nonsmooth" contact's projected Gauss-Seidel (particles/NonsmoothContact.hpp)
// against Siconos Numerics 4.4 (Debian libsiconos-numerics-dev; Acary & Brogliato 2008,
// "Numerical Methods for Nonsmooth Dynamical Systems") on the same 2D frictional contact
// problems (issue 14): a pile of N disks touching on a triangular lattice on the floor of a
// box, every contact at zero gap, each disk given one step of gravity, v_free = g dt. The
// exact answer is rest (V+ = 0); the impulses are not unique (a hyperstatic lattice).
// Siconos solves u = W r + q, W = H M^-1 H^T (the Delassus matrix, dense), q = H v_free, with
// r in the Coulomb cone and u in its dual (De Saxce), by its Gauss-Seidel (fc2d NSGS) and
// lexicographic Lemke solvers; V+ = v_free + M^-1 H^T r. Printed per N: wall time per solve
// (best of three, cold start: a new model each time; for Siconos with and without forming W)
// and the rest error max |V+| / (|g| dt). Lemke only up to 25 disks (dense pivoting).
// Usage: bench_contact_siconos [N ...]   (default 25 100 400)
#include "particles/CollisionModel.hpp"
#include "particles/NonsmoothContact.hpp"
#include "particles/ParticleSystem.hpp"

#include <siconos/numerics/FrictionContactProblem.h>
#include <siconos/numerics/Friction_cst.h>
#include <siconos/numerics/NonSmoothDrivers.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using namespace dlm::particles;

constexpr double kRadius = 0.05, kDt = 0.005, kG = 981.0, kFriction = 0.3;

/// Rows of `cols` touching disks, odd rows shifted by r (each disk touches two below).
ParticleOptions pile(int n, int cols) {
  ParticleOptions o;
  o.lx = 2.0 * kRadius * cols + kRadius;
  o.ly = 10.0;
  o.gravity = {0.0, -kG};
  o.collision = {"nonsmooth", {}};
  o.collision.parameters.set("restitution", 0.0);
  o.collision.parameters.set("friction", kFriction);
  o.collision.parameters.set("safety_gap", 0.0);
  o.collision.parameters.set("tol", 1e-10);
  o.collision.parameters.set("max_sweeps", 1000000);
  for (int k = 0; k < n; ++k) {
    const int row = k / cols, col = k % cols;
    ParticleSpec s;
    s.x = kRadius * (1.0 + 2.0 * col + (row % 2));
    s.y = kRadius * (1.0 + std::sqrt(3.0) * row);
    s.shape.parameters.set("radius", kRadius);
    s.density = 1.1;
    o.bodies.push_back(s);
  }
  return o;
}

struct PileContact {
  int i, j;  ///< j < 0: a wall
  Eigen::Vector2d n;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Contacts at zero gap (to 1e-9): pairs and the box's walls, n from i to j (into the wall).
std::vector<PileContact> contacts(const ParticleSystem& s, double lx) {
  std::vector<PileContact> c;
  const auto& x = s.positions();
  const double tol = 1e-9;
  for (int i = 0; i < s.n_bodies(); ++i) {
    for (int j = i + 1; j < s.n_bodies(); ++j) {
      const Eigen::Vector2d d = x.col(j) - x.col(i);
      if (d.norm() - 2.0 * kRadius <= tol) c.push_back({i, j, d.normalized()});
    }
    if (x(1, i) - kRadius <= tol) c.push_back({i, -1, {0.0, -1.0}});
    if (x(0, i) - kRadius <= tol) c.push_back({i, -1, {-1.0, 0.0}});
    if (lx - x(0, i) - kRadius <= tol) c.push_back({i, -1, {1.0, 0.0}});
  }
  return c;
}

struct Result {
  double seconds = 0.0, solve_seconds = 0.0, rest_error = 0.0;  ///< all; the solver call only
  int iterations = 0, info = 0;
};

/// Siconos on the same problem; `solver` a SICONOS_FRICTION_2D_* id.
Result siconos(const ParticleSystem& s, const std::vector<PileContact>& c,
               const Eigen::Matrix2Xd& v_free, int solver) {
  const int nb = s.n_bodies(), nc = static_cast<int>(c.size());
  // H: 2 nc x 3 nb, rows (u_n, u_t) per contact; u = n . (v_j(p) - v_i(p)), t = perp(n).
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2 * nc, 3 * nb);
  for (int k = 0; k < nc; ++k) {
    const Eigen::Vector2d n = c[k].n, t(-n.y(), n.x());
    h.block(2 * k, 3 * c[k].i, 1, 2) = -n.transpose();
    h.block(2 * k + 1, 3 * c[k].i, 1, 2) = -t.transpose();
    h(2 * k + 1, 3 * c[k].i + 2) = -kRadius;  // omega_i x (r n) = r omega_i t
    if (c[k].j >= 0) {
      h.block(2 * k, 3 * c[k].j, 1, 2) = n.transpose();
      h.block(2 * k + 1, 3 * c[k].j, 1, 2) = t.transpose();
      h(2 * k + 1, 3 * c[k].j + 2) = -kRadius;  // omega_j x (-r n) = -r omega_j t
    }
  }
  Eigen::VectorXd m_inv(3 * nb), v(3 * nb);
  for (int i = 0; i < nb; ++i) {
    m_inv.segment<3>(3 * i) << s.inverse_masses()[i], s.inverse_masses()[i],
        s.inverse_inertias()[i];
    v.segment<3>(3 * i) << v_free.col(i), 0.0;
  }
  Result res;
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::MatrixXd w = h * m_inv.asDiagonal() * h.transpose();  // column-major, as NM_DENSE
  Eigen::VectorXd q = h * v, mu = Eigen::VectorXd::Constant(nc, kFriction);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(2 * nc), u = Eigen::VectorXd::Zero(2 * nc);
  NumericsMatrix* nm = NM_create_from_data(NM_DENSE, 2 * nc, 2 * nc, w.data());
  FrictionContactProblem* fc = frictionContactProblem_new_with_data(2, nc, nm, q.data(), mu.data());
  SolverOptions* options = solver_options_create(solver);
  options->dparam[SICONOS_DPARAM_TOL] = 1e-10;
  options->iparam[SICONOS_IPARAM_MAX_ITER] = 1000000;
  const auto t1 = std::chrono::steady_clock::now();
  res.info = fc2d_driver(fc, r.data(), u.data(), options);
  res.solve_seconds = seconds_since(t1);
  res.iterations = options->iparam[SICONOS_IPARAM_ITER_DONE];
  res.seconds = seconds_since(t0);
  solver_options_delete(options);
  fc->M = nullptr;  // the data are Eigen's
  fc->q = nullptr;
  fc->mu = nullptr;
  frictionContactProblem_free(fc);
  nm->matrix0 = nullptr;  // Eigen's too
  NM_clear(nm);
  std::free(nm);
  const Eigen::VectorXd v_plus = v + m_inv.asDiagonal() * (h.transpose() * r);
  for (int i = 0; i < nb; ++i)
    res.rest_error = std::max(res.rest_error, v_plus.segment<2>(3 * i).norm() / (kG * kDt));
  return res;
}

Result ours(const ParticleOptions& o, const ParticleSystem& s, const Eigen::Matrix2Xd& v_free) {
  const auto model = make_collision_model(o.collision);  // cold: no warm start
  const Eigen::VectorXd w_free = Eigen::VectorXd::Zero(s.n_bodies());
  const auto t0 = std::chrono::steady_clock::now();
  const ImpulseSolve r =
      model->nonsmooth()->solve(s, s.positions(), s.angles(), v_free, w_free, kDt);
  Result res;
  res.seconds = res.solve_seconds = seconds_since(t0);
  res.iterations = r.sweeps;
  res.info = r.converged ? 0 : 1;
  for (int i = 0; i < s.n_bodies(); ++i)
    res.rest_error = std::max(res.rest_error, r.v.col(i).norm() / (kG * kDt));
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {25, 100, 400};
  std::printf(
      "| disks | contacts | solver | iterations | wall ms (best of 3) | of which the solver call | "
      "max |V+| / (g dt) | info |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (const int n : sizes) {
    const int cols = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
    const ParticleOptions o = pile(n, cols);
    const ParticleSystem s(o);
    const Eigen::Matrix2Xd v_free = Eigen::Vector2d(0.0, -kG * kDt).replicate(1, s.n_bodies());
    const std::vector<PileContact> c = contacts(s, o.lx);
    struct Named {
      const char* name;
      int id;
    };
    for (const Named& solver :
         {Named{"dlmfd PGS (nonsmooth)", -1}, Named{"Siconos fc2d NSGS", SICONOS_FRICTION_2D_NSGS},
          Named{"Siconos fc2d Lemke", SICONOS_FRICTION_2D_LEMKE}}) {
      if (solver.id == SICONOS_FRICTION_2D_LEMKE && n > 25) continue;  // dense pivoting: slow
      Result best;
      for (int rep = 0; rep < 3; ++rep) {
        const Result r = solver.id < 0 ? ours(o, s, v_free) : siconos(s, c, v_free, solver.id);
        if (rep == 0 || r.seconds < best.seconds) best = r;
      }
      std::printf("| %d | %zu | %s | %d | %.3f | %.3f | %.2e | %d |\n", n, c.size(), solver.name,
                  best.iterations, 1e3 * best.seconds, 1e3 * best.solve_seconds, best.rest_error,
                  best.info);
    }
  }
  return 0;
}
