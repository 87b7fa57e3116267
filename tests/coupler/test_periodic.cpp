// Bodies across periodic sides (issue 16, item 1) with the real fluid and particle modules: a
// body crossing the seam sees the forces of one away from it; the momentum of a doubly periodic
// box with moving and colliding bodies; positions stay unwrapped.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "coupler/Scene.hpp"
#include "fluid/FluidSolver.hpp"
#include "particles/ParticleSystem.hpp"

namespace {

using namespace dlm;

/// x-periodic channel 2 x 1 cm (64 x 32 cells), Couette start-up (bottom at rest, top u = 1),
/// eta = 0.05 (Re = 20), one neutrally buoyant disk r = 0.15 at (x0, 0.4), no gravity.
/// lx x ly cm with the given periodic sides and gravity (0, -g), fluid and particle meshes of
/// side h, collision range `range`, no bodies yet; one thread, direct rigidity solver.
coupler::SceneOptions periodic_scene(double lx, double ly, double h, std::array<bool, 2> periodic,
                                     double g, coupler::TimeOptions time, double range) {
  coupler::SceneOptions s;
  s.time = time;
  fluid::FluidOptions f;
  f.lx = lx;
  f.ly = ly;
  f.h = h;
  f.gravity = {0.0, -g};
  f.periodic = periodic;
  f.n_threads = 1;
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = lx;
  p.ly = ly;
  p.gravity = {0.0, -g};
  p.periodic = periodic;
  p.mesh_h = h;
  p.collision.parameters.set("range", range);
  s.particles = p;
  s.rigidity.solver = "direct";
  return s;
}

coupler::SceneOptions periodic_couette(double x0) {
  coupler::SceneOptions s =
      periodic_scene(2.0, 1.0, 1.0 / 32, {true, false}, 0.0, {0.0, 1.0, 0.01}, 1.0 / 32);
  s.fluid->viscosity = 0.05;
  s.fluid->walls[static_cast<int>(fluid::Side::top)].u = 1.0;
  particles::ParticleSpec b;
  b.x = x0;
  b.y = 0.45;
  b.u = 2.0;
  b.v = 0.3;
  b.omega = 3.0;
  b.shape.parameters.set("radius", 0.15);
  b.density = 1.0;
  s.particles->bodies = {b};
  return s;
}

TEST(Periodic, BodyCrossingTheSeamSeesTheForcesOfOneAwayFromIt) {
  // The mesh is invariant under a shift by 1 cm (32 cells), so the disk started at x = 1.9
  // (its support overlaps the seam at x = 2 from the start, its centre crosses it) and the
  // disk started at x = 0.9 must follow the same trajectory relative to their starts, up to
  // rounding and the solver tolerances. The disk is launched (u, v, omega) = (2, 0.3, 3) into a
  // fluid at rest (Couette start-up near the top wall): the drag slows it down, forces that are not
  // trivial.
  coupler::Scene seam(periodic_couette(1.9)), away(periodic_couette(0.9));
  double du = 0.0, dx = 0.0, dw = 0.0, u_max = 0.0, w_max = 0.0;
  for (int n = 0; n < 100; ++n) {
    seam.step();
    away.step();
    const auto& a = seam.particles();
    const auto& b = away.particles();
    du = std::max(du, (a.velocities().col(0) - b.velocities().col(0)).norm());
    dw = std::max(dw, std::abs(a.angular_velocities()[0] - b.angular_velocities()[0]));
    dx = std::max(dx,
                  (a.positions().col(0) - b.positions().col(0) - Eigen::Vector2d(1.0, 0.0)).norm());
    u_max = std::max(u_max, b.velocities().col(0).norm());
    w_max = std::max(w_max, std::abs(b.angular_velocities()[0]));
  }
  const double x_end = seam.particles().positions()(0, 0);
  std::printf(
      "seam crossing: x from 1.9 to %.4f (unwrapped); max |U| %.3e, |omega| %.3e; "
      "differences |dU| %.2e, |domega| %.2e, |dX| %.2e\n",
      x_end, u_max, w_max, du, dw, dx);
  EXPECT_GT(x_end, 2.0 + 0.1);  // the centre went through the seam
  EXPECT_GT(u_max, 0.5);
  EXPECT_GT(w_max, 0.5);
  EXPECT_LT(du, 1e-7 * u_max);
  EXPECT_LT(dw, 1e-7 * w_max);
  EXPECT_LT(dx, 1e-8);
  EXPECT_LT(seam.max_rigidity_residual(), 1e-10);
  EXPECT_NEAR(seam.particles().wrapped(seam.particles().positions().col(0)).x(), x_end - 2.0,
              1e-12);
}

/// Total momentum of the DLM formulation: the fluid fills the whole domain (rho_f u over it,
/// lumped), each body adds its excess (rho_s - rho_f) A U, A its particle mesh's area (the
/// volume Eq. 30 integrates over).
Eigen::Vector2d total_momentum(const coupler::Scene& s) {
  const auto& f = s.fluid();
  const double rho_f = f.options().density;
  Eigen::Vector2d p(rho_f * f.lumped_mass().dot(f.velocity_x()),
                    rho_f * f.lumped_mass().dot(f.velocity_y()));
  const auto& b = s.particles();
  for (int k = 0; k < b.n_bodies(); ++k)
    p += (b.densities()[k] - rho_f) * b.mesh(k).area() * b.velocities().col(k);
  return p;
}

/// 1 x 1 cm box periodic in x and y, no gravity, eta = 0.005, h = 1/64: body 0 moves right
/// through x = 1, body 1 left through x = 0 into it (they collide across the seam), body 2
/// down through y = 0. `heavy`: bodies 1 and 2 are 2x and 3x the fluid's density, else all are
/// density-matched. Returns the largest drift of the total momentum after the first step
/// relative to its value then, and checks the collision and the crossings.
double periodic_box_drift(bool heavy, const std::string& excess_inertia = "field") {
  coupler::SceneOptions s =
      periodic_scene(1.0, 1.0, 1.0 / 64, {true, true}, 0.0, {0.0, 0.6, 0.005}, 1.0 / 32);
  s.fluid->viscosity = 0.005;
  particles::ParticleSpec a, b, c;
  for (auto* q : {&a, &b, &c}) q->shape.parameters.set("radius", 0.1);
  a.x = 0.8, a.y = 0.5, a.u = 2.0, a.density = 1.0;
  b.x = 0.35, b.y = 0.52, b.u = heavy ? -1.0 : -2.0, b.density = heavy ? 2.0 : 1.0;
  c.x = 0.5, c.y = 0.15, c.v = -2.0, c.density = heavy ? 3.0 : 1.0;
  s.particles->bodies = {a, b, c};
  s.rigidity.excess_inertia = excess_inertia;
  coupler::Scene scene(s);
  scene.step();
  const Eigen::Vector2d p1 = total_momentum(scene);
  double drift = 0.0, min_gap = 1e9;
  for (int n = 1; n < 120; ++n) {
    scene.step();
    drift = std::max(drift, (total_momentum(scene) - p1).norm());
    const auto& ps = scene.particles();
    const Eigen::Vector2d d = ps.minimum_image(ps.positions().col(1) - ps.positions().col(0));
    min_gap = std::min(min_gap, d.norm() - 0.2);
  }
  const auto& ps = scene.particles();
  std::printf(
      "periodic box (%s, excess inertia %s): momentum after step 1 (%.4f, %.4f), largest "
      "drift since %.3e (%.2e); closest gap of bodies 0 and 1 %.4f cm; body 2 at y = %.3f "
      "(unwrapped)\n",
      heavy ? "bodies 1, 2, 3 x rho_f" : "density-matched", excess_inertia.c_str(), p1.x(), p1.y(),
      drift, drift / p1.norm(), min_gap, ps.positions()(1, 2));
  EXPECT_LT(min_gap, 1.0 / 32);          // they met (within the collision range)
  EXPECT_GT(min_gap, -0.01);             // without overlapping
  EXPECT_LT(ps.positions()(1, 2), 0.0);  // body 2 went through the bottom seam
  EXPECT_LT(scene.max_rigidity_residual(), 1e-10);
  return drift / p1.norm();
}

TEST(Periodic, MomentumOfADoublyPeriodicBoxWithCollidingBodies) {
  // Without walls and body forces the total momentum has no source. The Stokes sub-step keeps
  // it to round-off (fluid test PeriodicBox.StokesSubStepConservesMomentum), the multiplier's
  // net force is zero on a density-matched body (D[lambda]:D[v] vanishes for rigid v),
  // collision forces are pairwise opposite, and along a periodic direction the characteristics
  // sub-step gives back its interpolation's momentum deficit (FluidSolver's global fixer; 0.93 %
  // over the run without it). Density-matched bodies: round-off from the second step on (the
  // first sets the initial rigid motion at the nodes inside each body, whose lumped momentum
  // is not the body's). Bodies heavier than the fluid are not conserved: the excess inertia
  // of Eq. 30 reads u^n on the moved particle mesh P(t^{n+1}) (ux_old_), not U^n, and its
  // convective term is not the rigid one; the bound 5 % is a regression guard set after
  // measuring 2.9 % (3.1 % with the fixer; a seam that lost or doubled the contributions of
  // its nodes gives tens of %).
  EXPECT_LT(periodic_box_drift(false), 1e-10);
  EXPECT_LT(periodic_box_drift(true), 0.05);
  EXPECT_LT(periodic_box_drift(true, "rigid"), 1e-10);
}

}  // namespace

