#pragma once
// The sweep report: one self-contained HTML page (plots embedded as base64 PNG drawn with Cairo):
// summary table with paired differences, failed episodes, per-scenario bar charts with 95%
// error bars, metric distributions per policy, success / collision heatmaps over the `vary:`
// parameters, and top-down trajectory plots (per scenario: every policy's robot path on the
// same seed, with the people's paths; plus any episodes asked for by key).
#include <string>
#include <vector>

#include "eval/results.h"

namespace socnav::eval {

struct ReportOptions {
  std::vector<std::string> episodes;   // extra episodes (keys) to plot one by one
  int max_scenario_plots = 40;         // trajectory overlays, one per scenario, at most this
  std::vector<std::string> bar_metrics;   // empty: a headline set the results have
  std::vector<std::string> distribution_metrics;
};

// `results` should be read with trajectories. Throws std::invalid_argument for an unknown key.
std::string report_html(const ResultSet& results, const ReportOptions& options);

}  // namespace socnav::eval
