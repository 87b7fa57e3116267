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
#include <vector>

namespace dlm::study {

/// Runs the `study` command with its arguments (after the word `study`); returns the exit code.
/// Throws ConfigError on bad arguments or bad input.
int study_command(const std::vector<std::string>& args);

}  // namespace dlm::study
