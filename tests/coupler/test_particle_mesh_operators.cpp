// Particle-mesh operators: W integrates exactly, K's kernel is exactly the rigid motions.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "coupler/ParticleMeshOperators.hpp"
#include "particles/Disk.hpp"
#include "particles/Ellipse.hpp"

namespace {

using namespace dlm::coupler;

TEST(ParticleMeshOperators, MassMatrixIntegratesConstantsAndLinears) {
  const auto mesh = dlm::particles::Disk(0.1).make_mesh(1.0 / 64);
  const auto w = particle_mass_matrix(mesh.nodes, mesh.triangles);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(mesh.n_nodes());
  EXPECT_NEAR(one.dot(w * one), mesh.area(), 1e-15);
  // int_P x = 0 for a mesh centred on the origin (symmetric rings)
  const Eigen::VectorXd x = mesh.nodes.row(0).transpose();
  EXPECT_NEAR(one.dot(w * x), 0.0, 1e-15);
  // int_P x^2 of the P1 interpolant converges to pi r^4 / 4
  EXPECT_NEAR(x.dot(w * x), std::numbers::pi * 1e-4 / 4, 2e-2 * std::numbers::pi * 1e-4 / 4);
}

TEST(ParticleMeshOperators, BoundaryMassMatrixIntegratesOverThePerimeter) {
  // The traction coupling's boundary mass S: 1^T S 1 is the perimeter of the polygonal
  // boundary (converging to 2 pi r), the boundary's first moment is 0 for the centred disk,
  // and S lives on the boundary nodes only.
  const auto mesh = dlm::particles::Disk(0.1).make_mesh(1.0 / 64);
  const auto s = boundary_mass_matrix(mesh.nodes, mesh.triangles);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(mesh.n_nodes());
  double perimeter = 0.0, r_max = 0.0;
  for (int i = 0; i < mesh.n_nodes(); ++i) r_max = std::max(r_max, mesh.nodes.col(i).norm());
  int n_boundary = 0;
  for (int i = 0; i < mesh.n_nodes(); ++i) {
    const bool on_rim = mesh.nodes.col(i).norm() > r_max * (1 - 1e-9);
    n_boundary += on_rim;
    if (!on_rim) {
      EXPECT_EQ(s.col(i).norm(), 0.0) << "interior node " << i;
    }
  }
  perimeter = 2 * n_boundary * r_max * std::sin(std::numbers::pi / n_boundary);  // regular polygon
  EXPECT_NEAR(one.dot(s * one), perimeter, 1e-14);
  EXPECT_NEAR(perimeter, 2 * std::numbers::pi * 0.1, 1e-2 * 2 * std::numbers::pi * 0.1);
  const Eigen::VectorXd x = mesh.nodes.row(0).transpose();
  EXPECT_NEAR(one.dot(s * x), 0.0, 1e-15);
}

void expect_rigid_kernel(const dlm::particles::ParticleMesh& mesh, double theta) {
  Eigen::Matrix2d rot;
  rot << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  const Eigen::Matrix2Xd nodes = (rot * mesh.nodes).colwise() + Eigen::Vector2d(0.7, 3.1);
  const auto k = deformation_matrix(nodes, mesh.triangles);
  const auto r = rigid_modes(nodes, Eigen::Vector2d(0.7, 3.1));
  EXPECT_LT((k * r).norm(), 1e-10 * Eigen::MatrixXd(k).norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(k),
                                                           Eigen::EigenvaluesOnly);
  const auto& ev = eig.eigenvalues();
  const double scale = ev.maxCoeff();
  int n_zero = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) n_zero += std::abs(ev[i]) < 1e-12 * scale;
  EXPECT_EQ(n_zero, 3) << "kernel of K must be exactly the 3 rigid motions";
  EXPECT_GT(ev[3], 1e-8 * scale);            // the 4th eigenvalue is clearly non-zero
  EXPECT_GT(ev.minCoeff(), -1e-12 * scale);  // positive semi-definite
}

TEST(ParticleMeshOperators, DeformationMatrixKernelIsRigidMotionsOnDisk) {
  expect_rigid_kernel(dlm::particles::Disk(0.1).make_mesh(1.0 / 64), 0.3);
}

TEST(ParticleMeshOperators, DeformationMatrixKernelIsRigidMotionsOnEllipse) {
  expect_rigid_kernel(dlm::particles::Ellipse(0.2, 0.08).make_mesh(1.0 / 48), 1.1);
}

TEST(ParticleMeshOperators, DeformationMatrixGivesStrainEnergyOfAShear) {
  // u = (gamma y, 0): D:D = gamma^2 / 2 everywhere, so u^T K u = |P| gamma^2 / 2 exactly (P1).
  const auto mesh = dlm::particles::Disk(0.1).make_mesh(1.0 / 64);
  const auto k = deformation_matrix(mesh.nodes, mesh.triangles);
  const Eigen::Index n = mesh.n_nodes();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2 * n);
  u.head(n) = 3.0 * mesh.nodes.row(1).transpose();
  EXPECT_NEAR(u.dot(k * u), mesh.area() * 9.0 / 2.0, 1e-12);
}

}  // namespace
