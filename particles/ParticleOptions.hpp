#pragma once
/// \file ParticleOptions.hpp
/// Plain options of the particle module, with defaults and units (CGS: cm, g, s).
/// io/ fills these from the scene's `domain`, `gravity` and `particles` sections; nothing here
/// knows JSON.

#include <array>
#include <string>
#include <vector>

namespace dlm::particles {

/// One body as the scene describes it at t = start.
struct ParticleSpec {
  std::string shape = "disk";  ///< "disk" | "ellipse"
  double x = 1.0;              ///< centre, cm
  double y = 1.0;              ///< centre, cm
  double theta = 0.0;          ///< angle of the body frame, rad (ellipse: major axis)
  double radius = 0.1;         ///< disk radius, cm
  double semi_major = 0.0;     ///< ellipse semi-axis along the body x axis, cm
  double semi_minor = 0.0;     ///< ellipse semi-axis along the body y axis, cm
  double density = 1.01;       ///< rho_s, g/cm^3
  double u = 0.0;              ///< initial velocity, cm/s
  double v = 0.0;              ///< initial velocity, cm/s
  double omega = 0.0;          ///< initial angular velocity, rad/s (counter-clockwise)
};

/// Collision model parameters. Which keys a model reads is stated per key.
struct CollisionOptions {
  std::string model = "glowinski";    ///< CollisionModel name (particles/CollisionModel.hpp)
  double range = 1.5 / 96.0;          ///< glowinski: safety range rho, cm (about 1.5 h)
  double stiffness_particles = 1e-4;  ///< glowinski: epsilon_P (smaller = stiffer), dimensionless
  double stiffness_walls = 0.5e-4;    ///< glowinski: epsilon_W (smaller = stiffer), dimensionless
  double force_scale = 0.0;           ///< glowinski: c_ij, dyn; 0 = the pair's mean weight
                                      ///< (M_i + M_j)/2 |g| (walls: M_i |g|)
  double spring_stiffness = 1e5;      ///< spring-dashpot: normal stiffness k_n, g/s^2 (per cm)
  double restitution = 0.9;           ///< spring-dashpot: coefficient of restitution e in (0,1]
};

/// Particle integrator parameters (Eqs. 25-27).
struct IntegratorOptions {
  std::string model = "substep";        ///< ParticleIntegrator name: "substep" | "cvode"
  int substeps = 10;                    ///< substep: K collision sub-steps per time step (Eq. 25)
  double rtol = 1e-8;                   ///< cvode: relative tolerance
  double atol = 1e-10;                  ///< cvode: absolute tolerance (cm, cm/s)
  int max_steps = 100000;               ///< cvode: internal steps allowed per time step
  std::string linear_solver = "dense";  ///< cvode: Newton linear solver, "dense" (exact
                                        ///< difference-quotient Jacobian, O(N^2) memory) |
                                        ///< "gmres" (matrix-free SPGMR, O(N) memory, large N)
  bool seed_verbatim = false;      ///< substep: true = Eqs. 25-26 letter for letter (the collision
                                   ///< velocity of sub-steps 1..k-1 is dropped: a constant force
                                   ///< moves a body by F dt^2/(2MK), i.e. F is divided by K);
                                   ///< false = that velocity drifts in sub-step k (exact for a
                                   ///< constant force, converges as K grows). Identical for K = 1.
  double max_penetration = 0.5;    ///< failure bound: a contact gap below -max_penetration x the
                                   ///< smaller bounding radius throws ParticleFailure, fraction
  double max_energy_growth = 0.5;  ///< dry runs: kinetic + gravity potential energy above
                                   ///< (1 + this) x its initial value throws ParticleFailure
                                   ///< (explicit instability), fraction; < 0 disables. The
                                   ///< coupler applies the same bound to runs with a fluid
                                   ///< (coupler::Scene::check_energy)
};

struct ParticleOptions {
  double lx = 2.0;                             ///< box width, cm (walls at x = 0 and x = lx)
  double ly = 8.0;                             ///< box height, cm (walls at y = 0 and y = ly)
  std::array<double, 2> gravity{0.0, -981.0};  ///< g, cm/s^2
  double mesh_h = 1.0 / 64.0;                  ///< particle (Lagrange multiplier) mesh size h_p, cm
  CollisionOptions collision;
  IntegratorOptions integrator;
  std::vector<ParticleSpec> bodies;  ///< the particles, in id order
};

}  // namespace dlm::particles
