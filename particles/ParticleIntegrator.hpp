#pragma once
/// \file ParticleIntegrator.hpp
/// Step 2 of the seed's scheme (Sect. 3, Eqs. 25-27): the explicit position (and angle) update
/// under collision forces, X^n -> X^{n+1}, with the collision acceleration A_c^{n+1} that the
/// coupler adds as a body force to the momentum equations. Implementations: "substep" (the
/// seed's K sub-steps) and "cvode" (SUNDIALS CVODE, for stiff contacts); they take the same
/// input and return the same quantities, so the caller cannot tell them apart.
///
/// The ODE both integrate over [t^n, t^n + dt] (s = time since t^n):
///   dX/ds = V,  M dV/ds = F_c(X, theta, V, omega) + M a_ext,   V(0) = Vbar = (U^n + U^{n-1})/2
///   dtheta/ds = W,  I_p dW/ds = T_c(X, theta, V, omega),       W(0) = (omega^n + omega^{n-1})/2
/// with F_c, T_c the collision force and torque (CollisionForces). Outputs:
///   X^{n+1} = X(dt), theta^{n+1} = theta(dt),
///   A_c^{n+1} = 2/dt^2 (X^{n+1} - X^n - Vbar dt - a_ext dt^2/2)            (Eq. 27)
///   alpha_c^{n+1} = 2/dt^2 (theta^{n+1} - theta^n - Wbar dt)              (Eq. 27 for theta)
///   dV_c = V(dt) - Vbar - a_ext dt, dW_c = W(dt) - Wbar  (collision velocity change)
///
/// Coupled mode (the seed): the coupler passes U^n, U^{n-1} from Eq. 24 and a_ext = 0 (gravity
/// enters through the fluid); it uses X^{n+1}, theta^{n+1}, A_c^{n+1}, alpha_c^{n+1}.
/// Dry mode (DryDynamics): U^{n-1} = U^n, a_ext = g, and U^{n+1} = U^n + g dt + dV_c.
///
/// Non-smooth contact (collision model "nonsmooth", NonsmoothContact.hpp) replaces the force
/// integration of every integrator by one impulse solve on the step's mean velocity; then
/// A_c^{n+1} = dV_c / dt (the velocity change of the step as a constant acceleration).
///
/// Failures: step() throws ParticleFailure for a non-finite result, a centre outside the box (in
/// a direction that is not periodic), or a contact deeper than IntegratorOptions::max_penetration
/// x the smaller bounding radius.

#include "core/Registry.hpp"
#include "particles/CollisionForces.hpp"
#include "particles/ParticleOptions.hpp"
#include "particles/ParticleSystem.hpp"

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dlm::particles {

/// One step's input (all arrays 2 x N or N, body id order; references must outlive step()).
struct StepInput {
  double time = 0.0;                                ///< t^n, s (for messages)
  long step = 0;                                    ///< n (for messages)
  double dt = 0.0;                                  ///< s, > 0
  const Eigen::Matrix2Xd& x;                        ///< X^n, cm
  const Eigen::VectorXd& theta;                     ///< theta^n, rad
  const Eigen::Matrix2Xd& u;                        ///< U^n, cm/s
  const Eigen::Matrix2Xd& u_prev;                   ///< U^{n-1}, cm/s (= U^n at the first step)
  const Eigen::VectorXd& omega;                     ///< omega^n, rad/s
  const Eigen::VectorXd& omega_prev;                ///< omega^{n-1}, rad/s
  Eigen::Vector2d external_acceleration{0.0, 0.0};  ///< a_ext, cm/s^2 (0 coupled, g dry)
};

struct StepResult {
  Eigen::Matrix2Xd x;                                 ///< X^{n+1}, cm
  Eigen::VectorXd theta;                              ///< theta^{n+1}, rad
  Eigen::Matrix2Xd collision_acceleration;            ///< A_c^{n+1}, cm/s^2 (Eq. 27)
  Eigen::VectorXd collision_angular_acceleration;     ///< alpha_c^{n+1}, rad/s^2
  Eigen::Matrix2Xd collision_velocity_change;         ///< dV_c, cm/s
  Eigen::VectorXd collision_angular_velocity_change;  ///< dW_c, rad/s
  ContactDiagnostics contacts;                        ///< deepest contact at X^{n+1}
  long n_force_evaluations = 0;                       ///< F_c evaluations this step
  int contact_sweeps = 0;          ///< nonsmooth contact: Gauss-Seidel sweeps this step
  bool contacts_converged = true;  ///< nonsmooth contact: the sweeps reached the tolerance
};

class NonsmoothContact;

/// Deepest contact at (x, theta) among the touching or overlapping ones (gap <= 0), and their
/// number.
ContactDiagnostics contact_diagnostics(const ParticleSystem& system, const Eigen::Matrix2Xd& x,
                                       const Eigen::VectorXd& theta);

class ParticleIntegrator {
 public:
  virtual ~ParticleIntegrator() = default;
  virtual std::string name() const = 0;

  /// Advances one step (see file comment). Checks the input sizes and dt, calls the model's
  /// advance(), evaluates the contacts at X^{n+1} and checks the result; throws
  /// ParticleFailure on a numerical failure, std::invalid_argument on bad input.
  StepResult step(const ParticleSystem& system, CollisionForces& forces, const StepInput& in);

 protected:
  explicit ParticleIntegrator(const IntegratorOptions& options) : options_(options) {}
  /// Fills x, theta, the A_c / dV_c arrays and n_force_evaluations of out.
  virtual void advance(const ParticleSystem& system, CollisionForces& forces, const StepInput& in,
                       StepResult& out) = 0;
  /// The step of a model acting by impulses (NonsmoothContact.hpp), for every integrator.
  static void advance_by_impulses(const ParticleSystem& system, const NonsmoothContact& model,
                                  const StepInput& in, StepResult& out);

  IntegratorOptions options_;
};

/// What the memory estimate needs of an integrator without building it.
struct IntegratorInfo {
  /// Bytes of its own work arrays for n bodies beyond the shared step scratch (null: none).
  std::function<double(const core::Parameters&, double n_bodies)> extra_bytes;
};

/// Integrators are built from their parameters and the shared failure bounds.
using IntegratorRegistry =
    core::Registry<ParticleIntegrator, IntegratorInfo, const IntegratorOptions&>;

/// Every integrator, in registry order.
const IntegratorRegistry& integrator_registry();

/// The integrator options.model names; throws std::invalid_argument for an unknown name
/// (listing the valid ones) or a bad parameter.
std::unique_ptr<ParticleIntegrator> make_particle_integrator(const IntegratorOptions& options);

}  // namespace dlm::particles
