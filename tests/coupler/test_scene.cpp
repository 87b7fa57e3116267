// Scene tests with the real fluid and particle modules (short, coarse): what a scene builds,
// density-matched bodies (no special case), neutral disk in Couette flow, solver agreement,
// torque on an ellipse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "coupler/Scene.hpp"
#include "fluid/FluidSolver.hpp"
#include "particles/ParticleSystem.hpp"

namespace {

using namespace dlm;

coupler::SceneOptions channel(double h, double hp, double end) {
  coupler::SceneOptions s;
  s.time = {0.0, end, 0.01};
  fluid::FluidOptions f;
  f.lx = 2.0;
  f.ly = 4.0;
  f.h = h;
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = 2.0;
  p.ly = 4.0;
  p.mesh_h = hp;
  p.collision.parameters.set("range", hp);
  p.collision.parameters.set("force_scale", 0.3082);
  particles::ParticleSpec b;
  b.x = 1.0;
  b.y = 3.0;
  p.bodies = {b};
  s.particles = p;
  return s;
}

void run(coupler::Scene& scene, int n) {
  for (int i = 0; i < n; ++i) scene.step();
}

TEST(Scene, BuildsOnlyWhatTheSceneNeeds) {
  auto s = channel(1.0 / 16, 1.0 / 16, 0.1);
  auto pure = s;
  pure.particles.reset();
  coupler::Scene fluid_only(pure);
  EXPECT_TRUE(fluid_only.has_fluid());
  EXPECT_FALSE(fluid_only.has_particles());
  const auto has = [](const coupler::Scene& scene, const std::string& line) {
    for (const auto& m : scene.modules())
      if (m.rfind(line, 0) == 0) return true;
    return false;
  };
  EXPECT_EQ(fluid_only.modules()[0].rfind("fluid: newtonian", 0), 0u);
  EXPECT_TRUE(has(fluid_only, "not built: particles, collisions, rigidity step"));
  EXPECT_TRUE(has(fluid_only, "not built: polymer stress and conformation field"));
  EXPECT_FALSE(has(fluid_only, "fluid fields: velocity (2 per node), pressure (2h mesh), conf"));
  EXPECT_EQ(fluid_only.modules(), coupler::plan_scene(pure)) << "check lists what run builds";

  auto dry = s;
  dry.fluid.reset();
  coupler::Scene particles_only(dry);
  EXPECT_FALSE(particles_only.has_fluid());
  for (const auto& m : particles_only.modules()) {
    if (m.rfind("not built", 0) != 0) {
      EXPECT_EQ(m.find("rigidity"), std::string::npos);
    }
  }

  coupler::Scene both(s);
  bool rigidity = false, single = false;
  for (const auto& m : both.modules()) {
    rigidity =
        rigidity ||
        m.rfind(
            "rigidity: uzawa-cg, auto coupling, traction share 0.0609839 (Archimedes number 784.8",
            0) == 0;
    single = single || m.find("no neighbour search") != std::string::npos;
  }
  EXPECT_TRUE(rigidity);
  EXPECT_TRUE(single) << "one body needs no neighbour search";
  EXPECT_TRUE(has(particles_only, "not built: fluid, projection, rigidity step"));
  EXPECT_EQ(both.modules(), coupler::plan_scene(s));
}

TEST(Scene, DensityMatchedDiskAtRestStaysAtRestUnderGravity) {
  // rho_s = rho_f: the seed's point is that Eq. 30 needs no special case. In hydrostatic
  // balance the body must add nothing: the fluid velocity differs from that of the same scene
  // without the body by less than that scene's own noise (~3e-7 cm/s, the Stokes solver
  // tolerance; measured difference 2e-8), and the body moves no faster than that noise.
  auto s = channel(1.0 / 24, 1.0 / 16, 0.2);
  s.particles->bodies[0].density = 1.0;
  auto pure = s;
  pure.particles.reset();
  coupler::Scene scene(s), reference(pure);
  run(scene, 20);
  run(reference, 20);
  const double noise = reference.fluid().velocity_x().cwiseAbs().maxCoeff() +
                       reference.fluid().velocity_y().cwiseAbs().maxCoeff();
  EXPECT_LT((scene.fluid().velocity_x() - reference.fluid().velocity_x()).cwiseAbs().maxCoeff(),
            noise);
  EXPECT_LT((scene.fluid().velocity_y() - reference.fluid().velocity_y()).cwiseAbs().maxCoeff(),
            noise);
  EXPECT_LT(scene.particles().velocities().col(0).norm(), noise);
  EXPECT_LT(noise, 1e-6);
}

TEST(Scene, NeutralDiskInCouetteRotatesAtHalfTheShearRateAndStaysAtMidGap) {
  // configs/neutral_disk_couette.json, shortened: u = 2 y between walls at y = 0 and 1, so
  // gamma = 2/s; a freely suspended disk at low Re rotates at -gamma/2 (Jeffery 1922 for a
  // circle) slowed by the walls at 5 radii to 0.97744 of it (k = 0.2, Stokes flow: the
  // body-fitted finite elements of scripts/channel_cylinder_reference.py --couette, N = 96 and
  // 192 agree to 1e-5), and stays at mid-gap by symmetry. The held coupling (chosen: auto does
  // not hold a neutral body) gives it within 1 % over the last 0.2 s (the held nodes' staircase
  // makes omega jitter by +-3 % step to step; the traction/split step gives -1.0043, +2.8 %).
  coupler::SceneOptions s;
  s.time = {0.0, 1.0, 0.01};
  fluid::FluidOptions f;
  f.lx = 6.0;
  f.ly = 1.0;
  f.h = 1.0 / 48;
  f.viscosity = 1.0;
  f.alpha = 1.0;  // the reader's default for this scene (io/SceneConfig.cpp)
  f.beta = 0.0;
  f.walls[static_cast<int>(fluid::Side::top)].u = 2.0;
  f.walls[static_cast<int>(fluid::Side::left)] = {2.0, 0.0, "linear"};
  f.walls[static_cast<int>(fluid::Side::right)] = {2.0, 0.0, "linear"};
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = 6.0;
  p.ly = 1.0;
  p.mesh_h = 1.0 / 32;
  p.collision.parameters.set("range", 1.0 / 32);
  particles::ParticleSpec b;
  b.x = 1.5;
  b.y = 0.5;
  b.density = 1.0;
  p.bodies = {b};
  s.particles = p;
  s.rigidity.solver = "direct";
  s.rigidity.coupling = "held";
  coupler::Scene scene(s);
  run(scene, 80);
  double omega = 0.0;
  for (int n = 0; n < 20; ++n) {
    scene.step();
    omega += scene.particles().angular_velocities()[0] / 20;
  }
  std::printf("neutral disk in Couette flow: omega %.5f (mean over 0.8 ... 1 s), reference %.5f\n",
              omega, -0.97744);
  EXPECT_NEAR(omega / -0.97744, 1.0, 0.01) << "omega = " << omega;
  EXPECT_NEAR(scene.particles().positions()(1, 0), 0.5, 2e-3);
  EXPECT_NEAR(scene.particles().velocities()(0, 0), 1.0, 0.02);  // the mid-gap fluid speed
  EXPECT_LT(scene.max_rigidity_residual(), 1e-10);
}

TEST(Scene, UzawaCgAndDirectGiveTheSameTrajectory) {
  auto s = channel(1.0 / 32, 1.0 / 24, 0.2);
  particles::ParticleSpec b2 = s.particles->bodies[0];
  b2.y = 2.7;
  s.particles->bodies.push_back(b2);
  auto d = s;
  d.rigidity.solver = "direct";
  s.rigidity.tol = 1e-12;
  coupler::Scene uzawa(s), direct(d);
  run(uzawa, 20);
  run(direct, 20);
  const double diff = (uzawa.particles().positions() - direct.particles().positions()).norm();
  EXPECT_LT(diff, 1e-9);
  EXPECT_LT((uzawa.particles().velocities() - direct.particles().velocities()).norm(), 1e-7);
  EXPECT_LT(uzawa.max_rigidity_residual(), 1e-9);
  EXPECT_GT(uzawa.rigidity_iterations(), 20);  // it did iterate
}

TEST(Scene, LightAndHeavyBodiesStayStableAndRigid) {
  for (double rho : {0.5, 2.0, 10.0}) {
    auto s = channel(1.0 / 32, 1.0 / 24, 0.2);
    s.particles->bodies[0].density = rho;
    coupler::Scene scene(s);
    run(scene, 10);
    const double v = scene.particles().velocities()(1, 0);
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_EQ(v<0, rho> 1.0) << rho;  // sinks when heavier, rises when lighter
    EXPECT_LT(scene.max_rigidity_residual(), 1e-8) << rho;
  }
}

TEST(Scene, TiltedEllipseFeelsATorque) {
  auto s = channel(1.0 / 32, 1.0 / 24, 0.3);
  auto& b = s.particles->bodies[0];
  b.shape.name = "ellipse";
  b.shape.parameters.set("semi_major", 0.2);
  b.shape.parameters.set("semi_minor", 0.1);
  b.theta = std::atan(1.0);
  coupler::Scene scene(s);
  run(scene, 30);
  EXPECT_GT(std::abs(scene.particles().angular_velocities()[0]), 1e-3);
  EXPECT_GT(std::abs(scene.particles().angles()[0] - std::atan(1.0)), 1e-4);
}

}  // namespace

