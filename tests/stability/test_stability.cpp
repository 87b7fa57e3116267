// CI subset of the stability suite (bench/stability/stability_suite.cpp, docs/stability.md):
// each test runs one cheap case of configs/stability/ through bench_stability, which checks the
// outcome (exit 0, or exit 3 with a named cause), NaN/Inf, the rigidity residual, the energy or
// speed bound, overlaps and (Oldroyd-B) the positive definiteness of the conformation, and exits
// non-zero if any check fails. About 30 s in all on one core.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace {

/// Runs bench_stability on one case; returns its exit code, with its output in `output`.
int run_case(const std::string& name, std::string& output) {
  const auto work = std::filesystem::temp_directory_path() /
                    ("dlmfd_stability_ci_" + std::to_string(getpid()) + "_" + name);
  const std::string cmd = std::string(DLMFD_STABILITY_SUITE) + " --dlmfd " + DLMFD_BINARY +
                          " --timeout 120 --case " + name + " --work " + work.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) output += buf;
  const int status = p ? pclose(p) : -1;
  std::filesystem::remove_all(work);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class StabilityCase : public ::testing::TestWithParam<const char*> {};

TEST_P(StabilityCase, PassesEveryCheck) {
  std::string output;
  EXPECT_EQ(run_case(GetParam(), output), 0) << output;
}

// Cases that pass today, one of each kind: a settling disk (rho_s/rho_f = 2), the dry contact
// stiffness ladder at 1e3 and 1e6 times the soft spring (the latter stops loudly with substep),
// the stiffest Glowinski force in fluid with substep (stops loudly), bodies touching at t = 0
// (stops loudly), the Re = 100 cavity at Courant 2, Oldroyd-B Couette flow at Wi = 10; with the
// non-smooth contact, bodies touching at t = 0 and a disk of rho_s = 1000 landing; a disk of
// rho_s / rho_f = 0.2 rising with the virtual mass (issue 14; density_0p1_direct, which the
// energy guard used to stop, now runs to its end with it).
INSTANTIATE_TEST_SUITE_P(Ci, StabilityCase,
                         ::testing::Values("density_2", "dry_spring_k1e9_substep",
                                           "dry_spring_k1e12_substep",
                                           "fluid_glowinski_eps1e-8_substep", "touching_substep",
                                           "cavity_re100_courant2", "oldroyd_b_couette_wi10",
                                           "fluid_glowinski_eps1e-5_substep", "touching_cvode",
                                           "density_0p1_direct", "touching_nonsmooth",
                                           "density_1000_nonsmooth", "density_0p2"));

}  // namespace
