// Benchmark (issue 14): cost per step of the coupled scheme against the number of bodies on
// one mesh. The box and fluid of configs/sedimentation_1000.json (4 x 8 cm, h = 1/96, particle
// mesh 1/64, DKT fluid, dt = 0.005), disks r = 0.04, rho_s = 1.1 on the first N sites of its
// 40 x 25 lattice (spacing 0.1 cm from (0.05, 5.45)), N = 1, 10, 100, 1000; nonsmooth contact,
// direct rigidity solver, split coupling. Runs alternate N = 1, 10, 100, 1000, 1, 10, ... so
// that a shared machine's load falls on all alike. Prints ms per step, the ratio to N = 1
// (goal <= 1.5 at 1,000), and the share of the particle sub-steps: Eq. 24 (projection onto the
// rigid motions), the contact step (Eqs. 25-27), the rigidity step (Eq. 30).
//
// usage: bench_bodies [n_steps = 10] [rounds = 2]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "coupler/Scene.hpp"

namespace {

using namespace dlm;

coupler::SceneOptions scene(int n_bodies) {
  coupler::SceneOptions s;
  s.time = {0.0, 100.0, 0.005};
  fluid::FluidOptions f;
  f.lx = 4.0;
  f.ly = 8.0;
  f.h = 1.0 / 96;
  s.fluid = f;
  particles::ParticleOptions p;
  p.lx = f.lx;
  p.ly = f.ly;
  p.mesh_h = 1.0 / 64;
  p.collision = {"nonsmooth", {}};
  p.collision.parameters.set("friction", 0.3);
  p.collision.parameters.set("safety_gap", f.h / 2);
  for (int k = 0; k < n_bodies; ++k) {
    // Spread a subset over the lattice: every (1000 / N)-th site.
    const int site = k * (1000 / n_bodies);
    particles::ParticleSpec b;
    b.x = 0.05 + 0.1 * (site % 40);
    b.y = 5.45 + 0.1 * (site / 40);
    b.shape.parameters.set("radius", 0.04);
    b.density = 1.1;
    p.bodies.push_back(b);
  }
  s.particles = p;
  s.rigidity.solver = "direct";
  s.rigidity.coupling = "split";
  return s;
}

struct Timing {
  double per_step = 0.0;                  // ms
  std::map<std::string, double> substep;  // ms per step
};

Timing time_steps(int n_bodies, int n) {
  coupler::Scene sc(scene(n_bodies));
  sc.step();  // first step (no previous pressure) not timed
  const auto before = sc.timers();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) sc.step();
  Timing t;
  t.per_step =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  for (const auto& [name, entry] : sc.timers()) {
    const auto it = before.find(name);
    t.substep[name] = 1e3 * (entry.seconds - (it == before.end() ? 0.0 : it->second.seconds)) / n;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 10;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 2;
  std::printf("bench_bodies: %d steps per run, %d rounds, %s threads\n", n, rounds,
              std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "default");
  const std::vector<int> sizes = {1, 10, 100, 1000};
  std::map<int, std::vector<Timing>> runs;
  for (int r = 0; r < rounds; ++r)
    for (int nb : sizes) runs[nb].push_back(time_steps(nb, n));
  auto mean = [](const std::vector<Timing>& ts, const std::string& key) {
    double s = 0.0;
    for (const auto& t : ts) s += key.empty() ? t.per_step : t.substep.at(key);
    return s / static_cast<double>(ts.size());
  };
  const double one = mean(runs[1], "");
  std::printf(
      "\n| bodies | ms/step (runs) | / 1 body | Stokes | advection | Eq. 24 | contact | "
      "rigidity |\n|---|---|---|---|---|---|---|---|\n");
  for (int nb : sizes) {
    std::string each;
    for (const auto& t : runs[nb]) each += (each.empty() ? "" : ", ") + std::to_string(t.per_step);
    std::printf("| %d | %.1f (%s) | %.2f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", nb,
                mean(runs[nb], ""), each.c_str(), mean(runs[nb], "") / one,
                mean(runs[nb], "stokes_step"), mean(runs[nb], "advection_step"),
                mean(runs[nb], "recover_particle_velocity"), mean(runs[nb], "move_particles"),
                mean(runs[nb], "rigidity_step"));
  }
  return 0;
}
