#pragma once
/// \file CvodeIntegrator.hpp
/// The particle ODE of ParticleIntegrator.hpp solved by SUNDIALS 6.4 CVODE over one step:
/// state y = [X (2N), theta (N), V (2N), W (N)], y' = [V, W, F_c/M + a_ext, T_c/I_p], y(0) =
/// [X^n, theta^n, Vbar, Wbar]. Stiffness: a contact of stiffness k on a mass M has frequency
/// sqrt(k/M); with Glowinski's eps_P -> 0 or a hard spring it is far above 1/dt, the case for
/// which explicit sub-stepping fails and this integrator exists.
/// Method: variable-order variable-step BDF (CV_BDF), Newton iteration with a dense direct
/// linear solver and CVODE's difference-quotient Jacobian ("dense", O((6N)^2) memory, for up to
/// a few hundred bodies) or matrix-free GMRES ("gmres", SPGMR without preconditioner, O(N)
/// memory), or "auto" (the default): dense up to kCvodeDenseMaxBodies bodies, gmres above (the
/// dense Jacobian of 1,000 bodies would take 288 MB and an O(N^3) factorisation per Newton
/// setup); scalar tolerances rtol, atol (its parameters); at most max_steps internal steps
/// per time step; CVodeSetStopTime(dt) so that no step passes the end of the time step.
/// Returns X^{n+1}, theta^{n+1}, A_c^{n+1} (Eq. 27), dV_c exactly as SubstepIntegrator does.
///
/// C boundary: the SUNContext and the CVODE memory, vectors, matrix and linear solver are held
/// by RAII handles (CvodeIntegrator.cpp); user_data = this; the right-hand side catches every
/// C++ exception, stores it and returns -1 (unrecoverable); advance() rethrows it after CVode
/// returns. Every SUNDIALS return code is checked (std::runtime_error naming the call).

#include "particles/ParticleIntegrator.hpp"

#include <exception>
#include <memory>
#include <string>

namespace dlm::particles {

/// "auto": the dense linear solver up to this many bodies, gmres above.
inline constexpr int kCvodeDenseMaxBodies = 64;

/// The linear solver CVODE uses for `n_bodies` with the integrator parameters `parameters`
/// ("dense" or "gmres"; linear_solver absent: "auto").
std::string cvode_linear_solver(const core::Parameters& parameters, long n_bodies);

class CvodeIntegrator final : public ParticleIntegrator {
 public:
  /// `parameters`: those of cvode_integrator_entry() (all set).
  CvodeIntegrator(const core::Parameters& parameters, const IntegratorOptions& options);
  ~CvodeIntegrator() override;
  std::string name() const final { return "cvode"; }
  /// Internal CVODE steps of the last time step.
  long last_internal_steps() const { return last_steps_; }

  /// The CVODE right-hand side (y, ydot are N_Vector): for the C trampoline only.
  static int rhs_callback(double t, void* y, void* ydot, void* user_data);

 private:
  struct Solver;  // SUNDIALS objects (RAII), sized for one N
  void advance(const ParticleSystem& system, CollisionForces& forces, const StepInput& in,
               StepResult& out) final;
  /// y' = f(y) (callback body; may throw).
  void rhs(const double* y, double* ydot);

  double rtol_, atol_;
  long max_steps_;
  std::string linear_solver_;  ///< "dense", "gmres" or "auto"
  std::unique_ptr<Solver> solver_;
  // Valid during advance() only.
  const ParticleSystem* system_ = nullptr;  // non-owning
  CollisionForces* forces_ = nullptr;       // non-owning
  Eigen::Vector2d a_ext_{0.0, 0.0};
  Eigen::Matrix2Xd x_, v_, f_;
  Eigen::VectorXd th_, w_, tq_;
  long n_evals_ = 0;
  long last_steps_ = 0;
  std::exception_ptr error_;
};

/// Registry entry "cvode" with its parameters.
IntegratorRegistry::Entry cvode_integrator_entry();

}  // namespace dlm::particles
