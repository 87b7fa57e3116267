// Benchmark: the seed's DKT Case A (Section 4: 2 x 8 cm channel, h = 1/96, h_p = 1/64,
// dt = 0.01, two disks r = 0.1, rho_s = 1.01) through the full Marchuk-Yanenko step.
// Prints wall time per sub-step, the share of the rigidity and projection work, and peak
// memory. Goals: issue 5 (500 steps under 60 s, rigidity + projection under 10 %), issue 15
// (Case A in <= 17 s; docs/validation.md, Speed).
//
// usage: bench_dkt [n_steps = 500] [h_inverse = 96] [variant = scene]
//        bench_dkt compare [n_steps = 100]
// Variants of the fluid solvers (issue 15), each the same scene:
//   scene       as configs/dkt_case_a.json: solver_tol 1e-7, velocity blocks by "auto" (CG with
//               the diagonal on this block)
//   multigrid   solver_tol 1e-8, multigrid-CG velocity blocks (the solvers before issue 15 but
//               for the fast pressure Poisson solve of the preconditioner)
//   cg          solver_tol 1e-8, CG with the diagonal
// `compare` runs the three, each in its own process, in two interleaved rounds (A B C A B C: the
// machine is shared, ratios within a round count) and prints one table.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coupler/Scene.hpp"

namespace {

int run(int n_steps, int inv_h, const std::string& variant) {
  using namespace dlm;
  coupler::SceneOptions s;
  s.time = {0.0, n_steps * 0.01, 0.01};
  fluid::FluidOptions f;
  f.h = 1.0 / inv_h;
  if (variant == "scene") {
    f.solver_tol = 1e-7;
  } else if (variant == "multigrid") {
    f.solver_tol = 1e-8;
    f.velocity_solver.parameters.set("cg_max_condition", 0.0);
  } else if (variant == "cg") {
    f.solver_tol = 1e-8;
  } else {
    std::fprintf(stderr, "bench_dkt: unknown variant '%s' (scene, multigrid, cg)\n",
                 variant.c_str());
    return 2;
  }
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
  std::printf("DKT Case A: h = 1/%d, %d steps, variant %s, %s\n", inv_h, n_steps, variant.c_str(),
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
  const double cpu = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec +
                     1e-6 * ru.ru_stime.tv_usec;
  std::printf(
      "setup %.2f s, stepping %.2f s, total %.2f s (cpu %.2f s, cpu / wall %.2f); rigidity + "
      "projection %.1f%% of the step\n",
      setup, stepping, total, cpu, cpu / total, 100.0 * coupling / stepping);
  std::printf("peak memory %.0f MB; rigidity iterations %ld, max residual %.1e\n",
              ru.ru_maxrss / 1024.0, scene.rigidity_iterations(), scene.max_rigidity_residual());
  std::printf("| %-9s | %5d | %8.1f | %8.1f | %8.1f | %8.1f | %6.2f | %5.0f |\n", variant.c_str(),
              n_steps, 1e3 * stepping / n_steps, 1e3 * tm.at("stokes_step").seconds / n_steps,
              1e3 * tm.at("advection_step").seconds / n_steps,
              1e3 * tm.at("rigidity_step").seconds / n_steps, cpu / total, ru.ru_maxrss / 1024.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The machine is shared: passive OpenMP waits (before the OpenMP runtime starts).
  setenv("OMP_WAIT_POLICY", "passive", 0);
  if (argc >= 2 && std::string(argv[1]) == "compare") {
    const std::string n = argc >= 3 ? argv[2] : "100";
    std::string rows;
    for (int round = 0; round < 2; ++round)
      for (const char* v : {"multigrid", "cg", "scene"}) {
        const std::string cmd = std::string(argv[0]) + " " + n + " 96 " + v + " | tail -n 1";
        FILE* pipe = popen(cmd.c_str(), "r");
        char line[512];
        while (pipe && std::fgets(line, sizeof line, pipe)) rows += line;
        if (!pipe || pclose(pipe) != 0) rows += std::string("| ") + v + " failed |\n";
      }
    std::printf(
        "| variant   | steps | step ms  | Stokes   | advect.  | rigidity | cpu/wl | MB    |\n"
        "|-----------|-------|----------|----------|----------|----------|--------|-------|\n%s",
        rows.c_str());
    return 0;
  }
  return run(argc > 1 ? std::atoi(argv[1]) : 500, argc > 2 ? std::atoi(argv[2]) : 96,
             argc > 3 ? argv[3] : "scene");
}
