#pragma once
/// \file SceneOptions.hpp
/// Everything a run needs to know about the physics, as plain structs: the time window, the
/// optional fluid and particle parts, and the coupling (rigidity) solver. A scene without a
/// fluid runs the particles alone (dry granular dynamics); one without particles is pure fluid.

#include <optional>
#include <string>

#include "fluid/FluidOptions.hpp"
#include "particles/ParticleOptions.hpp"

namespace dlm::coupler {

struct TimeOptions {
  double start = 0.0;  ///< s
  double end = 5.0;    ///< s
  double dt = 0.01;    ///< s
};

/// Rigidity sub-step (Eq. 30) solver and its coupling to the viscous sub-steps (Scene.hpp).
struct RigidityOptions {
  std::string solver = "uzawa-cg";  ///< RigiditySolver name (coupler/RigiditySolver.hpp)
  double tol = 1e-10;               ///< relative residual tolerance
  int max_iter = 1000;              ///< iteration cap of iterative solvers
  /// How Eq. 30 meets the viscous sub-steps (Scene.hpp): "traction", "split" (the seed), or
  /// "auto" (resolved by resolve_coupling before a Scene is built).
  std::string coupling = "auto";
  /// Virtual mass alpha (of rho_f V) on both sides of Eq. 30 for bodies lighter than the fluid
  /// (Scene.hpp); 0: the seed's Eq. 30 as written.
  double virtual_mass = 1.0;
  /// The excess inertia of Eq. 30 (rigidity_excess_inertia_forms()): "field", the seed's
  /// (rho_s - rho_f) ((u^{n+1} - u^n) / dt + (u^{n+2/3} . grad) u^{n+2/3}) on P(t^{n+1}), or
  /// "rigid", the body's own motion: u^n replaced by its rigid velocity U^n + omega^n x r and
  /// the convective term by its centripetal acceleration -omega^2 r (momentum-conservative).
  std::string excess_inertia = "field";
};

struct SceneOptions {
  std::string name = "scene";
  TimeOptions time;
  std::optional<fluid::FluidOptions> fluid;             ///< absent: particles alone
  std::optional<particles::ParticleOptions> particles;  ///< absent: pure fluid
  RigidityOptions rigidity;
  /// Along a periodic direction with gravity the coupler adds the body force that balances the
  /// weight of the mixture, f = -g (1 + sum_k (rho_k - rho_f) A_k / (rho_f lx ly)) over the free
  /// bodies (A_k the particle-mesh area, the discrete weight), so no net external force acts:
  /// a suspension in an infinite periodic column (Scene::balancing_force). false: only
  /// fluid.body_force (the whole box then free-falls, and nothing settles relative to it).
  /// In a doubly periodic box without prescribed bodies the scene also holds the mixture's
  /// momentum at its initial value (Scene::hold_mixture_momentum): a uniform shift of fluid and
  /// bodies each step, which removes the mean drift the non-conservative sub-steps (the
  /// characteristics, Eq. 30's excess inertia) would otherwise accumulate.
  bool balance_weight = true;
};

}  // namespace dlm::coupler
