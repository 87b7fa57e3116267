#pragma once
/// \file Scene.hpp
/// A run's physics: builds only the modules a scene needs (DESIGN.md section 1) and advances
/// them one time step at a time by the Marchuk-Yanenko splitting of the seed (Section 3):
///
///   n -> n+1, with alpha + beta = 1, gamma = 0 (seed: alpha = beta = 1/2):
///   1. recover_particle_velocity  Eq. 24: U^n, omega^n = L2(W) projection of Pi u^n onto the
///                                  rigid motions of each body (exact mesh mass and inertia).
///   2. move_particles             Eqs. 25-27: X^{n+1}, theta^{n+1}, A_c^{n+1} by the particle
///                                  integrator from U^n, U^{n-1} and the collision forces.
///   3. stokes_step                Eq. 28: u^{n+1/3}, p^{n+1/3} (fluid module).
///   4. advection_step             Eq. 29: u^{n+2/3} (fluid module).
///   5. rigidity_step              Eq. 30: u^{n+1}, lambda^{n+1} on P(t^{n+1}), per cluster of
///                                  bodies sharing fluid nodes (RigiditySolver).
/// A scene without particles runs steps 3-4; one without fluid runs the particles alone
/// (particles::DryDynamics: gravity, walls, collisions).
///
/// How Eq. 30 meets the viscous sub-steps (rigidity.coupling; docs/validation.md, viscous
/// regime). Per body, a share s in [0, 1] of the known forces on its excess mass (buoyant
/// weight (rho_s - rho_f) V g, the collision force and torque of Eq. 27) enters Eqs. 28-29 as a
/// uniform traction on the body's boundary (the traction of a rigid disk in unbounded Stokes
/// flow is uniform; between walls it is not, at O(k^2) in the confinement k), spread at X^n where
/// u^n carries the body, each viscous sub-step taking the share of its viscosity; Eq. 30 then
/// applies the rest (1 - s of them, the excess inertia, the convective term, the multiplier). The
/// impulse of a step is unchanged.
///   - "split" (s = 0), the seed: Eqs. 28-29 treat the bodies as fluid. Each step Eq. 30 gives
///     a body its buoyancy impulse and the next viscous sub-steps, which do not know the body
///     is rigid, spread that momentum into the fluid: where the settling is creeping, a body's
///     speed tends to (rho_s - rho_f) |g| dt / rho_f above the drag-limited one (15x too fast
///     for a Stokes-regime disk at dt = 0.01).
///   - "traction" (s = 1): with all of the viscosity in Eq. 28 (alpha = 1, beta = 0; the
///     viscous solve of Eq. 29 does not see the pressure) a steady Stokes flow is a fixed point
///     whose drag hardly depends on dt: that of the uniform traction on a disk of fluid whose
///     non-rigid motion the rigidity step penalises by rho / dt; between walls it is 2 % slow
///     at k = 0.2 (scripts/traction_coupling_model.py; exact as dt -> 0). In an inertial
///     settling the impulse on the light fluid of P(t^n) pushes fluid ahead of the body: an
///     O(dt) error of the opposite sign (-7 % at DKT Case A's Re ~ 10, dt = 0.01).
///   - "auto" (unless it holds, below): s = 1 / (1 + (Ar / Ar_c)^2) (0 below 1e-3) by the
///     body's Archimedes number Ar = |rho_s - rho_f| rho_f |g| d^3 / eta^2 (d the equivalent
///     diameter, eta the fluid's viscosity), Ar_c = 200 where the two errors are equal (measured):
///     s -> 1 for creeping settling, -> 0 for inertial settling, a blend between whose errors
///     partly cancel.
///   - "held" (s = 1 in Eq. 30): no traction; the fluid nodes strictly inside each free body
///     at X^n, where u^n carries it, are held in Eq. 28 at a rigid velocity xi (hold_bodies; the
///     transport of Eq. 29 then carries them to X^{n+1}), and xi is solved so that the net
///     force and torque of the held nodes on the fluid are the known forces on the excess mass
///     (balance_free_holds). The Stokes problem is linear in xi: the step is solved once with
///     the body held at U^n and moved by a combination of its responses to the 3 rigid modes of
///     each free body (FluidSolver::solve_held_response), kept until a body has moved two cells.
///     At a steady creeping state the hold's force is the drag of the rigid body (the multiplier
///     of Eqs. 28-30 solved together, in direct-forcing form on a staircase of nodes): it does
///     not depend on dt and converges to the exact drag at first order in h (+1.3 % of Faxen at
///     19 cells per radius, against the traction's -2.2 %; settling square arrays at area
///     fraction 0.4: -10 % at h = 1/64 and -4.5 % at 1/128, against +108 %; docs/validation.md).
///     Cost: 3 Stokes solves per free body whenever one has moved two cells, and 3 stored
///     responses per free body (velocity, pressure and held forces).
///   - "auto" takes "held" where every free body settles creeping (0 < Ar < Ar_c), there are
///     at most kMaxAutoHeldBodies of them and beta = 0 (holds_free_bodies, ScenePlan.hpp); else
///     the per-body traction shares above. A neutral body (Ar = 0) is not held by auto: nothing
///     in the options tells a creeping shear flow from an inertial one.
/// Nothing else is lagged or stored; the traction's cost is one spread per body and step.
///
/// Bodies of prescribed motion have no known force to spread. Before step 3 the fluid nodes
/// inside them at X^{n+1} are held at the body's rigid velocity of t^{n+1} as Dirichlet nodes
/// of Eqs. 28-29 (hold_prescribed_bodies, FluidSolver::set_held_velocity: direct forcing on
/// the grid), so the viscous sub-steps do not carry fluid through the body, and the reader
/// puts all of the viscosity into Eq. 28 (alpha = 1: the viscous solve of Eq. 29 does not see
/// the pressure). Eq. 30 then meets the constraint on the particle mesh as before, and the
/// body's load adds the held nodes' reactions to its multiplier's. Without the hold the driven
/// disk's torque was -66 % off at nu dt / h^2 = 41; with it the load is dt-independent and
/// first order in h (the nodes strictly inside: a staircase; docs/validation.md).
///
/// Bodies lighter than the fluid (rigidity.virtual_mass = alpha, default 1): Eq. 30 carries
/// the excess inertia (rho_s - rho_f)(u^{n+1} - u^n) / dt, negative for rho_s < rho_f, whose
/// update is then an explicit extrapolation (the added-mass instability of partitioned
/// schemes: at rho_s / rho_f = 0.1 uzawa-cg meets an indefinite velocity matrix and the direct
/// solve trips the energy guard in five steps). After Schwarz, Kempe & Froehlich (2015, JCP
/// 281, "A temporal discretization scheme to compute the motion of light particles in viscous
/// flows by an immersed boundary method") a virtual mass alpha rho_f is added to the body on
/// both sides, alpha rho_f (U^{n+1} - U^n) / dt = alpha rho_f (U^n - U^{n-1}) / dt (an O(dt)
/// consistent term), so the excess inertia is rho_s - rho_f + alpha rho_f >= rho_s > 0 for
/// alpha >= 1. Measured (docs/validation.md, light bodies): 0.5 and 0.2 rise at the Faxen speed
/// (-2.4 and -2.1 %) after a damped transient; 0.1 runs in the inertial stability scene but in
/// creeping flow oscillates about the right speed without decaying.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "coupler/EnergyGuard.hpp"
#include "coupler/RigiditySolver.hpp"
#include "coupler/SceneOptions.hpp"
#include "coupler/ScenePlan.hpp"
#include "fluid/FluidState.hpp"

