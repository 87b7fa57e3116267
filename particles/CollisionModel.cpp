#include "particles/CollisionModel.hpp"

#include "particles/GlowinskiCollision.hpp"
#include "particles/NoCollision.hpp"
#include "particles/NonsmoothContact.hpp"
#include "particles/SpringDashpotCollision.hpp"

namespace dlm::particles {

const CollisionRegistry& collision_registry() {
  static const CollisionRegistry registry("collision model", "particles.collision.model",
                                          {
                                              glowinski_collision_entry(),
                                              spring_dashpot_collision_entry(),
                                              nonsmooth_contact_entry(),
                                              no_collision_entry(),
                                          });
  return registry;
}

std::unique_ptr<CollisionModel> make_collision_model(const core::ModelChoice& choice) {
  return collision_registry().make(choice);
}

}  // namespace dlm::particles
