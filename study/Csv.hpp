#pragma once
/// \file Csv.hpp
/// Reading the numeric CSV files a run writes (particles.csv, probes/<name>.csv, steps.csv):
/// a header line of column names, then rows of numbers separated by commas. Shared by the
/// study metrics (strict: a malformed file is an error naming the file and line) and
/// bench_stability (lenient: it also reads what a killed or failing run left behind and counts
/// what is not a finite number).

#include <filesystem>
#include <string>
#include <vector>

namespace dlm::study {

struct CsvTable {
  std::vector<std::string> header;        ///< column names
  std::vector<std::vector<double>> rows;  ///< one per non-empty line after the header
  long non_finite = 0;  ///< cells that are NaN, Inf or not a number (those read as parsed, or 0)
  /// Index of the column `name`, -1 if there is none.
  int column(const std::string& name) const;
};

/// Reads `file` (a trailing '\r' of a line is ignored; cells are parsed by strtod).
///  - Strict (`expected_header` not empty): the header line must equal it and every row must
///    hold exactly one number per column; anything else throws std::runtime_error naming the
///    file ("<file>: header '...', expected '...'", "<file>: line N has M numbers, expected K").
///  - Lenient (`expected_header` empty): rows are kept as they are (a short last line of a
///    killed run included).
/// Both throw std::runtime_error("cannot read <file>") if the file cannot be opened.
CsvTable read_csv(const std::filesystem::path& file, const std::string& expected_header = "");

}  // namespace dlm::study
