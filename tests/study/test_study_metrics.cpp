// Unit tests of the study metrics (study/StudyMetrics.hpp) on synthetic series with known
// answers, without running anything: observed orders, particle statistics (end, at, mean,
// trajectory), the three events (drafting, kissing, tumbling), probe profiles and points
// against exact polynomials and reference runs, and reading a run folder's CSV files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/StudyMetrics.hpp"
#include "tests/TempDir.hpp"

namespace {

namespace fs = std::filesystem;
using dlm::study::BodySeries;
using dlm::study::metric_error;
using dlm::study::metric_value;
using dlm::study::observed_order;
using dlm::study::ProbeProfile;
using dlm::study::RunOutputs;
using dlm::study::StudyMetric;
using dlm::study::StudyReference;

/// A body sampled at t = 0, dt, ..., t_end with rows t,x,y,theta,u,v,omega from `f(t)`.
template <class F>
BodySeries series(double t_end, double dt, F&& f) {
  BodySeries s;
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i <= n; ++i) s.push_back(f(i * dt));
  return s;
}

StudyMetric particle(const std::string& quantity, const std::string& statistic) {
  StudyMetric m;
  m.kind = "particle";
  m.quantity = quantity;
  m.statistic = statistic;
  return m;
}

TEST(ObservedOrder, IsTheSlopeOfLogErrorAgainstLogP) {
  EXPECT_NEAR(observed_order({0.1, 0.05, 0.025}, {3e-2, 7.5e-3, 1.875e-3}), 2.0, 1e-12);
  EXPECT_NEAR(observed_order({0.04, 0.02, 0.01}, {0.8, 0.4, 0.2}), 1.0, 1e-12);
  // least squares through scattered points: log e = 1.5 log p -+ 0.1 alternately. With
  // X = log p = 0, l, 2l, 3l (l = log 2) the slope is 1.5 + sum (X - X_mean) d / sum (X - X_mean)^2
  // = 1.5 + 0.2 l / (5 l^2).
  const std::vector<double> p = {1, 2, 4, 8};
  std::vector<double> e;
  for (std::size_t i = 0; i < p.size(); ++i)
    e.push_back(std::pow(p[i], 1.5) * std::exp(i % 2 ? 0.1 : -0.1));
  const double expected = 1.5 + 0.04 / std::log(2.0);
  EXPECT_NEAR(observed_order(p, e), expected, 1e-12);
}

TEST(ObservedOrder, SkipsNonPositiveAndNonFinitePointsAndNeedsTwo) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NEAR(observed_order({0.1, 0.05, 0.025, 0.0}, {1e-2, nan, 6.25e-4, 1.0}), 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(observed_order({0.1}, {1e-2})));
  EXPECT_TRUE(std::isnan(observed_order({0.1, 0.1}, {1e-2, 2e-2})));  // a single p
  EXPECT_TRUE(std::isnan(observed_order({0.1, 0.05}, {0.0, -1.0})));
}

