#include "particles/GlowinskiCollision.hpp"

namespace dlm::particles {

GlowinskiCollision::GlowinskiCollision(const core::Parameters& parameters)
    : rho_(parameters.number("range")),
      eps_p_(parameters.number("stiffness_particles")),
      eps_w_(parameters.number("stiffness_walls")),
      force_scale_(parameters.number("force_scale")) {}

CollisionRegistry::Entry glowinski_collision_entry() {
  return {"glowinski",
          "short-range repulsive force of Glowinski et al. (1999), safety range rho, walls by "
          "mirror particles",
          {core::positive("range", 1.5 / 96.0, 1e4, "cm",
                          "safety range rho within which the repulsive force acts (about 1.5 h)"),
           core::positive("stiffness_particles", 1e-4, 1e6, "",
                          "epsilon_P, particle-particle stiffness parameter (smaller = stiffer)"),
           core::positive("stiffness_walls", 0.5e-4, 1e6, "",
                          "epsilon_W, particle-wall stiffness parameter (smaller = stiffer)"),
           core::number("force_scale", 0.0, 0.0, 1e15, "dyn",
                        "force scale c_ij (0: the pair's mean weight (M_i + M_j)/2 |g|, walls "
                        "M_i |g|)")},
          [](const core::Parameters& p) { return std::make_unique<GlowinskiCollision>(p); }};
}

}  // namespace dlm::particles
