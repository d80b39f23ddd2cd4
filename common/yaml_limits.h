#pragma once
// The limits every YAML document read from outside obeys (scenarios, suites, training configs),
// checked before yaml-cpp builds a tree, so a small hostile file cannot eat memory or time.
#include <yaml-cpp/mark.h>

#include <cstdint>
#include <string>

#include "common/input_error.h"

namespace socnav {

inline constexpr std::uintmax_t kMaxYamlBytes = std::uintmax_t{16} << 20;  // per file
inline constexpr int kMaxYamlDepth = 64;            // nested maps/lists
inline constexpr long long kMaxYamlNodes = 250000;  // nodes once aliases are expanded
inline constexpr long long kMaxYamlExpandedBytes = 64LL << 20;  // scalar text, aliases expanded

// Throws InputError (FILE:LINE:COL) unless `text` is at most kMaxYamlBytes of UTF-8 without the
// control characters YAML forbids, nests at most kMaxYamlDepth levels and, with every alias
// expanded, has at most kMaxYamlNodes nodes and kMaxYamlExpandedBytes of scalar text. Syntax
// errors are left to the parser that follows.
void check_yaml_limits(const std::string& text, const std::string& file);

// FILE:LINE:COL of a yaml-cpp mark (0-based line and column); FILE:1:1 when it has none.
SourceLocation yaml_location(const std::string& file, const YAML::Mark& mark);

}  // namespace socnav