TEST(ParticleMetrics, EndAtMeanAndSpeedOfALinearSeries) {
  // x = 1 + 2 t, y = 5 - t, u = 3, v = -4 (speed 5), sampled every 0.1 s to 1 s
  RunOutputs run;
  run.bodies = {series(1.0, 0.1, [](double t) {
    return std::array<double, 7>{t, 1 + 2 * t, 5 - t, 0.0, 3.0, -4.0, 0.5 * t};
  })};
  EXPECT_DOUBLE_EQ(metric_value(particle("x", "end"), run), 3.0);
  auto at = particle("y", "at");
  at.t = 0.37;  // between samples: linear interpolation, exact for a linear series
  EXPECT_NEAR(metric_value(at, run), 5 - 0.37, 1e-14);
  auto mean = particle("x", "mean");
  mean.window = {0.25, 0.75};  // mean of a linear function: its value at the midpoint
  EXPECT_NEAR(metric_value(mean, run), 1 + 2 * 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(metric_value(particle("speed", "end"), run), 5.0);
  EXPECT_NEAR(metric_value(particle("omega", "end"), run), 0.5, 1e-15);
  auto outside = particle("x", "at");
  outside.t = 2.0;  // after the run: no value
  EXPECT_TRUE(std::isnan(metric_value(outside, run)));
  auto missing = particle("x", "end");
  missing.body = 3;
  EXPECT_TRUE(std::isnan(metric_value(missing, run)));
}

TEST(ParticleMetrics, MeanOfAQuadraticIsTheTrapezoidalRuleOnTheSamples) {
  // x = t^2 on samples every 0.5 s over [0, 1]: trapezoid (0 + 2*0.25 + 1) / 4 = 0.375
  RunOutputs run;
  run.bodies = {
      series(1.0, 0.5, [](double t) { return std::array<double, 7>{t, t * t, 0, 0, 0, 0, 0}; })};
  auto mean = particle("x", "mean");
  mean.window = {0.0, 1.0};
  EXPECT_DOUBLE_EQ(metric_value(mean, run), 0.375);
}

TEST(ParticleMetrics, ErrorsAgainstExactValuesAbsoluteAndRelative) {
  RunOutputs run;
  run.bodies = {
      series(1.0, 0.5, [](double t) { return std::array<double, 7>{t, 2.0, 0, 0, 0, -1.5, 0}; })};
  auto m = particle("v", "end");
  m.reference = StudyReference::exact;
  m.exact = -1.6;
  EXPECT_NEAR(metric_error(m, run, nullptr), 0.1, 1e-14);
  m.relative = true;
  EXPECT_NEAR(metric_error(m, run, nullptr), 0.1 / 1.6, 1e-14);
}

TEST(ParticleMetrics, TrajectoryIsTheLargestDifferenceToTheReferenceRun) {
  // reference: x = t, y = 1, sampled every 0.05 s; run: x = t + 0.01 sin(pi t), y = 1.002,
  // sampled every 0.1 s. The position error max_t |X - X_ref| over t <= 1 is at t = 1/2.
  RunOutputs ref, run;
  ref.bodies = {
      series(2.0, 0.05, [](double t) { return std::array<double, 7>{t, t, 1.0, 0, 1.0, 0, 0}; })};
  run.bodies = {series(2.0, 0.1, [](double t) {
    return std::array<double, 7>{t, t + 0.01 * std::sin(std::numbers::pi * t), 1.002, 0, 1.0, 0, 0};
  })};
  auto m = particle("position", "trajectory");
  m.until = 1.0;
  EXPECT_NEAR(metric_error(m, run, &ref), std::hypot(0.01, 0.002), 1e-12);
  auto x = particle("x", "trajectory");
  x.until = 1.0;
  x.relative = true;  // divided by the largest |x_ref| compared, 1
  EXPECT_NEAR(metric_error(x, run, &ref), 0.01, 1e-12);
  EXPECT_TRUE(std::isnan(metric_error(m, run, nullptr)));  // needs a reference run
  RunOutputs short_ref;
  short_ref.bodies = {
      series(0.5, 0.05, [](double t) { return std::array<double, 7>{t, t, 1.0, 0, 1.0, 0, 0}; })};
  EXPECT_TRUE(std::isnan(metric_error(m, run, &short_ref)));  // the reference ends too early
}

/// Two disks of radius 0.1: body 1 fixed at the origin, body 0 at centre distance 0.2 + g(t)
/// straight above it (surface gap g(t)), sampled every dt.
template <class G>
RunOutputs pair_with_gap(double t_end, double dt, G&& gap) {
  RunOutputs run;
  run.radii = {0.1, 0.1};
  run.bodies = {
      series(t_end, dt,
             [&](double t) { return std::array<double, 7>{t, 0, 0.2 + gap(t), 0, 0, 0, 0}; }),
      series(t_end, dt, [](double t) { return std::array<double, 7>{t, 0, 0, 0, 0, 0, 0}; })};
  return run;
}

StudyMetric event(const std::string& name) {
  StudyMetric m;
  m.kind = "event";
  m.event = name;
  m.body = 0;
  m.other = 1;
  return m;
}

TEST(EventMetrics, DraftingIsTheFirstTimeTheGapFallsBelowTheThresholdLinearInTime) {
  const RunOutputs run = pair_with_gap(2.0, 0.1, [](double t) { return 1.0 - t; });
  auto m = event("drafting");
  m.gap = 0.45;
  EXPECT_NEAR(metric_value(m, run), 0.55, 1e-12);
  m.gap = -5.0;  // never
  EXPECT_TRUE(std::isnan(metric_value(m, run)));
}

TEST(EventMetrics, KissingIsTheVertexOfTheParabolaThroughTheSamplesAroundTheMinimum) {
  // gap = (t - 0.637)^2 + 0.01: an exact parabola, so the three-point vertex is exact
  const RunOutputs run =
      pair_with_gap(1.5, 0.05, [](double t) { return (t - 0.637) * (t - 0.637) + 0.01; });
  auto m = event("kissing");
  m.span = 0.2;
  EXPECT_NEAR(metric_value(m, run), 0.637, 1e-9);
  // a dip within span of the start is no kiss: the window must lie inside the run
  const RunOutputs early =
      pair_with_gap(1.0, 0.05, [](double t) { return (t - 0.1) * (t - 0.1) + 0.01; });
  EXPECT_TRUE(std::isnan(metric_value(m, early)));
  // the error against another run: the difference of the two event times
  const RunOutputs later =
      pair_with_gap(1.5, 0.05, [](double t) { return (t - 0.737) * (t - 0.737) + 0.01; });
  EXPECT_NEAR(metric_error(m, later, &run), 0.1, 1e-9);
}

TEST(EventMetrics, TumblingIsWhenTheLineOfCentresPassesHorizontal) {
  // body 0 circles body 1: angle from the vertical w t, 90 degrees at t = 0.6
  const double w = std::numbers::pi / 2 / 0.6;
  RunOutputs run;
  run.radii = {0.1, 0.1};
  run.bodies = {
      series(1.0, 0.1,
             [&](double t) {
               return std::array<double, 7>{
                   t, 0.3 * std::sin(w * t), 0.3 * std::cos(w * t), 0, 0, 0, 0};
             }),
      series(1.0, 0.1, [](double t) { return std::array<double, 7>{t, 0, 0, 0, 0, 0, 0}; })};
  auto m = event("tumbling");
  // the angle is linear in t, so linear interpolation between samples is exact
  EXPECT_NEAR(metric_value(m, run), 0.6, 1e-12);
}

ProbeProfile parabola_probe(double bump) {
  // 11 points on x = 2, y = 0..1 with u = 4 y (1 - y), plus `bump` at y = 0.5
  ProbeProfile p;
  p.t = 3.0;
  for (int i = 0; i <= 10; ++i) {
    const double y = i / 10.0;
    p.x.push_back(2.0);
    p.y.push_back(y);
    p.u.push_back(4 * y * (1 - y) + (i == 5 ? bump : 0.0));
    p.v.push_back(0.0);
    p.p.push_back(-y);
  }
  return p;
}

/// The profile of u along probe `probe` against an exact reference in y (set by the caller).
StudyMetric exact_profile_of_u(const std::string& probe) {
  StudyMetric m;
  m.kind = "probe";
  m.probe = probe;
  m.quantity = "u";
  m.statistic = "profile";
  m.reference = StudyReference::exact;
  m.variable = "y";
  return m;
}

TEST(ProbeMetrics, ProfileAgainstAnExactPolynomialInMaxAndRmsNorms) {
  RunOutputs run;
  run.probes["mid"] = parabola_probe(1e-3);
  StudyMetric m = exact_profile_of_u("mid");
  m.polynomial = {{1, 4.0}, {2, -4.0}};
  EXPECT_NEAR(metric_error(m, run, nullptr), 1e-3, 1e-15);
  m.norm = "rms";
  EXPECT_NEAR(metric_error(m, run, nullptr), 1e-3 / std::sqrt(11.0), 1e-15);
  m.norm = "max";
  m.relative = true;  // divided by max |u_exact| = 1
  EXPECT_NEAR(metric_error(m, run, nullptr), 1e-3, 1e-15);
  m.probe = "elsewhere";
  EXPECT_TRUE(std::isnan(metric_error(m, run, nullptr)));
}

TEST(ProbeMetrics, ProfileAgainstATableOfPublishedValuesInterpolatedLinearly) {
  RunOutputs run;
  run.probes["mid"] = parabola_probe(1e-3);  // u = 4 y (1 - y), +1e-3 at y = 0.5
  StudyMetric m = exact_profile_of_u("mid");
  // At a sample (y = 0.5: 1 + 1e-3 against 1) and between samples: at y = 0.25 the linear
  // interpolant of the parabola is (u(0.2) + u(0.3)) / 2 = 0.74 against 0.75.
  m.table = {{0.5, 1.0}, {0.25, 0.75}};
  EXPECT_NEAR(metric_error(m, run, nullptr), 0.01, 1e-14);
  m.norm = "rms";
  EXPECT_NEAR(metric_error(m, run, nullptr), std::sqrt((1e-6 + 1e-4) / 2.0), 1e-14);
  m.table = {{1.5, 0.0}};  // outside the probe: no error can be formed
  EXPECT_TRUE(std::isnan(metric_error(m, run, nullptr)));
}

TEST(ProbeMetrics, ProfileAgainstAReferenceRunAndPointValues) {
  RunOutputs run, ref;
  run.probes["mid"] = parabola_probe(2e-3);
  ref.probes["mid"] = parabola_probe(0.0);
  StudyMetric m;
  m.kind = "probe";
  m.probe = "mid";
  m.quantity = "u";
  m.statistic = "profile";
  EXPECT_NEAR(metric_error(m, run, &ref), 2e-3, 1e-15);
  ref.probes["mid"].y[3] += 0.01;  // not the same sample points: no error can be formed
  EXPECT_TRUE(std::isnan(metric_error(m, run, &ref)));
  m.statistic = "point";
  m.point = {2.0, 0.52};  // nearest sample y = 0.5
  EXPECT_DOUBLE_EQ(metric_value(m, run), 1.0 + 2e-3);
  m.quantity = "p";
  EXPECT_DOUBLE_EQ(metric_value(m, run), -0.5);
}

class RunFolder : public dlm::test::TempDirTest {
 protected:
  RunFolder() : TempDirTest("study_metrics") {}
  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(dir_ / "probes");
  }
};

