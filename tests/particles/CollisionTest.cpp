// Collision response and the broad phase: registry, Glowinski and spring-dashpot formulas,
// action = reaction, torques, cell list = brute force.
#include "particles/CollisionForces.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/GlowinskiCollision.hpp"
#include "particles/ParticleSystem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dlm::particles {
namespace {

ParticleSpec disk(double x, double y, double r, double u = 0.0, double v = 0.0) {
  ParticleSpec s;
  s.shape.name = "disk";
  s.x = x;
  s.y = y;
  s.shape.parameters.set("radius", r);
  s.u = u;
  s.v = v;
  return s;
}

ParticleSpec ellipse(double x, double y, double a, double b, double theta) {
  ParticleSpec s;
  s.shape.name = "ellipse";
  s.x = x;
  s.y = y;
  s.shape.parameters.set("semi_major", a);
  s.shape.parameters.set("semi_minor", b);
  s.theta = theta;
  return s;
}

TEST(CollisionModel, RegistryAndFactory) {
  const auto& models = collision_registry().entries();
  ASSERT_EQ(models.size(), 4u);
  EXPECT_EQ(models[0].name, "glowinski");
  EXPECT_EQ(models[1].name, "spring-dashpot");
  EXPECT_EQ(models[2].name, "nonsmooth");
  EXPECT_EQ(models[3].name, "none");
  for (const auto& m : models) {
    const auto model = make_collision_model({m.name, {}});
    EXPECT_EQ(model->name(), m.name);
    EXPECT_EQ(model->has_forces(), m.info.has_forces);
    EXPECT_EQ(model->nonsmooth() != nullptr, m.info.impulses);
    EXPECT_FALSE(m.description.empty());
  }
  core::ModelChoice bad{"hertz", {}};
  try {
    make_collision_model(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("hertz"), std::string::npos);
    EXPECT_NE(msg.find("\"glowinski\", \"spring-dashpot\", \"nonsmooth\", \"none\""),
              std::string::npos);
  }
  bad.name = "spring-dashpot";
  bad.parameters.set("restitution", 1.5);
  EXPECT_THROW(make_collision_model(bad), std::invalid_argument);
}

TEST(CollisionModel, GlowinskiFormula) {
  const auto model = make_collision_model({"glowinski", core::Parameters{}
                                                            .set("range", 0.02)
                                                            .set("stiffness_particles", 1e-4)
                                                            .set("stiffness_walls", 0.5e-4)
                                                            .set("force_scale", 3.0)});
  const CollisionModel& g = *model;
  Contact c;
  c.gap = 0.005;
  // F = (c/eps_P) ((R_i + R_j + rho - d_ij)/rho)^2 with d_ij - R_i - R_j = gap.
  EXPECT_DOUBLE_EQ(g.normal_force(ContactInput{c, false, 1, 1, 0, 0}),
                   3.0 / 1e-4 * std::pow(0.015 / 0.02, 2));
  // Wall: mirror particle at gap 2 * 0.005.
  EXPECT_DOUBLE_EQ(g.normal_force(ContactInput{c, true, 1, 1, 0, 0}),
                   3.0 / 0.5e-4 * std::pow(0.01 / 0.02, 2));
  c.gap = 0.0200001;
  EXPECT_EQ(g.normal_force(ContactInput{c, false, 1, 1, 0, 0}), 0.0);
  c.gap = 0.0100001;
  EXPECT_EQ(g.normal_force(ContactInput{c, true, 1, 1, 0, 0}), 0.0);
}

TEST(CollisionForces, EqualAndOppositeAndTorqueFree_Disks) {
  ParticleOptions o;
  o.bodies = {disk(1.0, 1.0, 0.1), disk(1.21, 1.03, 0.1)};
  ParticleSystem sys(o);
  auto model = make_collision_model(o.collision);
  CollisionForces forces(sys, *model);
  Eigen::Matrix2Xd f;
  Eigen::VectorXd t;
  forces.compute(sys.positions(), sys.angles(), sys.velocities(), sys.angular_velocities(), f, t);
  EXPECT_GT(f.col(1).norm(), 0.0);
  EXPECT_EQ((f.col(0) + f.col(1)).norm(), 0.0);
  // Along the centre line, pushing apart.
  const Eigen::Vector2d d = sys.positions().col(1) - sys.positions().col(0);
  EXPECT_NEAR(std::abs(f.col(1).normalized().dot(d.normalized())), 1.0, 1e-15);
  EXPECT_GT(f.col(1).dot(d), 0.0);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[1], 0.0);
}

