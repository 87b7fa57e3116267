#pragma once
/// \file RigiditySolver.hpp
/// Solvers of the rigidity sub-step (seed Eq. 30, gamma = 0) for one cluster, chosen by name
/// (scene key `rigidity.solver`):
///   - "uzawa-cg": the seed's Uzawa conjugate gradient on the multiplier lambda (Section 3,
///     after Glowinski et al. 1999), preconditioned by (K + s W)^{-1} twice; tolerance on the
///     constraint residual ||K Pi u||.
///   - "direct": exact solve. Since ker K is exactly the rigid motions, K Pi u = 0 is
///     Pi u = R xi for some xi in R^3 per body, and the multiplier force (K Pi)^T lambda is any
///     Pi^T f with R^T f = 0. At the solution Pi^T E Pi u = Pi^T E R xi, so with the diagonal D:
///       f = G^{-1}(g - R xi) - E R xi,  G = Pi D^{-1} Pi^T,  g = Pi (u_fixed + D^{-1} b),
///       (R^T G^{-1} R + R^T E R) xi = R^T G^{-1} g,            (3 x 3 per body, coupled)
///       u = u_fixed + D^{-1} (b - Pi^T G^{-1} (g - R xi)).
///     One sparse Cholesky of G per cluster; rigid to round-off (Pi u = R xi for any xi). The
///     rigid-motion system is dense (G^{-1} couples the bodies of a cluster): for up to 8 bodies
///     it is formed (3 n_b solves with G) and factored; above, it is solved by conjugate
///     gradients preconditioned per body with the 3 x 3 block of its own nodes' part of G, one
///     solve with G an iteration, to 1e-13 (about 25 iterations for 100- and 400-body clusters
///     against 300 and 1200 solves; docs/validation.md, non-smooth contact).

#include <memory>
#include <string>
#include <vector>

#include "core/Registry.hpp"
#include "coupler/RigidityProblem.hpp"
#include "coupler/SceneOptions.hpp"

namespace dlm::coupler {

class RigiditySolver {
 public:
  virtual ~RigiditySolver() = default;
  /// Checks the problem's sizes, solves, measures the rigidity residual.
  RigidityResult solve(const RigidityProblem& problem) const;
  virtual const char* name() const = 0;

 protected:
  explicit RigiditySolver(const RigidityOptions& options) : options_(options) {}
  virtual void solve_cluster(const RigidityProblem& problem, RigidityResult& result) const = 0;
  /// The rigidity residual of velocity u (2 n_local): per body the rms strain rate of Pi u
  /// relative to the strain the step started from plus the body's own rate; the largest over
  /// the cluster. Fills result's residual, rms_strain_rate and rigid if `out` is given. The
  /// value logged per step and the one iterative solvers must bring below rigidity.tol.
  static double measure(const RigidityProblem& problem, const Eigen::VectorXd& u,
                        RigidityResult* out = nullptr);
  RigidityOptions options_;
};

/// Solvers are built from the rigidity options (tolerance, iteration cap).
using RigiditySolverRegistry = core::Registry<RigiditySolver, core::NoInfo, const RigidityOptions&>;
/// Every rigidity solver, in registry order.
const RigiditySolverRegistry& rigidity_solver_registry();
/// The solver options.solver names; throws std::invalid_argument listing the valid names for an
/// unknown one.
std::unique_ptr<RigiditySolver> make_rigidity_solver(const RigidityOptions& options);

/// A mode of the Scene with its one-line meaning.
struct CouplingInfo {
  const char* name;
  const char* description;
};
/// Every coupling of the rigidity step to the viscous sub-steps (rigidity.coupling, Scene.hpp).
const std::vector<CouplingInfo>& rigidity_couplings();

/// Every form of the excess inertia of Eq. 30 (rigidity.excess_inertia, SceneOptions.hpp).
const std::vector<CouplingInfo>& rigidity_excess_inertia_forms();

/// Failure of the rigidity step (no convergence, singular system): exit code 3.
class CouplingFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dlm::coupler