namespace dlm::fluid {
class FluidSolver;
}
namespace dlm::particles {
class ParticleSystem;
class DryDynamics;
class CollisionModel;
class CollisionForces;
class NonsmoothContact;
class ParticleIntegrator;
}  // namespace dlm::particles

namespace dlm::coupler {

/// Everything a step reads from the past: restoring it into a Scene built from the same
/// options continues bit for bit (checkpoint/restart).
struct SceneState {
  long step = 0;
  double time = 0.0;
  fluid::FluidState fluid;        ///< empty without a fluid
  Eigen::Matrix2Xd x, u, u_prev;  ///< X^n, U^n, U^{n-1} (2 x N; empty without bodies)
  Eigen::VectorXd theta, omega, omega_prev;
  bool first_step = true;  ///< U^{-1} not yet set (coupled runs)
  double dry_time = 0.0;   ///< particles::DryDynamics::State (dry runs)
  long dry_step = 0;
  double dry_initial_energy = 0.0;
  double energy_reference = 0.0;  ///< coupled runs: reference of the energy guard, erg/cm
  /// Non-smooth contact: the warm-start impulses (NonsmoothContact::warm_start); else empty.
  std::vector<double> contact_impulses;
  /// The last step's hydrodynamic loads (Scene::hydrodynamic_loads), 3 x N: output only, kept
  /// so that a restarted run writes the same first rows; empty without bodies.
  Eigen::Matrix3Xd hydrodynamic_loads;
};

/// Wall time per sub-step: total seconds and number of calls.
struct SubstepTime {
  double seconds = 0.0;
  long calls = 0;
};

class Scene {
 public:
  /// Builds the modules `options` needs. Throws std::invalid_argument for inconsistent options.
  explicit Scene(const SceneOptions& options);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// One time step t^n -> t^{n+1}. Throws fluid::FluidFailure, particles::ParticleFailure or
  /// CouplingFailure on numerical failure.
  void step();

