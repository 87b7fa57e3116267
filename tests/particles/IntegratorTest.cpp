// Particle integrators: registry, free flight and constant forces exact, Eq. 27, the verbatim
// seed variant, stiff contacts (substep failure detected, cvode stable and accurate),
// exceptions across the CVODE boundary.
#include "particles/CollisionForces.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/CvodeIntegrator.hpp"
#include "particles/ParticleFailure.hpp"
#include "particles/ParticleIntegrator.hpp"
#include "particles/ParticleSystem.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dlm::particles {
namespace {

ParticleSpec body(const std::string& shape, double x, double y, double u, double v) {
  ParticleSpec s;
  s.shape.name = shape;
  s.x = x;
  s.y = y;
  s.u = u;
  s.v = v;
  s.shape.parameters.set("radius", 0.1);
  s.shape.parameters.set("semi_major", 0.15);
  s.shape.parameters.set("semi_minor", 0.07);
  s.theta = 0.3;
  s.omega = 2.0;
  return s;
}

// A constant upward force f on every body, exerted "by the bottom wall" (range covers the box).
class ConstantLift final : public CollisionModel {
 public:
  explicit ConstantLift(double f) : f_(f) {}
  std::string name() const final { return "test-lift"; }
  double range() const final { return 1e3; }
  double normal_force(const ContactInput& in) const final {
    return in.wall && in.contact.normal.y() < -0.5 ? f_ : 0.0;
  }

 private:
  double f_;
};

class Throwing final : public CollisionModel {
 public:
  std::string name() const final { return "test-throw"; }
  double range() const final { return 1e3; }
  double normal_force(const ContactInput&) const final { throw std::logic_error("from rhs"); }
};

IntegratorOptions integrator(const std::string& name, int k = 10) {
  IntegratorOptions o;
  o.model.name = name;
  if (name == "substep") o.model.parameters.set("substeps", k);
  if (name == "cvode") o.model.parameters.set("rtol", 1e-10).set("atol", 1e-12);
  return o;
}

TEST(ParticleIntegrator, RegistryAndFactory) {
  const auto& all = integrator_registry().entries();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "substep");
  EXPECT_EQ(all[1].name, "cvode");
  EXPECT_EQ(make_particle_integrator(integrator("cvode"))->name(), "cvode");
  IntegratorOptions bad;
  bad.model.name = "rk4";
  try {
    make_particle_integrator(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"substep\", \"cvode\""), std::string::npos);
  }
  bad = integrator("substep", 0);
  EXPECT_THROW(make_particle_integrator(bad), std::invalid_argument);
}

class IntegratorExactness : public ::testing::TestWithParam<std::string> {};