namespace {

TEST(Scene, OldroydBStressIsZeroInsideTheBodyAndAbsentForNewtonian) {
  auto s = channel(1.0 / 32, 1.0 / 24, 0.1);
  coupler::Scene newtonian(s);
  EXPECT_EQ(newtonian.fluid().state().rheology.size(), 0u);  // no viscoelastic storage at all
  EXPECT_EQ(newtonian.fluid().rheology().memory_bytes(), 0u);
  s.fluid->rheology.name = "oldroyd-b";
  s.fluid->viscosity = 0.3;
  coupler::Scene scene(s);
  const auto listed = [&](const std::string& line) {
    return std::find(scene.modules().begin(), scene.modules().end(), line) != scene.modules().end();
  };
  EXPECT_TRUE(listed(
      "fluid fields: velocity (2 per node), pressure (2h mesh), conformation tensor (3 per node)"));
  EXPECT_TRUE(listed("polymer stress: zero inside the bodies (solid indicator per step)"));
  run(scene, 10);
  const auto c = scene.fluid().state().rheology;
  const auto& mesh = scene.fluid().mesh();
  ASSERT_EQ(c.size(), 3u * static_cast<std::size_t>(mesh.n_nodes()));
  // the fluid node nearest the body centre: C = I (no polymer stress in the rigid body)
  const Eigen::Vector2d x = scene.particles().positions().col(0);
  const int centre = mesh.node_id(static_cast<int>(std::lround(x.x() / mesh.h())),
                                  static_cast<int>(std::lround(x.y() / mesh.h())));
  EXPECT_NEAR(c[3 * centre], 1.0, 1e-12);
  EXPECT_NEAR(c[3 * centre + 1], 0.0, 1e-12);
  EXPECT_NEAR(c[3 * centre + 2], 1.0, 1e-12);
  // around the moving body the polymer is deformed
  double deformed = 0.0;
  for (int n = 0; n < mesh.n_nodes(); ++n)
    deformed = std::max(
        deformed, std::abs(c[3 * n] - 1.0) + std::abs(c[3 * n + 1]) + std::abs(c[3 * n + 2] - 1.0));
  EXPECT_GT(deformed, 1e-4);
  EXPECT_LT(scene.max_rigidity_residual(), 1e-8);
}

}  // namespace

