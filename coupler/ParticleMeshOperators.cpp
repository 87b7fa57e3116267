#include "coupler/ParticleMeshOperators.hpp"

#include <map>
#include <vector>

namespace dlm::coupler {

P1Triangle p1_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& c) {
  const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  P1Triangle t;
  t.area = 0.5 * std::abs(det);
  // grad phi_a = perp(opposite edge) / det (standard P1 formula).
  t.grad << (b.y() - c.y()), (c.x() - b.x()), (c.y() - a.y()), (a.x() - c.x()), (a.y() - b.y()),
      (b.x() - a.x());
  t.grad /= det;
  return t;
}

Eigen::SparseMatrix<double> particle_mass_matrix(const Eigen::Matrix2Xd& nodes,
                                                 const Eigen::Matrix3Xi& triangles) {
  const Eigen::Index n = nodes.cols();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(9 * triangles.cols());
  for (Eigen::Index e = 0; e < triangles.cols(); ++e) {
    const auto tri = p1_triangle(nodes.col(triangles(0, e)), nodes.col(triangles(1, e)),
                                 nodes.col(triangles(2, e)));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)  // int phi_a phi_b = |T| (1 + delta_ab) / 12
        t.emplace_back(triangles(a, e), triangles(b, e), tri.area * (a == b ? 2.0 : 1.0) / 12.0);
  }
  Eigen::SparseMatrix<double> w(n, n);
  w.setFromTriplets(t.begin(), t.end());
  return w;
}

Eigen::SparseMatrix<double> deformation_matrix(const Eigen::Matrix2Xd& nodes,
                                               const Eigen::Matrix3Xi& triangles) {
  const Eigen::Index n = nodes.cols();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(36 * triangles.cols());
  for (Eigen::Index e = 0; e < triangles.cols(); ++e) {
    const auto tri = p1_triangle(nodes.col(triangles(0, e)), nodes.col(triangles(1, e)),
                                 nodes.col(triangles(2, e)));
    // For u = phi_a e_i: D[u] = (e_i grad phi_a^T + grad phi_a e_i^T) / 2, so
    // D[phi_a e_i] : D[phi_b e_j] = (delta_ij g_a.g_b + g_a,j g_b,i) / 2.
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double gg = tri.grad.row(a).dot(tri.grad.row(b));
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) {
            const double v =
                0.5 * ((i == j ? gg : 0.0) + tri.grad(a, j) * tri.grad(b, i)) * tri.area;
            t.emplace_back(i * n + triangles(a, e), j * n + triangles(b, e), v);
          }
      }
  }
  Eigen::SparseMatrix<double> k(2 * n, 2 * n);
  k.setFromTriplets(t.begin(), t.end());
  return k;
}

Eigen::MatrixXd rigid_modes(const Eigen::Matrix2Xd& nodes, const Eigen::Vector2d& centre) {
  const Eigen::Index n = nodes.cols();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(2 * n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    r(i, 0) = 1.0;
    r(n + i, 1) = 1.0;
    r(i, 2) = -(nodes(1, i) - centre.y());  // omega x r = (-omega ry, omega rx)
    r(n + i, 2) = nodes(0, i) - centre.x();
  }
  return r;
}

}  // namespace dlm::coupler

namespace dlm::coupler {

Eigen::SparseMatrix<double> boundary_mass_matrix(const Eigen::Matrix2Xd& nodes,
                                                 const Eigen::Matrix3Xi& triangles) {
  std::map<std::pair<int, int>, int> count;  // edge (low, high) -> triangles holding it
  for (Eigen::Index t = 0; t < triangles.cols(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int a = triangles(e, t), b = triangles((e + 1) % 3, t);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& [edge, c] : count) {
    if (c != 1) continue;
    const double len = (nodes.col(edge.first) - nodes.col(edge.second)).norm();
    t.emplace_back(edge.first, edge.first, len / 3.0);  // 1D P1 mass: len/6 [2 1; 1 2]
    t.emplace_back(edge.second, edge.second, len / 3.0);
    t.emplace_back(edge.first, edge.second, len / 6.0);
    t.emplace_back(edge.second, edge.first, len / 6.0);
  }
  Eigen::SparseMatrix<double> s(nodes.cols(), nodes.cols());
  s.setFromTriplets(t.begin(), t.end());
  return s;
}

}  // namespace dlm::coupler