namespace {

/// F / (mu U) of a square array of cylinders settling in creeping flow: one disk (r = 0.1,
/// rho_s = 1.1) in the doubly periodic unit box, eta = 10 (Re = 5e-4), the weight of the
/// mixture balanced by the scene's body force (SceneOptions::balance_weight; without it the
/// whole box free-falls). F = (rho_s - rho_f) V |g| is the force per cell, U the disk's speed
/// relative to the cell-averaged velocity (Hasimoto 1959). `drift`: the total momentum's rate
/// of change over the run, relative to F (0 if the balance is that of the discrete weights).
double square_array_drag(double h, double* drift = nullptr, const char* coupling = "traction",
                         double r = 0.1) {
  const double pi = std::acos(-1.0), rho_s = 1.1, eta = 10.0, g = 981.0;
  const double volume = pi * r * r;
  coupler::SceneOptions s = periodic_scene(1.0, 1.0, h, {true, true}, g, {0.0, 0.3, 0.01}, h);
  s.fluid->viscosity = eta;
  s.fluid->alpha = 1.0;  // the defaults of the auto coupling's traction (io sets them so)
  s.fluid->beta = 0.0;
  particles::ParticleSpec b;
  b.x = b.y = 0.5;
  b.shape.parameters.set("radius", r);
  b.density = rho_s;
  s.particles->bodies = {b};
  s.rigidity.coupling = coupling;
  coupler::Scene scene(s);
  const auto momentum = [&] {
    const auto& fl = scene.fluid();
    return fl.lumped_mass().dot(fl.velocity_y()) +
           (rho_s - 1.0) * volume * scene.particles().velocities()(1, 0);
  };
  scene.step();
  const double p1 = momentum();
  for (int n = 1; n < 30; ++n) scene.step();  // viscous time L^2 / nu = 0.1 s
  if (drift) *drift = (momentum() - p1) / (0.29 * (rho_s - 1.0) * volume * g);
  const auto& fl = scene.fluid();
  const double mean_v = fl.lumped_mass().dot(fl.velocity_y()) / fl.lumped_mass().sum();
  const double u_rel = scene.particles().velocities()(1, 0) - mean_v;
  return (rho_s - 1.0) * volume * g / (eta * std::abs(u_rel));
}

TEST(Periodic, SettlingSquareArrayOfCylindersAgainstSanganiAcrivos) {
  // Sangani & Acrivos (1982, Int. J. Multiphase Flow 8), square array: F / (mu U) = 4 pi /
  // (-ln(c) / 2 - 0.738 + c - 0.887 c^2 + 2.039 c^3) (Hasimoto's series; 15.56 at c = 0.05 in
  // their Table 1), 12.286 at the area fraction c = pi r^2 = 0.0314 here, under the traction
  // coupling (the held one, auto's choice here, in the next test). The fictitious
  // boundary is first order in h: bounds 4 % at h = 1/64 and 2 % at 1/128, set after measuring
  // +2.57 % and +1.19 % (the extrapolation to h = 0 is within 0.1 % of the series).
  const double c = std::acos(-1.0) * 0.01;
  const double series =
      4.0 * std::acos(-1.0) / (-0.5 * std::log(c) - 0.738 + c - 0.887 * c * c + 2.039 * c * c * c);
  double drift = 0.0;
  const double coarse = square_array_drag(1.0 / 64, &drift), fine = square_array_drag(1.0 / 128);
  std::printf(
      "settling square array, c = %.4f: F / (mu U) = %.4f (h = 1/64), %.4f (1/128), "
      "series %.4f: %+.2f %%, %+.2f %%\n",
      c, coarse, fine, series, 100.0 * (coarse / series - 1.0), 100.0 * (fine / series - 1.0));
  EXPECT_LT(std::abs(coarse / series - 1.0), 0.04);
  EXPECT_LT(std::abs(fine / series - 1.0), 0.02);
  EXPECT_LT(std::abs(fine / series - 1.0), std::abs(coarse / series - 1.0));
  // The balancing body force is that of the discrete weights: no drift of the whole box (with
  // the exact pi r^2 instead of the particle mesh's area it was 0.51 % of F, the area deficit).
  std::printf("momentum drift of the box: %.2e of the weight per cell\n", drift);
  EXPECT_LT(std::abs(drift), 1e-4);
}

TEST(Periodic, DenseSquareArrayUnderTheHeldCouplingHasTheRigidBodysDrag) {
  // Area fraction c = 0.2 (r = 0.2523): Sangani & Acrivos (1982) Table 1, F / (mu U) = 51.53.
  // The traction coupling's uniform traction is far from a dense array's: +11.1 % at h = 1/64
  // (docs/validation.md). The held coupling (the default here, auto: a creeping body) holds the
  // body's fluid rigid: measured -3.56 % at h = 1/64 and -2.10 % at 1/128 (the staircase of held
  // nodes, first order in h); bounds set after measuring, with a margin of about 1.4x.
  const double r = std::sqrt(0.2 / std::acos(-1.0)), table = 51.53;
  const double held = square_array_drag(1.0 / 64, nullptr, "held", r);
  const double held_fine = square_array_drag(1.0 / 128, nullptr, "held", r);
  const double traction = square_array_drag(1.0 / 64, nullptr, "traction", r);
  std::printf(
      "square array c = 0.2: F / (mu U) held %.3f (h = 1/64, %+.2f %%), %.3f (1/128, %+.2f %%); "
      "traction %.3f (1/64, %+.2f %%); Sangani & Acrivos %.2f\n",
      held, 100 * (held / table - 1), held_fine, 100 * (held_fine / table - 1), traction,
      100 * (traction / table - 1), table);
  EXPECT_LT(std::abs(held / table - 1.0), 0.05);
  EXPECT_LT(std::abs(held_fine / table - 1.0), 0.03);
  EXPECT_LT(std::abs(held_fine / table - 1.0), std::abs(held / table - 1.0));
  EXPECT_GT(traction / table - 1.0, 0.08);  // the traction's known excess (docs)
}

}  // namespace

