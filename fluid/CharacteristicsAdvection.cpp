#include "fluid/CharacteristicsAdvection.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace dlm::fluid {

CharacteristicsAdvection::CharacteristicsAdvection(const StructuredMesh& mesh,
                                                   const StructuredMesh& pressure_mesh,
                                                   Interpolation interpolation)
    : AdvectionScheme(mesh), pressure_mesh_(pressure_mesh), interpolation_(interpolation) {
  assert(pressure_mesh.nx() * 2 == mesh.nx() && pressure_mesh.ny() * 2 == mesh.ny());
}

std::string CharacteristicsAdvection::name() const {
  return interpolation_ == Interpolation::linear ? "characteristics-p1" : "characteristics";
}

std::array<double, 2> CharacteristicsAdvection::interpolate(const Eigen::VectorXd& ux,
                                                            const Eigen::VectorXd& uy, double x,
                                                            double y) const {
  if (interpolation_ == Interpolation::linear) {
    const PointLocation loc = mesh_.locate_clamped(x, y);
    std::array<double, 2> v{0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      v[0] += loc.weights[k] * ux[loc.nodes[k]];
      v[1] += loc.weights[k] * uy[loc.nodes[k]];
    }
    return v;
  }
  // P2 on the 2h triangle: vertex nodes lambda (2 lambda - 1), edge nodes 4 lambda_a lambda_b.
  const PointLocation c = pressure_mesh_.locate_clamped(x, y);
  // The coarse triangle's vertices as offsets of its cell (StructuredMesh numbering): its six
  // P2 nodes are the fine nodes at twice the vertex indices and at their sums (edge midpoints);
  // node_id wraps them across a periodic seam.
  const int cell = c.triangle / 2;
  const int ci = cell % pressure_mesh_.nx();
  const int cj = cell / pressure_mesh_.nx();
  static constexpr int lower_right[3][2] = {{0, 0}, {1, 0}, {1, 1}};
  static constexpr int upper_left[3][2] = {{0, 0}, {1, 1}, {0, 1}};
  const auto& d = c.triangle % 2 == 0 ? lower_right : upper_left;
  int fine[6];
  for (int k = 0; k < 3; ++k) fine[k] = mesh_.node_id(2 * (ci + d[k][0]), 2 * (cj + d[k][1]));
  for (int k = 0; k < 3; ++k) {  // midpoint of edge (k, k+1)
    const int m = (k + 1) % 3;
    fine[3 + k] = mesh_.node_id(2 * ci + d[k][0] + d[m][0], 2 * cj + d[k][1] + d[m][1]);
  }
  const auto& l = c.weights;
  const double w[6] = {l[0] * (2.0 * l[0] - 1.0), l[1] * (2.0 * l[1] - 1.0),
                       l[2] * (2.0 * l[2] - 1.0), 4.0 * l[0] * l[1],
                       4.0 * l[1] * l[2],         4.0 * l[2] * l[0]};
  std::array<double, 2> v{0.0, 0.0};
  for (int comp = 0; comp < 2; ++comp) {
    const Eigen::VectorXd& u = comp == 0 ? ux : uy;
    double s = 0.0;
    double lo = u[fine[0]];
    double hi = lo;
    for (int k = 0; k < 6; ++k) {
      const double uk = u[fine[k]];
      s += w[k] * uk;
      lo = std::min(lo, uk);
      hi = std::max(hi, uk);
    }
    v[comp] = std::clamp(s, lo, hi);  // Bermejo & Staniforth 1992 clipping
  }
  return v;
}

void CharacteristicsAdvection::do_transport(const Eigen::VectorXd& wx, const Eigen::VectorXd& wy,
                                            double dt, const Eigen::VectorXd& fx,
                                            const Eigen::VectorXd& fy, Eigen::VectorXd& out_x,
                                            Eigen::VectorXd& out_y) const {
  const int n = mesh_.n_nodes();
#pragma omp parallel for schedule(static) if (n > 20000)
  for (int node = 0; node < n; ++node) {
    const auto xy = mesh_.node_coordinates(node);
    // RK2 (midpoint) foot of the characteristic in the frozen field w (u^{n+1/3} in Eq. 29).
    const double xm = xy[0] - 0.5 * dt * wx[node];
    const double ym = xy[1] - 0.5 * dt * wy[node];
    const auto wm = interpolate(wx, wy, xm, ym);
    const auto u_foot = interpolate(fx, fy, xy[0] - dt * wm[0], xy[1] - dt * wm[1]);
    out_x[node] = u_foot[0];
    out_y[node] = u_foot[1];
  }
}

AdvectionRegistry::Entry characteristics_advection_entry() {
  return {"characteristics",
          "backward characteristics, RK2 feet, clipped quadratic interpolation on the 2h macro "
          "element (default)",
          {},
          [](const core::Parameters&, const StructuredMesh& mesh, const StructuredMesh& pmesh) {
            return std::make_unique<CharacteristicsAdvection>(
                mesh, pmesh, CharacteristicsAdvection::Interpolation::quadratic_macro);
          }};
}

AdvectionRegistry::Entry characteristics_p1_advection_entry() {
  return {"characteristics-p1",
          "backward characteristics, RK2 feet, linear interpolation (monotone, more diffusive)",
          {},
          [](const core::Parameters&, const StructuredMesh& mesh, const StructuredMesh& pmesh) {
            return std::make_unique<CharacteristicsAdvection>(
                mesh, pmesh, CharacteristicsAdvection::Interpolation::linear);
          }};
}

}  // namespace dlm::fluid
