#pragma once
/// \file NonsmoothContact.hpp
/// Velocity-level non-smooth contact ("nonsmooth"): Moreau-Jean time stepping with contact
/// impulses by projected Gauss-Seidel over the contact graph (Moreau 1988, "Unilateral contact
/// and dry friction in finite freedom dynamics"; Jean 1999, "The non-smooth contact dynamics
/// method", CMAME 177; the sequential-impulse form of Catto 2005 / Erleben 2007). No force law
/// and no stiffness: resting contact and dense packings hold without tying dt to a contact time.
///
/// One step, given the mean velocity of the step without contact V_free = U^n + a_ext dt / 2,
/// W_free = omega^n (ParticleIntegrator.hpp; coupled runs: U^n from the fluid by Eq. 24,
/// a_ext = 0). Not the seed's Vbar = (U^n + U^{n-1}) / 2: after an impulse U^{n-1} is the
/// velocity before it, which the average brings back (a heavy disk landing on the floor then
/// bounces and gains energy without bound; measured in the density_1000 scene):
///   1. contacts at X^n: every wall and every pair with gap g <= safety_gap + margin, margin =
///      2 dt max_i (|V_i| + |W_i| R_i) (a body cannot close a larger gap in one step);
///   2. per contact the separation speed s = n . (v_j(p_j) - v_i(p_i)) (n from i to j) must reach
///        s+ >= b,  b = -(g - g_s) / dt                         (g > g_s: may close the gap),
///                  b = -beta (g - g_s) / dt                    (g <= g_s: position correction),
///      and where the free motion closes the gap within the step (g - g_s + s_free dt <= 0)
///      faster than the bounce threshold (-s_free > c_b |g| dt) the Newton impact law b =
///      max(b, -e s_free) (e the restitution; slower approaches, resting contact among them,
///      are plastic, else a pile chatters at e |g| dt and never settles). Impulses p_n >= 0,
///      complementary to s+ - b >= 0 (an LCP), and with friction |p_t| <= mu p_n, sticking
///      (s_t+ = 0) below the limit;
///   3. projected Gauss-Seidel: per contact the local update p_n <- max(0, p_n + (b - s) /
///      K_nn), then p_t <- clamp(p_t - s_t / K_tt, -mu p_n, mu p_n), K the contact's effective
///      inverse mass (1/m_i + 1/m_j + (r_i x n)^2/I_i + (r_j x n)^2/I_j), sweeps alternating
///      forward and backward until the largest complementarity residual (s - b where p_n > 0,
///      b - s > 0 where p_n = 0, s_t where a contact sticks) is below tol x the largest speed
///      of the problem (|b|, |s_free|), or max_sweeps;
///      each solve starts from the impulses of the same contacts in the previous one (warm
///      start: a resting pile then converges in a few sweeps);
///   4. if the sweeps do not converge with restitution (Newton's law on several impacts at once
///      can ask for a separation that no motion gives, as in a jammed packing), the step is
///      solved again without it: the plastic problem (b <= 0 but for overlaps) has a solution
///      (zero relative motion), and it takes energy out;
///   5. X^{n+1} = X^n + dt V+, theta^{n+1} = theta^n + dt W+; the collision velocity change
///      dV_c = V+ - V_free, and A_c = dV_c / dt, the constant acceleration giving the step's
///      velocity change (what Eq. 30 applies as rho_s A_c; the position formula of Eq. 27 does
///      not hold for an impulse).
/// With s+ >= -(g - g_s)/dt the end-of-step gap of two disks (or a disk and a wall) is at least
/// g_s: the distance of two points moving on straight lines is at least its projection on the
/// start normal. Other shapes rotate within a step and may overlap by O(dt^2); beta removes it.

#include "particles/CollisionModel.hpp"
#include "particles/ParticleSystem.hpp"

#include <Eigen/Dense>
#include <unordered_map>
#include <vector>

namespace dlm::particles {

/// The result of one contact solve.
struct ImpulseSolve {
  Eigen::Matrix2Xd v;     ///< V+, cm/s
  Eigen::VectorXd w;      ///< W+, rad/s
  int n_contacts = 0;     ///< contacts in the graph
  int n_active = 0;       ///< contacts with p_n > 0
  int sweeps = 0;         ///< Gauss-Seidel sweeps
  double residual = 0.0;  ///< largest complementarity residual / the problem's largest speed
  bool converged = true;
  bool plastic_fallback = false;  ///< restitution dropped for this step (see 4.)
};

class NonsmoothContact final : public CollisionModel {
 public:
  /// From the parameters of nonsmooth_contact_entry() (all set: the registry fills defaults).
  explicit NonsmoothContact(const core::Parameters& parameters);
  std::string name() const final { return "nonsmooth"; }
  double range() const final { return safety_gap_; }
  /// No force law: the search of CollisionForces is skipped, the integrator calls solve().
  bool has_forces() const final { return false; }
  double normal_force(const ContactInput&) const final { return 0.0; }
  const NonsmoothContact* nonsmooth() const final { return this; }

  /// Steps 1-3 above for bodies at (x, theta) with free mean velocities (v_free, w_free).
  ImpulseSolve solve(const ParticleSystem& system, const Eigen::Matrix2Xd& x,
                     const Eigen::VectorXd& theta, const Eigen::Matrix2Xd& v_free,
                     const Eigen::VectorXd& w_free, double dt) const;

  /// The warm-start impulses of the last solve, (pair key, p_n, p_t) per active contact, sorted
  /// by key: part of a run's state (checkpoints), so that a restart continues bit for bit.
  std::vector<double> warm_start() const;
  /// Restores warm_start()'s list (empty: a cold start).
  void set_warm_start(const std::vector<double>& impulses) const;

  double restitution() const { return e_; }
  double friction() const { return mu_; }

 private:
  double e_, mu_, safety_gap_, beta_, tol_, bounce_threshold_;
  int max_sweeps_;
  /// Impulses (p_n, p_t) of the last solve's active contacts, by pair key (warm start).
  mutable std::unordered_map<long, Eigen::Vector2d> previous_;
};

/// Registry entry "nonsmooth" with its parameters.
CollisionRegistry::Entry nonsmooth_contact_entry();

}  // namespace dlm::particles
