#include "scenarios/vary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/rng.h"

namespace socnav::scenarios {
namespace {

constexpr const char* kDistributions[] = {"uniform", "integer", "normal", "choice"};

struct Axis {
  std::string key;    // key path
  const Value* spec;  // the list (grid) or distribution map (random)
  bool random = false;
};

struct VaryBlock {
  std::vector<Axis> axes;
  long long samples = -1;  // -1: not given
  std::uint64_t seed = 0;
  bool seed_given = false;
  const Value* where = nullptr;
};

bool is_distribution(const Value& v) {
  if (!v.is_map()) return false;
  for (const char* d : kDistributions)
    if (v.has(d)) return true;
  return false;
}

VaryBlock parse_block(const Value& v) {
  VaryBlock block;
  if (v.is_null()) return block;
  if (!v.is_map()) v.fail("expected a map of key paths to value lists or distributions");
  block.where = &v;
  for (const auto& [key, spec] : v.map) {
    if (key == "samples") {
      block.samples = spec.as_int(1, 100000);
    } else if (key == "seed") {
      block.seed = static_cast<std::uint64_t>(spec.as_int(0, 1LL << 53));
      block.seed_given = true;
    } else if (spec.is_list()) {
      if (spec.list.empty()) spec.fail("expected at least one value to vary over");
      block.axes.push_back({key, &spec, false});
    } else if (is_distribution(spec)) {
      block.axes.push_back({key, &spec, true});
    } else {
      spec.fail(
          "expected a list of values or a distribution ({uniform: [lo, hi]}, "
          "{integer: [lo, hi]}, {normal: [mean, sd]}, {choice: [...]}), got " +
          spec.describe_kind());
    }
  }
  return block;
}

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

Value number_value(double x, const Value& where) {
  Value v;
  v.kind = Value::Kind::kScalar;
  v.scalar = format_number(x);
  v.where = where.where;
  v.path = where.path;
  return v;
}

std::vector<double> range_of(const Value& v, size_t n) {
  auto r = v.as_numbers();
  if (r.size() != n) v.fail("expected " + std::to_string(n) + " numbers");
  return r;
}

// Draws one value of a random axis.
Value draw(const Value& dist, Rng& rng) {
  dist.check_keys({"uniform", "integer", "normal", "clip", "choice"});
  int kinds = 0;
  for (const char* d : kDistributions) kinds += dist.has(d) ? 1 : 0;
  if (kinds != 1) dist.fail("expected exactly one of uniform, integer, normal, choice");
  if (const Value* u = dist.find("uniform")) {
    if (u->is_list() && u->list.size() == 2 && u->list[0].is_list()) {
      // A point uniform in the box [[lo_x, lo_y], [hi_x, hi_y]] (a start, a goal, a centre).
      const sim::Vec2 lo = u->list[0].as_point(), hi = u->list[1].as_point();
      if (lo.x() > hi.x() || lo.y() > hi.y())
        u->fail("expected [[lo_x, lo_y], [hi_x, hi_y]] with lo <= hi");
      Value point;
      point.kind = Value::Kind::kList;
      point.where = u->where;
      point.path = u->path;
      const double x = rng.uniform(lo.x(), hi.x());
      const double y = rng.uniform(lo.y(), hi.y());
      point.list = {number_value(x, *u), number_value(y, *u)};
      return point;
    }
    auto r = range_of(*u, 2);
    if (r[0] > r[1]) u->fail("expected [lo, hi] with lo <= hi");
    return number_value(rng.uniform(r[0], r[1]), *u);
  }
  if (const Value* u = dist.find("integer")) {
    range_of(*u, 2);
    long long lo = u->list[0].as_int(-(1LL << 53), 1LL << 53);
    long long hi = u->list[1].as_int(-(1LL << 53), 1LL << 53);
    if (lo > hi) u->fail("expected [lo, hi] with lo <= hi");
    return number_value(static_cast<double>(lo + static_cast<long long>(rng.below(
                                                     static_cast<std::uint64_t>(hi - lo + 1)))),
                        *u);
  }
  if (const Value* n = dist.find("normal")) {
    auto r = range_of(*n, 2);
    if (r[1] < 0) n->fail("expected [mean, sd] with sd >= 0");
    double x = rng.normal(r[0], r[1]);
    if (const Value* clip = dist.find("clip")) {
      auto c = range_of(*clip, 2);
      if (c[0] > c[1]) clip->fail("expected [lo, hi] with lo <= hi");
      x = std::min(std::max(x, c[0]), c[1]);
    }
    return number_value(x, *n);
  }
  const Value& choice = dist.required("choice");
  if (!choice.is_list() || choice.list.empty()) choice.fail("expected a non-empty list");
  if (dist.has("clip")) dist.required("clip").fail("clip applies to normal only");
  return choice.list[rng.below(choice.list.size())];
}

// A scalar as label text: quoted (JSON-style) when it is empty or holds a character that also
// structures labels or list/map text, so two different values never give one label.
std::string label_scalar(const std::string& text) {
  if (!text.empty() && text.find_first_of(",=[]{}:\"|\\\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Compact one-line text of a value for labels.
std::string label_text(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kNull:
      return "null";
    case Value::Kind::kScalar:
      return label_scalar(v.scalar);
    case Value::Kind::kList: {
      std::string s = "[";
      for (size_t i = 0; i < v.list.size(); ++i) s += (i ? "," : "") + label_text(v.list[i]);
      return s + "]";
    }
    case Value::Kind::kMap: {
      std::string s = "{";
      for (size_t i = 0; i < v.map.size(); ++i)
        s += (i ? "," : "") + v.map[i].first + ":" + label_text(v.map[i].second);
      return s + "}";
    }
  }
  return "";
}

// Rewrites the key paths stored in a value (and its children) so errors name the target path.
void repath(Value& v, const std::string& path) {
  v.path = path;
  for (size_t i = 0; i < v.list.size(); ++i)
    repath(v.list[i], path + "[" + std::to_string(i) + "]");
  for (auto& [k, child] : v.map) repath(child, path + "." + k);
}

struct Step {
  std::string key;  // map key, or "" for an index step
  long long index = -1;
};

std::vector<Step> parse_path(const std::string& path, const Value& where) {
  std::vector<Step> steps;
  size_t i = 0;
  auto bad = [&](const std::string& why) {
    throw InputError(where.where, "vary: bad key path '" + path + "': " + why);
  };
  while (i < path.size()) {
    size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) bad("empty key");
    steps.push_back({path.substr(i, j - i), -1});
    i = j;
    while (i < path.size() && path[i] == '[') {
      size_t close = path.find(']', i);
      if (close == std::string::npos) bad("missing ']'");
      std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        bad("list index must be a whole number");
      // No list in a scenario comes near this; longer digit strings would overflow.
      constexpr long long kMaxIndex = 1000000;
      const size_t nonzero = std::min(digits.find_first_not_of('0'), digits.size());
      if (digits.size() - nonzero > 7 || std::stoll(digits) > kMaxIndex)
        bad("list index " + digits + " is out of range (at most " + std::to_string(kMaxIndex) +
            ")");
      steps.push_back({"", std::stoll(digits)});
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') bad("expected '.' or '['");
      ++i;
      if (i == path.size()) bad("ends with '.'");
    }
  }
  if (steps.empty()) bad("empty path");
  const std::string& root = steps.front().key;
  if (root == "vary" || root == "extends" || root == "format")
    bad("'" + root + "' cannot be varied");
  return steps;
}

}  // namespace

void set_path(Value& doc, const std::string& key_path, const Value& value) {
  std::vector<Step> steps = parse_path(key_path, value);
  Value* node = &doc;
  std::string walked;
  for (size_t s = 0; s < steps.size(); ++s) {
    const Step& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step.index < 0) {
      if (node->is_null()) {  // a missing parent map: create it
        node->kind = Value::Kind::kMap;
      }
      if (!node->is_map()) {
        throw InputError(value.where, "vary: '" + key_path + "': '" + walked + "' is " +
                                          node->describe_kind() + ", not a map");
      }
      std::string child_path = walked.empty() ? step.key : walked + "." + step.key;
      Value* child = nullptr;
      for (auto& [k, v] : node->map)
        if (k == step.key) child = &v;
      if (!child) {
        Value fresh;
        fresh.where = value.where;
        fresh.path = child_path;
        node->map.emplace_back(step.key, fresh);
        child = &node->map.back().second;
      }
      walked = child_path;
      node = child;
    } else {
      if (!node->is_list()) {
        throw InputError(value.where, "vary: '" + key_path + "': '" + walked + "' is " +
                                          node->describe_kind() + ", not a list");
      }
      if (step.index >= static_cast<long long>(node->list.size())) {
        throw InputError(value.where, "vary: '" + key_path + "': '" + walked + "' has " +
                                          std::to_string(node->list.size()) + " items, no index " +
                                          std::to_string(step.index));
      }
      walked += "[" + std::to_string(step.index) + "]";
      node = &node->list[static_cast<size_t>(step.index)];
    }
    if (last) {
      *node = value;
      repath(*node, walked);
    }
  }
}

Value apply_overrides(const Value& doc, const Value& overrides) {
  Value out = doc;
  if (overrides.is_null()) return out;
  if (!overrides.is_map()) overrides.fail("expected a map of key paths to values");
  for (const auto& [key, v] : overrides.map) set_path(out, key, v);
  return out;
}

namespace {

// A vary: expansion before anything is drawn: the merged axes, checked (paths, samples, the
// variation count), and how many grid points and draws they make.
struct VaryPlan {
  std::vector<Axis> axes;        // file order (scenario axes, then new suite axes)
  std::vector<size_t> grid, random;  // indices into axes
  long long samples = 1;
  std::uint64_t seed = 0;
  size_t grid_points = 1;
};

VaryPlan plan_vary(const Value& scenario_vary, const Value& suite_vary) {
  VaryBlock own = parse_block(scenario_vary);
  VaryBlock suite = parse_block(suite_vary);
  VaryPlan plan;
  // Suite axes replace the scenario's axes with the same key; others are appended.
  std::vector<Axis>& axes = plan.axes;
  axes = own.axes;
  for (const auto& a : suite.axes) {
    bool replaced = false;
    for (auto& existing : axes)
      if (existing.key == a.key) {
        existing = a;
        replaced = true;
      }
    if (!replaced) axes.push_back(a);
  }
  long long samples = suite.samples >= 0 ? suite.samples : own.samples;
  plan.seed = suite.seed_given ? suite.seed : own.seed;
  bool any_random = false;
  for (const auto& a : axes) any_random = any_random || a.random;
  if (any_random && samples < 0) {
    const Value* where = suite.samples < 0 && suite.where ? suite.where : own.where;
    for (const auto& a : axes)
      if (a.random) where = a.spec;
    where->fail("vary: a random axis needs 'samples: N' (how many draws) in the same vary block");
  }
  plan.samples = any_random ? samples : 1;
  for (const auto& a : axes) parse_path(a.key, *a.spec);  // reject bad paths early
  for (size_t i = 0; i < axes.size(); ++i) (axes[i].random ? plan.random : plan.grid).push_back(i);

  // Checked as it grows: a product of many axes could wrap size_t and pass a final check.
  for (size_t g : plan.grid) {
    plan.grid_points *= axes[g].spec->list.size();
    if (plan.grid_points > kMaxVariations) break;
  }
  if (plan.grid_points > kMaxVariations ||
      plan.grid_points * static_cast<size_t>(plan.samples) > kMaxVariations) {
    (suite.where ? suite.where : own.where)
        ->fail("more than " + std::to_string(kMaxVariations) +
               " variations (split the grid into several suites)");
  }
  return plan;
}

}  // namespace

void check_vary(const Value& scenario_vary) {
  const VaryPlan plan = plan_vary(scenario_vary, Value{});
  // A distribution's errors come up on its first draw, whatever the stream.
  Rng rng(0);
  for (size_t r : plan.random) draw(*plan.axes[r].spec, rng);
}

std::vector<Variation> expand_vary(const Value& scenario_vary, const Value& suite_vary) {
  const VaryPlan plan = plan_vary(scenario_vary, suite_vary);
  const std::vector<Axis>& axes = plan.axes;
  const long long samples = plan.samples;
  const size_t grid_points = plan.grid_points;
  std::vector<const Axis*> grid, random;
  for (size_t g : plan.grid) grid.push_back(&axes[g]);
  for (size_t r : plan.random) random.push_back(&axes[r]);

  // Draw every random axis up front, from its own stream, so adding an axis never changes the
  // values of another.
  std::vector<std::vector<Value>> drawn(random.size());
  for (size_t r = 0; r < random.size(); ++r) {
    Rng rng(derive_seed(plan.seed, "vary:" + random[r]->key));
    for (size_t k = 0; k < grid_points * static_cast<size_t>(samples); ++k)
      drawn[r].push_back(draw(*random[r]->spec, rng));
  }

  std::vector<Variation> out;
  std::vector<size_t> digit(grid.size(), 0);
  for (size_t g = 0; g < grid_points; ++g) {
    // Mixed-radix counter: the last grid axis varies fastest.
    size_t rest = g;
    for (size_t i = grid.size(); i-- > 0;) {
      digit[i] = rest % grid[i]->spec->list.size();
      rest /= grid[i]->spec->list.size();
    }
    for (long long k = 0; k < samples; ++k) {
      Variation v;
      v.overrides = Value::empty_map();
      std::string label;
      auto add = [&](const std::string& key, const Value& value) {
        v.overrides.map.emplace_back(key, value);
        label += (label.empty() ? "" : ",") + key + "=" + label_text(value);
      };
      size_t draw_index = g * static_cast<size_t>(samples) + static_cast<size_t>(k);
      size_t gi = 0, ri = 0;
      for (const auto& a : axes) {  // file order in the label
        if (a.random) {
          add(a.key, drawn[ri++][draw_index]);
        } else {
          add(a.key, a.spec->list[digit[gi++]]);
        }
      }
      if (!random.empty())
        label += (label.empty() ? "" : ",") + std::string("sample=") + std::to_string(k);
      v.label = label;
      out.push_back(std::move(v));
    }
  }
  if (out.empty()) out.push_back({"", Value::empty_map()});
  return out;
}

}  // namespace socnav::scenarios
