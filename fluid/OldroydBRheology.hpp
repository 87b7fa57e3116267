#pragma once
/// \file OldroydBRheology.hpp
/// Oldroyd-B fluid (DESIGN.md section 2, "Rheology"; Singh et al. 1999 as run by the seed):
/// the total viscosity eta splits into a Newtonian solvent and a polymer part,
///   eta_s = beta_r eta,  eta_p = (1 - beta_r) eta,                   // Bird et al. 1987
///   tau = 2 eta_s D[u] + tau_p,  tau_p = (eta_p / lambda_r) (C - I),  // Bird et al. 1987
/// with the conformation tensor C (symmetric, SPD) obeying the upper-convected Maxwell law
///   DC/Dt - L C - C L^T = -(C - I) / lambda_r,  L_ij = du_i/dx_j.     // Bird et al. 1987
/// The solvent part is in the implicit viscous operators (implicit_viscosity() = eta_s); tau_p
/// enters the Stokes sub-step (Eq. 28) explicitly as -int tau_p^n : grad phi_i.
///
/// Discretisation. C is P1 on the velocity mesh (three values per node: Cxx, Cxy, Cyy).
/// advance() splits one step (Marchuk-Yanenko, first order in dt):
///  1. transport by backward characteristics in the velocity handed over (u^{n+2/3}): the same
///     RK2 (midpoint) foot as CharacteristicsAdvection (Pironneau 1982), feet projected onto
///     the rectangle, C interpolated P1 (linear) at the foot. P1 weights are >= 0 and sum to 1,
///     so the transported C is a convex combination of SPD matrices: SPD.
///  2. the local stretching/relaxation ODE at each node, with the nodal velocity gradient L
///     recovered as the area-weighted mean of the P1 gradients of the adjacent triangles, frozen
///     over the step. With A = L - I/(2 lambda_r) the ODE is dC/dt = A C + C A^T + I/lambda_r,
///     linear in C, whose exact solution (variation of constants) is
///       C(dt) = E C(0) E^T + (1/lambda_r) int_0^dt E(s) E(s)^T ds,  E(s) = exp(A s),
///     the integral by 3-point Gauss-Legendre quadrature (positive weights). Both terms are SPD
///     (a congruence of an SPD matrix, a positive sum of SPD matrices) for any dt, L and
///     Weissenberg number, so C stays SPD unconditionally. exp of a 2x2 matrix is closed-form
///     (Cayley-Hamilton: exp(sI + N) = e^s (cosh(d) I + sinh(d)/d N), N traceless, N^2 = d^2 I).
/// Why not log-conformation (Fattal & Kupferman 2004): it also guarantees SPD, but needs an
/// eigen-decomposition per node and step and a nonlinear ODE for log C; for Oldroyd-B with a
/// frozen L the ODE in C is linear and solved exactly, which is cheaper, keeps SPD by
/// construction and has no time-step error in homogeneous flows (only the splitting error).
///
/// Solid indicator: set_solid_fraction(chi), chi_i in [0, 1] per velocity node (the coupler's
/// particle indicator): tau_p is weighted by (1 - chi) (zero where chi = 1) and C is reset to I
/// where chi = 1 after each advance. An empty vector means no solid.
///
/// References: Bird, Armstrong & Hassager (1987) Dynamics of Polymeric Liquids vol. 1;
/// Fattal & Kupferman (2004) J. Non-Newt. Fluid Mech. 123; Singh, Joseph, Hesla, Glowinski &
/// Pan (2000) J. Non-Newt. Fluid Mech. 91; Pironneau (1982) Numer. Math. 38.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "fluid/Rheology.hpp"

namespace dlm::fluid {

class OldroydBRheology final : public Rheology {
 public:
  /// eta (total) in g/(cm s) > 0, lambda_r in s > 0, beta_r = eta_s / eta in (0, 1]; throws
  /// std::invalid_argument naming the option otherwise. n_nodes: velocity mesh nodes.
  OldroydBRheology(double eta, double lambda_r, double beta_r, int n_nodes);

  std::string name() const final { return "oldroyd-b"; }
  double implicit_viscosity() const final { return eta_s_; }
  void add_stokes_rhs(const RheologyContext& ctx, Eigen::VectorXd& fx,
                      Eigen::VectorXd& fy) const final;
  void advance(const RheologyContext& ctx) final;
  std::size_t n_state_values() const final { return c_.size(); }
  std::size_t memory_bytes() const final { return bytes_per_node() * (c_.size() / 3); }
  /// Per velocity node: C and its update (2 x 3 doubles), the nodal gradient (4 doubles) and
  /// triangle count (1 int) of advance(), the solid indicator (1 double).
  static constexpr std::size_t bytes_per_node() { return 11 * sizeof(double) + sizeof(int); }
  std::vector<double> state() const final { return c_; }
  void set_state(const std::vector<double>& values) final;
  void set_solid_fraction(const Eigen::VectorXd& chi) final;

  double solvent_viscosity() const { return eta_s_; }
  double polymer_viscosity() const { return eta_p_; }
  double relaxation_time() const { return lambda_; }
  /// (Cxx, Cxy, Cyy) at velocity node `node`.
  std::array<double, 3> conformation(int node) const {
    return {c_[3 * node], c_[3 * node + 1], c_[3 * node + 2]};
  }
  /// (tau_xx, tau_xy, tau_yy) of the polymer at `node`, dyn/cm^2 (weighted by 1 - chi).
  std::array<double, 3> polymer_stress(int node) const;
  /// Smallest eigenvalue of C over all nodes (> 0 while C is SPD).
  double min_eigenvalue() const;

 private:
  double eta_s_;
  double eta_p_;
  double lambda_;
  std::vector<double> c_;  // 3 per node: Cxx, Cxy, Cyy
  Eigen::VectorXd solid_;  // empty or n_nodes, in [0, 1]
};

/// Registry entry "oldroyd-b": parameters relaxation_time (lambda_r) and viscosity_ratio
/// (beta_r); its field is "conformation" (Cxx, Cxy, Cyy per velocity node).
RheologyRegistry::Entry oldroyd_b_rheology_entry();

}  // namespace dlm::fluid
