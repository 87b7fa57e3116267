#pragma once
/// \file StudyRunner.hpp
/// Runs the ladder of a study: each run is a child `dlmfd run SCENE --quiet --force
/// --out DIR/runs/<id> --set ...` (fork and exec of /proc/self/exe, with OMP_NUM_THREADS = the
/// study's threads and OMP_WAIT_POLICY=passive unless set), `jobs` at a time. The child's wall
/// time (steady clock, fork to reap) and peak resident memory (wait4 rusage ru_maxrss) are
/// measured here and kept beside its outputs in `study_run.json`; its stdout and stderr go to
/// DIR/runs/<id>.log. A run folder that already holds a completed run of the identical resolved
/// scene is reused (not run again) unless `force`. A failed child (exit code 3, or any other) is
/// recorded, not fatal. SIGINT / SIGTERM: no new run is started, the running ones are asked to
/// stop (they write their final checkpoint), and the outcomes so far are returned.

#include <limits>
#include <string>
#include <vector>

#include "study/Process.hpp"
#include "study/StudyConfig.hpp"

namespace dlm::study {

/// What became of one run.
struct RunOutcome {
  std::string status = "not run";  ///< done | failed | interrupted | error | not run
  int exit_code = -1;              ///< the child's exit code (128 + signal if killed)
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();
  double peak_rss_mb = std::numeric_limits<double>::quiet_NaN();  ///< MiB (ru_maxrss)
  long long steps = 0;
  double t_end = std::numeric_limits<double>::quiet_NaN();  ///< simulated time reached, s
  bool reused = false;                                      ///< a previous identical run was kept
  std::string message;  ///< run.json message or why it did not run
};

class StudyRunner {
 public:
  /// `dir`: the study's output folder (created by run()); jobs >= 1.
  StudyRunner(const StudyConfig& study, std::string dir, int jobs, bool force, bool quiet);

  /// Runs (or reuses) every run of the study; returns their outcomes in study order.
  std::vector<RunOutcome> run();
  /// True if run() was stopped by SIGINT or SIGTERM.
  bool interrupted() const { return interrupted_; }
  /// DIR/runs/<id>
  std::string run_dir(std::size_t i) const;

 private:
  bool reusable(std::size_t i, RunOutcome& outcome) const;
  void finish(std::size_t i, const ChildExit& exit, RunOutcome& o) const;

  const StudyConfig& study_;
  std::string dir_;
  int jobs_;
  bool force_, quiet_;
  bool interrupted_ = false;
};

}  // namespace dlm::study
