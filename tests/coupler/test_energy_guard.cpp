// coupler/EnergyGuard: the reference (initial energy + wall-driven scale + floor) and the stop.
#include <gtest/gtest.h>

#include <cmath>

#include "coupler/EnergyGuard.hpp"
#include "coupler/RigiditySolver.hpp"

namespace dlm {
namespace {

coupler::SceneOptions box(double wall_speed, double growth) {
  coupler::SceneOptions s;
  fluid::FluidOptions f;  // 2 x 8 cm, rho_f = 1, g = -981
  f.walls[static_cast<int>(fluid::Side::top)].u = wall_speed;
  s.fluid = f;
  particles::ParticleOptions p;
  p.integrator.max_energy_growth = growth;
  s.particles = p;
  return s;
}

TEST(EnergyGuard, ReferenceIsInitialPlusWallScalePlusFloor) {
  // 0.5 rho_max U^2 |Omega| = 0.5 * 2 * 3^2 * 16 = 144; floor 1e-12 * 1 * 981 * 8 * 16.
  const coupler::EnergyGuard g(box(3.0, 0.5), 10.0, 2.0);
  EXPECT_NEAR(g.reference(), 10.0 + 144.0 + 1e-12 * 981.0 * 8.0 * 16.0, 1e-12);
}

TEST(EnergyGuard, StopsAboveTheAllowedGrowthOnlyAndNotWhenOff) {
  const coupler::EnergyGuard g(box(0.0, 0.5), 100.0, 1.0);
  const double limit = 1.5 * g.reference();
  EXPECT_NO_THROW(g.check(limit * (1.0 - 1e-12), 1.0, 100));
  try {
    g.check(limit * (1.0 + 1e-9), 1.0, 100);
    FAIL() << "no stop above the limit";
  } catch (const coupler::CouplingFailure& e) {
    EXPECT_NE(std::string(e.what()).find("step 100"), std::string::npos) << e.what();
  }
  EXPECT_THROW(g.check(std::nan(""), 1.0, 100), coupler::CouplingFailure);  // NaN stops too
  const coupler::EnergyGuard off(box(0.0, -1.0), 100.0, 1.0);
  EXPECT_NO_THROW(off.check(1e30, 1.0, 100));
}

}  // namespace
}  // namespace dlm
