#pragma once
// A parsed YAML document as a plain, immutable tree that remembers where every node came from.
// The loader turns yaml-cpp nodes into Values once; everything after that (extends: merging,
// strict validation, parameter blocks handed to crowd models and policies) reads Values, so
// every error can name FILE:LINE:COL and the key path.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "common/yaml_limits.h"
#include "sim/core/types.h"

namespace socnav::scenarios {

// The YAML limits (kMaxYamlBytes, kMaxYamlDepth, ...) are common/yaml_limits.h's.
// m, the bound on every coordinate and point component (as_point, as_points).
inline constexpr double kMaxCoordinate = 1e6;

class Value {
 public:
  enum class Kind { kNull, kScalar, kList, kMap };

  Kind kind = Kind::kNull;
  std::string scalar;                               // raw text of a scalar
  std::vector<Value> list;                          // items of a list
  std::vector<std::pair<std::string, Value>> map;   // entries of a map, in file order
  SourceLocation where;                             // file:line:col of this node
  std::string path;                                 // key path, e.g. "crowd.people[2].speed"

  static Value empty_map() {
    Value v;
    v.kind = Kind::kMap;
    return v;
  }

  bool is_map() const { return kind == Kind::kMap; }
  bool is_list() const { return kind == Kind::kList; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_null() const { return kind == Kind::kNull; }

  const Value* find(const std::string& key) const;
  bool has(const std::string& key) const { return find(key) != nullptr; }

  // Typed reads; each throws InputError at this node's location naming the path and what was
  // expected. Numbers are finite; ranges are inclusive.
  double as_number() const;
  double as_number(double min, double max) const;
  long long as_int(long long min, long long max) const;
  bool as_bool() const;
  const std::string& as_string() const;
  sim::Vec2 as_point() const;                   // [x, y], each within +-kMaxCoordinate
  std::vector<sim::Vec2> as_points() const;     // [[x, y], ...], each within +-kMaxCoordinate
  std::vector<double> as_numbers() const;       // [a, b, ...]
  std::vector<double> as_numbers(double min, double max) const;

  // Lookups with defaults: the key may be absent; when present it must have the right type.
  double number(const std::string& key, double fallback, double min, double max) const;
  long long integer(const std::string& key, long long fallback, long long min, long long max) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  // A key that must be present.
  const Value& required(const std::string& key) const;

  // Throws on any key of this map that is not in `allowed`, listing the allowed ones.
  void check_keys(const std::vector<std::string>& allowed) const;

  [[noreturn]] void fail(const std::string& message) const;
  std::string describe_kind() const;
};

// Parses YAML text into a Value tree; syntax errors become InputError with the YAML position.
// The one YAML reader: the text must be UTF-8 without control characters, at most
// kMaxYamlDepth levels deep and kMaxYamlNodes nodes with aliases expanded (checked on the event
// stream before any tree is built, so an alias bomb costs nothing).
Value parse_yaml(const std::string& text, const std::string& file_name);
// The same for a file read with read_outside_file: regular files of at most kMaxYamlBytes.
Value parse_yaml_file(const std::string& path);
// The bytes of an outside file that the YAML names at `at` (extends:, a replay file:), read with
// read_outside_file (regular files only, at most max_bytes); any failure is an InputError at
// `at`'s location: "<prefix>no such <noun> 'PATH'" or "<prefix><noun> 'PATH': why".
std::string read_named_file(const Value& at, const std::string& path, const std::string& prefix,
                            const std::string& noun, std::uintmax_t max_bytes);

// Writes a Value tree back as YAML text (used by `socnav scenarios show`).
std::string to_yaml(const Value& value);

// Deep merge for `extends:`: maps merge key by key (override wins), everything else is replaced.
Value merge(const Value& base, const Value& override_value);

}  // namespace socnav::scenarios
