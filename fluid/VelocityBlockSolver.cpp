#include "fluid/VelocityBlockSolver.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "fluid/FluidFailure.hpp"
#include "fluid/PetscVelocityBlock.hpp"

namespace dlm::fluid {

namespace {

constexpr int kMaxMultigridIterations = 100;
constexpr int kMaxPetscIterations = 1000;

/// Threads for the two independent components: at most 2, at most the OpenMP limit.
int component_threads() {
#ifdef _OPENMP
  return std::min(2, omp_get_max_threads());
#else
  return 1;
#endif
}

}  // namespace

VelocityBlockSolver::VelocityBlockSolver(const FluidOperators& ops,
                                         const std::vector<char>& dirichlet, double c_mass,
                                         double c_visc, Method method, double tol,
                                         double cg_max_condition)
    : c_mass_(c_mass), c_visc_(c_visc), to_interior_(dirichlet.size(), -1), tol_(tol) {
  for (std::size_t n = 0; n < dirichlet.size(); ++n) {
    if (dirichlet[n]) continue;
    to_interior_[n] = static_cast<int>(interior_.size());
    interior_.push_back(static_cast<int>(n));
  }
  a_full_ = c_mass * ops.mass() + c_visc * ops.stiffness();  // Eqs. 28/29 velocity block
  {
    std::vector<int> to_dirichlet(dirichlet.size(), -1);
    for (std::size_t n = 0; n < dirichlet.size(); ++n) {
      if (!dirichlet[n]) continue;
      to_dirichlet[n] = static_cast<int>(dirichlet_nodes_.size());
      dirichlet_nodes_.push_back(static_cast<int>(n));
    }
    std::vector<Eigen::Triplet<double>> t;
    for (int r = 0; r < a_full_.outerSize(); ++r) {
      if (to_interior_[r] < 0) continue;
      for (FluidOperators::Matrix::InnerIterator it(a_full_, r); it; ++it) {
        const int d = to_dirichlet[it.col()];
        if (d >= 0) t.emplace_back(to_interior_[r], d, it.value());
      }
    }
    a_id_.resize(n_interior(), static_cast<Eigen::Index>(dirichlet_nodes_.size()));
    a_id_.setFromTriplets(t.begin(), t.end());
    a_id_.makeCompressed();
  }
  if (method == Method::structured)
    mg_ = VelocityMultigrid::try_build(ops, dirichlet, c_mass, c_visc, cg_max_condition);
  if (mg_) return;  // no factor needed
  petsc_wanted_ = method == Method::petsc;
  if (petsc_wanted_) {
    // The diagonal preconditions a well-conditioned block best, as on the structured path:
    // its condition bound from the stencil's symbol where the mesh has one (no hierarchy is
    // built for the probe), else algebraic multigrid.
    const auto probe = VelocityMultigrid::try_build(ops, dirichlet, c_mass, c_visc, 1e300);
    petsc_jacobi_ = probe && cg_max_condition > 0.0 && probe->condition() <= cg_max_condition;
  }
  factor();
}

void VelocityBlockSolver::factor() {
  // A_FF (A_II without the held unknowns): its lower triangle for the Cholesky factor, all of
  // it (on every process) for PETSc.
  petsc_.reset();
  const bool lower_only = !petsc_wanted_;
  const int n_free = free_.empty() ? n_interior() : static_cast<int>(free_.size());
  auto free_index = [&](int node) {
    const int k = to_interior_[static_cast<std::size_t>(node)];
    return k < 0 || free_.empty() ? k : to_free_[static_cast<std::size_t>(k)];
  };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(a_full_.nonZeros()));
  for (int r = 0; r < a_full_.outerSize(); ++r) {
    const int row = free_index(r);
    if (row < 0) continue;
    for (FluidOperators::Matrix::InnerIterator it(a_full_, r); it; ++it) {
      const int c = free_index(static_cast<int>(it.col()));
      if (c >= 0 && (!lower_only || c <= row)) t.emplace_back(row, c, it.value());
    }
  }
  if (petsc_wanted_) {
    Eigen::SparseMatrix<double, Eigen::RowMajor> a(n_free, n_free);
    a.setFromTriplets(t.begin(), t.end());
    petsc_ = std::make_unique<PetscVelocityBlock>(a, petsc_jacobi_);
    return;
  }
  Eigen::SparseMatrix<double> a(n_free, n_free);
  a.setFromTriplets(t.begin(), t.end());
  llt_.compute(a);
  if (llt_.info() != Eigen::Success) {
    throw FluidFailure("velocity block: sparse Cholesky factorisation failed (c_mass = " +
                       std::to_string(c_mass_) + ", c_visc = " + std::to_string(c_visc_) + ")");
  }
}