namespace {

// Issue 12, the viscous regime: a disk (r = 0.1, rho_s = 1.1) on the centre line of a closed
// 1 x 3 cm channel of eta = 10 (Re ~ 0.004, nu dt / h^2 = 230 at dt = 0.01, h = 1/48), whose
// drag is Faxen's for a cylinder midway between plane walls (Happel & Brenner 1965):
// F = 4 pi eta U / (ln(W/d) - 0.9157 + 1.7244 k^2 - 1.7302 k^4 + 2.4056 k^6 - 4.5913 k^8).
double stokes_settling_speed(const std::string& coupling, double alpha, double dt, int n) {
  coupler::SceneOptions s;
  s.time = {0.0, 0.1, dt};
  fluid::FluidOptions f;
  f.lx = 1.0;
  f.ly = 3.0;
  f.h = 1.0 / n;
  f.viscosity = 10.0;
  f.alpha = alpha;
  f.beta = 1.0 - alpha;
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = 1.0;
  p.ly = 3.0;
  p.mesh_h = 1.5 / n;
  p.collision.parameters.set("range", 1.5 / n);
  particles::ParticleSpec b;
  b.x = 0.5;
  b.y = 1.5;
  b.shape.parameters.set("radius", 0.1);
  b.density = 1.1;
  p.bodies = {b};
  s.particles = p;
  s.rigidity.coupling = coupling;
  coupler::Scene scene(s);
  run(scene, static_cast<int>(std::lround(0.1 / dt)));
  EXPECT_LT(scene.max_rigidity_residual(), 1e-9);
  return -scene.particles().velocities()(1, 0);
}

/// Faxen's drag on a cylinder of radius a midway between plane walls w apart is
/// 4 pi eta U / den (Happel & Brenner 1965).
double faxen_denominator(double a, double w) {
  const double k = 2.0 * a / w;
  return std::log(w / (2.0 * a)) - 0.9157 + 1.7244 * std::pow(k, 2) - 1.7302 * std::pow(k, 4) +
         2.4056 * std::pow(k, 6) - 4.5913 * std::pow(k, 8);
}

double faxen_speed(double drho, double g, double a, double w, double eta) {
  return drho * g * a * a * faxen_denominator(a, w) / (4.0 * eta);  // F = drho g pi a^2
}

TEST(Scene, TractionAndHeldCouplingsGiveTheStokesDragIndependentOfDt) {
  // Both converge to Faxen's speed at first order in h and do not depend on dt; the seed's
  // split step is set by the buoyancy impulse per step instead.
  //  - traction (alpha = 1): the fictitious-domain boundary; measured at 18faab2: -6.8 % at
  //    h = 1/48 (4.8 cells per radius), -3.2 % at 1/96, dt 0.01 vs 0.0025 within 0.06 %, split
  //    50x too fast; the bounds below were set after measuring, with a margin of about 1.5x;
  //  - held (Scene.hpp: the fluid inside the body held rigid in the Stokes sub-step at the
  //    velocity whose hold balances the buoyant weight, the rigid body's drag): the held nodes
  //    are a staircase inside the circle, as for the fixed disk below; the same bounds, taken
  //    before measuring +3.65 % and +2.01 % (ratio 1.8), dt 0.01 vs 0.0025 within 1e-5.
  const double exact = faxen_speed(0.1, 981.0, 0.1, 1.0, 10.0);
  for (const char* coupling : {"traction", "held"}) {
    const double coarse = stokes_settling_speed(coupling, 1.0, 0.01, 48);
    const double fine = stokes_settling_speed(coupling, 1.0, 0.01, 96);
    const double fine_dt = stokes_settling_speed(coupling, 1.0, 0.0025, 96);
    std::printf(
        "Stokes settling: Faxen %.5f cm/s; %s h = 1/48 %.5f (%+.2f %%), 1/96 %.5f (%+.2f %%) "
        "(dt 0.0025: %.5f)\n",
        exact, coupling, coarse, 100 * (coarse / exact - 1), fine, 100 * (fine / exact - 1),
        fine_dt);
    EXPECT_NEAR(fine / exact, 1.0, 0.05) << coupling;
    EXPECT_GT(std::abs(coarse / exact - 1.0), 1.6 * std::abs(fine / exact - 1.0))
        << coupling;                                      // ~ first order
    EXPECT_NEAR(fine_dt / fine, 1.0, 0.002) << coupling;  // no dt dependence
  }
  const double split = stokes_settling_speed("split", 0.5, 0.01, 48);
  std::printf("Stokes settling: split (seed) h = 1/48 %.5f\n", split);
  EXPECT_GT(split / exact, 3.0);  // the seed's split step: the buoyancy impulse per step
}

TEST(Scene, AutoCouplingSharesFollowTheArchimedesNumber) {
  // Ar = |rho_s - rho_f| rho_f |g| d^3 / eta^2: DKT's disk (d = 0.2, rho_s = 1.01, eta = 0.01)
  // has Ar = 784.8, the auto share 1 / (1 + (Ar/200)^2) = 0.0610; at eta = 1 (Ar = 0.0785) the
  // share is 1 - 1.5e-7.
  auto s = channel(1.0 / 32, 1.0 / 24, 0.1);
  EXPECT_NEAR(coupler::archimedes_number(s, 0), 0.01 * 981 * 0.008 / 1e-4, 1e-9);
  auto share = coupler::traction_shares(s);
  ASSERT_EQ(share.size(), 1u);
  EXPECT_NEAR(share[0], 1.0 / (1.0 + std::pow(784.8 / 200.0, 2)), 1e-12);
  EXPECT_NE(coupler::describe_coupling(s).find(
                "auto coupling, traction share 0.0609839 (Archimedes number 784.8;"),
            std::string::npos)
      << coupler::describe_coupling(s);
  s.fluid->viscosity = 1.0;
  EXPECT_GT(coupler::traction_shares(s)[0], 1.0 - 1e-6);
  s.particles->bodies[0].density = s.fluid->density;  // neutrally buoyant: Ar = 0
  EXPECT_EQ(coupler::traction_shares(s)[0], 1.0);
  s.rigidity.coupling = "split";
  EXPECT_EQ(coupler::traction_shares(s)[0], 0.0);
  s.rigidity.coupling = "traction";
  EXPECT_EQ(coupler::traction_shares(s)[0], 1.0);
  s.rigidity.coupling = "implicit";
  EXPECT_THROW(coupler::traction_shares(s), std::invalid_argument);
}

}  // namespace

