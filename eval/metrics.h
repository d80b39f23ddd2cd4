#pragma once
// Episode metrics, computed from the EpisodeLog alone. Each metric states its definition and
// source in docs/metrics.md. A metric that is undefined for an episode (time to goal of a failed
// run, distance to people with no people) is NaN, written as null — never a silent zero.
#include <string>
#include <utility>
#include <vector>

#include "sim/core/episode_log.h"
#include "sim/core/map.h"

namespace socnav::eval {

// What metrics need besides the log: the task and the robot's size.
struct EpisodeInfo {
  sim::Vec2 start{0, 0};
  sim::Vec2 goal{0, 0};
  double goal_radius = 0.3;  // m
  double robot_radius = 0.3; // m
  double time_limit = 60;    // s
  const sim::StaticMap* map = nullptr;
};

// Ordered (name, value) pairs; order is the catalogue order, stable across versions.
using MetricValues = std::vector<std::pair<std::string, double>>;

MetricValues compute_basic_metrics(const sim::EpisodeLog& log, const EpisodeInfo& info);

// Value of a metric by name; NaN when absent.
double metric(const MetricValues& values, const std::string& name);

}  // namespace socnav::eval