  double time() const { return time_; }
  long step_index() const { return step_; }
  double dt() const { return options_.time.dt; }
  const SceneOptions& options() const { return options_; }

  /// What this scene built, one line per module (e.g. "rigidity: direct"), then the fields it
  /// stores and "not built: ..." lines for what it leaves out (plan_scene(options)).
  const std::vector<std::string>& modules() const { return modules_; }
  /// Wall time per sub-step so far, by sub-step name.
  const std::map<std::string, SubstepTime>& timers() const { return timers_; }
  /// Largest relative rigidity residual (RigidityResult::residual) over all steps, and the
  /// last step's; total rigidity iterations.
  double max_rigidity_residual() const { return max_rigidity_residual_; }
  double last_rigidity_residual() const { return last_rigidity_residual_; }
  long rigidity_iterations() const { return rigidity_iterations_; }
  /// Held coupling: Stokes solves for the held responses so far and their Uzawa iterations
  /// (0 for the other couplings).
  long held_response_solves() const;
  long held_response_iterations() const;
  /// Rigidity iterations of the last step (summed over clusters).
  long last_rigidity_iterations() const { return last_rigidity_iterations_; }
  /// Hydrodynamic force and torque on each body over the last step, a column (F_x, F_y, T) per
  /// body (dyn/cm, dyn per cm of depth), the fluid's whole load including buoyancy: for a free
  /// body from its momentum balance, M (U^{n+1} - U^n)/dt - M g - M A_c (and I (omega^{n+1} -
  /// omega^n)/dt - I alpha_c), which is what the multiplier of Eq. 30 gave it; for a prescribed
  /// body what its constraint took from the fluid: its multiplier's (PrescribedMotion.hpp) and
  /// its held nodes' reactions in Eqs. 28-29 (FluidSolver::held_force_x). Zero before the
  /// first step and in a scene without fluid.
  const Eigen::Matrix3Xd& hydrodynamic_loads() const { return hydro_load_; }
  /// The body force (cm/s^2) added to fluid.body_force to balance the mixture's weight along
  /// the periodic directions (SceneOptions::balance_weight); (0, 0) if none.
  const Eigen::Vector2d& balancing_force() const { return balancing_force_; }

  bool has_fluid() const { return fluid_ != nullptr; }
  bool has_particles() const { return particles_ != nullptr; }
  fluid::FluidSolver& fluid() { return *fluid_; }
  const fluid::FluidSolver& fluid() const { return *fluid_; }
  particles::ParticleSystem& particles() { return *particles_; }
  const particles::ParticleSystem& particles() const { return *particles_; }

  SceneState state() const;
  /// Restores a state taken from a Scene of the same options. Throws std::invalid_argument if
  /// the sizes do not match.
  void set_state(const SceneState& state);

  /// Mechanical energy (fluid + bodies kinetic, bodies' buoyant potential), erg/cm; 0 for runs
  /// without both fluid and particles.
  double energy() const { return fluid_ && particles_ ? mechanical_energy() : 0.0; }

  /// Particle-mesh nodes of body k in world coordinates at the current position (cm).
  Eigen::Matrix2Xd body_nodes(int k) const;

