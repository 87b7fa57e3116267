#pragma once
/// \file CarreauYasudaRheology.hpp
/// Carreau-Yasuda shear-thinning fluid (Yasuda, Armstrong & Cohen 1981, Rheol. Acta 20, 163;
/// Bird, Armstrong & Hassager 1987, Eq. 4.1-9):
///
///   eta(gamma_dot) = eta_inf + (eta_0 - eta_inf) (1 + (lambda gamma_dot)^a)^((n - 1) / a),
///
/// eta_0 = fluid.viscosity (zero-shear), eta_inf the infinite-shear viscosity, lambda a time
/// constant, n the power-law index (n < 1 shear-thinning, n = 1 Newtonian), a the Yasuda
/// exponent (a = 2: the Carreau model). Time treatment: GeneralizedNewtonianRheology.hpp.

#include <cmath>

#include "fluid/GeneralizedNewtonianRheology.hpp"

namespace dlm::fluid {

class CarreauYasudaRheology final : public GeneralizedNewtonianRheology {
 public:
  CarreauYasudaRheology(double eta_0, double eta_inf, double lambda, double n, double a);
  std::string name() const final { return "carreau-yasuda"; }
  double viscosity(double shear_rate) const final {
    const double s = std::pow(1.0 + std::pow(lambda_ * shear_rate, a_), (n_ - 1.0) / a_);
    return eta_inf_ + (eta_0_ - eta_inf_) * s;  // Yasuda et al. 1981
  }

 private:
  double eta_0_, eta_inf_, lambda_, n_, a_;
};

/// Registry entry "carreau-yasuda": parameters infinite_shear_viscosity, time_constant,
/// power_index, yasuda_exponent (eta_0 is fluid.viscosity).
RheologyRegistry::Entry carreau_yasuda_rheology_entry();

}  // namespace dlm::fluid
