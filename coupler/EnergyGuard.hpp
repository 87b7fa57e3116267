#pragma once
/// \file EnergyGuard.hpp
/// The energy guard of a run with fluid and particles: the mechanical energy (fluid and body
/// kinetic energy, the bodies' buoyant potential) must not exceed (1 + growth) times a
/// reference, else the step is reported as a numerical failure (an explicit instability: a
/// contact too stiff for the collision sub-steps, an unstable coupling). growth is
/// particles.integrator.max_energy_growth (< 0: off).

#include "coupler/SceneOptions.hpp"

namespace dlm::fluid {
class FluidSolver;
}
namespace dlm::particles {
class ParticleSystem;
}

namespace dlm::coupler {

/// Fluid + body kinetic energy and the bodies' buoyant potential, erg per cm of depth:
/// rho_f/2 int_Omega |u|^2 (lumped mass; the fluid fills the bodies) + the bodies' excess
/// (1 - rho_f/rho_s)(M|U|^2 + I omega^2)/2 + (rho_s - rho_f) V g.(c - X) >= 0 with c the box
/// corner of least potential.
double mechanical_energy(const SceneOptions& options, const fluid::FluidSolver& fluid,
                         const particles::ParticleSystem& particles);

class EnergyGuard {
 public:
  EnergyGuard() = default;
  /// Reference: `initial_energy` plus the kinetic energy of the box moving at the fastest wall
  /// speed (what wall-driven flow can reach) at the largest density (fluid or `max_body_density`),
  /// plus a floor of 1e-12 of the hydrostatic scale rho_f |g| ly |Omega| (so that round-off of a
  /// scene at rest does not trip it). `options` needs a fluid and particles.
  EnergyGuard(const SceneOptions& options, double initial_energy, double max_body_density);

  /// Throws CouplingFailure naming the time, step and the likely causes when `energy` exceeds
  /// (1 + growth) x reference.
  void check(double energy, double time, long step) const;

  double reference() const { return reference_; }
  /// A restored run keeps the reference of the run it continues.
  void set_reference(double reference) { reference_ = reference; }

 private:
  double reference_ = 0.0;  ///< erg/cm
  double growth_ = -1.0;    ///< < 0: off
};

}  // namespace dlm::coupler
