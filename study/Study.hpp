#pragma once
/// \file Study.hpp
/// `dlmfd study STUDY.json [--out DIR] [--jobs N] [--force] [--quiet]` and `dlmfd study --keys`:
/// validates the study and every run's scene (bad input: ConfigError, nothing written), runs
/// the ladder (StudyRunner), evaluates the metrics and writes DIR/study.csv, orders.csv,
/// study.md (StudyReport), then DIR/study.png with scripts/plot_study.py.
///  - DIR defaults to studies/<study name>; runs go to DIR/runs/<family>-<k>/.
///  - --jobs defaults to (CPUs this process may use) / (the study's threads), at least 1.
///  - The plot script is found at $DLMFD_SCRIPTS/plot_study.py, else in a `scripts/` folder
///    beside the executable or one of its parent folders, else beside the study file or one of
///    its parent folders (a source tree holds configs/ and scripts/ side by side). It runs under
///    $DLMFD_PYTHON, else /usr/bin/python3, else python3 on the PATH. Without it (or without
///    matplotlib) the tables are written and the PNG is reported as skipped; that is not an error.
/// Exit code: 0 when the study completed, also when some runs failed (the tables record them:
/// a failed run is a result, not a fatal error); 1 when stopped by a signal or on an I/O error.

#include <string>

namespace dlm::study {

/// The arguments of `dlmfd study` (parsed by the command line, app/main.cpp).
struct StudyArgs {
  std::string file;    ///< STUDY.json (not needed with `keys`)
  std::string out;     ///< output folder; empty: studies/<study name>
  int jobs = 0;        ///< runs at a time; 0: CPUs / threads per run
  bool force = false;  ///< run again even where a completed identical run exists
  bool quiet = false;  ///< no progress lines
  bool keys = false;   ///< print the STUDY.json key reference instead
};

/// Runs the `study` command; returns the exit code. Throws io::ConfigError on bad input.
int study_command(const StudyArgs& args);

}  // namespace dlm::study
