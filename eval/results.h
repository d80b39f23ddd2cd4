#pragma once
// Sweep results in memory: one EpisodeRecord per episode, as the sweep stores them in
// results.sqlite (sim/results_db.h reads and writes the file). Aggregation, regression checks,
// comparison tables and reports all work on a ResultSet.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "eval/metrics.h"

namespace socnav::eval {

struct EpisodeRecord {
  long index = 0;             // position in the suite's expansion (sort key)
  std::string key;            // scenario|variation|seed|policy (scenarios::EpisodeSpec::key)
  std::string config_hash;    // scenarios::config_hash; "" when the scenario failed to load
  std::string scenario;
  std::string scenario_file;
  std::string variation;      // "" or "a=1,b=2"
  std::uint64_t seed = 0;
  std::string policy;
  std::string status = "ok";  // "ok" or "failed" (threw; `error` says why)
  std::string outcome;        // success, collision, timeout ("" when failed)
  std::string error;
  long steps = 0;
  double sim_time = 0;        // s, simulated
  MetricValues metrics;       // the profile's outputs, in order
  // Diagnostics, never compared: wall time of the episode, of setup and of metrics (ms).
  double wall_ms = 0, setup_ms = 0, metrics_ms = 0;
  // Decisions whose plan hit the planner's wall-clock budget (a safe stop instead of the plan):
  // the one way machine load can change an episode, so sweeps report it.
  long plan_timeouts = 0;
  std::string trajectory;     // decimated robot/people paths as JSON (see docs/sweeps.md)

  bool ok() const { return status == "ok"; }
};

struct ResultSet {
  std::string source;                          // file it was read from, for messages
  std::map<std::string, std::string> meta;     // schema_version, metrics_profile, suite, ...
  std::vector<EpisodeRecord> episodes;         // index order
  // (scenario, variation) -> map geometry JSON, for trajectory plots.
  std::map<std::pair<std::string, std::string>, std::string> maps;

  std::string metrics_profile() const;
  // Policies, scenarios and metric names in first-appearance (index) order.
  std::vector<std::string> policies() const;
  std::vector<std::string> scenarios() const;
  std::vector<std::string> metric_names() const;
};

// results.csv: one row per episode in index order, fixed columns then one column per metric;
// undefined values are empty cells. Deterministic: no wall-clock columns.
std::string results_csv(const ResultSet& results);

// "a=1,b=x" -> {{"a","1"},{"b","x"}}; a label that is not k=v pairs is one parameter
// "variation".
std::vector<std::pair<std::string, std::string>> parse_variation(const std::string& label);

}  // namespace socnav::eval
