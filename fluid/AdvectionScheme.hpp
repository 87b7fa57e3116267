#pragma once
/// \file AdvectionScheme.hpp
/// Swappable transport part of the advection sub-step (Eq. 29), chosen by
/// FluidOptions::advection through make_advection_scheme(); advection_registry() lists the names.
/// A scheme maps u^{n+1/3} to the transported field u~ (the value carried to each node by the
/// flow over dt); FluidSolver then does the implicit beta-share viscous solve
/// (rho/dt) M u^{n+2/3} + beta eta K u^{n+2/3} = (rho/dt) M u~ (Eq. 29).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/Registry.hpp"
#include "fluid/StructuredMesh.hpp"

namespace dlm::fluid {

class AdvectionScheme {
 public:
  virtual ~AdvectionScheme() = default;
  virtual std::string name() const = 0;

  /// Transports (ux, uy) (nodal, cm/s, all nodes of the velocity mesh) by itself over dt > 0 (s)
  /// into (out_x, out_y). Dirichlet node values of the output are unspecified (the caller
  /// imposes the wall data). Throws std::invalid_argument on size mismatch or dt <= 0.
  void transport(const Eigen::VectorXd& ux, const Eigen::VectorXd& uy, double dt,
                 Eigen::VectorXd& out_x, Eigen::VectorXd& out_y) const;
  /// The same for a field (fx, fy) carried along the characteristics of another frozen field
  /// (wx, wy): out = f at the feet X_i of the trajectories of w through the nodes over dt. The
  /// second-order time scheme (FluidSolver.hpp, "bdf2") needs it: its feet follow an
  /// extrapolated velocity, and it carries u^{n-1} over 2 dt. transport(u, dt) is
  /// transport_by(u, dt, u). Throws like transport.
  void transport_by(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy, double dt,
                    const Eigen::VectorXd& fx, const Eigen::VectorXd& fy, Eigen::VectorXd& out_x,
                    Eigen::VectorXd& out_y) const;

 protected:
  AdvectionScheme(const StructuredMesh& mesh) : mesh_(mesh) {}
  /// out = f at the feet of the characteristics of the frozen field w over dt.
  virtual void do_transport(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy, double dt,
                            const Eigen::VectorXd& fx, const Eigen::VectorXd& fy,
                            Eigen::VectorXd& out_x, Eigen::VectorXd& out_y) const = 0;
  const StructuredMesh& mesh_;
};

/// Schemes are built on (velocity mesh, pressure mesh); the meshes must outlive them.
using AdvectionRegistry =
    core::Registry<AdvectionScheme, core::NoInfo, const StructuredMesh&, const StructuredMesh&>;

/// Every scheme, in registry order.
const AdvectionRegistry& advection_registry();

/// The scheme called `name` on (velocity mesh, pressure mesh); the meshes must outlive it.
/// Throws std::invalid_argument for an unknown name, listing the valid ones.
std::unique_ptr<AdvectionScheme> make_advection_scheme(const std::string& name,
                                                       const StructuredMesh& mesh,
                                                       const StructuredMesh& pressure_mesh);

}  // namespace dlm::fluid
