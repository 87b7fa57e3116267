#pragma once
// Bodies for the dry-dynamics tests: a disk of density 1 at (x, y) moving at (u, v).
#include "particles/ParticleOptions.hpp"

namespace dlm::particles::test {

inline ParticleSpec disk(double x, double y, double r, double u = 0.0, double v = 0.0) {
  ParticleSpec s;
  s.x = x;
  s.y = y;
  s.shape.parameters.set("radius", r);
  s.u = u;
  s.v = v;
  s.density = 1.0;
  return s;
}

}  // namespace dlm::particles::test