bool VelocityBlockSolver::set_held(const std::vector<char>& held) {
  std::vector<int> h;
  for (std::size_t n = 0; n < held.size(); ++n) {
    if (!held[n]) continue;
    const int k = n < to_interior_.size() ? to_interior_[n] : -1;
    if (k < 0)
      throw std::invalid_argument("VelocityBlockSolver::set_held: node " + std::to_string(n) +
                                  " is not an unknown of the block (a wall node or outside)");
    h.push_back(k);
  }
  if (h == held_) return false;
  held_.swap(h);
  if (mg_) {
    mg_->set_held(held_);
    return false;
  }
  free_.clear();
  to_free_.clear();
  if (!held_.empty()) {
    to_free_.assign(static_cast<std::size_t>(n_interior()), 0);
    for (int k : held_) to_free_[static_cast<std::size_t>(k)] = -1;
    for (int k = 0; k < n_interior(); ++k) {
      if (to_free_[static_cast<std::size_t>(k)] < 0) continue;
      to_free_[static_cast<std::size_t>(k)] = static_cast<int>(free_.size());
      free_.push_back(k);
    }
  }
  factor();
  return true;
}

void VelocityBlockSolver::hold(const Eigen::VectorXd& full, Eigen::VectorXd& x) const {
  if (held_.empty()) return;
  if (x.size() != n_interior()) x.setZero(n_interior());
  for (int k : held_) x[k] = full[interior_[static_cast<std::size_t>(k)]];
}

Eigen::VectorXd VelocityBlockSolver::dirichlet_values(const Eigen::VectorXd& full) const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(dirichlet_nodes_.size()));
  for (std::size_t k = 0; k < dirichlet_nodes_.size(); ++k) v[k] = full[dirichlet_nodes_[k]];
  return v;
}

Eigen::VectorXd VelocityBlockSolver::lifted_rhs(const Eigen::VectorXd& f,
                                                const Eigen::VectorXd& ud) const {
  Eigen::VectorXd b = restrict(f);
  b.noalias() -= a_id_ * dirichlet_values(ud);
  return b;
}

Eigen::VectorXd VelocityBlockSolver::restrict(const Eigen::VectorXd& full) const {
  Eigen::VectorXd r(n_interior());
  for (int k = 0; k < n_interior(); ++k) r[k] = full[interior_[k]];
  return r;
}

void VelocityBlockSolver::extend(const Eigen::VectorXd& interior, Eigen::VectorXd& full) const {
  for (int k = 0; k < n_interior(); ++k) full[interior_[k]] = interior[k];
}

VelocityBlockSolver::~VelocityBlockSolver() = default;

bool VelocityBlockSolver::uses_diagonal_cg() const {
  return (mg_ && mg_->diagonal_only()) || (petsc_ && petsc_->jacobi());
}

void VelocityBlockSolver::solve_interior(Eigen::VectorXd& rx, Eigen::VectorXd& ry) const {
  Eigen::VectorXd x;
  Eigen::VectorXd y;
  solve_interior(rx, ry, x, y, tol_);
  rx.swap(x);
  ry.swap(y);
}

Eigen::VectorXd VelocityBlockSolver::free_rhs(const Eigen::VectorXd& b,
                                              const Eigen::VectorXd& x) const {
  if (held_.empty()) return b;
  // b_F - A_FH x_H (a_full_ is symmetric: the held columns are read as the held rows).
  Eigen::VectorXd t = b;
  if (x.size() == n_interior()) {
    for (int k : held_) {
      const double v = x[k];
      if (v == 0.0) continue;
      for (FluidOperators::Matrix::InnerIterator it(a_full_,
                                                    interior_[static_cast<std::size_t>(k)]);
           it; ++it) {
        const int j = to_interior_[static_cast<std::size_t>(it.col())];
        if (j >= 0) t[j] -= it.value() * v;
      }
    }
  }
  Eigen::VectorXd f(static_cast<Eigen::Index>(free_.size()));
  for (std::size_t i = 0; i < free_.size(); ++i) f[static_cast<Eigen::Index>(i)] = t[free_[i]];
  return f;
}

