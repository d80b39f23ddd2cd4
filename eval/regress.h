#pragma once
// Regression checks for CI: a baseline (BASELINE.json, written by `socnav baseline`) holds every
// group's metric means and 95% intervals; `socnav regress` recomputes them from new results and
// flags each metric that got worse by more than its tolerance, beyond the new interval:
//   higher is better: regressed when  current.hi   < baseline.mean - allowed
//   lower  is better: regressed when  current.lo   > baseline.mean + allowed
// with allowed = abs + rel * |baseline.mean| (per-metric tolerances, default 0), and the mean
// in place of the interval bound when there is no interval (one episode). A group or metric of
// the baseline missing from the results, or a metric that became undefined, is a regression too.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/aggregate.h"

namespace socnav::eval {

inline constexpr const char* kBaselineFormat = "socnav/baseline@1";
inline constexpr const char* kToleranceFormat = "socnav/tolerance@1";

struct BaselineMetric {
  Interval value;
  Better better = Better::kNone;
  bool is_rate = false;
};

struct BaselineGroup {
  std::string scenario, variation, policy;
  long episodes = 0;
  std::vector<std::pair<std::string, BaselineMetric>> metrics;  // results' order
};

struct Baseline {
  std::string metrics_profile;
  std::string suite;
  GroupBy group_by = GroupBy::kScenarioPolicy;
  std::vector<BaselineGroup> groups;
};

Baseline make_baseline(const ResultSet& results, GroupBy by);
nlohmann::json baseline_to_json(const Baseline& baseline);
// Throws InputError (file:line:col for JSON syntax, the JSON path for a wrong field).
Baseline read_baseline(const std::string& path);
Baseline baseline_from_json_text(const std::string& text, const std::string& name_for_errors);

struct Tolerance {
  double abs = 0;
  double rel = 0;
  std::optional<Better> better;  // overrides the metric's direction
  bool ignore = false;
};

struct Tolerances {
  Tolerance fallback;                        // `default:`
  std::map<std::string, Tolerance> metrics;  // by metric name
  const Tolerance& for_metric(const std::string& name) const;
};

// Tolerance file (YAML):
//   format: socnav/tolerance@1
//   default: {abs: 0, rel: 0}
//   metrics:
//     success: {abs: 0.1}
//     time_to_goal: {rel: 0.05, better: lower}
//     duration: {ignore: true}
Tolerances read_tolerances(const std::string& path);

enum class Verdict { kOk, kImproved, kRegressed };

struct Finding {
  std::string group;   // label
  std::string metric;
  Verdict verdict = Verdict::kOk;
  std::string reason;  // what changed, for humans
};

struct RegressReport {
  std::vector<Finding> findings;  // every regressed or improved metric
  long checks = 0;                // metric comparisons made
  long groups = 0;
  long regressions() const;
  long improvements() const;
};

RegressReport regress(const ResultSet& results, const Baseline& baseline,
                      const Tolerances& tolerances);
std::string format_regress(const RegressReport& report);

const char* to_string(GroupBy by);
GroupBy group_by_from_string(const std::string& s);  // policy, scenario, variation

}  // namespace socnav::eval
