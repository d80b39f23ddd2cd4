#pragma once
// Time-parameterisation of a geometric path for the unicycle: a speed profile along the path
// that cruises at the action's speed, slows where the curvature would exceed the yaw-rate limit,
// respects the acceleration limit from the robot's current speed, and stops at the path's end.
#include <vector>

#include "agents/robot/trajectory.h"
#include "agents/robot/unicycle.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct TimingOptions {
  double t0 = 0;           // s, time of the first pose
  double v_start = 0;      // m/s, current speed magnitude along the path
  double cruise = 0.6;     // m/s
  bool reverse = false;    // drive the path backwards (poses keep the robot's heading)
  double min_duration = 0; // s, hold the last pose at least until t0 + min_duration
  double yaw_fraction = 0.8;  // share of the yaw-rate limit the profile may use
};

// `poses`: (n >= 1) densely sampled path, first = the robot's pose. Returns points with
// increasing t; v is signed (negative when reversing), w the yaw rate of each segment.
Trajectory time_parameterize(const std::vector<sim::Pose2>& poses, const RobotLimits& limits,
                             const TimingOptions& options);

// Turns in place from `pose` to `heading` (rad) at a fraction of the yaw-rate limit, then holds.
Trajectory rotate_in_place(const sim::Pose2& pose, double heading, const RobotLimits& limits,
                           double t0, double min_duration);

}  // namespace socnav::agents
