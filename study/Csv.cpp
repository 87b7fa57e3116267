#include "study/Csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dlm::study {

int CsvTable::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

CsvTable read_csv(const std::filesystem::path& file, const std::string& expected_header) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  const bool strict = !expected_header.empty();
  CsvTable t;
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (strict && line != expected_header)
    throw std::runtime_error(file.string() + ": header '" + line + "', expected '" +
                             expected_header + "'");
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) t.header.push_back(cell);
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<double> row;
    std::size_t numbers = 0;  // leading cells that are numbers
    bool all_numbers = true;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      const bool number = end != cell.c_str() && *end == '\0';
      all_numbers = all_numbers && number;
      if (all_numbers) ++numbers;
      if (!number || !std::isfinite(v)) ++t.non_finite;
      row.push_back(v);
    }
    if (strict && (!all_numbers || row.size() != t.header.size()))
      throw std::runtime_error(file.string() + ": line " + std::to_string(line_no) + " has " +
                               std::to_string(numbers) + " numbers, expected " +
                               std::to_string(t.header.size()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace dlm::study