TEST(CollisionForces, EllipseTorqueAtWall) {
  ParticleOptions o;
  // Tilted ellipse near the bottom: the lowest point is off the vertical through the centre.
  const double th = 0.6, a = 0.2, b = 0.08;
  const double low =
      std::sqrt(a * a * std::pow(std::sin(th), 2) + b * b * std::pow(std::cos(th), 2));
  o.bodies = {ellipse(1.0, low + 0.005, a, b, th), ellipse(1.0, 4.0, a, b, 0.0)};
  o.bodies[1].y = b + 0.005;  // aligned: lowest point straight below the centre
  o.bodies[1].x = 1.5;
  ParticleSystem sys(o);
  auto model = make_collision_model(o.collision);
  CollisionForces forces(sys, *model);
  Eigen::Matrix2Xd f;
  Eigen::VectorXd t;
  forces.compute(sys.positions(), sys.angles(), sys.velocities(), sys.angular_velocities(), f, t);
  EXPECT_GT(f(1, 0), 0.0);  // pushed up
  EXPECT_NEAR(f(0, 0), 0.0, 1e-12 * f(1, 0));
  // Lowest point of the tilted ellipse lies to the right of the centre? torque = r x F != 0.
  EXPECT_GT(std::abs(t[0]), 1e-3 * f(1, 0) * a);
  EXPECT_NEAR(t[1], 0.0, 1e-12 * f(1, 1) * a);
  // Torque is (p - X) x F with p the contact point.
  const Eigen::Vector2d p_rel =
      Eigen::Vector2d(std::sin(th) * std::cos(th) * (b * b - a * a) / low, -low);
  EXPECT_NEAR(t[0], p_rel.x() * f(1, 0), 1e-9 * std::abs(t[0]));
}

TEST(CollisionForces, EllipsePairTorqueAndMomentum) {
  ParticleOptions o;
  o.collision.parameters.set("range", 0.2);  // the pair is about 0.05 apart
  o.bodies = {ellipse(1.0, 1.0, 0.2, 0.08, 0.4), ellipse(1.3, 1.1, 0.2, 0.08, -0.9)};
  ParticleSystem sys(o);
  auto model = make_collision_model(o.collision);
  CollisionForces forces(sys, *model);
  Eigen::Matrix2Xd f;
  Eigen::VectorXd t;
  forces.compute(sys.positions(), sys.angles(), sys.velocities(), sys.angular_velocities(), f, t);
  ASSERT_GT(f.col(1).norm(), 0.0);
  EXPECT_EQ((f.col(0) + f.col(1)).norm(), 0.0);
  EXPECT_GT(std::abs(t[0]), 1e-4 * f.col(0).norm() * 0.2);
  // Angular momentum about the origin is conserved: sum X x F + T = 0.
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  const double l = cross(sys.positions().col(0), f.col(0)) +
                   cross(sys.positions().col(1), f.col(1)) + t[0] + t[1];
  EXPECT_NEAR(l, 0.0, 1e-9 * f.col(0).norm());
}

