#pragma once
// One way to read a number from the command line: CLI11 validators that parse the whole text
// strictly (decimal digits for integers, a finite number for reals) and check an inclusive
// range, so that no option is silently changed. CLI11's own conversion alone wraps "-1" into
// 2^64-1, saturates 2^64 and reads "010" as octal, and its Range lets "nan" through; these
// validators run first and leave only canonical text for it to convert (attach IntRange and
// SeedRange with ->transform(), which may rewrite the text; RealRange with ->check()). A bad
// value is exit 2 with one line, "--opt: Value '...' is not ... in [lo, hi]".
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace socnav::cli {

// Seeds: what a suite's seeds: list accepts (scenarios/suite.cpp), exactly representable in
// the JSON and SQLite files results go to.
inline constexpr long long kMaxSeed = 1LL << 53;

// A whole number in [lo, hi], written in decimal (optional sign, no fraction, no exponent).
// The text is rewritten canonically ("007" -> "7") before CLI11 converts it.
inline CLI::Validator IntRange(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const std::string bad = "Value '" + text + "' is not a whole number in " + range;
        size_t i = 0;
        bool negative = false;
        if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
        if (i == text.size()) return bad;
        constexpr unsigned long long kLimit = 1ULL << 62;  // far outside any range here
        unsigned long long magnitude = 0;
        for (; i < text.size(); ++i) {
          if (text[i] < '0' || text[i] > '9') return bad;
          const unsigned digit = static_cast<unsigned>(text[i] - '0');
          if (magnitude > (kLimit - digit) / 10) return bad;
          magnitude = magnitude * 10 + digit;
        }
        const long long value =
            negative ? -static_cast<long long>(magnitude) : static_cast<long long>(magnitude);
        if (value < lo || value > hi) return bad;
        text = std::to_string(value);
        return "";
      },
      "INT " + range);
}

// A finite number in [lo, hi] ("nan", "inf" and overflowing text are refused).
inline CLI::Validator RealRange(double lo, double hi) {
  auto fmt = [](double x) {
    std::string s = std::to_string(x);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  const std::string range = "[" + fmt(lo) + ", " + fmt(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const std::string bad = "Value '" + text + "' is not a finite number in " + range;
        if (text.empty()) return bad;
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(begin, &end);
        if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) return bad;
        if (value < lo || value > hi) return bad;
        return "";
      },
      "NUMBER " + range);
}

// Episode seeds.
inline CLI::Validator SeedRange() { return IntRange(0, kMaxSeed); }

}  // namespace socnav::cli
