// bench_fluid: cost of the fluid sub-steps on the seed's 2 x 8 cm channel (Case A parameters:
// rho 1, eta 0.01, g = -981, dt = 0.01), a printed table, never a timed assertion.
//
//   bench_fluid                      runs every (h, threads, rheology) row, each in its own
//                                    process: Newtonian at h = 1/48, 1/96, 1/144, 1/192 (the
//                                    cost's growth with N), Oldroyd-B at 1/96 (issue 7: its step
//                                    cost relative to Newtonian)
//   bench_fluid <1/h> <threads> [n] [rheology] [velocity solver]
//                                    one row: n timed steps (default 10) after 2 warm-up steps;
//                                    rheology newtonian (default) or oldroyd-b (lambda_r = 3 s,
//                                    eta_s / eta = 0.5, the model defaults)
//   bench_fluid solvers [n]          the velocity-block paths at h = 1/96, 2 threads, in two
//                                    interleaved rounds: auto (diagonal CG on this block) and
//                                    auto with cg_max_condition = 0 (multigrid-CG)
//   bench_fluid rheologies [n]       every registered rheology at h = 1/96, one thread, with
//                                    its default parameters, in two interleaved rounds (the
//                                    machine is shared: ratios to the newtonian row count)
//
// Columns: Uzawa it = Uzawa-CG iterations per Stokes sub-step; MG it = multigrid-CG iterations
// per step and velocity component, summed over all velocity solves of the step (0 = Cholesky);
// L nnz/row = Cholesky factor fill (0 = multigrid).
//
// The flow is a set of smooth vortices (speeds up to ~5 cm/s, Courant ~5 at h = 1/96) under
// gravity, so that Uzawa-CG and the characteristics do real work every step.

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fluid/FluidSolver.hpp"
#include "fluid/MemoryEstimate.hpp"
#include "fluid/Rheology.hpp"

using dlm::fluid::FluidOptions;
using dlm::fluid::FluidSolver;

