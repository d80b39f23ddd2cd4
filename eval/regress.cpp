#include "eval/regress.h"

#include <cmath>
#include <cstdio>

#include "scenarios/value.h"
#include "common/input_error.h"
#include "common/outside_file.h"

namespace socnav::eval {
namespace {

using nlohmann::json;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

Better better_from_string(const std::string& s, const std::string& where, const std::string& file) {
  if (s == "higher") return Better::kHigher;
  if (s == "lower") return Better::kLower;
  if (s == "none") return Better::kNone;
  throw InputError({file, 0, 0}, where + ": expected 'higher', 'lower' or 'none', got '" + s + "'");
}

// Reads JSON fields with errors that name the file and the JSON path.
struct JsonReader {
  std::string file;
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError({file, 0, 0}, path + ": " + what);
  }
  const json& field(const json& obj, const std::string& key, const std::string& path) const {
    if (!obj.is_object()) fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(path, "missing key '" + key + "'");
    return *it;
  }
  std::string string(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = field(obj, key, path);
    if (!v.is_string()) fail(path + "." + key, "expected a string");
    return v.get<std::string>();
  }
  double number(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = field(obj, key, path);
    if (v.is_null()) return kNan;
    if (!v.is_number()) fail(path + "." + key, "expected a number or null");
    return v.get<double>();
  }
};

std::string fmt(double v) {
  if (!std::isfinite(v)) return "undefined";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string fmt(const Interval& i) {
  std::string s = fmt(i.mean);
  if (std::isfinite(i.lo)) s += " [" + fmt(i.lo) + ", " + fmt(i.hi) + "]";
  return s + " (n=" + std::to_string(i.n) + ")";
}

std::string group_label(const std::string& scenario, const std::string& variation,
                        const std::string& policy) {
  GroupSummary g;
  g.scenario = scenario;
  g.variation = variation;
  g.policy = policy;
  return g.label();
}

}  // namespace

const char* to_string(GroupBy by) {
  switch (by) {
    case GroupBy::kPolicy: return "policy";
    case GroupBy::kScenarioPolicy: return "scenario";
    case GroupBy::kVariationPolicy: return "variation";
  }
  return "scenario";
}

GroupBy group_by_from_string(const std::string& s) {
  if (s == "policy") return GroupBy::kPolicy;
  if (s == "scenario") return GroupBy::kScenarioPolicy;
  if (s == "variation") return GroupBy::kVariationPolicy;
  throw std::invalid_argument("unknown grouping '" + s + "' (known: policy, scenario, variation)");
}

Baseline make_baseline(const ResultSet& results, GroupBy by) {
  Baseline b;
  b.metrics_profile = results.metrics_profile();
  auto suite = results.meta.find("suite");
  b.suite = suite == results.meta.end() ? "" : suite->second;
  b.group_by = by;
  for (const auto& g : summarise(results, by)) {
    BaselineGroup bg{g.scenario, g.variation, g.policy, g.episodes, {}};
    for (const auto& m : g.metrics) {
      OutputInfo info = output_info(results, m.name);
      bg.metrics.push_back({m.name, {m.value, info.better, m.is_rate}});
    }
    b.groups.push_back(std::move(bg));
  }
  return b;
}

json baseline_to_json(const Baseline& b) {
  json groups = json::array();
  for (const auto& g : b.groups) {
    json metrics = json::object();
    for (const auto& [name, m] : g.metrics) {
      metrics[name] = {{"mean", number_or_null(m.value.mean)},
                       {"lo", number_or_null(m.value.lo)},
                       {"hi", number_or_null(m.value.hi)},
                       {"n", m.value.n},
                       {"better", to_string(m.better)},
                       {"rate", m.is_rate}};
    }
    groups.push_back({{"scenario", g.scenario},
                      {"variation", g.variation},
                      {"policy", g.policy},
                      {"episodes", g.episodes},
                      {"metrics", metrics}});
  }
  return {{"format", kBaselineFormat},
          {"metrics_profile", b.metrics_profile},
          {"suite", b.suite},
          {"group_by", to_string(b.group_by)},
          {"groups", groups}};
}

Baseline baseline_from_json_text(const std::string& text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw InputError(json_error_location(file, text, e.byte),
                     "not valid JSON (" + (pos == std::string::npos ? what : what.substr(pos)) + ")");
  }
  JsonReader r{file};
  if (r.string(doc, "format", "baseline") != kBaselineFormat)
    r.fail("format", "expected '" + std::string(kBaselineFormat) + "'");
  Baseline b;
  b.metrics_profile = r.string(doc, "metrics_profile", "baseline");
  b.suite = doc.contains("suite") ? r.string(doc, "suite", "baseline") : "";
  try {
    b.group_by = group_by_from_string(r.string(doc, "group_by", "baseline"));
  } catch (const std::invalid_argument& e) {
    r.fail("group_by", e.what());
  }
  const json& groups = r.field(doc, "groups", "baseline");
  if (!groups.is_array()) r.fail("groups", "expected an array");
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const json& g = groups[gi];
    std::string path = "groups[" + std::to_string(gi) + "]";
    BaselineGroup bg;
    bg.scenario = r.string(g, "scenario", path);
    bg.variation = r.string(g, "variation", path);
    bg.policy = r.string(g, "policy", path);
    const json& ep = r.field(g, "episodes", path);
    if (!ep.is_number_integer()) r.fail(path + ".episodes", "expected an integer");
    bg.episodes = ep.get<long>();
    const json& metrics = r.field(g, "metrics", path);
    if (!metrics.is_object()) r.fail(path + ".metrics", "expected an object");
    for (auto it = metrics.begin(); it != metrics.end(); ++it) {
      std::string mp = path + ".metrics." + it.key();
      BaselineMetric m;
      m.value.mean = r.number(*it, "mean", mp);
      m.value.lo = r.number(*it, "lo", mp);
      m.value.hi = r.number(*it, "hi", mp);
      const json& n = r.field(*it, "n", mp);
      if (!n.is_number_integer()) r.fail(mp + ".n", "expected an integer");
      m.value.n = n.get<long>();
      m.better = better_from_string(r.string(*it, "better", mp), mp + ".better", file);
      const json& rate = r.field(*it, "rate", mp);
      if (!rate.is_boolean()) r.fail(mp + ".rate", "expected true or false");
      m.is_rate = rate.get<bool>();
      bg.metrics.emplace_back(it.key(), m);
    }
    b.groups.push_back(std::move(bg));
  }
  return b;
}