TEST_F(RunFolder, ReadsParticlesByBodyAndTheLastOutputOfEachProbe) {
  std::ofstream(dir_ / "particles.csv") << "t,id,x,y,theta,u,v,omega,fx,fy,torque\n"
                                           "0,0,1,2,0,0,0,0,0,0,0\n0,1,3,4,0,0,0,0,0,0,0\n"
                                           "0.5,0,1.5,2,0.1,1,0,0.2,1,2,3\n"
                                           "0.5,1,3,3.5,0,0,-1,0,4,5,6\n";
  std::ofstream(dir_ / "probes" / "c.csv") << "t,x,y,u,v,p\n"
                                              "0,1,0,0,0,0\n0,1,1,0,0,0\n"
                                              "0.5,1,0,0.25,0,-1\n0.5,1,1,0.75,0,-2\n";
  const RunOutputs out = dlm::study::read_run_outputs(dir_.string(), {0.1, 0.2});
  ASSERT_EQ(out.bodies.size(), 2u);
  ASSERT_EQ(out.bodies[1].size(), 2u);
  EXPECT_EQ(out.bodies[1][1], (std::array<double, 7>{0.5, 3, 3.5, 0, 0, -1, 0}));
  EXPECT_EQ(out.bodies[0][1][6], 0.2);
  EXPECT_EQ(out.radii, (std::vector<double>{0.1, 0.2}));
  ASSERT_EQ(out.probes.count("c"), 1u);
  const auto& c = out.probes.at("c");
  EXPECT_EQ(c.t, 0.5);
  EXPECT_EQ(c.u, (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(c.p, (std::vector<double>{-1, -2}));
}

TEST_F(RunFolder, AMalformedFileNamesTheFileAndTheLine) {
  std::ofstream(dir_ / "particles.csv") << "t,id,x,y,theta,u,v,omega,fx,fy,torque\n"
                                           "0,0,1,2,0,0,0,0,0,0,0\n0,1,3\n";
  try {
    dlm::study::read_run_outputs(dir_.string(), {});
    FAIL() << "no error for a short row";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("particles.csv: line 3 has 3 numbers, expected 11"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir_ / "particles.csv") << "t,id,x,y\n";
  EXPECT_THROW(dlm::study::read_run_outputs(dir_.string(), {}), std::runtime_error);
}

}  // namespace
