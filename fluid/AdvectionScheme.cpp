#include "fluid/AdvectionScheme.hpp"

#include <stdexcept>

#include "fluid/CharacteristicsAdvection.hpp"

namespace dlm::fluid {

void AdvectionScheme::transport(const Eigen::VectorXd& ux, const Eigen::VectorXd& uy, double dt,
                                Eigen::VectorXd& out_x, Eigen::VectorXd& out_y) const {
  transport_by(ux, uy, dt, ux, uy, out_x, out_y);
}

void AdvectionScheme::transport_by(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy, double dt,
                                   const Eigen::VectorXd& fx, const Eigen::VectorXd& fy,
                                   Eigen::VectorXd& out_x, Eigen::VectorXd& out_y) const {
  const Eigen::Index n = mesh_.n_nodes();
  if (wx.size() != n || wy.size() != n || fx.size() != n || fy.size() != n) {
    throw std::invalid_argument("AdvectionScheme::transport: velocity size differs from mesh");
  }
  if (!(dt > 0.0)) throw std::invalid_argument("AdvectionScheme::transport: dt must be > 0");
  out_x.resize(n);
  out_y.resize(n);
  do_transport(wx, wy, dt, fx, fy, out_x, out_y);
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