Baseline read_baseline(const std::string& path) {
  return baseline_from_json_text(read_outside_file(path), path);
}

const Tolerance& Tolerances::for_metric(const std::string& name) const {
  auto it = metrics.find(name);
  return it == metrics.end() ? fallback : it->second;
}

Tolerances read_tolerances(const std::string& path) {
  scenarios::Value doc = scenarios::parse_yaml_file(path);
  if (!doc.is_map()) doc.fail("expected a tolerance document (a YAML map)");
  doc.check_keys({"format", "default", "metrics"});
  const scenarios::Value& format = doc.required("format");
  if (format.as_string() != kToleranceFormat)
    format.fail("unsupported format '" + format.scalar + "' (expected " + kToleranceFormat + ")");
  auto read_one = [](const scenarios::Value& v, Tolerance base) {
    if (!v.is_map()) v.fail("expected a map with abs, rel, better or ignore");
    v.check_keys({"abs", "rel", "better", "ignore"});
    base.abs = v.number("abs", base.abs, 0, 1e300);
    base.rel = v.number("rel", base.rel, 0, 1e300);
    base.ignore = v.boolean("ignore", base.ignore);
    if (const scenarios::Value* b = v.find("better")) {
      const std::string& s = b->as_string();
      if (s == "higher") base.better = Better::kHigher;
      else if (s == "lower") base.better = Better::kLower;
      else if (s == "none") base.better = Better::kNone;
      else b->fail("expected higher, lower or none, got '" + s + "'");
    }
    return base;
  };
  Tolerances t;
  if (const scenarios::Value* d = doc.find("default")) t.fallback = read_one(*d, {});
  if (const scenarios::Value* m = doc.find("metrics")) {
    if (!m->is_map()) m->fail("expected a map of metric name -> tolerance");
    for (const auto& [name, v] : m->map) t.metrics[name] = read_one(v, t.fallback);
  }
  return t;
}

