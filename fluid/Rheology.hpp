#pragma once
/// \file Rheology.hpp
/// Swappable constitutive model of the fluid (DESIGN.md section 2, "Rheology"), chosen by
/// FluidOptions::rheology (name + its own parameters) from rheology_registry(). Adding a model
/// = one new file deriving from Rheology and defining its registry entry (parameters and
/// RheologyInfo) + one line in Rheology.cpp.
///
/// The solvers treat every model the same way:
///  - the implicit viscous operators of Eqs. 28 and 29 use implicit_viscosity() (the total eta
///    for a Newtonian fluid, the solvent viscosity for Oldroyd-B, the reference viscosity of a
///    generalised Newtonian fluid), fixed for the run, so their matrices are built once;
///  - a viscosity that varies with the flow (variable_viscosity(), viscosity_field()) enters as
///    the explicit stress 2 (eta(u^n) - eta_ref) D[u^n] (GeneralizedNewtonianRheology.hpp): the
///    solver needs no rebuilt matrix, and a steady state is that of the full eta(u);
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

#include "core/Registry.hpp"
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
  /// True if the viscosity changes with the flow (a generalised Newtonian fluid).
  virtual bool variable_viscosity() const { return false; }
  /// The viscosity on each h triangle of ctx.mesh for the velocity in ctx, g/(cm s) (size
  /// n_triangles); default: implicit_viscosity() everywhere.
  virtual void viscosity_field(const RheologyContext& ctx, Eigen::VectorXd& eta) const {
    eta.setConstant(ctx.mesh.n_triangles(), implicit_viscosity());
  }
  /// Solid indicator per velocity node, chi in [0, 1] (1 inside a particle), from the coupler:
  /// a model with extra stress makes it vanish where chi = 1. Empty = no solid. Default: ignored.
  virtual void set_solid_fraction(const Eigen::VectorXd& /*chi*/) {}
};

/// What other modules need to know of a model without building it: the field it stores (the
/// output writer, the reader's `output.fields` choices and the memory estimate use it).
struct RheologyInfo {
  std::string field;         ///< name of its per-velocity-node field in output.fields, "" none
  std::string field_label;   ///< what the field is, for the run plan ("conformation tensor")
  int field_components = 0;  ///< doubles per velocity node of that field (state() layout)
  std::string field_doc;     ///< one line for the key reference
  std::size_t bytes_per_node = 0;  ///< bytes per velocity node it holds, transient peak included
  bool variable_viscosity =
      false;  ///< eta varies with the flow (the reader then defaults alpha = 1)
};

/// Models are built from their parameters and the fluid's options (viscosity, mesh).
using RheologyRegistry = core::Registry<Rheology, RheologyInfo, const FluidOptions&>;

/// Every model, in registry order.
const RheologyRegistry& rheology_registry();

/// The model options.rheology names; throws std::invalid_argument for an unknown name (listing
/// the valid ones) or a bad parameter.
std::unique_ptr<Rheology> make_rheology(const FluidOptions& options);

}  // namespace dlm::fluid
