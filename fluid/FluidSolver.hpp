#pragma once
/// \file FluidSolver.hpp
/// The fluid part of one Marchuk-Yanenko time step n -> n+1 (seed Section 3, DESIGN.md
/// section 2), for fixed dt, on the P1-iso-P2/P1 structured mesh:
///
///  stokes_step    (Eq. 28, share alpha of the viscosity): find u^{n+1/3}, p^{n+1/3} with
///                   (rho/dt) M (u^{n+1/3} - u^n) - rho M g + alpha eta K u^{n+1/3} - B^T p = F,
///                   B u^{n+1/3} = 0, u = u_Gamma on the walls, int p = 0,
///                 F the explicit extra stress of the rheology (0 for newtonian), an optional
///                 body force and share alpha of an optional nodal load. Solver: Uzawa-CG on the
///                 pressure with the Cahouet & Chabard (1988) preconditioner, warm-started from
///                 p^n; velocity block by multigrid-CG on the nested meshes (large meshes) or
///                 sparse Cholesky factored once (options.velocity_solver; StokesSolver,
///                 VelocityBlockSolver).
///  advection_step (Eq. 29, share beta): backward characteristics (CharacteristicsAdvection)
///                 u~ = u^{n+1/3} o X, then the implicit viscous solve
///                   (rho/dt) M (u^{n+2/3} - u~) + beta eta K u^{n+2/3} = share beta of the
///                   nodal load (0 without one), u = u_Gamma,
///                 by the same velocity-block solver (shared with Eq. 28 when alpha = beta),
///                 multigrid-CG started from u~.
///  (the rigidity step, Eq. 30, is the coupler's: it overwrites velocity_x()/velocity_y() at the
///  nodes under the particles, giving u^{n+1}.)
///
/// The viscous term 2 eta D[u]:D[v] is taken as eta grad u : grad v (see FluidOperators.hpp).
/// The scheme is first order in dt; its steady states carry an O(dt) splitting error (the beta
/// viscous part does not see the pressure), measured in tests/fluid.
///
/// options.time_scheme = "bdf2" replaces the two sub-steps by one second-order step (BDF2 along
/// characteristics: Boukir, Maday, Metivet & Razafindrakoto 1997; Xiu & Karniadakis 2001):
///   stokes_step   (rho/(2 dt)) M (3 u^{n+1} - 4 u^n o X1 + u^{n-1} o X2) + eta K u^{n+1}
///                   - B^T p^{n+1} = rho M g + F,  B u^{n+1} = 0,
///                 X1 the foot at t_n of the trajectory through the node at t_{n+1} in the
///                 extrapolated field u^{n+1/2} = (3 u^n - u^{n-1}) / 2, X2 the foot at t_{n-1}
///                 in u^n (both RK2 midpoint, so O(dt^3) per step), the whole viscosity
///                 (alpha = 1, beta = 0) and the same Uzawa solver with rho/dt -> 3 rho/(2 dt).
///                 The first step is backward Euler along the characteristics of u^0 (the
///                 solver is built for rho/dt; the second step rebuilds its velocity block for
///                 3 rho/(2 dt), StokesSolver::set_mass_coefficient).
///  advection_step only the rheology's transport and the outflow check (the velocity is done).
/// Second order in dt for a Newtonian fluid without bodies (tests/fluid); explicit extra
/// stresses and the coupler's rigidity step (Eq. 30) stay first order. It keeps u^{n-1} (two
/// vectors, in the state for restarts).
/// References: Sharma & Patankar (2000) Eqs. 28-29; Glowinski (2003) Handbook Numer. Anal. IX;
/// Cahouet & Chabard (1988) Int. J. Numer. Meth. Fluids 8; Pironneau (1982) Numer. Math. 38.
///
/// Fields are nodal Eigen vectors: velocity on mesh() (n_nodes), pressure on pressure_mesh().
/// One array per field: after stokes_step it holds level n+1/3, after advection_step n+2/3.
/// Threads: if options.n_threads > 0 the constructor sets the OpenMP and Eigen thread counts
/// (process-wide).

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "fluid/AdvectionScheme.hpp"
#include "fluid/FluidOperators.hpp"
#include "fluid/FluidOptions.hpp"
#include "fluid/FluidSample.hpp"
#include "fluid/FluidState.hpp"
#include "fluid/FluidStepStatistics.hpp"
#include "fluid/Rheology.hpp"
#include "fluid/StokesSolver.hpp"
#include "fluid/StructuredMesh.hpp"
#include "fluid/VelocityBlockSolver.hpp"
#include "fluid/WallConditions.hpp"