long RegressReport::regressions() const {
  long n = 0;
  for (const auto& f : findings) n += f.verdict == Verdict::kRegressed;
  return n;
}

long RegressReport::improvements() const {
  long n = 0;
  for (const auto& f : findings) n += f.verdict == Verdict::kImproved;
  return n;
}

RegressReport regress(const ResultSet& results, const Baseline& baseline,
                      const Tolerances& tolerances) {
  if (baseline.metrics_profile != results.metrics_profile()) {
    throw InputError({results.source, 0, 0},
                     "results use metrics profile '" + results.metrics_profile() +
                         "' but the baseline was made with '" + baseline.metrics_profile + "'");
  }
  RegressReport report;
  std::vector<GroupSummary> current = summarise(results, baseline.group_by);
  for (const auto& bg : baseline.groups) {
    ++report.groups;
    std::string label = group_label(bg.scenario, bg.variation, bg.policy);
    const GroupSummary* cg = nullptr;
    for (const auto& g : current)
      if (g.scenario == bg.scenario && g.variation == bg.variation && g.policy == bg.policy)
        cg = &g;
    if (!cg || cg->episodes == 0) {
      report.findings.push_back({label, "", Verdict::kRegressed,
                                 cg ? "every episode failed" : "group missing from the results"});
      continue;
    }
    for (const auto& [name, bm] : bg.metrics) {
      const Tolerance& tol = tolerances.for_metric(name);
      Better better = tol.better.value_or(bm.better);
      if (tol.ignore || better == Better::kNone || !std::isfinite(bm.value.mean)) continue;
      ++report.checks;
      const MetricSummary* cm = cg->find(name);
      if (!cm) {
        report.findings.push_back({label, name, Verdict::kRegressed, "metric missing"});
        continue;
      }
      const Interval& c = cm->value;
      if (!std::isfinite(c.mean)) {
        report.findings.push_back({label, name, Verdict::kRegressed,
                                   fmt(bm.value) + " -> undefined (no episode defines it)"});
        continue;
      }
      // A hair of slack so floating-point dust in a recomputed interval is never a change.
      const double allowed =
          tol.abs + tol.rel * std::abs(bm.value.mean) + 1e-9 * std::max(1.0, std::abs(bm.value.mean));
      const bool has_ci = std::isfinite(c.lo) && std::isfinite(c.hi);
      const double worst_side = better == Better::kHigher ? (has_ci ? c.hi : c.mean)
                                                          : (has_ci ? c.lo : c.mean);
      const double best_side = better == Better::kHigher ? (has_ci ? c.lo : c.mean)
                                                         : (has_ci ? c.hi : c.mean);
      const double sign = better == Better::kHigher ? 1.0 : -1.0;
      std::string change = fmt(bm.value) + " -> " + fmt(c) + " (" + to_string(better) +
                           " is better, allowed " + fmt(allowed) + ")";
      if (sign * (worst_side - bm.value.mean) < -allowed) {
        report.findings.push_back({label, name, Verdict::kRegressed, change});
      } else if (sign * (best_side - bm.value.mean) > allowed) {
        report.findings.push_back({label, name, Verdict::kImproved, change});
      }
    }
  }
  return report;
}

std::string format_regress(const RegressReport& report) {
  std::string out;
  for (const auto& f : report.findings) {
    out += f.verdict == Verdict::kRegressed ? "REGRESSED  " : "improved   ";
    out += f.group;
    if (!f.metric.empty()) out += "  " + f.metric;
    out += ": " + f.reason + "\n";
  }
  out += "regress: " + std::to_string(report.regressions()) + " regression(s), " +
         std::to_string(report.improvements()) + " improvement(s) in " +
         std::to_string(report.checks) + " checks over " + std::to_string(report.groups) +
         " groups\n";
  return out;
}

}  // namespace socnav::eval
