#pragma once
// Text from outside (YAML, command-line arguments, echoed input in error messages): one UTF-8
// check, and one way to echo untrusted bytes so a message stays on one line and stays valid
// UTF-8 (JSON writers refuse anything else). Header-only: InputError uses it.
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace socnav {

// Length of the valid UTF-8 sequence starting at s[i] (1-4), or 0 when it is invalid
// (overlong forms, surrogates and code points past U+10FFFF are invalid, as in RFC 3629).
inline size_t utf8_sequence_length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t n;
  unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;  // no UTF-16 surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

// Byte offset of the first invalid UTF-8 sequence in `s`, or std::string::npos when it is valid.
inline size_t utf8_invalid_offset(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    size_t n = utf8_sequence_length(s, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string::npos;
}

inline bool is_valid_utf8(std::string_view s) { return utf8_invalid_offset(s) == std::string::npos; }

// `s` made safe to echo in a one-line message: \n, \r, \t as themselves escaped, other control
// characters (C0, DEL, C1, U+2028/U+2029) and every byte of an invalid UTF-8 sequence as \xNN or
// \uNNNN; valid printable UTF-8 is kept as is.
inline std::string escape_for_message(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  char buf[8];
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
      ++i;
      continue;
    }
    if (n == 1) {
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c == '\t') {
        out += "\\t";
      } else if (c < 0x20 || c == 0x7F) {
        std::snprintf(buf, sizeof buf, "\\x%02X", c);
        out += buf;
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
    const bool c1_control = c == 0xC2 && c1 < 0xA0;                          // U+0080..U+009F
    const bool line_sep = n == 3 && c == 0xE2 && c1 == 0x80 &&
                          (static_cast<unsigned char>(s[i + 2]) & 0xFE) == 0xA8;  // U+2028/9
    if (c1_control || line_sep) {
      unsigned cp = c1_control ? c1 : 0x2028u + (static_cast<unsigned char>(s[i + 2]) - 0xA8u);
      std::snprintf(buf, sizeof buf, "\\u%04X", cp);
      out += buf;
    } else {
      out.append(s.substr(i, n));
    }
    i += n;
  }
  return out;
}

}  // namespace socnav
