#pragma once
/// \file ParticleMeshOperators.hpp
/// P1 finite-element operators on a particle (Lagrange-multiplier) mesh, in world coordinates.
/// Vector fields on the mesh are stored component-blocked: [x_0..x_{n-1}, y_0..y_{n-1}].
///
/// - W, the scalar consistent mass matrix: int_P phi_i phi_j (so 1^T W f = int_P f exactly for
///   P1 f). DESIGN.md section 2: int_P f.v ~ (Pi f)^T W (Pi v).
/// - K, the deformation matrix: int_P D[phi_a] : D[phi_b] over vector hat functions (seed
///   Eqs. 19 and 30: int_P D[lambda]:D[v] = lambda^T K Pi v). Its kernel is exactly the rigid
///   motions on a connected mesh (dimension 3 in 2D).
/// - R, the rigid-motion basis at the nodes: columns (1,0), (0,1), (-(y - yc), x - xc).

#include <Eigen/Dense>
#include <Eigen/Sparse>

namespace dlm::coupler {

/// Area and constant gradients of the three P1 hat functions of a triangle (a, b, c).
struct P1Triangle {
  double area;
  Eigen::Matrix<double, 3, 2> grad;  ///< row a: grad phi_a, 1/cm
};
P1Triangle p1_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& c);

/// n x n consistent P1 mass matrix of the mesh (nodes 2 x n, triangles 3 x m, cm).
Eigen::SparseMatrix<double> particle_mass_matrix(const Eigen::Matrix2Xd& nodes,
                                                 const Eigen::Matrix3Xi& triangles);

/// n x n consistent P1 mass matrix of the mesh boundary (int over dP of phi_i phi_j, the edges
/// that belong to one triangle only), cm.
Eigen::SparseMatrix<double> boundary_mass_matrix(const Eigen::Matrix2Xd& nodes,
                                                 const Eigen::Matrix3Xi& triangles);

/// 2n x 2n matrix of int D[u]:D[v] (component-blocked), symmetric positive semi-definite.
Eigen::SparseMatrix<double> deformation_matrix(const Eigen::Matrix2Xd& nodes,
                                               const Eigen::Matrix3Xi& triangles);

/// 2n x 3 rigid-motion basis about `centre` (translation x, translation y, rotation).
Eigen::MatrixXd rigid_modes(const Eigen::Matrix2Xd& nodes, const Eigen::Vector2d& centre);

}  // namespace dlm::coupler
