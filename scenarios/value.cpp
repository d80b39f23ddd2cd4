#include "scenarios/value.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "common/outside_file.h"
#include "common/utf8.h"
#include "common/yaml_limits.h"

namespace socnav::scenarios {
namespace {

// Key paths ("crowd.people[2].speed") are stored on every node: bound their total too, as a long
// key deep in a document is repeated on every node below it.
struct ConvertBudget {
  const std::string& file;
  long long path_bytes = 0;
};

Value convert(const YAML::Node& node, ConvertBudget& budget, const std::string& path,
              const SourceLocation& fallback) {
  const std::string& file = budget.file;
  budget.path_bytes += static_cast<long long>(path.size());
  if (budget.path_bytes > kMaxYamlExpandedBytes) {
    throw InputError(node.Mark().line >= 0 ? yaml_location(file, node.Mark()) : fallback,
                     "YAML too large once expanded (key paths over " +
                         std::to_string(kMaxYamlExpandedBytes) + " bytes)");
  }
  Value v;
  // Empty documents and empty values have no mark of their own: use the enclosing one.
  v.where = node.Mark().line >= 0 ? yaml_location(file, node.Mark()) : fallback;
  v.path = path;
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      v.kind = Value::Kind::kScalar;
      v.scalar = node.Scalar();
      if (!is_valid_utf8(v.scalar)) v.fail("invalid UTF-8 in text");  // e.g. from escapes
      break;
    case YAML::NodeType::Sequence: {
      v.kind = Value::Kind::kList;
      size_t i = 0;
      for (const auto& item : node) {
        v.list.push_back(convert(item, budget, path + "[" + std::to_string(i++) + "]", v.where));
      }
      break;
    }
    case YAML::NodeType::Map: {
      v.kind = Value::Kind::kMap;
      std::unordered_set<std::string> seen;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          throw InputError(yaml_location(file, kv.first.Mark()), "map keys must be plain words");
        }
        std::string key = kv.first.Scalar();
        if (!is_valid_utf8(key)) {
          throw InputError(yaml_location(file, kv.first.Mark()), "invalid UTF-8 in a key");
        }
        if (!seen.insert(key).second) {
          throw InputError(yaml_location(file, kv.first.Mark()), "duplicate key '" + key + "'");
        }
        SourceLocation key_at = yaml_location(file, kv.first.Mark());
        v.map.emplace_back(key,
                           convert(kv.second, budget, path.empty() ? key : path + "." + key, key_at));
        // An empty value's mark is wherever the parser stopped (the next line, or past the end):
        // name its key instead.
        if (v.map.back().second.is_null()) v.map.back().second.where = key_at;
      }
      break;
    }
    default:
      v.kind = Value::Kind::kNull;
  }
  return v;
}

void emit(YAML::Emitter& out, const Value& v) {
  switch (v.kind) {
    case Value::Kind::kNull:
      out << YAML::Null;
      break;
    case Value::Kind::kScalar:
      out << v.scalar;
      break;
    case Value::Kind::kList: {
      // Flow style for points and polylines: [x, y] and [[x, y], ...] stay on one line.
      auto scalars_only = [](const Value& l) {
        for (const auto& item : l.list)
          if (!item.is_scalar()) return false;
        return true;
      };
      bool flat = true;
      for (const auto& item : v.list)
        flat = flat && (item.is_scalar() || (item.is_list() && scalars_only(item)));
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& item : v.list) emit(out, item);
      out << YAML::EndSeq;
      break;
    }
    case Value::Kind::kMap:
      if (v.map.empty()) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const auto& [key, item] : v.map) {
        out << YAML::Key << key << YAML::Value;
        emit(out, item);
      }
      out << YAML::EndMap;
      break;
  }
}

}  // namespace

const Value* Value::find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& [k, v] : map)
    if (k == key) return &v;
  return nullptr;
}

std::string Value::describe_kind() const {
  switch (kind) {
    case Kind::kNull:
      return "nothing";
    case Kind::kScalar:
      return "'" + scalar + "'";
    case Kind::kList:
      return "a list";
    case Kind::kMap:
      return "a map";
  }
  return "?";
}

void Value::fail(const std::string& message) const {
  throw InputError(where, (path.empty() ? std::string() : path + ": ") + message);
}

double Value::as_number() const {
  if (kind != Kind::kScalar) fail("expected a number, got " + describe_kind());
  const char* begin = scalar.c_str();
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(d)) {
    fail("expected a finite number, got " + describe_kind());
  }
  return d;
}

double Value::as_number(double min, double max) const {
  double d = as_number();
  if (d < min || d > max) {
    std::ostringstream msg;
    msg << "expected a number in [" << min << ", " << max << "], got " << scalar;
    fail(msg.str());
  }
  return d;
}

long long Value::as_int(long long min, long long max) const {
  double d = as_number();
  if (std::floor(d) != d) fail("expected a whole number, got " + scalar);
  if (d < static_cast<double>(min) || d > static_cast<double>(max)) {
    fail("expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) +
         "], got " + scalar);
  }
  return static_cast<long long>(d);
}