namespace {

int run_row(int inv_h, int threads, int n_steps, const std::string& rheology,
            const std::string& velocity_solver) {
  FluidOptions o;  // seed Case A defaults: 2 x 8 cm, rho 1, eta 0.01, g -981
  o.h = 1.0 / inv_h;
  o.rheology.name = rheology;
  // "auto", "multigrid", "cholesky", or "auto-mg": auto with the diagonal-CG path off.
  o.velocity_solver.name = velocity_solver == "auto-mg" ? "auto" : velocity_solver;
  if (velocity_solver == "auto-mg") o.velocity_solver.parameters.set("cg_max_condition", 0.0);
  o.n_threads = threads;
  const double dt = 0.01;
  const auto t0 = std::chrono::steady_clock::now();
  FluidSolver s(o, dt);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double pi = std::acos(-1.0);
  const double c = 3.0;  // stream function psi = c sin^2(pi x / 2) sin^2(pi y / 2)
  s.set_initial_velocity([&](double x, double y) -> std::array<double, 2> {
    const double sx = std::sin(pi * x / 2), sy = std::sin(pi * y / 2);
    return {c * sx * sx * pi * sy * std::cos(pi * y / 2),
            -c * sy * sy * pi * sx * std::cos(pi * x / 2)};
  });
  double t = 0.0, stokes = 0.0, advection = 0.0;
  int iterations = 0;
  const auto& block = s.stokes_solver().velocity_block();
  long long mg0 = 0;
  for (int n = 0; n < n_steps + 2; ++n) {
    t += dt;
    if (n == 2) mg0 = block.multigrid_iterations();
    s.stokes_step(t);
    s.advection_step(t);
    if (n >= 2) {
      stokes += s.statistics().stokes_seconds;
      advection += s.statistics().advection_seconds;
      iterations += s.statistics().stokes_iterations;
    }
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double peak_mb = ru.ru_maxrss / 1024.0;
  const double umax =
      std::max(s.velocity_x().cwiseAbs().maxCoeff(), s.velocity_y().cwiseAbs().maxCoeff());
  std::printf(
      "| 1/%-3d | %-10s | %-9s | %7d | %7d | %2d | %8.2f | %8.2f | %7.1f | %8.2f | %6.1f | %6.1f | "
      "%8.1f "
      "| %8.1f "
      "| %5.2f | %5.1f |\n",
      inv_h, rheology.c_str(),
      block.uses_diagonal_cg() ? "cg" : (block.uses_multigrid() ? "multigrid" : "cholesky"),
      2 * s.mesh().n_nodes(), s.pressure_mesh().n_nodes(), threads, 1e3 * stokes / n_steps,
      1e3 * advection / n_steps, 1e3 * (stokes + advection) / n_steps, setup,
      static_cast<double>(iterations) / n_steps,
      static_cast<double>(block.multigrid_iterations() - mg0) / (2.0 * n_steps), peak_mb,
      dlm::fluid::estimate_memory_bytes(o) / 1048576.0,
      static_cast<double>(s.stokes_solver().velocity_block().factor_nonzeros()) /
          s.stokes_solver().velocity_block().n_interior(),
      umax * dt / o.h);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The machine is shared: spinning OpenMP threads lose badly when a core is taken by someone
  // else, so the benchmark asks for passive waiting (before the OpenMP runtime starts).
  setenv("OMP_WAIT_POLICY", "passive", 0);
  const bool rheologies = argc >= 2 && std::string(argv[1]) == "rheologies";
  const bool solvers = argc >= 2 && std::string(argv[1]) == "solvers";
  if (argc >= 3 && !rheologies && !solvers) {
    return run_row(std::atoi(argv[1]), std::atoi(argv[2]), argc >= 4 ? std::atoi(argv[3]) : 10,
                   argc >= 5 ? argv[4] : "newtonian", argc >= 6 ? argv[5] : "auto");
  }
  std::printf(
      "| h     | rheology   | velocity  | vel dofs | p dofs | th | Stokes ms | advect ms | step ms "
      "| setup s | "
      "Uzawa it | "
      "MG it | peak MB | est. MB | L nnz/row | Courant |\n");
  std::printf(
      "|-------|------------|-----------|---------|---------|----|----------|----------|---------|-"
      "---------|--"
      "------|------"
      "|-------|----|----------|-------|-------|\n");
  std::fflush(stdout);
  if (rheologies) {
    const std::string n = argc >= 3 ? argv[2] : "10";
    for (int round = 0; round < 2; ++round)
      for (const auto& entry : dlm::fluid::rheology_registry().entries()) {
        const std::string cmd = std::string(argv[0]) + " 96 1 " + n + " " + entry.name;
        if (std::system(cmd.c_str()) != 0) std::printf("row %s failed\n", entry.name.c_str());
        std::fflush(stdout);
      }
    return 0;
  }
  if (solvers) {
    // The velocity-block paths side by side (A B A B), 2 threads: the diagonal-CG path that
    // "auto" takes on the Case A block (condition bound ~4) against multigrid-CG.
    const std::string n = argc >= 3 ? argv[2] : "10";
    for (int round = 0; round < 2; ++round)
      for (const char* v : {"auto", "auto-mg"}) {
        const std::string cmd = std::string(argv[0]) + " 96 2 " + n + " newtonian " + v;
        if (std::system(cmd.c_str()) != 0) std::printf("row %s failed\n", v);
        std::fflush(stdout);
      }
    return 0;
  }
  struct Row {
    int inv_h;
    const char* rheology;
  };
  for (const Row row : {Row{48, "newtonian"}, Row{96, "newtonian"}, Row{96, "oldroyd-b"},
                        Row{144, "newtonian"}, Row{192, "newtonian"}}) {
    for (int threads : {1, 2}) {
      const std::string cmd = std::string(argv[0]) + " " + std::to_string(row.inv_h) + " " +
                              std::to_string(threads) + " 10 " + row.rheology;
      if (std::system(cmd.c_str()) != 0)
        std::printf("row 1/%d, %d threads, %s failed\n", row.inv_h, threads, row.rheology);
      std::fflush(stdout);
    }
  }
  return 0;
}
