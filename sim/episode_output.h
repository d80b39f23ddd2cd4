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

// One row per logged step: t, robot_x, robot_y, robot_theta, robot_v, robot_w, then for each
// person k the columns p<k>_<column> below (group -1: alone; active 0: not in the scene yet or
// any more). Numbers are the shortest text that reads back as the same double.
inline constexpr const char* kPersonColumns[] = {"x",       "y",      "vx",    "vy",
                                                 "heading", "radius", "group", "active"};
std::string trajectory_csv(const EpisodeLog& log);

// Writes text to path atomically (temp file + rename): a crash never leaves half a file.
void write_file_atomic(const std::string& path, const std::string& text);

// Metric values as JSON: NaN (undefined) becomes null.
nlohmann::json metrics_json(const eval::MetricValues& metrics);

std::string socnav_version();

}  // namespace socnav::sim
