#pragma once
/// \file NoCollision.hpp
/// No collision force: bodies pass through each other and the walls (tests, dilute scenes).

#include "particles/CollisionModel.hpp"

namespace dlm::particles {

class NoCollision final : public CollisionModel {
 public:
  std::string name() const final { return "none"; }
  double range() const final { return 0.0; }
  bool has_forces() const final { return false; }
  double normal_force(const ContactInput&) const final { return 0.0; }
};

/// Registry entry "none" (no parameters).
inline CollisionRegistry::Entry no_collision_entry() {
  return {"none",
          "no collision force",
          {},
          [](const core::Parameters&) { return std::make_unique<NoCollision>(); },
          {false}};
}

}  // namespace dlm::particles