namespace {

TEST(Scene, PrescribedBodyFollowsItsModulatedVelocity) {
  // A disk driven at u = sin(2 pi t / T) cm/s (T = 0.2 s; core/Modulation.hpp) in a closed box
  // of fluid: its velocity is the prescribed one at every step, its centre moves by
  // sum dt U(t^n) (the explicit position update, Eq. 25, with U^n), and the fluid pushes back:
  // the hydrodynamic load changes sign with the velocity.
  coupler::SceneOptions s;
  s.time = {0.0, 1.0, 0.01};
  fluid::FluidOptions f;
  f.lx = 2.0;
  f.ly = 1.0;
  f.h = 1.0 / 32;
  f.viscosity = 0.1;
  f.gravity = {0.0, 0.0};
  f.n_threads = 1;
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = 2.0;
  p.ly = 1.0;
  p.gravity = {0.0, 0.0};
  p.mesh_h = 1.0 / 32;
  p.collision.parameters.set("range", 1.0 / 32);
  particles::ParticleSpec b;
  b.x = 1.0;
  b.y = 0.5;
  b.u = 1.0;
  b.motion = particles::Motion::prescribed;
  b.modulation = "sine";
  b.period = 0.2;
  p.bodies = {b};
  s.particles = p;
  s.rigidity.solver = "direct";
  coupler::Scene scene(s);
  const double pi = std::acos(-1.0);
  double x = 1.0, du = 0.0, f_pos = 0.0, f_neg = 0.0;
  for (int n = 0; n < 15; ++n) {  // three quarters of a period: the body is displaced
    x += 0.01 * std::sin(2.0 * pi * n * 0.01 / 0.2);  // U(t^n) dt
    scene.step();
    const double t = scene.time();
    // after a step U holds U^n of that step (Eq. 24 at its start); the load is the last step's
    du = std::max(
        du, std::abs(scene.particles().velocities()(0, 0) - std::sin(2.0 * pi * (t - 0.01) / 0.2)));
    f_pos = std::max(f_pos, scene.hydrodynamic_loads()(0, 0));
    f_neg = std::min(f_neg, scene.hydrodynamic_loads()(0, 0));
  }
  std::printf(
      "modulated prescribed disk: |U - U(t)| %.2e, x %.6f (expected %.6f), load in "
      "[%.3e, %.3e]\n",
      du, scene.particles().positions()(0, 0), x, f_neg, f_pos);
  EXPECT_LT(du, 1e-12);
  EXPECT_NEAR(scene.particles().positions()(0, 0), x, 1e-12);
  EXPECT_GT(x - 1.0, 0.02);
  EXPECT_GT(f_pos, 0.0);  // drag against the motion, both ways
  EXPECT_LT(f_neg, 0.0);
}

}  // namespace

