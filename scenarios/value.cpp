#include "scenarios/value.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace socnav::scenarios {
namespace {

Value convert(const YAML::Node& node, const std::string& file, const std::string& path) {
  Value v;
  v.where = {file, node.Mark().line + 1, node.Mark().column + 1};
  v.path = path;
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      v.kind = Value::Kind::kScalar;
      v.scalar = node.Scalar();
      break;
    case YAML::NodeType::Sequence: {
      v.kind = Value::Kind::kList;
      size_t i = 0;
      for (const auto& item : node) {
        v.list.push_back(convert(item, file, path + "[" + std::to_string(i++) + "]"));
      }
      break;
    }
    case YAML::NodeType::Map:
      v.kind = Value::Kind::kMap;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          throw InputError({file, kv.first.Mark().line + 1, kv.first.Mark().column + 1},
                           "map keys must be plain words");
        }
        std::string key = kv.first.Scalar();
        for (const auto& existing : v.map) {
          if (existing.first == key) {
            throw InputError({file, kv.first.Mark().line + 1, kv.first.Mark().column + 1},
                             "duplicate key '" + key + "'");
          }
        }
        v.map.emplace_back(key, convert(kv.second, file, path.empty() ? key : path + "." + key));
      }
      break;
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
  return {list[0].as_number(), list[1].as_number()};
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
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({file_name, e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg);
  }
  return convert(root, file_name, "");
}

Value parse_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_yaml(buffer.str(), path);
}

std::string to_yaml(const Value& value) {
  YAML::Emitter out;
  emit(out, value);
  return std::string(out.c_str()) + "\n";
}

Value merge(const Value& base, const Value& override_value) {
  if (!base.is_map() || !override_value.is_map()) return override_value;
  Value out = base;
  for (const auto& [key, v] : override_value.map) {
    bool replaced = false;
    for (auto& [k, existing] : out.map) {
      if (k == key) {
        existing = merge(existing, v);
        replaced = true;
      }
    }
    if (!replaced) out.map.emplace_back(key, v);
  }
  return out;
}

}  // namespace socnav::scenarios