namespace dlm::fluid {

class FluidSolver {
 public:
  /// Body force per unit mass (cm/s^2) at (x, y, t), added to gravity in Eq. 28.
  using BodyForce = std::function<std::array<double, 2>(double x, double y, double t)>;
  /// Velocity field (cm/s) at (x, y).
  using VelocityField = std::function<std::array<double, 2>(double x, double y)>;
  /// Time-dependent wall velocity (cm/s) at boundary point (x, y) and time t (s).
  using WallData = std::function<std::array<double, 2>(double x, double y, double t)>;

  /// Builds meshes, operators and factorisations for time step dt (s). The velocity starts at
  /// rest inside and at the wall data on the boundary; pressure 0. Throws std::invalid_argument
  /// for invalid options (naming the field), FluidFailure if a factorisation fails.
  FluidSolver(const FluidOptions& options, double dt);
  ~FluidSolver();
  FluidSolver(const FluidSolver&) = delete;
  FluidSolver& operator=(const FluidSolver&) = delete;

  // --- sub-steps (non-virtual entry points) ---
  /// Eq. 28: u^n -> u^{n+1/3}, p^{n+1/3}. t_next = t_{n+1} (s), the time of the wall data and
  /// body force. Throws FluidFailure on non-convergence, a non-finite value or divergence.
  void stokes_step(double t_next);
  /// Eq. 29: u^{n+1/3} -> u^{n+2/3}. Throws FluidFailure like stokes_step.
  void advection_step(double t_next);

