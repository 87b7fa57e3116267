// Benchmark: the seed's DKT Case A (Section 4: 2 x 8 cm channel, h = 1/96, h_p = 1/64,
// dt = 0.01, two disks r = 0.1, rho_s = 1.01) through the full Marchuk-Yanenko step.
// Prints wall time per sub-step, the share of the rigidity and projection work, and peak
// memory. Goal (issue 5): 500 steps (5 s) under 60 s, rigidity + projection under 10%.
//
// usage: bench_dkt [n_steps = 500] [h_inverse = 96]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coupler/Scene.hpp"

int main(int argc, char** argv) {
  using namespace dlm;
  const int n_steps = argc > 1 ? std::atoi(argv[1]) : 500;
  const int inv_h = argc > 2 ? std::atoi(argv[2]) : 96;
  coupler::SceneOptions s;
  s.time = {0.0, n_steps * 0.01, 0.01};
  fluid::FluidOptions f;
  f.h = 1.0 / inv_h;
  s.fluid = f;
  particles::ParticleOptions p;
  p.mesh_h = 1.5 / inv_h;  // the seed's 1/64 for h = 1/96
  p.collision.parameters.set("range", 1.5 / inv_h);
  p.collision.parameters.set("force_scale", 0.3082);  // buoyant weight
  particles::ParticleSpec a, b;
  a.x = b.x = 1.0;
  a.y = 7.2;
  b.y = 6.8;
  p.bodies = {a, b};
  s.particles = p;
  const auto t0 = std::chrono::steady_clock::now();
  coupler::Scene scene(s);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int n = 0; n < n_steps; ++n) scene.step();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("DKT Case A: h = 1/%d, %d steps, %s\n", inv_h, n_steps,
              std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "default threads");
  std::printf("%-28s %12s %10s %8s\n", "sub-step", "ms/call", "calls", "share");
  double stepping = 0.0;
  for (const auto& [name, t] : scene.timers()) stepping += t.seconds;
  for (const auto& [name, t] : scene.timers())
    std::printf("%-28s %12.3f %10ld %7.1f%%\n", name.c_str(), 1e3 * t.seconds / t.calls, t.calls,
                100.0 * t.seconds / stepping);
  const auto& tm = scene.timers();
  const double coupling =
      tm.at("rigidity_step").seconds + tm.at("recover_particle_velocity").seconds;
  std::printf(
      "setup %.2f s, stepping %.2f s, total %.2f s; rigidity + projection %.1f%% of the step\n",
      setup, stepping, total, 100.0 * coupling / stepping);
  std::printf("peak memory %.0f MB; rigidity iterations %ld, max residual %.1e\n",
              ru.ru_maxrss / 1024.0, scene.rigidity_iterations(), scene.max_rigidity_residual());
  return 0;
}
