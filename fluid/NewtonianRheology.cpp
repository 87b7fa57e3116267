#include "fluid/NewtonianRheology.hpp"

#include <stdexcept>
#include <string>

namespace dlm::fluid {

NewtonianRheology::NewtonianRheology(double eta) : eta_(eta) {
  if (!(eta > 0.0)) {
    throw std::invalid_argument("fluid.viscosity must be > 0 g/(cm s) (got " + std::to_string(eta) +
                                ")");
  }
}

RheologyRegistry::Entry newtonian_rheology_entry() {
  return {"newtonian",
          "constant viscosity eta, tau = 2 eta D[u] (no stress field)",
          {},
          [](const core::Parameters&, const FluidOptions& o) {
            return std::make_unique<NewtonianRheology>(o.viscosity);
          },
          {}};
}

}  // namespace dlm::fluid
