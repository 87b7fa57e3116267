// Polygon particle meshes (PolygonMesh.hpp): exact area at every h, orientation, boundary nodes
// on the polygon, node spacing and minimum angle (bounds set after measuring, printed by the
// tests), and the mesh quadrature of the area, first and second moments against the polygon's
// exact moments, with the observed order of the one rule that is not exact.
#include "particles/Polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace dlm::particles {
namespace {

constexpr double pi = std::numbers::pi;
const double sqrt3 = std::sqrt(3.0);

struct Case {
  const char* name;
  Polygon polygon;
  double size;  ///< shortest side, cm: the meshes use h = size / 2 ... size / 16
  double min_angle_deg;
  double min_edge_ratio;
  double max_edge_ratio;
};

// Bounds chosen after measuring over h = size/2, /3, /4, /5, /6, /8, /11, /16, /23, /32 (the
// measured extremes are printed by MeshQualityAndBoundary), with margin:
//   square side 0.25:             min angle 24.12 deg (at h = size/8; 29-45 deg at the other h),
//                                 edges in [0.507, 1.522] h
//   rectangle 1 x 0.1 (aspect 10): min angle 24.12 deg (h = size/8), edges in [0.507, 1.522] h
//   equilateral triangle side 0.3: min angle 30.00 deg (h = size/2), edges in [0.577, 1.528] h
std::vector<Case> cases() {
  return {
      {"square", Polygon({{0, 0}, {0.25, 0}, {0.25, 0.25}, {0, 0.25}}), 0.25, 22.0, 0.45, 1.6},
      {"thin rectangle", Polygon({{0, 0}, {1.0, 0}, {1.0, 0.1}, {0, 0.1}}), 0.1, 22.0, 0.45, 1.6},
      {"triangle", Polygon({{0, 0}, {0.3, 0}, {0.15, 0.15 * sqrt3}}), 0.3, 28.0, 0.5, 1.6},
  };
}

// Edges held by one triangle only (the mesh boundary), as (low, high) node pairs.
std::vector<std::pair<int, int>> boundary_edges(const ParticleMesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (int t = 0; t < m.n_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.triangles(k, t), b = m.triangles((k + 1) % 3, t);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::vector<std::pair<int, int>> edges;
  for (const auto& [e, n] : count) {
    EXPECT_LE(n, 2);  // conforming: no edge in three triangles
    if (n == 1) edges.push_back(e);
  }
  return edges;
}

TEST(PolygonMesh, MeshQualityAndBoundary) {
  for (const Case& c : cases()) {
    const Polygon& p = c.polygon;
    double worst_angle = pi, worst_min_edge = 1e300, worst_max_edge = 0.0;
    for (int n : {2, 3, 4, 5, 6, 8, 11, 16, 23, 32}) {
      const double h = c.size / n;
      const ParticleMesh m = p.make_mesh(h);
      SCOPED_TRACE(std::string(c.name) + " h = size/" + std::to_string(n));
      // Area: the boundary nodes lie on the polygon and include its vertices, so the triangles
      // tile it exactly: round-off only, bounded by n_triangles eps |P| (measured at most
      // 1e-13 |P| with 2e4 triangles).
      EXPECT_NEAR(m.area(), p.area(), 1e-16 * m.n_triangles() * p.area());
      EXPECT_GT(m.min_signed_area(), 0.0);  // all counter-clockwise, none degenerate
      EXPECT_GT(m.min_signed_area(), 1e-3 * h * h);
      // Every node inside or on the polygon; the mesh boundary on the polygon, as long as it.
      const double tol = 1e-15 * p.bounding_radius();
      for (int i = 0; i < m.n_nodes(); ++i) EXPECT_LE(p.signed_distance(m.nodes.col(i)), tol);
      double boundary_length = 0.0;
      for (const auto& [a, b] : boundary_edges(m)) {
        EXPECT_NEAR(p.signed_distance(m.nodes.col(a)), 0.0, tol);
        EXPECT_NEAR(p.signed_distance(m.nodes.col(b)), 0.0, tol);
        EXPECT_NEAR(p.signed_distance(0.5 * (m.nodes.col(a) + m.nodes.col(b))), 0.0, tol);
        boundary_length += (m.nodes.col(a) - m.nodes.col(b)).norm();
      }
      EXPECT_NEAR(boundary_length, p.perimeter(), 1e-14 * p.perimeter());
      for (const auto& v : p.vertices()) {
        double nearest = 1e300;
        for (int i = 0; i < m.n_nodes(); ++i)
          nearest = std::min(nearest, (m.nodes.col(i) - v).norm());
        EXPECT_LT(nearest, tol);
      }
      // Node count about area / (sqrt(3) h^2 / 2) (one node per lattice cell) plus the
      // perimeter / h boundary nodes: within a factor 2.
      const double expected = p.area() / (0.5 * sqrt3 * h * h) + p.perimeter() / h;
      EXPECT_GT(m.n_nodes(), 0.5 * expected);
      EXPECT_LT(m.n_nodes(), 2.0 * expected + 4);
      EXPECT_GT(m.min_angle(), c.min_angle_deg * pi / 180.0);
      EXPECT_GT(m.min_edge(), c.min_edge_ratio * h);
      EXPECT_LT(m.max_edge(), c.max_edge_ratio * h);
      worst_angle = std::min(worst_angle, m.min_angle());
      worst_min_edge = std::min(worst_min_edge, m.min_edge() / h);
      worst_max_edge = std::max(worst_max_edge, m.max_edge() / h);
    }
    std::printf("[measured] %-15s min angle %.2f deg, edges in [%.3f, %.3f] h\n", c.name,
                worst_angle * 180.0 / pi, worst_min_edge, worst_max_edge);
  }
}

TEST(PolygonMesh, LargeSpacingGivesTheVertexFan) {
  // h above the polygon size: no lattice node, the centroid fanned to the vertices.
  const Polygon tri({{0, 0}, {0.3, 0}, {0.15, 0.15 * sqrt3}});
  const ParticleMesh m = tri.make_mesh(1.0);
  EXPECT_EQ(m.n_nodes(), 4);
  EXPECT_EQ(m.n_triangles(), 3);
  EXPECT_NEAR(m.area(), tri.area(), 1e-15);
  EXPECT_GT(m.min_signed_area(), 0.0);
}

// Moments of the mesh: area sum_T |T|, first moment sum_T |T| c_T (the centroid rule, exact for
// linear integrands), second moment sum_T |T|/6 (sum_a |x_a|^2 + sum_{a<b} x_a.x_b) (exact for
// quadratics on a triangle; it is r^T M r with M the P1 mass matrix |T|/12 (1 + delta_ab) the
// coupler assembles), and the vertex rule sum_T |T|/3 sum_a |x_a|^2 (the row-summed, lumped
// mass matrix), whose error is exactly sum_T |T| sum_edges |e|^2 / 12 > 0: O(h^2).
struct MeshMoments {
  double area = 0.0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  double second = 0.0;
  double second_lumped = 0.0;
};

MeshMoments moments(const ParticleMesh& m) {
  MeshMoments r;
  for (int t = 0; t < m.n_triangles(); ++t) {
    const Eigen::Vector2d a = m.nodes.col(m.triangles(0, t)), b = m.nodes.col(m.triangles(1, t)),
                          c = m.nodes.col(m.triangles(2, t));
    const double area = 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    r.area += area;
    r.first += area * (a + b + c) / 3.0;
    const double squares = a.squaredNorm() + b.squaredNorm() + c.squaredNorm();
    r.second += area / 6.0 * (squares + a.dot(b) + b.dot(c) + c.dot(a));
    r.second_lumped += area / 3.0 * squares;
  }
  return r;
}

TEST(PolygonMesh, QuadratureOfTheMomentsAndOrderOfTheLumpedRule) {
  for (const Case& c : cases()) {
    const Polygon& p = c.polygon;
    const double r = p.bounding_radius();
    std::vector<double> log_h, log_err;
    for (int n : {4, 8, 16, 32}) {
      const double h = c.size / n;
      const ParticleMesh m = p.make_mesh(h);
      const MeshMoments mm = moments(m);
      SCOPED_TRACE(std::string(c.name) + " h = size/" + std::to_string(n));
      // Exact rules: to round-off, n_triangles eps times the size of the terms (the body frame
      // has the centroid at the origin).
      const double round_off = 1e-16 * m.n_triangles();
      EXPECT_NEAR(mm.area, p.area(), round_off * p.area());
      EXPECT_NEAR(mm.first.norm(), 0.0, round_off * p.area() * r);
      EXPECT_NEAR(mm.second, p.polar_moment(), round_off * p.area() * r * r);
      // Lumped rule: error sum_T |T| sum_e |e|^2 / 12, |P| h^2 / 4 for equilateral triangles
      // of side h. Measured err / (|P| h^2) in [0.216, 0.389] (printed; 0.24-0.27 at h =
      // size/32), pairwise orders 1.57 to 2.85 (the boundary division round(L/h) and the
      // lattice's fit change with h), fitted orders 2.12 (square), 2.05 (rectangle), 2.17
      // (triangle). Bounds chosen after measuring, with margin.
      const double err = mm.second_lumped - p.polar_moment();
      const double ratio = err / (p.area() * h * h);
      std::printf("[measured] %-15s h = size/%-2d lumped J error %.3e, err/(|P| h^2) %.3f\n",
                  c.name, n, err, ratio);
      EXPECT_GT(ratio, 0.18);
      EXPECT_LT(ratio, 0.45);
      if (!log_h.empty()) {
        const double order = (log_err.back() - std::log(err)) / (log_h.back() - std::log(h));
        std::printf("[measured] %-15s   order %.3f\n", c.name, order);
        EXPECT_GT(order, 1.4);
        EXPECT_LT(order, 3.1);
      }
      log_h.push_back(std::log(h));
      log_err.push_back(std::log(err));
    }
    // Least-squares slope of log err against log h over the four meshes.
    const double mh = std::accumulate(log_h.begin(), log_h.end(), 0.0) / 4;
    const double me = std::accumulate(log_err.begin(), log_err.end(), 0.0) / 4;
    double sxy = 0.0, sxx = 0.0;
    for (int k = 0; k < 4; ++k) {
      sxy += (log_h[k] - mh) * (log_err[k] - me);
      sxx += (log_h[k] - mh) * (log_h[k] - mh);
    }
    std::printf("[measured] %-15s fitted order %.3f\n", c.name, sxy / sxx);
    EXPECT_NEAR(sxy / sxx, 2.0, 0.25) << c.name;
  }
}

}  // namespace
}  // namespace dlm::particles
