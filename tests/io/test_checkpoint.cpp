// Unit tests of checkpoint.h5 without the dlmfd executable: write_checkpoint then
// read_checkpoint gives back every field of coupler::SceneState bit for bit (coupled and dry
// states), the resolved scene and the version; unreadable files are ConfigErrors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "io/Checkpoint.hpp"
#include "io/ConfigError.hpp"
#include "io/RunRecord.hpp"
#include "tests/TempDir.hpp"

namespace {

namespace fs = std::filesystem;
using dlm::coupler::SceneState;

/// Same bits (so -0.0 differs from 0.0 and NaN payloads are compared too).
bool same_bits(const double* a, const double* b, std::size_t n) {
  return n == 0 || std::memcmp(a, b, n * sizeof(double)) == 0;
}
template <class M>
::testing::AssertionResult same(const M& a, const M& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure()
           << "shape " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  if (!same_bits(a.data(), b.data(), static_cast<std::size_t>(a.size())))
    return ::testing::AssertionFailure() << "values differ";
  return ::testing::AssertionSuccess();
}

class Checkpoint : public dlm::test::TempDirTest {
 protected:
  Checkpoint() : TempDirTest("checkpoint") {}

  /// A state of `n_bodies` bodies and `n_nodes` fluid nodes filled with awkward values:
  /// random doubles over many decades, -0.0, the smallest subnormal, the largest double.
  static SceneState awkward_state(int n_bodies, int n_nodes, std::size_t n_rheology) {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-300, 300);
    auto value = [&] { return std::ldexp(mantissa(rng), exponent(rng)); };
    auto vector = [&](int n) {
      Eigen::VectorXd v(n);
      for (int i = 0; i < n; ++i) v[i] = value();
      if (n > 2) {
        v[0] = -0.0;
        v[1] = std::numeric_limits<double>::denorm_min();
        v[2] = std::numeric_limits<double>::max();
      }
      return v;
    };
    auto matrix = [&](int n) {
      Eigen::Matrix2Xd m(2, n);
      for (int i = 0; i < n; ++i) m.col(i) << value(), value();
      return m;
    };
    SceneState s;
    s.step = 123456789012L;
    s.time = 0.1 + 0.2;  // 0.30000000000000004
    s.first_step = false;
    s.dry_time = value();
    s.dry_step = -7;
    s.dry_initial_energy = value();
    s.energy_reference = value();
    s.fluid.ux = vector(n_nodes);
    s.fluid.uy = vector(n_nodes);
    s.fluid.p = vector(n_nodes / 4);
    for (std::size_t i = 0; i < n_rheology; ++i) s.fluid.rheology.push_back(value());
    s.fluid.prev_ux = vector(n_nodes);  // u^{n-1} of fluid.time_scheme "bdf2"
    s.fluid.prev_uy = vector(n_nodes);
    s.x = matrix(n_bodies);
    s.u = matrix(n_bodies);
    s.u_prev = matrix(n_bodies);
    s.theta = vector(n_bodies);
    s.omega = vector(n_bodies);
    s.omega_prev = vector(n_bodies);
    return s;
  }

  static void expect_equal(const SceneState& a, const SceneState& b) {
    EXPECT_EQ(a.step, b.step);
    EXPECT_TRUE(same_bits(&a.time, &b.time, 1));
    EXPECT_EQ(a.first_step, b.first_step);
    EXPECT_TRUE(same_bits(&a.dry_time, &b.dry_time, 1));
    EXPECT_EQ(a.dry_step, b.dry_step);
    EXPECT_TRUE(same_bits(&a.dry_initial_energy, &b.dry_initial_energy, 1));
    EXPECT_TRUE(same_bits(&a.energy_reference, &b.energy_reference, 1));
    EXPECT_TRUE(same(a.fluid.ux, b.fluid.ux)) << "fluid.ux";
    EXPECT_TRUE(same(a.fluid.uy, b.fluid.uy)) << "fluid.uy";
    EXPECT_TRUE(same(a.fluid.p, b.fluid.p)) << "fluid.p";
    EXPECT_TRUE(same(a.fluid.prev_ux, b.fluid.prev_ux)) << "fluid.prev_ux";
    EXPECT_TRUE(same(a.fluid.prev_uy, b.fluid.prev_uy)) << "fluid.prev_uy";
    ASSERT_EQ(a.fluid.rheology.size(), b.fluid.rheology.size());
    EXPECT_TRUE(
        same_bits(a.fluid.rheology.data(), b.fluid.rheology.data(), a.fluid.rheology.size()))
        << "fluid.rheology";
    EXPECT_TRUE(same(a.x, b.x)) << "x";
    EXPECT_TRUE(same(a.u, b.u)) << "u";
    EXPECT_TRUE(same(a.u_prev, b.u_prev)) << "u_prev";
    EXPECT_TRUE(same(a.theta, b.theta)) << "theta";
    EXPECT_TRUE(same(a.omega, b.omega)) << "omega";
    EXPECT_TRUE(same(a.omega_prev, b.omega_prev)) << "omega_prev";
  }
};

