#pragma once
// Reading a trajectory back for `socnav score`: socnav's own trajectory.csv or one written by any
// tool in the same column layout (docs/metrics.md, "Trajectories"), plus the episode facts the
// metrics need (radii, goal, walls, events) from an episode.json or a scenario.
#include <memory>
#include <optional>
#include <string>

#include "eval/metrics.h"
#include "sim/core/episode_log.h"
#include "sim/core/map.h"

namespace socnav::sim {

// Parses trajectory CSV text. Required columns: t, robot_x, robot_y and p<k>_x, p<k>_y for each
// person k; the others (robot_theta, robot_v, robot_w, p<k>_vx, _vy, _heading, _radius, _group,
// _active) are derived or defaulted when absent (docs/metrics.md). Empty person cells mean the
// person is not in the scene. Rows must be evenly spaced in t. Throws InputError at FILE:LINE:COL.
EpisodeLog parse_trajectory_csv(const std::string& text, const std::string& file_name);

// What the metrics know about an episode besides its log; owns the map EpisodeInfo points to.
struct EpisodeFacts {
  eval::EpisodeInfo info;
  std::shared_ptr<StaticMap> map = std::make_shared<StaticMap>();
  // The recorded contact / goal events and outcome, when episode.json has them.
  std::optional<std::vector<Event>> events;
  Outcome outcome = Outcome::kRunning;
  std::vector<DecisionRecord> decisions;  // t, age, text, action, status, plan_status
};

// Moves what the facts recorded (events, outcome, decisions) into a log read from a trajectory;
// without recorded events, derives them (derive_events).
void apply_facts(EpisodeLog& log, const EpisodeFacts& facts);

// From episode.json text (robot, time_limit, walls, events, outcome). Throws InputError naming
// the key.
EpisodeFacts episode_facts_from_json(const std::string& text, const std::string& file_name);

// Without recorded events (a foreign trajectory): contacts where d_s < 0 or the robot's disc
// touches a wall, goal reached inside the goal radius, the outcome from whichever came first
// (timeout otherwise). Adds them to the log.
void derive_events(EpisodeLog& log, const eval::EpisodeInfo& info);

}  // namespace socnav::sim
