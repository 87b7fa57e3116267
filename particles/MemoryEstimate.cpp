#include "particles/MemoryEstimate.hpp"

#include <algorithm>
#include <cmath>

#include "particles/MakeShape.hpp"
#include "particles/ParticleIntegrator.hpp"

namespace dlm::particles {

std::size_t estimate_memory_bytes(const ParticleOptions& options) {
  const double n = static_cast<double>(options.bodies.size());
  const double h = options.mesh_h > 0.0 ? options.mesh_h : 1.0;
  double mesh_bytes = 0.0;
  for (const ParticleSpec& b : options.bodies) {
    const double r = make_shape(b)->bounding_radius();
    const double rings = std::max(1.0, std::ceil(std::max(r, 0.0) / h + 0.5));
    const double nodes = 1.0 + 3.0 * rings * (rings + 1.0);
    const double tris = 6.0 * rings * rings;
    mesh_bytes += nodes * 2 * sizeof(double) + tris * 3 * sizeof(int) + 128.0;
  }
  const double state = n * (6 + 4 + 6) * sizeof(double)     // state, static arrays, prev
                       + n * (sizeof(ParticleSpec) + 96.0)  // options copy, shape objects
                       + n * 3 * sizeof(int) + (4 * n + 17) * sizeof(int);  // cell list
  double integrator = 20.0 * 3.0 * n * sizeof(double);  // substep scratch + step results
  const auto& chosen = options.integrator.model;
  const auto& entry = integrator_registry().at(chosen.name);
  if (entry.info.extra_bytes)
    integrator += entry.info.extra_bytes(
        core::Parameters::with_defaults(entry.parameters, chosen.parameters), n);
  return static_cast<std::size_t>(1.5 * (mesh_bytes + state + integrator)) + 65536;
}

}  // namespace dlm::particles
