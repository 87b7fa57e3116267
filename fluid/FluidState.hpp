#pragma once
/// \file FluidState.hpp
/// Everything a FluidSolver step reads from the past: restoring it with FluidSolver::set_state
/// on a solver built from the same options and dt continues bit for bit.

#include <vector>

#include <Eigen/Core>

namespace dlm::fluid {

struct FluidState {
  Eigen::VectorXd ux;            ///< nodal velocity x, cm/s (velocity mesh)
  Eigen::VectorXd uy;            ///< nodal velocity y, cm/s
  Eigen::VectorXd p;             ///< nodal pressure, dyn/cm^2 (pressure mesh; warm start)
  std::vector<double> rheology;  ///< the rheology model's own fields (empty for newtonian)
  /// u^{n-1} of the second-order time scheme ("bdf2"; empty for "splitting" and before its
  /// first step), velocity mesh.
  Eigen::VectorXd prev_ux;
  Eigen::VectorXd prev_uy;
};

}  // namespace dlm::fluid