 private:
  void recover_particle_velocity();  // Eq. 24
  void move_particles();             // Eqs. 25-27
  void stokes_step();                // Eq. 28
  void advection_step();             // Eq. 29
  void rigidity_step();              // Eq. 30
  /// Traction coupling: per body its share of the known forces on its excess mass as a uniform
  /// boundary traction at the particle-mesh nodes `nodes` (world frame, component-blocked,
  /// dyn/cm).
  Eigen::VectorXd excess_traction(int k, const Eigen::Matrix2Xd& nodes) const;
  /// The net force and torque of those forces about `centre` (the traction's N, times the
  /// share); r: rigid_modes(nodes, centre), which the callers use too.
  Eigen::Vector3d excess_load(int k, const Eigen::Matrix2Xd& nodes, const Eigen::Vector2d& centre,
                              const Eigen::MatrixXd& r) const;
  /// Traction coupling: the tractions at X^n (nodes_n) as the fluid's nodal load.
  void spread_traction(const std::vector<Eigen::Matrix2Xd>& nodes_n);
  void impose_initial_rigid_motion();
  /// Bodies of prescribed motion: the fluid nodes inside them at X^{n+1} held at the body's
  /// rigid velocity of t^{n+1} through the viscous sub-steps (FluidSolver::set_held_velocity);
  /// with the held coupling also the free bodies', at U^n + omega^n x r.
  void hold_bodies();
  /// Held coupling, after the Stokes sub-step: each free body's held velocity moved by a
  /// combination of the fluid's held responses so that the net force and torque of its held
  /// nodes are the known forces on its excess mass (Scene.cpp).
  void balance_free_holds();
  /// Momentum of the mixture, rho_f sum_i m_i u_i + sum_k (rho_k - rho_f) A_k U_k (g cm/s per cm).
  Eigen::Vector2d mixture_momentum() const;
  /// Adds a uniform velocity to fluid and bodies (a change of frame) so that the mixture's
  /// momentum is the initial one (SceneOptions::balance_weight, doubly periodic).
  void hold_mixture_momentum();
  /// The collision model of the run if it acts by impulses (coupled or dry), else null.
  const particles::NonsmoothContact* impulse_model() const;
  /// Fluid + body kinetic energy and the bodies' buoyant potential, erg per cm of depth.
  double mechanical_energy() const;
  void update_solid_fraction();
  /// Calls fn(node id, position relative to the centre) for each interior fluid node inside
  /// body k (signed distance < 0).
  template <class F>
  void for_each_node_inside(int k, F&& fn) const;
  /// The same for the body at centre x and angle theta.
  template <class F>
  void for_each_node_inside(int k, const Eigen::Vector2d& x, double theta, F&& fn) const;

  SceneOptions options_;
  double time_ = 0.0;
  long step_ = 0;
  std::vector<std::string> modules_;
  std::map<std::string, SubstepTime> timers_;

  std::unique_ptr<fluid::FluidSolver> fluid_;
  std::unique_ptr<particles::ParticleSystem> particles_;
  std::unique_ptr<particles::DryDynamics> dry_;
  std::unique_ptr<particles::CollisionModel> collision_model_;
  std::unique_ptr<particles::CollisionForces> collision_forces_;
  std::unique_ptr<particles::ParticleIntegrator> integrator_;
  std::unique_ptr<RigiditySolver> rigidity_;

  // Coupled-run state between sub-steps.
  Eigen::Matrix2Xd u_prev_;     ///< U^{n-1}
  Eigen::VectorXd omega_prev_;  ///< omega^{n-1}
  Eigen::Matrix2Xd u_prev2_;    ///< in the rigidity step: U^{n-1} (u_prev_ then holds U^n)
  Eigen::VectorXd omega_prev2_;
  bool first_step_ = true;
  Eigen::Matrix3Xd hydro_load_;                                ///< hydrodynamic_loads()
  Eigen::Vector2d balancing_force_ = Eigen::Vector2d::Zero();  ///< balancing_force()
  /// Doubly periodic with a balanced weight: the mixture's momentum is held at its initial
  /// value (hold_mixture_momentum) against the non-conservative sub-steps.
  bool hold_momentum_ = false;
  Eigen::Vector2d initial_momentum_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2Xd collision_acc_;  ///< A_c^{n+1} (Eq. 27)
  Eigen::VectorXd collision_ang_acc_;
  Eigen::VectorXd ux_old_, uy_old_;  ///< u^n, kept for Eq. 30
  /// The nodes held by hold_prescribed_bodies this step: body, node, offset from the centre.
  struct HeldNode {
    int body;
    int node;
    Eigen::Vector2d rel;
  };
  std::vector<HeldNode> held_;
  /// Held coupling: the fluid's responses to each free body's rigid modes and their Jacobian,
  /// for the held set they were computed on (Scene.cpp); null for the other couplings.
  struct FreeHold;
  std::unique_ptr<FreeHold> free_hold_;
  std::vector<double> traction_share_;  ///< per body (traction_shares); all 0: none spread
  bool traction_ = false;               ///< some share > 0
  /// Traction coupling: each body's boundary mass matrix (rotation-invariant, built once).
  std::vector<Eigen::SparseMatrix<double>> boundary_mass_;
  double max_rigidity_residual_ = 0.0;
  EnergyGuard energy_guard_;  ///< fluid and particles: the explicit-instability stop
  double last_rigidity_residual_ = 0.0;
  long rigidity_iterations_ = 0;
  long last_rigidity_iterations_ = 0;
};

}  // namespace dlm::coupler
