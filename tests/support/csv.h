// Tiny CSV reader for the tests' reference files: a header row of names, then numbers.
#pragma once

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qscope::test {

struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  int Column(const std::string& name) const {
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    throw std::runtime_error("no column " + name);
  }
  double At(size_t row, const std::string& name) const { return rows[row][Column(name)]; }
};

inline Csv ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Csv csv;
  std::string line, cell;
  std::getline(in, line);
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) csv.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

inline std::string ReferencePath(const std::string& file) {
  return std::string(QSCOPE_TEST_REFERENCE_DIR) + "/" + file;
}

}  // namespace qscope::test
