#pragma once
/// \file FluidStepStatistics.hpp
/// Cost and convergence of the last sub-steps of a FluidSolver (for logs and benchmarks).

namespace dlm::fluid {

struct FluidStepStatistics {
  int stokes_iterations = 0;       ///< Uzawa-CG iterations of the last Stokes sub-step
  double stokes_residual = 0.0;    ///< its final relative residual
  double stokes_seconds = 0.0;     ///< wall time of the last Stokes sub-step, s
  double advection_seconds = 0.0;  ///< wall time of the last advection sub-step, s
  /// Factorisations of the velocity blocks after the constructor's (the held nodes changed on
  /// the Cholesky or PETSc path; the structured path masks them instead: FluidSolver.hpp)
  long long velocity_block_builds = 0;
  /// Largest inward normal speed at an outflow node after the last step (backflow through a
  /// do-nothing side, which the condition does not control), cm/s; 0 without outflow.
  double outflow_backflow = 0.0;
  double max_outflow_backflow = 0.0;       ///< the largest outflow_backflow so far, cm/s
  double max_outflow_backflow_time = 0.0;  ///< when it was seen, s
};

}  // namespace dlm::fluid
