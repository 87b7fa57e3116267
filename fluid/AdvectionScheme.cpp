#include "fluid/AdvectionScheme.hpp"

#include <stdexcept>

#include "fluid/CharacteristicsAdvection.hpp"

namespace dlm::fluid {

void AdvectionScheme::transport(const Eigen::VectorXd& ux, const Eigen::VectorXd& uy, double dt,
                                Eigen::VectorXd& out_x, Eigen::VectorXd& out_y) const {
  if (ux.size() != mesh_.n_nodes() || uy.size() != mesh_.n_nodes()) {
    throw std::invalid_argument("AdvectionScheme::transport: velocity size differs from mesh");
  }
  if (!(dt > 0.0)) throw std::invalid_argument("AdvectionScheme::transport: dt must be > 0");
  out_x.resize(mesh_.n_nodes());
  out_y.resize(mesh_.n_nodes());
  do_transport(ux, uy, dt, out_x, out_y);
}

const AdvectionRegistry& advection_registry() {
  static const AdvectionRegistry registry(
      "advection scheme", "fluid.advection",
      {characteristics_advection_entry(), characteristics_p1_advection_entry()});
  return registry;
}

std::unique_ptr<AdvectionScheme> make_advection_scheme(const std::string& name,
                                                       const StructuredMesh& mesh,
                                                       const StructuredMesh& pressure_mesh) {
  return advection_registry().make(name, {}, mesh, pressure_mesh);
}

}  // namespace dlm::fluid
