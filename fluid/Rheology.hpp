#pragma once
/// \file Rheology.hpp
/// Swappable constitutive model of the fluid (DESIGN.md section 2, "Rheology"), chosen by
/// FluidOptions::rheology through make_rheology(); rheology_registry() lists the names.
///
/// The solvers treat every model the same way:
///  - the implicit viscous operators of Eqs. 28 and 29 use implicit_viscosity() (the total eta
///    for a Newtonian fluid, the solvent viscosity for Oldroyd-B), fixed for the run;
///  - an extra stress tau (e.g. the Oldroyd-B polymer stress) enters the Stokes right-hand side
///    explicitly as -int tau^n : grad v through add_stokes_rhs();
///  - the model advances its own fields (conformation tensor) after the advection sub-step in
///    advance(), from u^{n+2/3}.
/// A model without extra stress (newtonian) keeps the defaults: no field, no work.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fluid/FluidOptions.hpp"
#include "fluid/RheologyContext.hpp"

namespace dlm::fluid {

class Rheology {
 public:
  virtual ~Rheology() = default;

  virtual std::string name() const = 0;
  /// Viscosity of the implicit viscous operator, g/(cm s), > 0.
  virtual double implicit_viscosity() const = 0;
  /// Adds the explicit extra-stress load (-int tau : grad phi_i, dyn) of Eq. 28 to fx, fy.
  virtual void add_stokes_rhs(const RheologyContext& /*ctx*/, Eigen::VectorXd& /*fx*/,
                              Eigen::VectorXd& /*fy*/) const {}
  /// Advances the model's own fields over one step with the velocity in ctx (u^{n+2/3}).
  virtual void advance(const RheologyContext& /*ctx*/) {}
  /// Number of doubles of the model's state (0 for newtonian) and get/set for restarts.
  virtual std::size_t n_state_values() const { return 0; }
  /// Bytes the model holds for its fields, including the transient peak of advance().
  virtual std::size_t memory_bytes() const { return 0; }
  virtual std::vector<double> state() const { return {}; }
  virtual void set_state(const std::vector<double>& /*values*/) {}
  /// Solid indicator per velocity node, chi in [0, 1] (1 inside a particle), from the coupler:
  /// a model with extra stress makes it vanish where chi = 1. Empty = no solid. Default: ignored.
  virtual void set_solid_fraction(const Eigen::VectorXd& /*chi*/) {}
};

/// {name, one-line description} of every model.
std::vector<std::pair<std::string, std::string>> rheology_registry();

/// The model named options.rheology; throws std::invalid_argument naming the valid ones.
std::unique_ptr<Rheology> make_rheology(const FluidOptions& options);

}  // namespace dlm::fluid