namespace {

TEST(Periodic, DoublyPeriodicSettlingHoldsTheMixtureMomentum) {
  // Inertial settling (eta = 0.01, rho_s = 1.5) of two disks in a doubly periodic box with the
  // weight balanced: without the momentum hold the non-conservative sub-steps let the whole box
  // accelerate (periodic_column: 0.7 cm/s^2); with it the mixture's momentum stays at its
  // initial value up to one step's own change, and the disks settle relative to the fluid.
  coupler::SceneOptions s =
      periodic_scene(1.0, 1.0, 1.0 / 32, {true, true}, 981.0, {0.0, 0.2, 0.005}, 1.0 / 32);
  particles::ParticleSpec a, b;
  for (auto* q : {&a, &b}) {
    q->shape.parameters.set("radius", 0.1);
    q->density = 1.5;
  }
  a.x = 0.3, a.y = 0.5, b.x = 0.7, b.y = 0.65;
  s.particles->bodies = {a, b};
  coupler::Scene scene(s);
  // The mixture's momentum after each step (the hold acts at the start of the next, on U^n;
  // a step's own non-conservation shows in between).
  std::vector<double> p_y;
  for (int n = 0; n < 40; ++n) {
    scene.step();
    const auto& fl = scene.fluid();
    double py = fl.lumped_mass().dot(fl.velocity_y());
    for (int k = 0; k < 2; ++k)
      py += 0.5 * scene.particles().mesh(k).area() * scene.particles().velocities()(1, k);
    p_y.push_back(py);
  }
  const double impulse = 2 * 0.5 * 0.0314 * 981 * 0.005;  // of the excess weight, per step
  double worst = 0.0;
  for (double q : p_y) worst = std::max(worst, std::abs(q));
  const double v = scene.particles().velocities().row(1).mean();
  std::printf(
      "doubly periodic settling: |mixture momentum| at most %.2e g cm/s (%.1f %% of one "
      "step's impulse), at steps 20 and 40 %.2e %.2e; mean body v %.3f cm/s, balancing "
      "force %.3f cm/s^2\n",
      worst, 100.0 * worst / impulse, p_y[19], p_y[39], v, scene.balancing_force().y());
  // Without the hold the momentum would accumulate a few per cent of the impulse per step
  // (periodic_column: 3 % of the weight); with it it stays bounded: below 15 % of one step's
  // impulse (measured 7 %, bound set after measuring) and not growing from step 20 to 40.
  EXPECT_LT(worst, 0.15 * impulse);
  EXPECT_LT(std::abs(p_y[39]), 0.15 * impulse);
  EXPECT_LT(v, -1.0);  // settling
  const double areas = scene.particles().mesh(0).area() + scene.particles().mesh(1).area();
  EXPECT_NEAR(scene.balancing_force().y(), 981.0 * (1.0 + 0.5 * areas), 1e-9);  // mesh areas
  EXPECT_EQ(scene.balancing_force().x(), 0.0);
}

}  // namespace
