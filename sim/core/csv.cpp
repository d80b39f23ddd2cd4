#include "sim/core/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace socnav::sim {

std::vector<CsvField> split_csv_line(const std::string& line) {
  std::vector<CsvField> out;
  const bool comma = line.find(',') != std::string::npos;
  size_t i = 0;
  while (i <= line.size()) {
    if (!comma) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
    }
    size_t end = i;
    while (end < line.size() &&
           (comma ? line[end] != ',' : (line[end] != ' ' && line[end] != '\t')))
      ++end;
    size_t b = i, e = end;  // trim spaces around comma-separated fields
    while (b < e && (line[b] == ' ' || line[b] == '\t')) ++b;
    while (e > b && (line[e - 1] == ' ' || line[e - 1] == '\t')) --e;
    out.push_back({line.substr(b, e - b), static_cast<int>(b) + 1});
    if (end >= line.size()) break;
    i = end + 1;
  }
  return out;
}

bool parse_finite_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && errno != ERANGE && std::isfinite(out);
}

}  // namespace socnav::sim
