#pragma once
// Bad input from outside (YAML, CSV, weights, tokenizer files) is thrown as InputError inside a
// module and printed once at the CLI boundary as "socnav: error: FILE:LINE:COL: message", exit 2.
// The message echoes input (a path, a scalar, a key), so it is escaped here once: one line, valid
// UTF-8, whatever bytes the input held.
#include <cstddef>
#include <stdexcept>
#include <string>

#include "common/utf8.h"

namespace socnav {

struct SourceLocation {
  std::string file;  // path as given by the user; empty when unknown
  int line = 0;      // 1-based; 0 when unknown (e.g. a tensor name is used instead)
  int column = 0;    // 1-based; 0 when unknown

  std::string str() const {
    std::string s = file.empty() ? "<input>" : file;
    if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
    return s;
  }
};

// Where a JSON parse error is: nlohmann::json::parse_error::byte is the 1-based index of the byte
// the parser stopped at in `text`.
inline SourceLocation json_error_location(const std::string& file, const std::string& text,
                                          size_t byte) {
  SourceLocation at{file, 1, 1};
  for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++at.line;
      at.column = 1;
    } else {
      ++at.column;
    }
  }
  return at;
}

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& message)
      : std::runtime_error(escape_for_message(where.str()) + ": " +
                           escape_for_message(message)),
        where_(std::move(where)), message_(escape_for_message(message)) {}
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace socnav
