#pragma once
/// \file RigidityAssembly.hpp
/// Builds the rigidity problem of seed Eq. 30 (gamma = 0, lumped fluid mass) for a cluster of
/// bodies from plain fluid and particle data, and writes the result back. Right-hand side, per
/// velocity component (RigidityProblem.hpp for the matrices):
///
///   b = D u^{n+2/3} + Pi^T ( W [ (rho_s - rho_f)/dt Pi u^n - (rho_s - rho_f)(c - g) + rho_s A_c ]
///                            - f_a )
///
/// with D = rho_f m_i / dt, c = (u^{n+2/3}.grad) u^{n+2/3} at the particle nodes, g gravity and
/// A_c the collision acceleration of Eq. 27 (a rigid field A_c + alpha_c x r), and f_a the
/// force that the viscous sub-steps already applied at the particle nodes this step (zero for
/// the seed's split coupling; the traction coupling, Scene.hpp).
/// Also: clusters of bodies whose supports share fluid nodes (solved together, DESIGN.md 2.5).

#include <vector>

#include <Eigen/Dense>

#include "coupler/Projection.hpp"
#include "coupler/RigidityProblem.hpp"

namespace dlm::coupler {

/// One body at time n+1, in world coordinates.
struct RigidBodyInput {
  Eigen::Matrix2Xd nodes;  ///< particle-mesh nodes, world frame, cm
  const Eigen::Matrix3Xi* triangles = nullptr;
  std::vector<NodeLocation> locations;      ///< of each node in the fluid mesh
  Eigen::Vector2d centre{0.0, 0.0};         ///< cm
  double density = 1.0;                     ///< rho_s, g/cm^3
  Eigen::Vector2d collision_acc{0.0, 0.0};  ///< A_c, cm/s^2 (Eq. 27)
  double collision_ang_acc = 0.0;           ///< angular part of A_c, rad/s^2
  Eigen::VectorXd convective;               ///< 2n, c at the nodes (component-blocked); empty: 0
  /// 2n, f_a at the nodes (component-blocked, dyn/cm): the force the viscous sub-steps applied
  /// to the fluid this step; empty: 0.
  Eigen::VectorXd applied_force;
  /// Virtual mass density alpha rho_f added to both sides of Eq. 30 (Schwarz, Kempe & Froehlich
  /// 2015): LHS (U^{n+1} - U^n), RHS the previous step's (U^n - U^{n-1}); 0: none.
  double virtual_density = 0.0;
  Eigen::Vector3d previous_change{0.0, 0.0, 0.0};  ///< (U, V, omega)^n - (U, V, omega)^{n-1}
  /// rigidity.excess_inertia = "rigid": the body's (U, V, omega)^n, whose rigid field replaces
  /// u^n in the excess inertia and whose centripetal acceleration -omega^2 r the convective
  /// term (which must then be empty); false: the seed's field form.
  bool rigid_inertia = false;
  Eigen::Vector3d motion_n{0.0, 0.0, 0.0};
};

/// The fluid side, global nodal vectors (one entry per velocity node).
struct RigidFluidInput {
  const Eigen::VectorXd* lumped_mass = nullptr;  ///< m_i = int phi_i, cm^2
  const std::vector<char>* fixed = nullptr;      ///< Dirichlet nodes
  const Eigen::VectorXd* u_star = nullptr;       ///< u^{n+2/3}, x
  const Eigen::VectorXd* v_star = nullptr;       ///< u^{n+2/3}, y
  const Eigen::VectorXd* u_old = nullptr;        ///< u^n, x
  const Eigen::VectorXd* v_old = nullptr;        ///< u^n, y
  double density = 1.0;                          ///< rho_f
  double dt = 0.01;
  Eigen::Vector2d gravity{0.0, -981.0};
  /// Coefficient of (rho_f / dt) M u^{n+1} in the fluid's step (FluidSolver::inertia_factor:
  /// 1 for the splitting, 3/2 for bdf2's BDF2 steps): the fluid's correction in Eq. 30 is
  /// weighted alike, D = inertia rho_f m_i / dt, so that the body's excess inertia and weight
  /// keep their size (with 1 under a BDF2 fluid step they would count 3/2 times).
  double inertia = 1.0;
};

/// The problem of the bodies `members` (indices into `bodies`), with its projection.
RigidityProblem assemble_rigidity_problem(const std::vector<RigidBodyInput>& bodies,
                                          const std::vector<int>& members,
                                          const RigidFluidInput& fluid, Projection& projection);

/// Writes the cluster's u^{n+1} into the global velocity vectors.
void scatter_rigidity_result(const Projection& projection, const RigidityResult& result,
                             Eigen::VectorXd& u, Eigen::VectorXd& v);

/// Groups bodies whose particle nodes' fluid triangles share a fluid node (union-find): of all
/// `bodies`, or of the listed `members` only (indices into `bodies`).
std::vector<std::vector<int>> rigidity_clusters(const std::vector<RigidBodyInput>& bodies);
std::vector<std::vector<int>> rigidity_clusters(const std::vector<RigidBodyInput>& bodies,
                                                const std::vector<int>& members);

}  // namespace dlm::coupler
