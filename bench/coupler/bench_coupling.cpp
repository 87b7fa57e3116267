// Benchmark (issue 12): step cost of the traction coupling (alpha = 1, beta = 0) against the
// seed's split coupling (alpha = beta = 1/2) on two scenes, run alternately A B A B so that a
// shared machine's load falls on both alike:
//   - DKT Case A (seed Section 4: 2 x 8 cm, h = 1/96, h_p = 1/64, dt = 0.01, two disks
//     r = 0.1, rho_s = 1.01, eta = 0.01; Archimedes number 785, auto share 0.06),
//   - the Stokes case (configs/stokes_settling.json: 2 x 6 cm, one disk r = 0.2, rho_s = 1.1,
//     eta = 10; Archimedes number 0.063, auto share 1).
// Prints ms per step and per sub-step for each, and the traction / split ratio (goal <= 1.5).
//
// usage: bench_coupling [n_steps = 30] [rounds = 2]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "coupler/Scene.hpp"
#include "fluid/FluidSolver.hpp"

namespace {

using namespace dlm;

coupler::SceneOptions dkt() {
  coupler::SceneOptions s;
  s.time = {0.0, 100.0, 0.01};
  fluid::FluidOptions f;
  f.h = 1.0 / 96;
  s.fluid = f;
  particles::ParticleOptions p;
  p.mesh_h = 1.0 / 64;
  p.collision.parameters.set("range", 1.0 / 64);
  p.collision.parameters.set("force_scale", 0.3082);
  particles::ParticleSpec a, b;
  a.x = b.x = 1.0;
  a.y = 7.2;
  b.y = 6.8;
  p.bodies = {a, b};
  s.particles = p;
  return s;
}

coupler::SceneOptions stokes() {
  coupler::SceneOptions s;
  s.time = {0.0, 100.0, 0.01};
  fluid::FluidOptions f;
  f.ly = 6.0;
  f.h = 1.0 / 96;
  f.viscosity = 10.0;
  s.fluid = f;
  particles::ParticleOptions p;
  p.ly = f.ly;
  p.mesh_h = 1.0 / 64;
  p.collision.parameters.set("range", 1.0 / 64);
  particles::ParticleSpec b;
  b.x = 1.0;
  b.y = 3.5;
  b.shape.parameters.set("radius", 0.2);
  b.density = 1.1;
  p.bodies = {b};
  s.particles = p;
  return s;
}

struct Timing {
  double per_step = 0.0;                  // ms
  std::map<std::string, double> substep;  // ms per step
  double stokes_iterations = 0.0;         // mean Uzawa iterations
};

Timing time_steps(coupler::SceneOptions s, const std::string& coupling, int n) {
  s.rigidity.coupling = coupling;
  s.fluid->alpha = coupling == "traction" ? 1.0 : 0.5;
  s.fluid->beta = 1.0 - s.fluid->alpha;
  coupler::Scene scene(s);
  scene.step();  // first step (no previous pressure) not timed
  const auto before = scene.timers();
  long iterations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    scene.step();
    iterations += scene.fluid().statistics().stokes_iterations;
  }
  Timing t;
  t.per_step =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  for (const auto& [name, entry] : scene.timers()) {
    const auto it = before.find(name);
    t.substep[name] = 1e3 * (entry.seconds - (it == before.end() ? 0.0 : it->second.seconds)) / n;
  }
  t.stokes_iterations = static_cast<double>(iterations) / n;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 30;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 2;
  std::printf("bench_coupling: %d steps per run, %d rounds A B A B, %s threads\n", n, rounds,
              std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "default");
  for (const auto& [name, options] :
       {std::pair{"DKT Case A", dkt()}, std::pair{"Stokes case", stokes()}}) {
    std::printf("\n%s (Archimedes number %.3g)\n", name, coupler::archimedes_number(options, 0));
    std::printf("%-8s %-9s %9s %8s  %s\n", "round", "coupling", "ms/step", "Uzawa",
                "ms/step by sub-step");
    double sum[2] = {0.0, 0.0};
    for (int r = 0; r < rounds; ++r)
      for (int c = 0; c < 2; ++c) {
        const std::string coupling = c == 0 ? "split" : "traction";
        const Timing t = time_steps(options, coupling, n);
        sum[c] += t.per_step;
        std::printf("%-8d %-9s %9.1f %8.1f ", r + 1, coupling.c_str(), t.per_step,
                    t.stokes_iterations);
        for (const auto& [sub, ms] : t.substep) std::printf(" %s %.1f", sub.c_str(), ms);
        std::printf("\n");
      }
    std::printf("traction / split step cost: %.2f\n", sum[1] / sum[0]);
  }
  return 0;
}
