#include "fluid/FenePRheology.hpp"

#include "fluid/StructuredMesh.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dlm::fluid {

FenePRheology::FenePRheology(double eta, double lambda_r, double beta_r, double extensibility,
                             int n_nodes, Form form)
    : ConformationRheology(eta, lambda_r, beta_r, n_nodes, form), l2_(extensibility) {
  if (!(extensibility > 2.0) || !std::isfinite(extensibility)) {
    throw std::invalid_argument("fluid.extensibility must be > 2 (L^2 > d = 2; got " +
                                std::to_string(extensibility) + ")");
  }
}

ConformationRheology::Sym2 FenePRheology::stress_function(const Sym2& c) const {
  const double f = peterlin_factor(c);  // Bird et al. 1980: tau_p = (eta_p/lambda)(f C - I)
  return {f * c[0] - 1.0, f * c[1], f * c[2] - 1.0};
}

/// dC/dt = L C + C L^T - (f C - I)/lambda over dt for frozen L, with f frozen at the implicit
/// trapezoidal value f_bar = (f(C^n) + f(C^{n+1}))/2 (see the header). For a frozen f_bar the
/// exact solution (ConformationRheology::linear_update with A = L - f_bar/(2 lambda) I) is
///   C(f_bar) = e^{-f_bar dt/lambda} M_0 + sum_q w_q e^{-f_bar s_q/lambda} P_q,
///   M_0 = exp(L dt) C^n exp(L dt)^T,  P_q = exp(L s_q) exp(L s_q)^T,
/// with the 3-point Gauss-Legendre nodes s_q and weights w_q (including 1/lambda), so the
/// matrices are built once and the scalar equation for f_bar costs two exponentials an
/// iteration (the four decays are products of two).
ConformationRheology::Sym2 FenePRheology::local_update(const Sym2& c, const Mat2& l,
                                                       double dt) const {
  const double lambda = relaxation_time();
  const double l2 = l2_;
  const double f0 = peterlin_factor(c);
  const auto e = expm_gauss_times(l, dt);
  const Sym2 m0 = congruence(e[n_gauss], c);
  const auto& xg = gauss_nodes();
  const auto& wg = gauss_weights();
  const Sym2 id{1.0, 0.0, 1.0};
  std::array<Sym2, n_gauss> p;
  std::array<double, n_gauss> s, w;
  for (int q = 0; q < n_gauss; ++q) {
    s[q] = 0.5 * dt * (1.0 + xg[q]);
    p[q] = congruence(e[static_cast<std::size_t>(q)], id);
    w[q] = wg[q] * 0.5 * dt / lambda;
  }
  // The decays e^{-x dt/lambda} and e^{-x s_q/lambda}: the Gauss nodes are symmetric (s_1 =
  // dt/2, s_2 - s_1 = s_1 - s_0), so all four are products of e^{-x s_0/lambda} and
  // r = e^{-x (s_1 - s_0)/lambda}, each <= 1 (no overflow): two exponentials instead of four.
  static_assert(n_gauss == 3, "the decays below assume the 3-point rule");
  auto decays = [&](double x, std::array<double, n_gauss>& eq) {
    const double r = std::exp(-x * (s[1] - s[0]) / lambda);
    eq[0] = std::exp(-x * s[0] / lambda);
    eq[1] = eq[0] * r;
    eq[2] = eq[1] * r;
    return eq[1] * eq[1];  // e^{-x dt/lambda}
  };
  // T(x) = tr C(x) and its derivative dT/dx (both terms decrease with x); the decays at x are
  // kept in eq, e0 for the update below.
  std::array<double, n_gauss> eq;
  double e0 = 0.0;
  auto trace = [&](double x, double& slope) {
    e0 = decays(x, eq);
    double t = e0 * (m0[0] + m0[2]);
    slope = -(dt / lambda) * t;
    for (int q = 0; q < n_gauss; ++q) {
      const double tq = w[q] * eq[q] * (p[q][0] + p[q][2]);
      t += tq;
      slope -= (s[q] / lambda) * tq;
    }
    return t;
  };
  // phi(x) = (L^2 - T(x)) (2 x - f0) - (L^2 - 2): negative at x = f0/2 and wherever T >= L^2,
  // strictly increasing elsewhere; one root. Safeguarded Newton from x = f0 (the root in a
  // steady state), bisection once the root is bracketed, doubling before. A Newton step below
  // 1e-14 x ends it before the safeguard, at the x just evaluated (whose decays are then the
  // update's): at the root the step is rounding, which may fall on the wrong side of the
  // bracket, and bisecting from there cost eight iterations (10.6 an update on average in
  // bench_fluid's FENE-P step, 2.9 without).
  double lo = 0.5 * f0;
  double hi = std::numeric_limits<double>::infinity();
  double x = f0;
  bool evaluated = false;  // eq and e0 are those of x
  for (int it = 0; it < 200; ++it) {
    double slope = 0.0;
    const double t = trace(x, slope);
    const double phi = (l2 - t) * (2.0 * x - f0) - (l2 - 2.0);
    evaluated = true;
    if (phi == 0.0) break;
    if (phi < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    const double dphi = -slope * (2.0 * x - f0) + 2.0 * (l2 - t);
    double next = x - phi / dphi;
    if (std::abs(next - x) <= 1e-14 * x) break;  // converged
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * x;
    x = next;
    evaluated = false;
    if (std::isfinite(hi) && hi - lo <= 1e-15 * hi) break;
  }
  if (!evaluated) e0 = decays(x, eq);
  Sym2 out{e0 * m0[0], e0 * m0[1], e0 * m0[2]};
  for (int q = 0; q < n_gauss; ++q) {
    const double wq = w[q] * eq[q];
    for (int k = 0; k < 3; ++k) out[k] += wq * p[q][k];
  }
  return out;
}

RheologyRegistry::Entry fene_p_rheology_entry() {
  std::vector<core::ParameterSpec> parameters = ConformationRheology::polymer_parameters();
  parameters.push_back(core::number(
      "extensibility", 100.0, 2.0, 1e8, "",
      "FENE-P squared maximum extension L^2 = largest tr C (planar dumbbells, > 2; Bird et al. "
      "1980)",
      true));
  return {"fene-p",
          "FENE-P: solvent beta_r eta + polymer stress (eta_p/lambda_r)(f C - I), f = (L^2 - 2)/"
          "(L^2 - tr C), C SPD, tr C < L^2",
          parameters,
          [](const core::Parameters& p, const FluidOptions& o) {
            const StructuredMesh mesh(o.lx, o.ly, o.h);
            return std::make_unique<FenePRheology>(
                o.viscosity, p.number("relaxation_time"), p.number("viscosity_ratio"),
                p.number("extensibility"), mesh.n_nodes(), ConformationRheology::form_of(p));
          },
          {"conformation", "conformation tensor", 3,
           "polymer conformation tensor (Cxx, Cxy, Cyy) at the velocity nodes",
           ConformationRheology::bytes_per_node()}};
}

}  // namespace dlm::fluid
