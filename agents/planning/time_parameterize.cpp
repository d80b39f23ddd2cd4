#include "agents/planning/time_parameterize.h"

#include <algorithm>
#include <cmath>

namespace socnav::agents {

Trajectory time_parameterize(const std::vector<sim::Pose2>& poses, const RobotLimits& limits,
                             const TimingOptions& o) {
  Trajectory out;
  if (poses.empty()) return out;
  const size_t n = poses.size();
  const double vmax_abs = o.reverse ? 0.5 * limits.max_speed : limits.max_speed;
  const double cruise = std::clamp(o.cruise, 0.0, vmax_abs);
  const double accel = std::max(1e-3, limits.max_acceleration);
  const double wmax = std::max(1e-3, o.yaw_fraction * limits.max_angular_speed);

  std::vector<double> ds(n, 0.0), dtheta(n, 0.0), vcap(n, cruise);
  for (size_t i = 0; i + 1 < n; ++i) {
    ds[i] = std::hypot(poses[i + 1].x - poses[i].x, poses[i + 1].y - poses[i].y);
    dtheta[i] = sim::wrap_angle(poses[i + 1].theta - poses[i].theta);
    // Curvature limit |w| = v |dtheta/ds| <= wmax on the segment (and at both its ends).
    if (std::abs(dtheta[i]) > 1e-9) {
      double cap = ds[i] > 1e-9 ? wmax * ds[i] / std::abs(dtheta[i]) : 0.0;
      vcap[i] = std::min(vcap[i], cap);
      vcap[i + 1] = std::min(vcap[i + 1], cap);
    }
  }
  std::vector<double> v(n);
  v[0] = std::min(std::max(0.0, o.v_start), vcap[0]);
  for (size_t i = 0; i + 1 < n; ++i)
    v[i + 1] = std::min(vcap[i + 1], std::sqrt(v[i] * v[i] + 2.0 * accel * ds[i]));
  v[n - 1] = 0.0;  // stop at the end of the path
  for (size_t i = n - 1; i-- > 0;) v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * accel * ds[i]));

  double t = o.t0;
  const double sign = o.reverse ? -1.0 : 1.0;
  for (size_t i = 0; i < n; ++i) {
    TrajectoryPoint p;
    p.t = t;
    p.pose = poses[i];
    p.v = sign * v[i];
    if (i + 1 < n) {
      double vm = 0.5 * (v[i] + v[i + 1]);
      double dt;
      if (ds[i] < 1e-9) {
        // A turn on the spot (zero length): at the yaw-rate limit.
        dt = std::abs(dtheta[i]) / wmax;
      } else {
        dt = vm > 1e-9 ? ds[i] / vm : 0.0;
      }
      p.w = dt > 1e-9 ? dtheta[i] / dt : 0.0;
      out.points.push_back(p);
      if (dt <= 1e-9) continue;  // duplicate pose
      t += dt;
    } else {
      p.w = 0.0;
      out.points.push_back(p);
    }
  }
  // Drop duplicates in time (zero-length, zero-turn segments), keeping the later point.
  std::vector<TrajectoryPoint> clean;
  for (const auto& p : out.points) {
    if (!clean.empty() && p.t <= clean.back().t + 1e-9) clean.back() = p;
    else clean.push_back(p);
  }
  out.points = std::move(clean);
  if (out.points.back().t < o.t0 + o.min_duration) {
    TrajectoryPoint last = out.points.back();
    last.t = o.t0 + o.min_duration;
    last.v = 0;
    last.w = 0;
    out.points.push_back(last);
  }
  return out;
}

Trajectory rotate_in_place(const sim::Pose2& pose, double heading, const RobotLimits& limits,
                           double t0, double min_duration) {
  Trajectory out;
  double w = 0.6 * limits.max_angular_speed;
  double delta = sim::wrap_angle(heading - pose.theta);
  double duration = std::abs(delta) / std::max(1e-3, w);
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / 0.1)));
  for (int i = 0; i <= steps; ++i) {
    double u = static_cast<double>(i) / steps;
    TrajectoryPoint p;
    p.t = t0 + u * duration;
    p.pose = {pose.x, pose.y, sim::wrap_angle(pose.theta + u * delta)};
    p.v = 0;
    p.w = i < steps ? (delta >= 0 ? w : -w) : 0.0;
    out.points.push_back(p);
  }
  if (duration < min_duration) out.points.push_back({t0 + min_duration, out.points.back().pose, 0, 0});
  if (out.points.size() >= 2 && out.points[1].t <= out.points[0].t) out.points.erase(out.points.begin());
  return out;
}

}  // namespace socnav::agents
