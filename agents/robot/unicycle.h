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

// Trajectory tracker (Kanayama et al. 1990, "A stable tracking control method for an autonomous
// mobile robot"): feed-forward (v, w) from the reference at time t plus feedback on the error
// expressed in the robot frame (along-track e_x, cross-track e_y, heading e_theta):
//   v = v_r cos(e_theta) + k_x e_x
//   w = w_r + v_r (k_y e_y + k_theta sin(e_theta))
// Reverse segments (v_r < 0) are tracked in the mirrored frame (robot heading + pi), and a
// reference at rest turns the robot in place toward the reference heading. An empty
// trajectory means stop. Stateless: the same inputs give the same command.
class TrajectoryTracker {
 public:
  struct Config {
    double k_x = 1.5;       // 1/s, along-track gain
    double k_y = 4.0;       // 1/m^2, cross-track gain (scaled by v_r)
    double k_theta = 3.0;   // 1/m, heading gain (scaled by v_r)
    double k_rest = 2.5;    // 1/s, heading gain when the reference is at rest
    double rest_speed = 0.02;  // m/s, below this the reference counts as at rest
  };
  TrajectoryTracker() = default;
  explicit TrajectoryTracker(Config config) : config_(config) {}
  // The command for the step that ends at time t (s): tracks the reference pose at t.
  VelocityCommand command(const sim::RobotState& robot, const Trajectory& trajectory,
                          double t) const;

 private:
  Config config_;
};

}  // namespace socnav::agents
