#pragma once
/// \file StudyMetrics.hpp
/// The outputs of one finished run that a study's metrics read (particles.csv, probes/*.csv),
/// and the metric values and errors (definitions in StudyConfig.hpp, StudyMetric).

#include <array>
#include <map>
#include <string>
#include <vector>

#include "study/StudyConfig.hpp"

namespace dlm::study {

/// Time series of one body: rows t, x, y, theta, u, v, omega (particles.csv order).
using BodySeries = std::vector<std::array<double, 7>>;

/// The last output of one probe: sample points and u, v, p.
struct ProbeProfile {
  double t = 0.0;
  std::vector<double> x, y, u, v, p;
};

/// What the metrics read from one run folder.
struct RunOutputs {
  std::vector<BodySeries> bodies;              ///< by body id
  std::vector<double> radii;                   ///< cm, from the run's scene
  std::map<std::string, ProbeProfile> probes;  ///< by probe name
};

/// Reads particles.csv (if any) and every probes/<name>.csv of `dir`. Throws std::runtime_error
/// naming the file and line on a malformed file.
RunOutputs read_run_outputs(const std::string& dir, const std::vector<double>& radii);

/// The metric's value on one run (NaN where it has none, e.g. a trajectory of every body).
double metric_value(const StudyMetric& m, const RunOutputs& run);

/// The metric's error on `run` against `reference` (a run's outputs, or nullptr for an exact
/// reference), absolute or relative as the metric says. NaN if it cannot be formed (e.g. the
/// event did not happen in one of the runs).
double metric_error(const StudyMetric& m, const RunOutputs& run, const RunOutputs* reference);

/// Least-squares slope of log e against log p over the points with e > 0 and p > 0 (the
/// observed order of convergence); NaN with fewer than two such points or a single p.
double observed_order(const std::vector<double>& p, const std::vector<double>& e);

}  // namespace dlm::study
