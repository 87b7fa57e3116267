#pragma once
/// \file GlowinskiCollision.hpp
/// Short-range repulsive force of Glowinski, Pan, Hesla & Joseph (1999), "A distributed
/// Lagrange multiplier/fictitious domain method for particulate flows", Int. J. Multiphase Flow
/// 25, 755-794 (the collision model of the seed, Sect. 3 step 2; also restated in Glowinski et
/// al. 2001 JCP 169 and Van Landeghem et al. 2024, arXiv:2402.19093, Sect. 3):
///
///   particles:  F_ij = (c_ij / eps_P) ((R_i + R_j + rho - d_ij) / rho)^2 (G_i - G_j) / d_ij
///               for d_ij <= R_i + R_j + rho, 0 otherwise;
///   walls:      F_i^W = (c_i / eps_W) ((2 R_i + rho - d'_i) / rho)^2 (G_i - G'_i) / d'_i
///               with G'_i the mirror image of G_i in the wall, d'_i = |G_i - G'_i|;
///
/// rho the safety range (cm), eps_P, eps_W small positive stiffness parameters
/// (dimensionless), c_ij a force scale (dyn). Written with the surface gap
/// g = d_ij - R_i - R_j this is f = (c / eps_P) ((rho - g) / rho)^2 along the centre line for
/// g <= rho; the wall case is the same with the gap to the mirror body, 2 g_wall. For
/// ellipses the closest-point gap and normal of ContactGeometry replace d_ij - R_i - R_j and
/// the centre line (the closest points are the mirror images of each other at a wall, so the
/// mirror gap is still 2 g_wall). The force keeps acting (quadratically growing) below g = 0.
///
/// Parameters (declared in glowinski_collision_entry()): range = rho, stiffness_particles =
/// eps_P, stiffness_walls = eps_W, force_scale = c (0: the pair's mean weight (M_i + M_j)/2 |g|,
/// walls M_i |g|, as commonly chosen after Glowinski et al.).

#include "particles/CollisionModel.hpp"

namespace dlm::particles {

class GlowinskiCollision final : public CollisionModel {
 public:
  /// From the parameters of glowinski_collision_entry() (all set: the registry fills defaults).
  explicit GlowinskiCollision(const core::Parameters& parameters);
  std::string name() const final { return "glowinski"; }
  double range() const final { return rho_; }
  double normal_force(const ContactInput& input) const final {
    const double c = force_scale_ > 0.0 ? force_scale_ : input.weight;
    // Walls: the gap to the mirror particle is twice the gap to the wall.
    const double gap = input.wall ? 2.0 * input.contact.gap : input.contact.gap;
    if (gap > rho_) return 0.0;
    const double s = (rho_ - gap) / rho_;                 // (R_i + R_j + rho - d_ij) / rho
    return (c / (input.wall ? eps_w_ : eps_p_)) * s * s;  // Glowinski et al. 1999
  }

 private:
  double rho_, eps_p_, eps_w_, force_scale_;
};

/// Registry entry "glowinski" with its parameters.
CollisionRegistry::Entry glowinski_collision_entry();

}  // namespace dlm::particles
