#pragma once
/// \file SpringDashpotCollision.hpp
/// Linear spring-dashpot normal contact (discrete element method of Cundall & Strack 1979,
/// "A discrete numerical model for granular assemblies", Geotechnique 29, 47-65), frictionless:
///
///   f = k_n delta + c_n v_n    for overlap delta = -gap > 0, 0 otherwise,
///
/// with v_n = (v_i - v_j) . n the closing speed at the contact points. The damping follows from
/// the coefficient of restitution e and the effective mass m* = M_i M_j / (M_i + M_j) (walls:
/// m* = M_i) so that an isolated binary collision rebounds with exactly e (Schaefer, Dippel &
/// Wolf 1996, J. Phys. I France 6, 5-20, Eq. 20; also Pöschel & Schwager 2005, Sect. 3.1):
///
///   c_n = 2 zeta sqrt(m* k_n),   zeta = -ln e / sqrt(pi^2 + ln^2 e),
///   contact time t_c = pi / (omega_0 sqrt(1 - zeta^2)),  omega_0 = sqrt(k_n / m*).
///
/// The force is not clipped at zero (the dashpot may pull briefly before separation): that is
/// the model for which the e formula is exact. Friction (mu > 0): a viscously regularised
/// Coulomb force f_t = sign(v_t) min(mu max(f, 0), c_t |v_t|) along the tangent, c_t =
/// 2 sqrt(m* k_n) (the contact's critical damping), v_t the
/// sliding speed at the contact points (Haff & Werner 1986, Powder Technol. 48, 239-245; no
/// tangential spring, so no history). Parameters: spring_stiffness = k_n (dyn/cm per unit depth,
/// g/s^2), restitution = e in (0, 1], friction = mu (0: frictionless, the default).

#include "particles/CollisionModel.hpp"

namespace dlm::particles {

class SpringDashpotCollision final : public CollisionModel {
 public:
  /// From the parameters of spring_dashpot_collision_entry() (all set).
  explicit SpringDashpotCollision(const core::Parameters& parameters);
  std::string name() const final { return "spring-dashpot"; }
  double range() const final { return 0.0; }
  double normal_force(const ContactInput& input) const final;
  bool has_friction() const final { return mu_ > 0.0; }
  double tangential_force(const ContactInput& input, double f_n) const final;
  /// zeta(e) above.
  double damping_ratio() const { return zeta_; }

 private:
  double k_n_, zeta_, mu_;
};

/// Registry entry "spring-dashpot" with its parameters.
CollisionRegistry::Entry spring_dashpot_collision_entry();

}  // namespace dlm::particles
