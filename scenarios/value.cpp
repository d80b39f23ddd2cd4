#include "scenarios/value.h"

#include <yaml-cpp/depthguard.h>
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

namespace socnav::scenarios {
namespace {

SourceLocation location_of(const std::string& file, const YAML::Mark& m) {
  return {file, m.line + 1, m.column + 1};
}

// The text must be UTF-8 (JSON outputs and messages carry it) without the control characters
// YAML forbids (tab, LF and CR are allowed).
void check_text(const std::string& text, const std::string& file) {
  size_t bad = utf8_invalid_offset(text);
  if (bad != std::string::npos) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "invalid UTF-8 (byte 0x%02X): YAML files must be UTF-8",
                  static_cast<unsigned char>(text[bad]));
    throw InputError(json_error_location(file, text, bad + 1), buf);
  }
  for (size_t i = 0; i < text.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "control character 0x%02X is not allowed in YAML", c);
      throw InputError(json_error_location(file, text, i + 1), buf);
    }
  }
}

// A pass over the parser's event stream before any tree is built: nesting depth, and the node
// count and scalar bytes once every alias is expanded (an alias costs the size of what it
// names), so a "billion laughs" file is refused at the alias that crosses a limit, in linear
// time.
class LimitCheck : public YAML::EventHandler {
 public:
  explicit LimitCheck(const std::string& file) : file_(file) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 0); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, static_cast<long long>(value.size()));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const auto& f : open_)
      if (f.anchor == anchor && anchor != YAML::NullAnchor)
        fail(mark, "alias refers to a node that contains it (a cycle)");
    auto it = sizes_.find(anchor);
    add(mark, it == sizes_.end() ? Size{1, 0} : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Size {
    long long nodes = 0;
    long long bytes = 0;  // scalar text
  };
  struct Open {
    YAML::anchor_t anchor;
    Size before;  // total_ before this collection
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const {
    throw InputError(location_of(file_, mark), message);
  }
  void add(const YAML::Mark& mark, Size n) {
    total_.nodes += n.nodes;
    total_.bytes += n.bytes;
    if (total_.nodes > kMaxYamlNodes) {
      fail(mark, "more than " + std::to_string(kMaxYamlNodes) +
                     " YAML nodes once aliases are expanded (an alias bomb?)");
    }
    if (total_.bytes > kMaxYamlExpandedBytes) {
      fail(mark, "more than " + std::to_string(kMaxYamlExpandedBytes) +
                     " bytes of YAML text once aliases are expanded (an alias bomb?)");
    }
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, long long bytes) {
    add(mark, {1, bytes});
    if (anchor != YAML::NullAnchor) sizes_[anchor] = {1, bytes};
  }
  void start(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (static_cast<int>(open_.size()) >= kMaxYamlDepth) {
      fail(mark, "YAML nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    }
    open_.push_back({anchor, total_});
    add(mark, {1, 0});
  }
  void end() {
    Open f = open_.back();
    open_.pop_back();
    if (f.anchor != YAML::NullAnchor) {
      sizes_[f.anchor] = {total_.nodes - f.before.nodes, total_.bytes - f.before.bytes};
    }
  }

  const std::string& file_;
  std::vector<Open> open_;
  std::unordered_map<YAML::anchor_t, Size> sizes_;
  Size total_;
};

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
    throw InputError(node.Mark().line >= 0 ? location_of(file, node.Mark()) : fallback,
                     "YAML too large once expanded (key paths over " +
                         std::to_string(kMaxYamlExpandedBytes) + " bytes)");
  }
  Value v;
  // Empty documents and empty values have no mark of their own: use the enclosing one.
  v.where = node.Mark().line >= 0 ? location_of(file, node.Mark()) : fallback;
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
          throw InputError(location_of(file, kv.first.Mark()), "map keys must be plain words");
        }
        std::string key = kv.first.Scalar();
        if (!is_valid_utf8(key)) {
          throw InputError(location_of(file, kv.first.Mark()), "invalid UTF-8 in a key");
        }
        if (!seen.insert(key).second) {
          throw InputError(location_of(file, kv.first.Mark()), "duplicate key '" + key + "'");
        }
        SourceLocation key_at = location_of(file, kv.first.Mark());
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
  if (text.size() > kMaxYamlBytes) {
    throw InputError({file_name, 0, 0}, "YAML text of " + std::to_string(text.size()) +
                                            " bytes, more than the " +
                                            std::to_string(kMaxYamlBytes) + " accepted");
  }
  check_text(text, file_name);
  YAML::Node root;
  try {
    {
      std::istringstream in(text);
      YAML::Parser parser(in);
      LimitCheck limits(file_name);
      parser.HandleNextDocument(limits);
    }
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(location_of(file_name, e.mark),
                     "YAML nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  } catch (const YAML::Exception& e) {
    SourceLocation at = e.mark.line >= 0 ? location_of(file_name, e.mark)
                                         : SourceLocation{file_name, 1, 1};
    throw InputError(at, "malformed YAML: " + e.msg);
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