  // --- fields ---
  /// Nodal velocity components (cm/s), mutable: the coupler overwrites values under particles.
  /// Dirichlet nodes are reset to the wall data by every sub-step.
  Eigen::VectorXd& velocity_x() { return ux_; }
  Eigen::VectorXd& velocity_y() { return uy_; }
  const Eigen::VectorXd& velocity_x() const { return ux_; }
  const Eigen::VectorXd& velocity_y() const { return uy_; }
  /// Nodal pressure on pressure_mesh() (dyn/cm^2, zero mean), p^{n+1/3} after stokes_step.
  Eigen::VectorXd& pressure() { return p_; }
  const Eigen::VectorXd& pressure() const { return p_; }
  /// Lumped mass per velocity node: int phi_i (cm^2); multiply by rho for a nodal mass (g/cm).
  const Eigen::VectorXd& lumped_mass() const { return ops_->lumped_mass(); }
  /// Sets the velocity to u0 at every interior node (wall data kept on the boundary). The field
  /// should be discretely divergence-free; the first Stokes step projects it anyway.
  void set_initial_velocity(const VelocityField& u0);
  /// Optional body force in Eq. 28 (empty function = none).
  void set_body_force(BodyForce f) { body_force_ = std::move(f); }
  /// Optional nodal load for the next step: a lumped nodal force F_i (dyn/cm), i.e. the force
  /// density F_i / m_i, entering as its consistent load M (F / m) (so that the mass part of
  /// the sub-steps answers it with dt F_i / (rho m_i), as a lumped-mass model of the fluid
  /// expects). Share alpha / (alpha + beta) of it enters the right-hand side of Eq. 28 and
  /// share beta / (alpha + beta) that of the viscous solve of Eq. 29, so that each viscous
  /// sub-step carries the share of the load that matches its share of the viscosity (a flow in
  /// which the viscous stress balances the load is then a fixed point of both). Empty vectors =
  /// none. Used by the coupler for the lagged multiplier force of the consistent rigidity
  /// coupling (coupler/Scene.hpp). Throws std::invalid_argument for a size mismatch.
  void set_nodal_load(Eigen::VectorXd fx, Eigen::VectorXd fy);
  /// Velocity nodes held at given values through the next step, like wall nodes: Dirichlet
  /// rows of Eqs. 28-29, and the values set again after the transport of Eq. 29. The coupler
  /// holds the fluid nodes inside bodies of prescribed motion at the body's rigid velocity, so
  /// that the viscous sub-steps see the body and do not carry fluid through it (issue 16: a
  /// driven disk's torque was dt-dependent where nu dt / h^2 is large). ux, uy: the values at
  /// `nodes`, in the same order; empty vectors: none. Where the set of nodes changes, the next
  /// stokes_step hands it to the velocity blocks (VelocityBlockSolver::set_held: the structured
  /// path masks its iteration, Cholesky and PETSc factor again). stokes_only (empty, or one
  /// flag per node): nodes held in the Stokes sub-step (Eq. 28) only and transported freely in
  /// Eq. 29 (with beta > 0 its viscous solve holds them too); the coupler's held coupling holds
  /// a free body's fluid so, at X^n, and the transport carries it to X^{n+1}. Throws
  /// std::invalid_argument for a wall node, a node out of range or repeated, or a size mismatch.
  void set_held_velocity(std::vector<int> nodes, Eigen::VectorXd ux, Eigen::VectorXd uy,
                         std::vector<char> stokes_only = {});
  /// The force (dyn/cm) each held node exerted on the fluid over the last step, the momentum
  /// its constraint supplied divided by dt: the residual of its rows of Eqs. 28-29, A u - B^T p
  /// - f (Stokes sub-step) plus the viscous solve's or the transport's share of Eq. 29 (none for
  /// a node held in Eq. 28 only); zero at the other nodes, empty without held nodes.
  const Eigen::VectorXd& held_force_x() const { return held_fx_; }
  const Eigen::VectorXd& held_force_y() const { return held_fy_; }
  /// The part of the last stokes_step that the held values alone give: the Stokes problem of
  /// Eq. 28 with the same operator and held set, no load, u^n = 0, zero wall data and the held
  /// nodes at (hx, hy) (in set_held_velocity's order). ux, uy, p: its solution; fx, fy: the
  /// force of each held node (held_force_x()'s meaning: per node, zero at the others).
  struct HeldResponse {
    Eigen::VectorXd ux, uy, p, fx, fy;
  };
  /// Solves for a HeldResponse, starting from r's fields if they have the mesh's sizes (the
  /// response to a nearby held set converges in a few iterations). Returns the Uzawa
  /// iterations. The Stokes problem is linear, so that the step's solution for other held
  /// values is the last one plus a combination of responses (add_held_response): the free-body
  /// hold of the rigidity coupling (coupler/Scene.hpp). Call after stokes_step, before
  /// advection_step. Throws std::invalid_argument for a size mismatch, FluidFailure like
  /// stokes_step.
  int solve_held_response(const Eigen::VectorXd& hx, const Eigen::VectorXd& hy, HeldResponse& r);
  /// Adds c times a response to u^{n+1/3}, p^{n+1/3}, the held values and the held nodes'
  /// forces. A response of an earlier held set is the response of the current one up to the
  /// nodes that entered or left it (the caller decides when that is close enough).
  void add_held_response(const HeldResponse& r, double c);
  /// Optional time-dependent wall data u_Gamma(x, y, t) (Eq. 4), replacing options.walls from
  /// the next sub-step on: each sub-step evaluates it at its t_next (empty function = the
  /// constant options.walls). Used for unsteady exact solutions (start-up Poiseuille flow).
  /// Each evaluation checks zero net flux (std::invalid_argument otherwise).
  void set_wall_data(WallData f) {
    wall_data_ = std::move(f);
    wall_time_ = std::numeric_limits<double>::quiet_NaN();
  }
  /// (u, v, p) at (x, y) by P1 interpolation (velocity on the h mesh, pressure on the 2h mesh).
  /// Throws std::out_of_range for a point outside the rectangle (see StructuredMesh::locate).
  FluidSample sample(double x, double y) const;

  /// Complete state for restarts; set_state checks sizes (std::invalid_argument).
  FluidState state() const;
  void set_state(const FluidState& state);

  // --- structure ---
  const FluidOptions& options() const { return options_; }
  double dt() const { return dt_; }
  const StructuredMesh& mesh() const { return mesh_; }
  const StructuredMesh& pressure_mesh() const { return pressure_mesh_; }
  const FluidOperators& operators() const { return *ops_; }
  const Rheology& rheology() const { return *rheology_; }
  /// Per velocity node, 1 inside a rigid body and 0 in the fluid (the coupler's indicator):
  /// the rheology's extra stress is zero where it is 1 (Rheology::set_solid_fraction).
  void set_solid_fraction(const Eigen::VectorXd& chi) { rheology_->set_solid_fraction(chi); }
  const AdvectionScheme& advection() const { return *advection_; }
  const StokesSolver& stokes_solver() const { return *stokes_; }
  /// dirichlet_mask()[node] != 0 for prescribed velocity nodes.
  const std::vector<char>& dirichlet_mask() const { return dirichlet_; }
  const FluidStepStatistics& statistics() const { return stats_; }
  /// The coefficient of (rho / dt) M u^{n+1} in the last stokes_step: 1 for the splitting and
  /// bdf2's first (backward Euler) step, 3/2 for a BDF2 step. The coupler weights the fluid's
  /// correction in Eq. 30 with it.
  double inertia_factor() const { return inertia_; }
  /// Bytes held by the solver's matrices, factors and fields.
  std::size_t memory_bytes() const;