TEST_P(IntegratorExactness, FreeFlightAndConstantForces) {
  ParticleOptions o;
  o.bodies = {body("disk", 1.0, 4.0, 3.0, -2.0), body("ellipse", 0.7, 2.0, -1.0, 0.5)};
  ParticleSystem sys(o);
  const Eigen::Matrix2Xd u = sys.velocities();
  Eigen::Matrix2Xd u_prev = u;
  u_prev.row(0).array() += 0.4;  // Vbar = (U^n + U^{n-1})/2 differs from U^n
  const Eigen::VectorXd w = sys.angular_velocities(), w_prev = 0.5 * w;
  const double dt = 0.01;
  const Eigen::Matrix2Xd v_bar = 0.5 * (u + u_prev);
  const Eigen::VectorXd w_bar = 0.5 * (w + w_prev);
  auto integ = make_particle_integrator(integrator(GetParam(), 7));
  // substep: exact to round-off; cvode: exact to its tolerances (rtol 1e-10 of |X| ~ 4 cm).
  const double tol_x = GetParam() == "substep" ? 1e-12 : 1e-8;
  const double tol_a = 2.0 * tol_x / (dt * dt);  // Eq. 27 amplifies position errors by 2/dt^2

  // 1. Free flight, no external force: X + Vbar dt, A_c = 0.
  {
    auto none = make_collision_model({"none", {}});
    CollisionForces forces(sys, *none);
    const StepResult r = integ->step(
        sys, forces, StepInput{0.0, 0, dt, sys.positions(), sys.angles(), u, u_prev, w, w_prev});
    EXPECT_LT((r.x - (sys.positions() + v_bar * dt)).norm(), tol_x);
    EXPECT_LT((r.theta - (sys.angles() + w_bar * dt)).norm(), tol_x);
    EXPECT_LT(r.collision_acceleration.norm(), tol_a);
    EXPECT_LT(r.collision_velocity_change.norm(), tol_a * dt);
  }
  // 2. Constant external acceleration (dry gravity): X + Vbar dt + g dt^2/2, A_c = 0.
  {
    auto none = make_collision_model({"none", {}});
    CollisionForces forces(sys, *none);
    StepInput in{0.0, 0, dt, sys.positions(), sys.angles(), u, u_prev, w, w_prev};
    in.external_acceleration = {0.0, -981.0};
    const StepResult r = integ->step(sys, forces, in);
    Eigen::Matrix2Xd exact = sys.positions() + v_bar * dt;
    exact.row(1).array() -= 0.5 * 981.0 * dt * dt;
    EXPECT_LT((r.x - exact).norm(), tol_x);
    EXPECT_LT(r.collision_acceleration.norm(), tol_a);
  }
  // 3. Constant collision force f: X + Vbar dt + (f/M) dt^2/2, A_c = f/M (Eq. 27), dV_c = f dt/M.
  {
    const double f = 2.5;
    ConstantLift lift(f);
    CollisionForces forces(sys, lift);
    const StepResult r = integ->step(
        sys, forces, StepInput{0.0, 0, dt, sys.positions(), sys.angles(), u, u_prev, w, w_prev});
    for (int i = 0; i < 2; ++i) {
      const double a = f / sys.masses()[i];
      EXPECT_NEAR(r.x(1, i), sys.positions()(1, i) + v_bar(1, i) * dt + 0.5 * a * dt * dt, tol_x);
      EXPECT_NEAR(r.collision_acceleration(1, i), a, tol_a);
      EXPECT_NEAR(r.collision_velocity_change(1, i), a * dt, tol_a * dt);
      EXPECT_NEAR(r.collision_acceleration(0, i), 0.0, tol_a);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, IntegratorExactness, ::testing::Values("substep", "cvode"));

TEST(SubstepIntegrator, SeedVerbatimDividesAConstantForceByK) {
  // Eqs. 25-26 letter for letter: K sub-steps of h^2/2 each give F dt^2/(2 M K).
  ParticleOptions o;
  o.bodies = {body("disk", 1.0, 4.0, 0.0, 1.0)};
  ParticleSystem sys(o);
  ConstantLift lift(1.0);
  CollisionForces forces(sys, lift);
  for (int k : {1, 4, 10}) {
    IntegratorOptions io = integrator("substep", k);
    io.model.parameters.set("seed_verbatim", true);
    auto integ = make_particle_integrator(io);
    const double dt = 0.01;
    const StepResult r = integ->step(
        sys, forces,
        StepInput{0.0, 0, dt, sys.positions(), sys.angles(), sys.velocities(), sys.velocities(),
                  sys.angular_velocities(), sys.angular_velocities()});
    const double a = 1.0 / sys.masses()[0];
    EXPECT_NEAR(r.x(1, 0), 4.0 + dt + 0.5 * a * dt * dt / k, 1e-13);
    EXPECT_NEAR(r.collision_acceleration(1, 0), a / k, 1e-8 * a);  // Eq. 27
  }
}

// Two disks closing head-on at 20 cm/s under a stiff Glowinski force (eps_P = 1e-6): contact
// frequency about 7e4 rad/s, so h omega = 7 with K = 10 at dt = 1 ms.
ParticleOptions stiff_pair() {
  ParticleOptions o;
  o.gravity = {0.0, 0.0};
  o.collision.name = "glowinski";
  o.collision.parameters.set("range", 0.02);
  o.collision.parameters.set("stiffness_particles", 1e-6);
  o.collision.parameters.set("force_scale", 0.0314159 * 981.0);  // weight scale (gravity is off)
  ParticleSpec a = body("disk", 0.85, 4.0, 10.0, 0.0), b = body("disk", 1.15, 4.0, -10.0, 0.0);
  a.density = b.density = 1.0;
  a.omega = b.omega = 0.0;
  o.bodies = {a, b};
  return o;
}

// Relative velocity after n_steps of dt with the given integrator (state carried as DryDynamics
// does: Vbar = U^n).
Eigen::Matrix2Xd run_pair(const IntegratorOptions& io, double dt, int n_steps,
                          Eigen::Matrix2Xd* x_out = nullptr) {
  ParticleOptions o = stiff_pair();
  ParticleSystem sys(o);
  auto model = make_collision_model(o.collision);
  CollisionForces forces(sys, *model);
  auto integ = make_particle_integrator(io);
  for (int n = 0; n < n_steps; ++n) {
    const StepResult r = integ->step(
        sys, forces,
        StepInput{n * dt, n, dt, sys.positions(), sys.angles(), sys.velocities(), sys.velocities(),
                  sys.angular_velocities(), sys.angular_velocities()});
    sys.velocities() += r.collision_velocity_change;
    sys.positions() = r.x;
    sys.angles() = r.theta;
  }
  if (x_out) *x_out = sys.positions();
  return sys.velocities();
}

TEST(StiffContact, SubstepWithSmallKFailsLoudly) {
  for (int k : {1, 2, 5, 10}) {
    try {
      run_pair(integrator("substep", k), 1e-3, 20);
      FAIL() << "substep K = " << k << " should have failed";
    } catch (const ParticleFailure& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("particle"), std::string::npos);
      EXPECT_NE(msg.find("step"), std::string::npos);
      EXPECT_FALSE(e.bodies().empty());
      EXPECT_GE(e.step(), 1);
    }
  }
}

TEST(StiffContact, CvodeStableAndMatchesConvergedReference) {
  const double dt = 1e-3;
  const int n_steps = 20;
  Eigen::Matrix2Xd x_ref, x_cv;
  // Reference: substep converged in K (h omega about 0.01).
  const Eigen::Matrix2Xd u_ref = run_pair(integrator("substep", 2000), dt, n_steps, &x_ref);
  const Eigen::Matrix2Xd u_half = run_pair(integrator("substep", 1000), dt, n_steps);
  // Second order in h: halving h divides the error by 4 (measured 1.56e-4 -> 2.24e-5 at K =
  // 1000 -> 2000 for |u + 10|).
  ASSERT_LT((u_ref - u_half).norm(), 1e-3);
  // Elastic rebound: velocities reversed.
  EXPECT_NEAR(u_ref(0, 0), -10.0, 1e-4);
  EXPECT_NEAR(u_ref(0, 1), 10.0, 1e-4);
  IntegratorOptions io = integrator("cvode");
  const Eigen::Matrix2Xd u_cv = run_pair(io, dt, n_steps, &x_cv);
  // cvode (rtol 1e-10) is closer to the exact elastic rebound than the K = 2000 reference.
  EXPECT_NEAR(u_cv(0, 0), -10.0, 1e-6);
  EXPECT_LT((u_cv - u_ref).norm(), 1e-4);
  EXPECT_LT((x_cv - x_ref).norm(), 1e-6);
  // Momentum is conserved.
  EXPECT_NEAR(u_cv(0, 0) + u_cv(0, 1), 0.0, 1e-9);
}

TEST(CvodeIntegrator, ExceptionInRightHandSideIsRethrownAfterCvode) {
  ParticleOptions o;
  o.bodies = {body("disk", 1.0, 4.0, 0.0, 0.0)};
  ParticleSystem sys(o);
  Throwing model;
  CollisionForces forces(sys, model);
  auto integ = make_particle_integrator(integrator("cvode"));
  StepInput in{0.0,
               0,
               1e-3,
               sys.positions(),
               sys.angles(),
               sys.velocities(),
               sys.velocities(),
               sys.angular_velocities(),
               sys.angular_velocities()};
  EXPECT_THROW(integ->step(sys, forces, in), std::logic_error);
  // Usable again afterwards.
  auto none = make_collision_model({"none", {}});
  CollisionForces free_forces(sys, *none);
  EXPECT_NO_THROW(integ->step(sys, free_forces, in));
}

TEST(CvodeIntegrator, GmresMatchesDense) {
  IntegratorOptions dense = integrator("cvode"), gmres = integrator("cvode");
  gmres.model.parameters.set("linear_solver", "gmres");
  const Eigen::Matrix2Xd u_d = run_pair(dense, 1e-3, 20), u_g = run_pair(gmres, 1e-3, 20);
  EXPECT_LT((u_d - u_g).norm(), 1e-4);
}

}  // namespace
}  // namespace dlm::particles