void VelocityBlockSolver::scatter_free(const Eigen::VectorXd& f, Eigen::VectorXd& x) const {
  if (held_.empty()) {
    x = f;
    return;
  }
  if (x.size() != n_interior()) x.setZero(n_interior());  // held values 0
  for (std::size_t i = 0; i < free_.size(); ++i) x[free_[i]] = f[static_cast<Eigen::Index>(i)];
}

void VelocityBlockSolver::solve_interior(const Eigen::VectorXd& bx, const Eigen::VectorXd& by,
                                         Eigen::VectorXd& x, Eigen::VectorXd& y, double tol) const {
  if (!iterative()) {
    // The two components are independent triangular sweeps: one per thread.
    Eigen::VectorXd fx = free_rhs(bx, x);
    Eigen::VectorXd fy = free_rhs(by, y);
#pragma omp parallel for schedule(static, 1) \
    num_threads(component_threads()) if (n_interior() > 20000)
    for (int c = 0; c < 2; ++c) {
      Eigen::VectorXd& r = c == 0 ? fx : fy;
      r = llt_.solve(r);
    }
    scatter_free(fx, x);
    scatter_free(fy, y);
    return;
  }
  if (petsc_) {  // distributed over the processes: one component after the other
    for (int c = 0; c < 2; ++c) {
      Eigen::VectorXd& v = c == 0 ? x : y;
      const Eigen::VectorXd f = free_rhs(c == 0 ? bx : by, v);
      Eigen::VectorXd g;
      if (v.size() == n_interior()) {  // the initial guess on the free unknowns
        g.resize(f.size());
        for (Eigen::Index i = 0; i < f.size(); ++i)
          g[i] = held_.empty() ? v[i] : v[free_[static_cast<std::size_t>(i)]];
      }
      mg_iterations_[c] += petsc_->solve(f, g, tol, kMaxPetscIterations);
      scatter_free(g, v);
    }
    return;
  }
  // Exceptions must not leave an OpenMP region: keep the first message, rethrow after.
  std::string failure[2];
#pragma omp parallel for schedule(static, 1) \
    num_threads(component_threads()) if (n_interior() > 20000)
  for (int c = 0; c < 2; ++c) {
    try {
      mg_iterations_[c] +=
          mg_->solve(c, c == 0 ? bx : by, c == 0 ? x : y, tol, kMaxMultigridIterations);
    } catch (const FluidFailure& e) {
      failure[c] = e.what();
    }
  }
  for (const std::string& f : failure)
    if (!f.empty()) throw FluidFailure(f);
}

void VelocityBlockSolver::solve_full(const Eigen::VectorXd& fx, const Eigen::VectorXd& fy,
                                     const Eigen::VectorXd& udx, const Eigen::VectorXd& udy,
                                     Eigen::VectorXd& ux, Eigen::VectorXd& uy) const {
  // Dirichlet lifting: f_I - A_ID u_D.
  Eigen::VectorXd rx = lifted_rhs(fx, udx);
  Eigen::VectorXd ry = lifted_rhs(fy, udy);
  Eigen::VectorXd gx;
  Eigen::VectorXd gy;
  if (iterative() && ux.size() == n_nodes() && uy.size() == n_nodes()) {  // initial guess
    gx = restrict(ux);
    gy = restrict(uy);
  }
  hold(udx, gx);
  hold(udy, gy);
  solve_interior(rx, ry, gx, gy, tol_);
  rx.swap(gx);
  ry.swap(gy);
  if (ux.size() != n_nodes()) ux.resize(n_nodes());
  if (uy.size() != n_nodes()) uy.resize(n_nodes());
  for (int n : dirichlet_nodes_) {
    ux[n] = udx[n];
    uy[n] = udy[n];
  }
  extend(rx, ux);
  extend(ry, uy);
}

std::size_t VelocityBlockSolver::factor_nonzeros() const {
  if (iterative()) return 0;
  return static_cast<std::size_t>(llt_.matrixL().nestedExpression().nonZeros());
}

std::size_t VelocityBlockSolver::memory_bytes() const {
  return factor_nonzeros() * (sizeof(double) + sizeof(int)) + (mg_ ? mg_->memory_bytes() : 0) +
         (petsc_ ? petsc_->memory_bytes() : 0) +
         static_cast<std::size_t>(a_id_.nonZeros()) * (sizeof(double) + sizeof(int)) +
         static_cast<std::size_t>(a_full_.nonZeros()) * (sizeof(double) + sizeof(int)) +
         (interior_.size() + to_interior_.size() + held_.size() + free_.size() + to_free_.size()) *
             sizeof(int);
}