 private:
  /// bdf2: the transported history (hx, hy) of the right-hand side (times rho/dt M), and
  /// u^{n-1} <- u^n.
  void bdf2_history(Eigen::VectorXd& hx, Eigen::VectorXd& hy);
  /// Eq. 29's velocity part: transport, then the beta share of the viscosity.
  void advect_velocity();
  void impose_walls();
  /// Sets the held nodes to their values (after impose_walls).
  void impose_held();
  /// The Dirichlet data of the velocity solves: the wall data, with the held values if any.
  const Eigen::VectorXd& boundary_x() const { return held_.empty() ? wall_x_ : bc_x_; }
  const Eigen::VectorXd& boundary_y() const { return held_.empty() ? wall_y_ : bc_y_; }
  /// Along each periodic direction, adds the transport's momentum deficit (b -> t) back to the
  /// free nodes uniformly (a global fixer; FluidSolver.cpp).
  void keep_periodic_momentum(const Eigen::VectorXd& bx, const Eigen::VectorXd& by,
                              Eigen::VectorXd& tx, Eigen::VectorXd& ty) const;
  /// Gives the velocity blocks the held set held_mask_ (it changed).
  void hold_in_velocity_blocks();
  void update_wall_data(double t);
  void check_wall_flux() const;
  void check_fields(const char* where, double t) const;
  RheologyContext context(double t) const;

  FluidOptions options_;
  double dt_;
  StructuredMesh mesh_;
  StructuredMesh pressure_mesh_;
  std::unique_ptr<FluidOperators> ops_;
  std::unique_ptr<Rheology> rheology_;
  WallConditions walls_;
  std::vector<char> dirichlet_;          // the wall nodes (dirichlet_mask())
  std::vector<char> held_mask_;          // per node: 1 at the held nodes
  std::vector<char> pressure_outflow_;   // StokesSolver's pressure_outflow
  std::vector<int> held_;                // set_held_velocity
  std::vector<char> stokes_only_;        // per held node: released in the transport (or empty)
  std::vector<char> kept_in_transport_;  // per node: held through the transport too
  Eigen::VectorXd held_x_;
  Eigen::VectorXd held_y_;
  bool held_changed_ = false;  // held_mask_ changed: tell the velocity blocks before solving
  Eigen::VectorXd bc_x_;       // wall data with the held values (boundary_x())
  Eigen::VectorXd bc_y_;
  Eigen::VectorXd held_fx_;  // held_force_x()
  Eigen::VectorXd held_fy_;
  Eigen::VectorXd wall_x_;  // Dirichlet data (0 at interior nodes)
  Eigen::VectorXd wall_y_;
  std::unique_ptr<StokesSolver> stokes_;
  std::unique_ptr<VelocityBlockSolver> beta_block_;  // only if beta != alpha and beta > 0
  bool bdf2_ = false;                                // options.time_scheme == "bdf2"
  double inertia_ = 1.0;                             // inertia_factor()
  Eigen::VectorXd prev_x_;                           // bdf2: u^{n-1} (empty before the first step)
  Eigen::VectorXd prev_y_;
  double transport_seconds_ = 0.0;  // bdf2: the transport inside stokes_step (statistics)
  std::unique_ptr<AdvectionScheme> advection_;
  BodyForce body_force_;
  WallData wall_data_;
  double wall_time_ = std::numeric_limits<double>::quiet_NaN();  // t of wall_x_, wall_y_
  Eigen::VectorXd load_x_;  // nodal load (set_nodal_load); empty = none
  Eigen::VectorXd load_y_;
  Eigen::VectorXd ux_;
  Eigen::VectorXd uy_;
  Eigen::VectorXd p_;
  FluidStepStatistics stats_;
  std::vector<int> outflow_all_;  // velocity nodes of the outflow sides (not Dirichlet)
};

}  // namespace dlm::fluid
