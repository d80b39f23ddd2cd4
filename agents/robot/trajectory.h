#pragma once
// A time-parameterised robot trajectory: what the planner hands the controller between decisions.
#include <vector>

#include "sim/core/types.h"

namespace socnav::agents {

struct TrajectoryPoint {
  double t = 0;          // s, absolute episode time
  sim::Pose2 pose;       // m, rad
  double v = 0, w = 0;   // m/s, rad/s
};

struct Trajectory {
  std::vector<TrajectoryPoint> points;  // increasing t
  bool empty() const { return points.empty(); }
  // Pose at time t, linearly interpolated; clamps to the ends.
  TrajectoryPoint at(double t) const;
};

}  // namespace socnav::agents