namespace {

/// A disk of prescribed motion (radius a, centre (lx/2, ly/2)) in a box of fluid of viscosity
/// eta, no gravity, alpha = 1; `walls_v`: the v of the left, right and top sides (the bottom
/// then open) or 0 for a closed box at rest. Returns the body's load (F_x, F_y, T) after `steps`.
Eigen::Vector3d prescribed_disk_load(double lx, double ly, double a, double eta, double h,
                                     double dt, int steps, double walls_v, double omega) {
  coupler::SceneOptions s;
  s.time = {0.0, dt * steps, dt};
  fluid::FluidOptions f;
  f.lx = lx;
  f.ly = ly;
  f.h = h;
  f.viscosity = eta;
  f.gravity = {0.0, 0.0};
  f.alpha = 1.0;  // the reader's default for a scene with a prescribed body
  f.beta = 0.0;
  f.n_threads = 1;
  if (walls_v != 0.0) {
    for (auto side : {fluid::Side::left, fluid::Side::right, fluid::Side::top})
      f.walls[static_cast<int>(side)].v = walls_v;
    f.walls[static_cast<int>(fluid::Side::bottom)].type = "outflow";
  }
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = lx;
  p.ly = ly;
  p.gravity = {0.0, 0.0};
  p.mesh_h = 1.5 * h;
  p.collision.name = "none";
  particles::ParticleSpec b;
  b.x = lx / 2;
  b.y = ly / 2;
  b.shape.parameters.set("radius", a);
  b.omega = omega;
  b.motion = particles::Motion::prescribed;
  p.bodies = {b};
  s.particles = p;
  s.rigidity.solver = "direct";
  coupler::Scene scene(s);
  for (int n = 0; n < steps; ++n) scene.step();
  return scene.hydrodynamic_loads().col(0);
}

TEST(Scene, FixedDiskBetweenMovingWallsHasFaxensDragIndependentOfDt) {
  // A fixed disk (a = 0.2) on the centre line of a 2 x 6 channel whose sides and inflow move
  // at -0.1 cm/s, open at the bottom: the frame of a disk moving at 0.1 cm/s between walls at
  // rest, eta = 10 (Re = 0.004, nu dt / h^2 = 230 ... 920). Faxen's drag 16.533 dyn/cm; the
  // flow is steady by t = 0.1 s (the diffusion time W^2 / nu = 0.4 s). The fluid nodes inside
  // the body are held in the viscous sub-steps (Scene.hpp), so the drag does not depend on
  // dt; without that, the viscous sub-steps carried the fluid through the body (drag 1.05 at
  // h = 1/48, dt = 0.01). Measured at the commit of this test: -3.6 % at h = 1/48, -2.1 % at
  // 1/96 (first order: the held nodes are a staircase inside the circle), dt 0.01 against
  // 0.0025 within 0.03 % at h = 1/48; bounds set after measuring, with a margin of 1.5x and 10x.
  const double w = 2.0, a = 0.2, eta = 10.0, u = 0.1;
  const double exact = 4.0 * std::acos(-1.0) * eta * u / faxen_denominator(a, w);
  const double coarse = prescribed_disk_load(w, 6.0, a, eta, 1.0 / 48, 0.01, 10, -u, 0.0)[1];
  const double fine = prescribed_disk_load(w, 6.0, a, eta, 1.0 / 96, 0.01, 10, -u, 0.0)[1];
  const double coarse_dt = prescribed_disk_load(w, 6.0, a, eta, 1.0 / 48, 0.0025, 40, -u, 0.0)[1];
  std::printf(
      "fixed disk between moving walls: drag Faxen %.4f; h = 1/48 %.4f (dt 0.0025: "
      "%.4f), 1/96 %.4f dyn/cm\n",
      exact, -coarse, -coarse_dt, -fine);
  EXPECT_NEAR(-fine / exact, 1.0, 0.03);
  EXPECT_GT(std::abs(-coarse / exact - 1.0), 1.3 * std::abs(-fine / exact - 1.0));
  EXPECT_NEAR(coarse_dt / coarse, 1.0, 0.003);
}

TEST(Scene, DrivenDiskTorqueDoesNotDependOnDt) {
  // A disk (a = 0.2) turning at omega = 1 rad/s at the centre of a closed 2 x 2 box, nu = 1
  // (Re = 0.04), h = 1/64: the torque 4 pi mu omega a^2 R^2 / (R^2 - a^2) of a circular outer
  // wall lies between 0.5129 (R = sqrt 2, the box's circumscribed circle) and 0.5236 (R = 1,
  // inscribed). Before the fluid nodes inside the body were held, the torque was -0.175 at
  // dt = 0.01 and -0.413 at 0.001 (nu dt / h^2 = 41 and 4.1; docs/validation.md). Measured at
  // the commit of this test, t = 0.3 s: -0.4888 and -0.4904 at dt = 0.01 and 0.0025 (nu dt / h^2
  // = 41 and 10), 5 % below the band (first order in h: the staircase of held nodes; -0.5073 at
  // h = 1/128); bounds set after measuring.
  const double coarse_dt =
      prescribed_disk_load(2.0, 2.0, 0.2, 1.0, 1.0 / 64, 0.01, 30, 0.0, 1.0)[2];
  const double fine_dt =
      prescribed_disk_load(2.0, 2.0, 0.2, 1.0, 1.0 / 64, 0.0025, 120, 0.0, 1.0)[2];
  std::printf("driven disk torque: dt 0.01 %.4f, dt 0.0025 %.4f (band 0.5129 ... 0.5236)\n",
              coarse_dt, fine_dt);
  EXPECT_NEAR(coarse_dt / fine_dt, 1.0, 0.01);
  EXPECT_GT(-coarse_dt, 0.5129 * 0.9);
  EXPECT_LT(-coarse_dt, 0.5236 * 1.02);
}

}  // namespace
