#pragma once
// Files an episode leaves in its output folder: episode.json (scenario, seed, policy, outcome,
// metrics, decisions, timings, versions) and trajectory.csv (one row per physics step). The CSV
// and every field of the JSON outside "timings" are deterministic: same inputs, same bytes.
#include <string>

#include <nlohmann/json.hpp>

#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "sim/episode.h"

namespace socnav::sim {

eval::EpisodeInfo episode_info(const scenarios::Scenario& scenario);

// The deterministic part of episode.json (no wall-clock timings).
nlohmann::json episode_summary(const scenarios::Scenario& scenario, const RunOptions& options,
                               const EpisodeResult& result, const eval::MetricValues& metrics);
// Adds wall-clock timings and versions: what a human reads, not what tests hash.
nlohmann::json with_timings(nlohmann::json summary, const EpisodeResult& result);

std::string trajectory_csv(const EpisodeLog& log);

// Writes text to path atomically (temp file + rename): a crash never leaves half a file.
void write_file_atomic(const std::string& path, const std::string& text);

// Metric values as JSON: NaN (undefined) becomes null.
nlohmann::json metrics_json(const eval::MetricValues& metrics);

std::string socnav_version();

}  // namespace socnav::sim