bool Value::as_bool() const {
  if (kind == Kind::kScalar) {
    if (scalar == "true" || scalar == "yes" || scalar == "on") return true;
    if (scalar == "false" || scalar == "no" || scalar == "off") return false;
  }
  fail("expected true or false, got " + describe_kind());
}

const std::string& Value::as_string() const {
  if (kind != Kind::kScalar) fail("expected text, got " + describe_kind());
  return scalar;
}

sim::Vec2 Value::as_point() const {
  if (kind != Kind::kList || list.size() != 2)
    fail("expected a point [x, y], got " + describe_kind());
  double c[2];
  for (int k = 0; k < 2; ++k) {
    c[k] = list[k].as_number();
    if (std::abs(c[k]) > kMaxCoordinate) {
      std::ostringstream msg;
      msg << "coordinate out of range: expected |x|, |y| <= " << kMaxCoordinate << " m, got "
          << list[k].scalar;
      list[k].fail(msg.str());
    }
  }
  return {c[0], c[1]};
}

std::vector<sim::Vec2> Value::as_points() const {
  if (kind != Kind::kList) fail("expected a list of points [[x, y], ...], got " + describe_kind());
  std::vector<sim::Vec2> out;
  for (const auto& item : list) out.push_back(item.as_point());
  return out;
}

std::vector<double> Value::as_numbers() const {
  if (kind != Kind::kList) fail("expected a list of numbers, got " + describe_kind());
  std::vector<double> out;
  for (const auto& item : list) out.push_back(item.as_number());
  return out;
}

std::vector<double> Value::as_numbers(double min, double max) const {
  if (kind != Kind::kList) fail("expected a list of numbers, got " + describe_kind());
  std::vector<double> out;
  for (const auto& item : list) out.push_back(item.as_number(min, max));
  return out;
}

double Value::number(const std::string& key, double fallback, double min, double max) const {
  const Value* v = find(key);
  return v ? v->as_number(min, max) : fallback;
}

long long Value::integer(const std::string& key, long long fallback, long long min,
                         long long max) const {
  const Value* v = find(key);
  return v ? v->as_int(min, max) : fallback;
}

bool Value::boolean(const std::string& key, bool fallback) const {
  const Value* v = find(key);
  return v ? v->as_bool() : fallback;
}

std::string Value::string(const std::string& key, const std::string& fallback) const {
  const Value* v = find(key);
  return v ? v->as_string() : fallback;
}

const Value& Value::required(const std::string& key) const {
  if (kind != Kind::kMap) fail("expected a map with key '" + key + "', got " + describe_kind());
  const Value* v = find(key);
  if (!v) fail("missing required key '" + key + "'");
  return *v;
}

void Value::check_keys(const std::vector<std::string>& allowed) const {
  if (kind != Kind::kMap) fail("expected a map, got " + describe_kind());
  for (const auto& [key, v] : map) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw InputError(v.where, (v.path.empty() ? key : v.path) + ": unknown key '" + key +
                                    "' (expected one of: " + known + ")");
    }
  }
}

Value parse_yaml(const std::string& text, const std::string& file_name) {
  YAML::Node root;
  try {
    check_yaml_limits(text, file_name);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {  // syntax errors (check_yaml_limits bounds the depth)
    throw InputError(yaml_location(file_name, e.mark), "malformed YAML: " + e.msg);
  }
  ConvertBudget budget{file_name};
  Value doc = convert(root, budget, "", {file_name, 1, 1});
  if (doc.is_null()) doc.where = {file_name, 1, 1};  // an empty document: its start
  return doc;
}

std::string read_named_file(const Value& at, const std::string& path, const std::string& prefix,
                            const std::string& noun, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::status(path, ec).type() == std::filesystem::file_type::not_found) {
    at.fail(prefix + "no such " + noun + " '" + path + "'");
  }
  try {
    return read_outside_file(path, max_bytes);
  } catch (const InputError& e) {
    at.fail(prefix + noun + " '" + path + "': " + e.message());
  }
}

Value parse_yaml_file(const std::string& path) {
  return parse_yaml(read_outside_file(path, kMaxYamlBytes), path);
}

std::string to_yaml(const Value& value) {
  YAML::Emitter out;
  emit(out, value);
  return std::string(out.c_str()) + "\n";
}

Value merge(const Value& base, const Value& override_value) {
  if (!base.is_map() || !override_value.is_map()) return override_value;
  Value out = base;
  std::unordered_map<std::string, size_t> index;  // keys are unique (parse_yaml checks)
  for (size_t i = 0; i < out.map.size(); ++i) index.emplace(out.map[i].first, i);
  for (const auto& [key, v] : override_value.map) {
    auto it = index.find(key);
    if (it != index.end()) {
      out.map[it->second].second = merge(out.map[it->second].second, v);
    } else {
      index.emplace(key, out.map.size());
      out.map.emplace_back(key, v);
    }
  }
  return out;
}

}  // namespace socnav::scenarios
