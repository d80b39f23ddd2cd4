#pragma once
// Small episode logs built by hand for the metric tests: robot samples at t = dt, 2 dt, ...,
// people added to every step so far (edit log.steps[i].people[k] for motion, spawning, groups).
#include <gtest/gtest.h>

#include <string>

#include "eval/metrics.h"

namespace socnav::eval::test_logs {

using sim::Vec2;

// A log built by hand: robot samples (x, y, theta, v, w) at t = dt, 2dt, ... plus people.
struct LogBuilder {
  sim::EpisodeLog log;
  EpisodeInfo info;
  explicit LogBuilder(double dt) { log.dt = dt; }
  LogBuilder& robot(double x, double y = 0, double theta = 0, double v = 0, double w = 0) {
    sim::StepRecord s;
    s.t = static_cast<double>(log.steps.size() + 1) * log.dt;
    s.robot.pose = {x, y, theta};
    s.robot.v = v;
    s.robot.w = w;
    log.steps.push_back(s);
    return *this;
  }
  // Adds person k (same state at every step so far) to every step.
  LogBuilder& person(Vec2 p, Vec2 v = {0, 0}, double heading = 0, int group = -1,
                     double radius = 0.25) {
    for (auto& s : log.steps) {
      sim::PersonState ps;
      ps.id = static_cast<int>(s.people.size());
      ps.position = p;
      ps.velocity = v;
      ps.heading = heading;
      ps.group = group;
      s.people.push_back(ps);
    }
    sim::PersonAttributes a;
    a.radius = radius;
    log.attributes.push_back(a);
    return *this;
  }
  // Adds person k with position pos(i) and the same logged velocity at every log step i so far.
  template <class PositionAt>
  LogBuilder& person_path(PositionAt pos, Vec2 v = {0, 0}, double radius = 0.25) {
    person({0, 0}, v, 0, -1, radius);
    for (size_t i = 0; i < log.steps.size(); ++i) log.steps[i].people.back().position = pos(i);
    return *this;
  }
  // A person contact blamed on the robot.
  LogBuilder& contact(double t, int person) {
    return event(t, sim::EventKind::kCollisionPerson, person, true);
  }
  LogBuilder& event(double t, sim::EventKind kind, int other = -1, bool fault = false) {
    log.events.push_back({t, kind, other, fault});
    return *this;
  }
  MetricValues metrics(const std::string& profile = kDefaultProfile) {
    return compute_metrics(log, info, profile);
  }
};

// The value of one output; a test failure when it is missing.
inline double m(const MetricValues& v, const std::string& name) {
  for (const auto& [n, x] : v)
    if (n == name) return x;
  ADD_FAILURE() << "no metric " << name;
  return 0;
}

}  // namespace socnav::eval::test_logs
