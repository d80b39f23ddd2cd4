#pragma once
// Aggregation of a sweep: per (scenario, policy) — or per policy, or per (scenario, variation,
// policy) — the mean of every metric with a 95% interval (seeded bootstrap; Wilson for 0/1
// rates), and paired differences between two policies over the episodes they share (same
// scenario, variation and seed).
#include <string>
#include <vector>

#include "eval/results.h"
#include "eval/stats.h"

namespace socnav::eval {

enum class GroupBy { kPolicy, kScenarioPolicy, kVariationPolicy };

struct MetricSummary {
  std::string name;
  Interval value;
  bool is_rate = false;   // 0/1 per episode: Wilson interval
  long undefined = 0;     // episodes where the metric was NaN (excluded from the mean)
};

struct GroupSummary {
  std::string scenario;   // "" when grouped by policy only
  std::string variation;  // "" unless grouped by variation
  std::string policy;
  long episodes = 0;      // ok episodes
  long failed = 0;        // episodes that threw (no metrics)
  std::vector<MetricSummary> metrics;  // metric order of the results

  const MetricSummary* find(const std::string& metric) const;
  std::string label() const;  // "scenario [variation] / policy"
};

std::vector<GroupSummary> summarise(const ResultSet& results, GroupBy by);

struct PairedDifference {
  std::string scenario;    // "" for all scenarios pooled
  std::string metric;
  std::string reference;   // policy A
  std::string candidate;   // policy B
  Interval difference;     // mean of B - A over pairs, bootstrap interval
};

// B - A for every metric over the pairs (scenario, variation, seed) where both ran ok and the
// metric is defined for both; per scenario when per_scenario, else pooled.
std::vector<PairedDifference> paired_differences(const ResultSet& results,
                                                 const std::string& reference,
                                                 const std::string& candidate, bool per_scenario);

// What the results' profile says about a metric: direction and whether it is a 0/1 rate.
OutputInfo output_info(const ResultSet& results, const std::string& metric);

}  // namespace socnav::eval
