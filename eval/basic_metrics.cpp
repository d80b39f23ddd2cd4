// The basic metrics of the foundation: outcome, collisions, time to goal, path length and the
// minimum distance to people (surface distance d_s = d_c - r_r - r_k, clamped at 0 as HuNavSim).
#include <algorithm>
#include <cmath>
#include <limits>

#include "eval/metrics.h"

namespace socnav::eval {

double metric(const MetricValues& values, const std::string& name) {
  for (const auto& [n, v] : values)
    if (n == name) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

MetricValues compute_basic_metrics(const sim::EpisodeLog& log, const EpisodeInfo& info) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MetricValues m;
  int person_collisions = 0, wall_collisions = 0;
  double goal_time = nan;
  for (const auto& e : log.events) {
    if (e.kind == sim::EventKind::kCollisionPerson) ++person_collisions;
    if (e.kind == sim::EventKind::kCollisionWall) ++wall_collisions;
    if (e.kind == sim::EventKind::kGoalReached && std::isnan(goal_time)) goal_time = e.t;
  }
  double path = 0;
  double min_dist = std::numeric_limits<double>::infinity();
  bool any_person = false;
  sim::Vec2 prev = info.start;
  for (const auto& s : log.steps) {
    sim::Vec2 pos = s.robot.pose.position();
    path += (pos - prev).norm();
    prev = pos;
    for (size_t k = 0; k < s.people.size(); ++k) {
      if (!s.people[k].active) continue;
      double rk = k < log.attributes.size() ? log.attributes[k].radius : 0.25;
      double ds = (pos - s.people[k].position).norm() - info.robot_radius - rk;
      min_dist = std::min(min_dist, std::max(0.0, ds));
      any_person = true;
    }
  }
  double duration = log.steps.empty() ? 0.0 : log.steps.back().t;
  m.emplace_back("success", log.outcome == sim::Outcome::kSuccess ? 1.0 : 0.0);
  m.emplace_back("collision", (person_collisions + wall_collisions) > 0 ? 1.0 : 0.0);
  m.emplace_back("timeout", log.outcome == sim::Outcome::kTimeout ? 1.0 : 0.0);
  m.emplace_back("collisions_person", person_collisions);
  m.emplace_back("collisions_wall", wall_collisions);
  m.emplace_back("time_to_goal", goal_time);
  m.emplace_back("duration", duration);
  m.emplace_back("path_length", path);
  m.emplace_back("min_distance_to_people", any_person ? min_dist : nan);
  return m;
}

}  // namespace socnav::eval