namespace {
core::ParameterSpec inner_tol_ratio_spec() {
  return core::number("inner_tol_ratio", 1e-2, 0.0, 1.0, "",
                      "iterative velocity solves stop at this ratio x solver_tol (inexact Uzawa "
                      "inner solves)",
                      true);
}

VelocitySolverRegistry::Entry entry(std::string name, std::string description,
                                    std::vector<core::ParameterSpec> parameters,
                                    VelocitySolverInfo info, bool petsc = false) {
  return {std::move(name), std::move(description), std::move(parameters),
          [want = info.wants_multigrid, petsc](const core::Parameters& p, const FluidOperators& ops,
                                               const std::vector<char>& dirichlet, double c_mass,
                                               double c_visc, double solver_tol) {
            using Method = VelocityBlockSolver::Method;
            const double n_interior =
                static_cast<double>(std::count(dirichlet.begin(), dirichlet.end(), 0));
            const double ratio = p.has("inner_tol_ratio") ? p.number("inner_tol_ratio") : 1e-2;
            const double cg = p.has("cg_max_condition") ? p.number("cg_max_condition") : 0.0;
            const Method method = petsc                         ? Method::petsc
                                  : want(p, n_interior, c_mass) ? Method::structured
                                                                : Method::cholesky;
            return std::make_unique<VelocityBlockSolver>(ops, dirichlet, c_mass, c_visc, method,
                                                         std::max(ratio * solver_tol, 1e-14), cg);
          },
          std::move(info)};
}
}  // namespace

const VelocitySolverRegistry& velocity_solver_registry() {
  static const VelocitySolverRegistry registry(
      "velocity solver", "fluid.velocity_solver",
      {entry("auto",
             "where the mesh allows it and it is large: CG with the diagonal for a "
             "well-conditioned block, else multigrid-CG; otherwise sparse Cholesky",
             {core::integer("multigrid_min_nodes", 20000, 0, 1000000000,
                            "unknowns per component from which multigrid is used"),
              core::number("cg_max_condition", 6.0, 0.0, 1e12, "",
                           "a block whose condition bound is at most this is solved by CG "
                           "with the diagonal, not with multigrid (0: never)"),
              inner_tol_ratio_spec()},
             {[](const core::Parameters& p, double n_interior, double c_mass) {
               return c_mass > 0.0 &&
                      n_interior >= static_cast<double>(p.integer("multigrid_min_nodes"));
             }}),
       entry("cholesky", "sparse Cholesky (AMD ordering), factored once", {},
             {[](const core::Parameters&, double, double) { return false; }}),
       entry("multigrid", "CG with a geometric multigrid V-cycle on the nested meshes",
             {inner_tol_ratio_spec()},
             {[](const core::Parameters&, double, double) { return true; }}),
       entry("petsc",
             "PETSc CG, distributed over the processes of an mpirun: with the diagonal for a "
             "well-conditioned block, else with algebraic multigrid (hypre BoomerAMG)",
             {core::number("cg_max_condition", 6.0, 0.0, 1e12, "",
                           "a block whose condition bound is at most this is solved by CG "
                           "with the diagonal, not with multigrid (0: never)"),
              inner_tol_ratio_spec()},
             {[](const core::Parameters&, double, double) { return false; }}, true)});
  return registry;
}

std::unique_ptr<VelocityBlockSolver> make_velocity_block_solver(const core::ModelChoice& choice,
                                                                const FluidOperators& ops,
                                                                const std::vector<char>& dirichlet,
                                                                double c_mass, double c_visc,
                                                                double solver_tol) {
  return velocity_solver_registry().make(choice, ops, dirichlet, c_mass, c_visc, solver_tol);
}

double inner_tolerance(const core::ModelChoice& choice, double solver_tol) {
  const auto& e = velocity_solver_registry().at(choice.name);
  const core::Parameters p = core::Parameters::with_defaults(e.parameters, choice.parameters);
  const double ratio = p.has("inner_tol_ratio") ? p.number("inner_tol_ratio") : 1e-2;
  return std::max(ratio * solver_tol, 1e-14);
}

}  // namespace dlm::fluid