TEST_F(Checkpoint, RoundTripGivesBackEveryFieldBitForBit) {
  const SceneState s = awkward_state(3, 40, 120);
  const std::string path = (dir_ / "checkpoint.h5").string();
  const std::string scene = R"({"name": "t", "time": {"end": 1.5}})";
  dlm::io::write_checkpoint(path, s, scene);
  EXPECT_FALSE(fs::exists(path + ".tmp"));  // written under a temporary name, then renamed
  const dlm::io::Checkpoint c = dlm::io::read_checkpoint(path);
  EXPECT_EQ(c.resolved_json, scene);
  EXPECT_EQ(c.version, dlm::io::version_string());
  expect_equal(s, c.state);
  EXPECT_TRUE(c.state.fluid.ux[0] == 0.0 && std::signbit(c.state.fluid.ux[0]));  // -0.0 kept
}

TEST_F(Checkpoint, DryStateWithoutFluidAndAFirstStepFlagRoundTrips) {
  SceneState s = awkward_state(2, 0, 0);
  s.first_step = true;
  s.step = 0;
  const std::string path = (dir_ / "dry.h5").string();
  dlm::io::write_checkpoint(path, s, "{}");
  const auto c = dlm::io::read_checkpoint(path);
  expect_equal(s, c.state);
  EXPECT_EQ(c.state.fluid.ux.size(), 0);
  EXPECT_TRUE(c.state.fluid.rheology.empty());
}

TEST_F(Checkpoint, OverwritingKeepsOnlyTheNewState) {
  const std::string path = (dir_ / "checkpoint.h5").string();
  dlm::io::write_checkpoint(path, awkward_state(3, 40, 0), "{}");
  SceneState later = awkward_state(1, 8, 3);
  later.step = 2;
  dlm::io::write_checkpoint(path, later, "{\"a\": 1}");
  const auto c = dlm::io::read_checkpoint(path);
  expect_equal(later, c.state);
  EXPECT_EQ(c.resolved_json, "{\"a\": 1}");
}

TEST_F(Checkpoint, UnreadableFilesAreConfigErrorsNamingTheFile) {
  const std::string missing = (dir_ / "nope.h5").string();
  try {
    dlm::io::read_checkpoint(missing);
    FAIL() << "no error for a missing file";
  } catch (const dlm::io::ConfigError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find("no such checkpoint file"), std::string::npos);
  }
  const std::string text = (dir_ / "text.h5").string();
  std::ofstream(text) << "not HDF5\n";
  try {
    dlm::io::read_checkpoint(text);
    FAIL() << "no error for a text file";
  } catch (const dlm::io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable dlmfd checkpoint"), std::string::npos);
  }
}

TEST(RestartDifferences, IgnoreTimeEndAndOutputAndNameTheRest) {
  const std::string a =
      R"({"name": "a", "time": {"end": 1, "dt": 0.01}, "output": {"every": 5},
          "fluid": {"viscosity": 0.01}, "particles": {"list": [{"x": 1}]}})";
  const std::string b =
      R"({"name": "b", "time": {"end": 2, "dt": 0.01}, "output": {"every": 1},
          "fluid": {"viscosity": 0.02}, "particles": {"list": [{"x": 1}, {"x": 2}]}})";
  EXPECT_TRUE(dlm::io::restart_differences(a, a).empty());
  const auto d = dlm::io::restart_differences(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], "/fluid/viscosity: checkpoint 0.01, scene 0.02");
  EXPECT_EQ(d[1], "/particles/list/1/x: checkpoint (absent), scene 2");
}

}  // namespace
