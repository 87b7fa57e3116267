#pragma once
/// \file SubstepIntegrator.hpp
/// The seed's explicit position update with K collision sub-steps (Sect. 3 step 2), h = dt/K,
/// s_k = k h, X^{n+1,0} = X^n, Vbar = (U^n + U^{n-1})/2:
///
///   X^{*n+1,k} = X^{n+1,k-1} + Vbar h + a_ext (s_k^2 - s_{k-1}^2)/2 + V_c^{k-1} h     (Eq. 25)
///   X^{n+1,k}  = X^{*n+1,k} + M^{-1} (F(X^{n+1,k-1}) + F(X^{*n+1,k}))/2 h^2/2          (Eq. 26)
///   V_c^k      = V_c^{k-1} + M^{-1} (F(X^{n+1,k-1}) + F(X^{*n+1,k}))/2 h
///   X^{n+1} = X^{n+1,K},  A_c^{n+1} by Eq. 27, dV_c = V_c^K.
///
/// With a_ext = 0 and V_c = 0 the first two lines are Eqs. 25-26 verbatim. Two additions,
/// both documented in ParticleOptions:
///  - a_ext (dry runs only, 0 when coupled) enters as its exact drift, so free fall is exact;
///  - V_c, the collision velocity gained in sub-steps 1..k-1 of the same step, drifts in
///    sub-step k. Without it (IntegratorOptions::seed_verbatim = true) a constant force moves a
///    body by F dt^2/(2 M K) instead of F dt^2/(2 M), i.e. Eqs. 25-26 divide F by K and do not
///    converge as K grows; with it a constant force is exact and the scheme is velocity Verlet
///    on the sub-steps, converging (order 2 in h) to the ODE CvodeIntegrator solves. For K = 1
///    both are identical. V_c is reset every step (the fluid carries the velocity).
/// Angles: the same scheme on theta with T_c / I_p and omega in place of F_c / M and U.
/// Velocity-dependent forces (spring-dashpot damping) are evaluated with the sub-step start
/// velocity V^{k-1} = Vbar + a_ext s_{k-1} + V_c^{k-1} at X^{n+1,k-1} and the predicted
/// V^{k-1} + (F^{k-1}/M + a_ext) h at X^{*n+1,k}.
/// Cost: 2K force evaluations per step. Stability: explicit; about h omega_c < 2 for a contact
/// of frequency omega_c (failures are detected by ParticleIntegrator::step).

#include "particles/ParticleIntegrator.hpp"

namespace dlm::particles {

class SubstepIntegrator final : public ParticleIntegrator {
 public:
  /// `parameters`: those of substep_integrator_entry() (all set).
  SubstepIntegrator(const core::Parameters& parameters, const IntegratorOptions& options);
  std::string name() const final { return "substep"; }

 private:
  void advance(const ParticleSystem& system, CollisionForces& forces, const StepInput& in,
               StepResult& out) final;

  int substeps_;
  bool seed_verbatim_;
  // Scratch, reused between steps.
  Eigen::Matrix2Xd f0_, f1_, x_star_, vc_, v_, v_star_, acc_;
  Eigen::VectorXd t0_, t1_, th_star_, wc_, w_, w_star_, alpha_;
};

/// Registry entry "substep" with its parameters.
IntegratorRegistry::Entry substep_integrator_entry();

}  // namespace dlm::particles
