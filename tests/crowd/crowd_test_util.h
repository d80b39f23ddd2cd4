#pragma once
// Helpers for the crowd tests: inline scenarios and episode runs.
#include <cmath>
#include <string>

#include "scenarios/scenario.h"
#include "sim/episode.h"
#include "sim/episode_output.h"

namespace socnav::crowd_test {

// A scenario with an open 40 x 40 m floor (no walls unless `map` says so), the robot parked at
// `robot` (x, y, theta) heading for `goal`, and the given crowd block (YAML, indented 2).
inline std::string scenario_yaml(const std::string& crowd, const std::string& robot = "[-15, -15, 0]",
                                 const std::string& goal = "[-14, -15]", double time_limit = 12,
                                 const std::string& map = "") {
  return "format: socnav/scenario@1\nname: crowd_test\n" +
         (map.empty() ? std::string() : "map:\n" + map) + "robot:\n  start: " + robot +
         "\n  goal: " + goal + "\n  radius: 0.3\n  max_speed: 1.0\ncrowd:\n" + crowd +
         "time_limit: " + std::to_string(time_limit) +
         "\nphysics_dt: 0.05\ndecision_period: 0.5\nstop_on_collision: false\n"
         "policy: {name: goal-straight}\n";
}

inline sim::EpisodeResult run(const std::string& yaml, const std::string& policy = "stop",
                              std::uint64_t seed = 1) {
  scenarios::Scenario s = scenarios::load_scenario_text(yaml, SOCNAV_SOURCE_DIR "/tests/data/crowd/inline.yaml");
  sim::RunOptions options;
  options.policy = policy;
  options.seed = seed;
  return sim::run_episode(s, options);
}

inline double dist(const sim::Vec2& a, const sim::Vec2& b) { return (a - b).norm(); }

}  // namespace socnav::crowd_test
