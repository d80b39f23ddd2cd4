#include "agents/robot/unicycle.h"

#include <algorithm>
#include <cmath>

namespace socnav::agents {

VelocityCommand limit_command(const VelocityCommand& wanted, const sim::RobotState& now,
                              const RobotLimits& limits, double dt) {
  VelocityCommand c = wanted;
  c.v = std::clamp(c.v, -0.5 * limits.max_speed, limits.max_speed);
  c.w = std::clamp(c.w, -limits.max_angular_speed, limits.max_angular_speed);
  double dv = limits.max_acceleration * dt, dw = limits.max_angular_acceleration * dt;
  c.v = std::clamp(c.v, now.v - dv, now.v + dv);
  c.w = std::clamp(c.w, now.w - dw, now.w + dw);
  return c;
}

sim::Pose2 integrate_unicycle(const sim::Pose2& p, double v, double w, double dt) {
  sim::Pose2 out = p;
  if (std::abs(w) < 1e-9) {
    out.x += v * std::cos(p.theta) * dt;
    out.y += v * std::sin(p.theta) * dt;
  } else {
    double th = p.theta + w * dt;
    out.x += v / w * (std::sin(th) - std::sin(p.theta));
    out.y -= v / w * (std::cos(th) - std::cos(p.theta));
    out.theta = sim::wrap_angle(th);
  }
  return out;
}

VelocityCommand TrajectoryTracker::command(const sim::RobotState& robot,
                                           const Trajectory& trajectory, double t) const {
  if (trajectory.empty()) return {0, 0};
  TrajectoryPoint ref = trajectory.at(t);
  TrajectoryPoint ahead = trajectory.at(t + config_.lookahead_time);
  sim::Vec2 to_ahead = ahead.pose.position() - robot.pose.position();
  double along = to_ahead.dot(sim::Vec2(std::cos(robot.pose.theta), std::sin(robot.pose.theta)));
  VelocityCommand c;
  if (to_ahead.norm() < 0.05 || std::abs(ref.v) < 1e-3) {
    // At rest on the reference: align with its heading and hold position.
    c.v = 0.0;
    c.w = config_.heading_gain * sim::wrap_angle(ahead.pose.theta - robot.pose.theta);
    if (to_ahead.norm() >= 0.05 && along > 0) c.v = config_.distance_gain * along;
    return c;
  }
  double bearing = std::atan2(to_ahead.y(), to_ahead.x());
  double err = sim::wrap_angle(bearing - robot.pose.theta);
  c.w = config_.heading_gain * err;
  // Slow down while the heading error is large so the robot turns before it drives.
  double align = std::max(0.0, std::cos(err));
  sim::Vec2 to_ref = ref.pose.position() - robot.pose.position();
  double along_ref = to_ref.dot(sim::Vec2(std::cos(robot.pose.theta), std::sin(robot.pose.theta)));
  c.v = std::max(0.0, (ref.v + config_.distance_gain * along_ref) * align);
  return c;
}

}  // namespace socnav::agents
