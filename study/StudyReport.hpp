#pragma once
/// \file StudyReport.hpp
/// A study's results: every metric's value and error on every finished run (against the exact
/// value, the finest run of the run's family, or the reference run), the observed order of
/// each family and metric, and the files that hold them:
///   study.csv   one row per run: family, run, status, exit code, reused, the parameters (every
///               key any run overrides, as resolved in this run's scene), p, wall time, steps,
///               simulated end time, peak memory, then per metric value, error and reference
///               (the run id compared with, or "exact"), and the run's message;
///   orders.csv  family, metric, parameter, order, points, reference: the least-squares slope of
///               log error against log p over the family's finished runs except its reference;
///   study.md    the same as Markdown tables (metrics, runs, orders).

#include <string>
#include <vector>

#include "study/StudyConfig.hpp"
#include "study/StudyRunner.hpp"

namespace dlm::study {

struct MetricResult {
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();
  std::string reference;  ///< "exact", the reference run's id, or "" (not evaluated)
};

struct StudyOrder {
  std::string family;
  std::string metric;
  std::string parameter;  ///< key path, "1/" + key path if inverse
  double order = std::numeric_limits<double>::quiet_NaN();
  int points = 0;  ///< runs in the fit
};

struct StudyResults {
  std::vector<std::vector<MetricResult>> metrics;  ///< [run][metric]
  std::vector<StudyOrder> orders;                  ///< families x metrics that apply
  std::vector<std::string> warnings;               ///< outputs that could not be read, ...
};

/// Reads the outputs of the finished runs (folders `run_dirs`) and evaluates every metric.
StudyResults evaluate_study(const StudyConfig& study, const std::vector<RunOutcome>& outcomes,
                            const std::vector<std::string>& run_dirs);

/// Writes study.csv, orders.csv and study.md into `dir`.
void write_study_tables(const StudyConfig& study, const std::vector<RunOutcome>& outcomes,
                        const StudyResults& results, const std::string& dir);

}  // namespace dlm::study
