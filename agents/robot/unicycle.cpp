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
  // Reverse motion is forward motion of the mirrored robot (heading + pi, speeds negated); the
  // yaw rate is the same in both frames.
  bool reverse = ref.v < 0;
  double theta = reverse ? sim::wrap_angle(robot.pose.theta + M_PI) : robot.pose.theta;
  double ref_theta = reverse ? sim::wrap_angle(ref.pose.theta + M_PI) : ref.pose.theta;
  double v_r = std::abs(ref.v);
  double dx = ref.pose.x - robot.pose.x, dy = ref.pose.y - robot.pose.y;
  double e_x = std::cos(theta) * dx + std::sin(theta) * dy;
  double e_y = -std::sin(theta) * dx + std::cos(theta) * dy;
  double e_theta = sim::wrap_angle(ref_theta - theta);

  VelocityCommand c;
  if (v_r < config_.rest_speed) {
    // At rest on the reference: turn toward its heading, creep onto its position.
    c.v = config_.k_x * e_x * std::max(0.0, std::cos(e_theta));
    c.w = ref.w + config_.k_rest * e_theta;
  } else {
    c.v = v_r * std::cos(e_theta) + config_.k_x * e_x;
    c.w = ref.w + v_r * (config_.k_y * e_y + config_.k_theta * std::sin(e_theta));
  }
  if (reverse) c.v = -c.v;
  return c;
}

}  // namespace socnav::agents
