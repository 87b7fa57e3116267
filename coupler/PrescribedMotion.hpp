#pragma once
/// \file PrescribedMotion.hpp
/// The rigidity sub-step (Eq. 30) of bodies of prescribed motion (particles/ParticleOptions.hpp,
/// Motion::prescribed): the rigid velocity xi_k = (U, V, omega) of each body is given, so the
/// constraint D[u] = 0 of a free body becomes Pi u = R xi at its particle nodes, and the fluid
/// velocity is the one nearest to u^{n+2/3} in the lumped-mass norm that meets it,
///
///   min 1/2 (u - u*)^T D (u - u*)  s.t.  Pi u = R xi,   D = diag(rho_f m_i / dt),
///
/// per velocity component (Eq. 30 with gamma = 0, the multiplier mu on the particle nodes):
///   u = u* + D^-1 Pi^T mu,   (Pi D^-1 Pi^T) mu = R xi - Pi u*.
/// Dirichlet nodes keep their values (their columns of Pi drop out of the solve). The small
/// SPD system is factored by sparse LDL^T with a 1e-12 relative diagonal shift, so that a
/// rank-deficient Pi (two particle nodes in one fluid triangle) still solves in the least-squares
/// sense; the residual reports how well the constraint is met.
///
/// The hydrodynamic force and torque on body k are what its multiplier takes from the fluid in
/// the step (the direct-forcing force of fictitious-domain methods; Glowinski, Pan, Hesla,
/// Joseph & Periaux 2001, Sect. 5; Uhlmann 2005, Eq. 20):
///   F_k = -sum_i (Pi^T mu_k)_i,   T_k = -sum_i (x_i - X_k) x (Pi^T mu_k)_i,
/// plus rho_f V dU/dt and rho_f J domega/dt of the fluid carried inside the body, zero for the
/// constant motions allowed here. The Scene adds the reactions of the fluid nodes it held
/// inside the body in the Stokes and advection sub-steps (Scene.hpp); together they are the
/// pressure and viscous force on the body at steady state.

#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "coupler/RigidityProblem.hpp"

namespace dlm::coupler {

struct PrescribedResult {
  Eigen::VectorXd u;                  ///< 2 n_local: u^{n+1} at the local nodes
  std::vector<Eigen::Vector3d> load;  ///< per body (F_x, F_y, T) on the body, dyn/cm, dyn
  double residual = 0.0;  ///< largest |Pi u - R xi| at a particle node over the largest |R xi|
                          ///< + |u*| (0: met exactly)
};

/// Solves the problem above for the bodies of `problem` (assembled as for free bodies: its
/// d, fixed, u_fixed, u_start = u*, pi and the bodies' rigid modes r are used), xi[k] the
/// prescribed motion of body k. `local_xy`: coordinates of the local fluid nodes (2 x n_local);
/// `centres`: the bodies' centres; `image` maps a node's offset from a centre to its minimum
/// image along the periodic directions (identity when empty).
PrescribedResult solve_prescribed(
    const RigidityProblem& problem, const std::vector<Eigen::Vector3d>& xi,
    const Eigen::Matrix2Xd& local_xy, const std::vector<Eigen::Vector2d>& centres,
    const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& image = {});

}  // namespace dlm::coupler
