#pragma once
// Side-by-side policy comparison: one table per scope (all scenarios pooled, or per scenario),
// rows = metrics, columns = policies, cells "mean ± half-width of the 95% interval", the best
// policy in bold (Markdown) or marked * (text) by the metric's direction; then the paired
// difference of every other policy against the first over the episodes they share.
#include <string>
#include <vector>

#include "eval/aggregate.h"

namespace socnav::eval {

enum class TableFormat { kMarkdown, kText, kHtml };

struct CompareOptions {
  std::vector<std::string> policies;  // empty: every policy, first-appearance order
  std::vector<std::string> metrics;   // empty: the headline metrics the results have
  bool per_scenario = false;
  bool paired = true;                 // add the paired-difference table
  TableFormat format = TableFormat::kMarkdown;
};

// The metrics a comparison shows by default (those the results have, in this order; every
// output when the profile is not socnav).
std::vector<std::string> headline_metrics(const ResultSet& results);

// Throws std::invalid_argument for a policy or metric the results do not have.
std::string compare_table(const ResultSet& results, const CompareOptions& options);

// "0.123 ± 0.045"; "undefined" for NaN; "0.5 (n=1)" without an interval.
std::string format_interval(const Interval& i);

}  // namespace socnav::eval
