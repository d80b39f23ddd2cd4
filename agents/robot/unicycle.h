#pragma once
// Differential-drive (unicycle) robot: speed and acceleration limits, and a tracking controller
// that follows a time-parameterised trajectory between decisions.
#include "agents/robot/trajectory.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct RobotLimits {
  double max_speed = 1.0;                 // m/s (forward); reverse is limited to half
  double max_angular_speed = 1.5;         // rad/s
  double max_acceleration = 1.0;          // m/s^2
  double max_angular_acceleration = 3.0;  // rad/s^2
};

struct VelocityCommand {
  double v = 0;  // m/s
  double w = 0;  // rad/s
};

// Clamps a command to the limits, including the acceleration limits from the current (v, w).
VelocityCommand limit_command(const VelocityCommand& wanted, const sim::RobotState& now,
                              const RobotLimits& limits, double dt);

// Integrates the unicycle exactly over dt (arc for w != 0).
sim::Pose2 integrate_unicycle(const sim::Pose2& pose, double v, double w, double dt);

// Pure-pursuit style tracker: steers toward the trajectory point a short look-ahead time ahead of
// t, with feed-forward speed from the trajectory. An empty trajectory means stop.
class TrajectoryTracker {
 public:
  struct Config {
    double lookahead_time = 0.5;  // s
    double heading_gain = 2.5;    // 1/s, yaw rate per rad of heading error
    double distance_gain = 0.8;   // 1/s, speed correction per m along-track error
  };
  TrajectoryTracker() = default;
  explicit TrajectoryTracker(Config config) : config_(config) {}
  VelocityCommand command(const sim::RobotState& robot, const Trajectory& trajectory,
                          double t) const;

 private:
  Config config_;
};

}  // namespace socnav::agents
