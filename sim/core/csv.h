#pragma once
// The small CSV dialect of socnav's outside text tables (recorded tracks, trajectories): fields
// separated by commas when the line has one, else by spaces or tabs; spaces around a field are
// trimmed; numbers must be finite and use the whole field.
#include <string>
#include <vector>

namespace socnav::sim {

struct CsvField {
  std::string text;
  int column = 1;  // 1-based byte column of the field's first character, for error messages
};

std::vector<CsvField> split_csv_line(const std::string& line);
// True and `out` set when `text` is one finite number (strtod syntax) and nothing else.
bool parse_finite_number(const std::string& text, double& out);

}  // namespace socnav::sim
