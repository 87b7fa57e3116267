// Regression test (label "regression"): lid-driven cavity against Ghia, Ghia & Shin (1982),
// Table I, u on the vertical centre line x = 0.5. Unit cavity, lid u = 1 (the lid owns the top
// corners), rho = 1, eta = 1/Re, gravity 0, run from rest to a steady state with the full split
// scheme (Eqs. 28 + 29, characteristics at Courant numbers above 1).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fluid/FluidSolver.hpp"

namespace dlm::fluid {
namespace {

struct GhiaRow {
  double y, u100, u1000;
};

std::vector<GhiaRow> read_ghia() {
  std::ifstream in(std::string(DLMFD_SOURCE_DIR) + "/tests/fluid/data/ghia1982_u.csv");
  std::vector<GhiaRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'y') continue;
    std::istringstream s(line);
    GhiaRow r{};
    char comma = 0;
    s >> r.y >> comma >> r.u100 >> comma >> r.u1000;
    rows.push_back(r);
  }
  return rows;
}

/// Max |u_h(0.5, y_k) - u_Ghia(y_k)| over the table rows after running to steady state.
double cavity_error(double re, int n, double dt, double t_max, int* steps_out,
                    const std::string& scheme = "splitting") {
  FluidOptions o;
  o.lx = o.ly = 1.0;
  o.h = 1.0 / n;
  o.density = 1.0;
  o.viscosity = 1.0 / re;
  o.gravity = {0.0, 0.0};
  o.n_threads = 1;  // small mesh: threads cost more than they give on a shared machine
  o.walls[static_cast<int>(Side::top)] = {1.0, 0.0, "uniform"};
  o.time_scheme = scheme;
  if (scheme == "bdf2") {  // the whole viscosity in its one solve
    o.alpha = 1.0;
    o.beta = 0.0;
  }
  FluidSolver s(o, dt);
  const int n_max = static_cast<int>(std::lround(t_max / dt));
  int steps = -1;
  for (int k = 1; k <= n_max; ++k) {
    const Eigen::VectorXd ux = s.velocity_x();
    s.stokes_step(k * dt);
    s.advection_step(k * dt);
    // Steady state: max |du/dt| < 1e-4 (lid speed 1, cavity size 1).
    if ((s.velocity_x() - ux).cwiseAbs().maxCoeff() < 1e-4 * dt) {
      steps = k;
      break;
    }
  }
  *steps_out = steps;
  const auto rows = read_ghia();
  EXPECT_EQ(rows.size(), 17u);
  double err = 0;
  for (const auto& r : rows) {
    const double ref = re < 500 ? r.u100 : r.u1000;
    err = std::max(err, std::abs(s.sample(0.5, r.y).u - ref));
  }
  return err;
}

TEST(LidDrivenCavity, Re100MatchesGhia) {
  int steps = 0;
  const double err = cavity_error(100.0, 64, 0.02, 20.0, &steps);  // Courant 1.3 at the lid
  std::printf("cavity Re=100 h=1/64 dt=0.02: steady after %d steps, max |u - u_Ghia| = %.4f\n",
              steps, err);
  EXPECT_GT(steps, 0);
  EXPECT_LT(err, 0.02);  // measured 0.0162
}

TEST(LidDrivenCavity, Re1000MatchesGhia) {
  int steps = 0;
  const double err = cavity_error(1000.0, 96, 0.03, 60.0, &steps);  // Courant 2.9 at the lid
  std::printf("cavity Re=1000 h=1/96 dt=0.03: steady after %d steps, max |u - u_Ghia| = %.4f\n",
              steps, err);
  // Measured 0.082 (h = 1/64, dt = 0.05 gave 0.113): the thin wall layers of Re = 1000 need a
  // finer mesh, and the first-order splitting leaves an O(dt) error in the steady state.
  EXPECT_GT(steps, 0);
  EXPECT_LT(err, 0.09);
}

TEST(LidDrivenCavity, Re1000WithBdf2HalvesTheError) {
  int steps = 0;
  const double err = cavity_error(1000.0, 96, 0.03, 60.0, &steps, "bdf2");
  std::printf(
      "cavity Re=1000 h=1/96 dt=0.03 bdf2: steady after %d steps, max |u - u_Ghia| = %.4f\n", steps,
      err);
  // fluid.time_scheme "bdf2" (second order in time): measured 0.0407 when steady (t = 49 s;
  // 0.0403 at t = 60 s in the study, the same at dt = 0.015, 0.0412 at 0.06: what is left is
  // the error in h, docs/studies.md), against 0.082 for the splitting at this dt above. The
  // bound 0.045 was set after that measurement: it keeps the time error below a tenth of the
  // splitting's.
  EXPECT_GT(steps, 0);
  EXPECT_LT(err, 0.045);
}

}  // namespace
}  // namespace dlm::fluid
