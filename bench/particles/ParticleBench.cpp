// Particle module benchmark (printed table, never an assertion): collision force evaluation and
// one coupling step (a_ext = 0, Vbar from U^n, U^{n-1}) of each integrator for 100, 1,000 and
// 10,000 disks in a dense random packing (area fraction about 0.5: a jittered square lattice
// with gaps inside the Glowinski range, so every body has active contacts).
#include "particles/CollisionForces.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/ParticleIntegrator.hpp"
#include "particles/ParticleSystem.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

using namespace dlm::particles;

namespace {

ParticleOptions packing(int n) {
  ParticleOptions o;
  const double r = 0.01, pitch = 2.0 * r + 0.012;  // gaps 0.012 < range 0.0156
  const int per_row = static_cast<int>(std::ceil(std::sqrt(n)));
  o.lx = o.ly = per_row * pitch + pitch;
  o.mesh_h = 1.0 / 64;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002), vel(-1.0, 1.0);
  for (int k = 0; k < n; ++k) {
    ParticleSpec s;
    s.shape.parameters.set("radius", r);
    s.x = pitch * (1 + k % per_row) + jitter(rng);
    s.y = pitch * (1 + k / per_row) + jitter(rng);
    s.u = vel(rng);
    s.v = vel(rng);
    o.bodies.push_back(s);
  }
  return o;
}

template <class F>
double time_per_call_ms(F&& f, double min_seconds = 0.3) {
  using clock = std::chrono::steady_clock;
  f();  // warm-up
  int calls = 0;
  const auto t0 = clock::now();
  double elapsed = 0.0;
  do {
    f();
    ++calls;
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
  } while (elapsed < min_seconds);
  return 1e3 * elapsed / calls;
}

}  // namespace

int main() {
  std::printf("%8s %10s %14s %18s %18s %18s\n", "bodies", "contacts", "forces [ms]",
              "substep K=10 [ms]", "cvode gmres [ms]", "cvode dense [ms]");
  for (int n : {100, 1000, 10000}) {
    const ParticleOptions o = packing(n);
    ParticleSystem sys(o);
    auto model = make_collision_model(o.collision);
    CollisionForces forces(sys, *model);
    Eigen::Matrix2Xd f;
    Eigen::VectorXd t;
    const double t_force = time_per_call_ms([&] {
      forces.reset_diagnostics();
      forces.compute(sys.positions(), sys.angles(), sys.velocities(), sys.angular_velocities(), f,
                     t);
    });
    const long contacts = forces.diagnostics().n_contacts;
    const double dt = 1e-4;  // default Glowinski contact on 0.01 cm disks: omega ~ 3.5e4 rad/s
    const StepInput in{0.0,
                       0,
                       dt,
                       sys.positions(),
                       sys.angles(),
                       sys.velocities(),
                       sys.velocities(),
                       sys.angular_velocities(),
                       sys.angular_velocities()};
    auto step_ms = [&](IntegratorOptions io, double min_seconds) {
      auto integ = make_particle_integrator(io);
      return time_per_call_ms([&] { integ->step(sys, forces, in); }, min_seconds);
    };
    IntegratorOptions sub;
    sub.model.parameters.set("substeps", 10);
    IntegratorOptions gm;
    gm.model = {
        "cvode",
        dlm::core::Parameters{}.set("linear_solver", "gmres").set("rtol", 1e-6).set("atol", 1e-9)};
    IntegratorOptions dense = gm;
    dense.model.parameters.set("linear_solver", "dense");
    const double t_sub = step_ms(sub, 0.3);
    const double t_gm = step_ms(gm, 0.3);
    char dense_cell[32];
    if (n <= 100) {
      std::snprintf(dense_cell, sizeof dense_cell, "%18.3f", step_ms(dense, 0.3));
    } else {
      std::snprintf(dense_cell, sizeof dense_cell, "%18s", "(skipped: 6N^2)");
    }
    std::printf("%8d %10ld %14.3f %18.3f %18.3f %s\n", n, contacts, t_force, t_sub, t_gm,
                dense_cell);
  }
  std::printf(
      "cvode: rtol 1e-6, atol 1e-9, dt = 0.1 ms; dense Jacobian by difference quotients "
      "needs 6N right-hand sides per Jacobian and (6N)^2 doubles.\n");
  return 0;
}
