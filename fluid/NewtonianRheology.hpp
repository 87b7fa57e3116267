#pragma once
/// \file NewtonianRheology.hpp
/// Newtonian fluid, tau = 2 eta D[u] with constant eta (seed Eq. 7): everything is in the
/// implicit viscous operators; no stress field is allocated.

#include "fluid/Rheology.hpp"

namespace dlm::fluid {

class NewtonianRheology final : public Rheology {
 public:
  /// eta in g/(cm s); throws std::invalid_argument unless eta > 0.
  explicit NewtonianRheology(double eta);
  std::string name() const final { return "newtonian"; }
  double implicit_viscosity() const final { return eta_; }

 private:
  double eta_;
};

/// Registry entry "newtonian" (no parameters: eta is fluid.viscosity).
RheologyRegistry::Entry newtonian_rheology_entry();

}  // namespace dlm::fluid