TEST(CollisionForces, CellListEqualsBruteForceFor1000RandomBodies) {
  ParticleOptions o;
  o.lx = 4.0;
  o.ly = 4.0;
  o.collision.parameters.set("range", 0.02);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ux(0.1, 3.9), ur(0.02, 0.05), ua(0.0, 6.28), uv(-5.0, 5.0);
  for (int k = 0; k < 1000; ++k) {
    if (k % 10 == 3) {
      o.bodies.push_back(ellipse(ux(rng), ux(rng), 0.06, 0.03, ua(rng)));
    } else {
      o.bodies.push_back(disk(ux(rng), ux(rng), ur(rng), uv(rng), uv(rng)));
    }
  }
  for (const std::string name : {"glowinski", "spring-dashpot", "spring-dashpot friction"}) {
    o.collision.name = name.substr(0, name.find(' '));
    if (name == "spring-dashpot friction") o.collision.parameters.set("friction", 0.3);
    ParticleSystem sys(o);
    auto model = make_collision_model(o.collision);
    CollisionForces cells(sys, *model, true), brute(sys, *model, false);
    Eigen::Matrix2Xd f1, f2;
    Eigen::VectorXd t1, t2;
    cells.compute(sys.positions(), sys.angles(), sys.velocities(), sys.angular_velocities(), f1,
                  t1);
    brute.compute(sys.positions(), sys.angles(), sys.velocities(), sys.angular_velocities(), f2,
                  t2);
    EXPECT_GT(cells.diagnostics().n_contacts, 100) << name;  // random overlaps: many contacts
    EXPECT_EQ(cells.diagnostics().n_contacts, brute.diagnostics().n_contacts);
    // Bit-identical (same visiting order).
    EXPECT_TRUE((f1.array() == f2.array()).all()) << name;
    EXPECT_TRUE((t1.array() == t2.array()).all()) << name;
    // Total force of particle-particle contacts cancels; only walls remain.
  }
}

// The pair list kept between evaluations (Verlet skin) and the threaded sums (N >= 2000) give
// forces bit-identical to brute force after small moves (list reused) and large ones (list
// rebuilt), for any thread count.
TEST(CollisionForces, ReusedPairListAndThreadsEqualBruteForceAfterMoves) {
  ParticleOptions o;
  o.lx = 6.0;
  o.ly = 6.0;
  o.collision.parameters.set("range", 0.02);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> ux(0.2, 5.8), ur(0.02, 0.05), ua(0.0, 6.28), uv(-5.0, 5.0),
      jump(-0.002, 0.002), big(-0.05, 0.05);
  for (int k = 0; k < 3000; ++k) {
    if (k % 10 == 3) {
      o.bodies.push_back(ellipse(ux(rng), ux(rng), 0.06, 0.03, ua(rng)));
    } else {
      o.bodies.push_back(disk(ux(rng), ux(rng), ur(rng), uv(rng), uv(rng)));
    }
  }
  o.collision.name = "spring-dashpot";
  ParticleSystem sys(o);
  auto model = make_collision_model(o.collision);
  CollisionForces cells(sys, *model, true), brute(sys, *model, false);
  Eigen::Matrix2Xd x = sys.positions(), f1, f2;
  Eigen::VectorXd theta = sys.angles(), t1, t2;
#ifdef _OPENMP
  const int threads_before = omp_get_max_threads();
#endif
  for (int round = 0; round < 6; ++round) {
    if (round > 0) {
      for (int i = 0; i < sys.n_bodies(); ++i) {
        const double s =
            round % 3 == 0 ? big(rng) : jump(rng);  // round 3: beyond the skin (rebuild)
        x(0, i) = std::clamp(x(0, i) + s, 0.1, 5.9);
        x(1, i) = std::clamp(x(1, i) - s, 0.1, 5.9);
        theta[i] += 10.0 * s;
      }
    }
#ifdef _OPENMP
    omp_set_num_threads(1 + round % 3);
#endif
    cells.reset_diagnostics();
    brute.reset_diagnostics();
    cells.compute(x, theta, sys.velocities(), sys.angular_velocities(), f1, t1);
    brute.compute(x, theta, sys.velocities(), sys.angular_velocities(), f2, t2);
    EXPECT_GT(cells.diagnostics().n_contacts, 100) << round;
    EXPECT_EQ(cells.diagnostics().n_contacts, brute.diagnostics().n_contacts) << round;
    EXPECT_EQ(cells.diagnostics().body_i, brute.diagnostics().body_i) << round;
    EXPECT_EQ(cells.diagnostics().body_j, brute.diagnostics().body_j) << round;
    EXPECT_EQ(cells.diagnostics().min_gap, brute.diagnostics().min_gap) << round;
    EXPECT_TRUE((f1.array() == f2.array()).all()) << round;
    EXPECT_TRUE((t1.array() == t2.array()).all()) << round;
  }
#ifdef _OPENMP
  omp_set_num_threads(threads_before);
#endif
}

}  // namespace
}  // namespace dlm::particles
