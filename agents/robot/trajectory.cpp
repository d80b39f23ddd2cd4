#include "agents/robot/trajectory.h"

#include <algorithm>

namespace socnav::agents {

TrajectoryPoint Trajectory::at(double t) const {
  if (points.empty()) return {};
  if (t <= points.front().t) return points.front();
  if (t >= points.back().t) return points.back();
  auto it = std::upper_bound(points.begin(), points.end(), t,
                             [](double time, const TrajectoryPoint& p) { return time < p.t; });
  const TrajectoryPoint& b = *it;
  const TrajectoryPoint& a = *(it - 1);
  double u = (t - a.t) / (b.t - a.t);
  TrajectoryPoint p;
  p.t = t;
  p.pose.x = a.pose.x + u * (b.pose.x - a.pose.x);
  p.pose.y = a.pose.y + u * (b.pose.y - a.pose.y);
  p.pose.theta = sim::wrap_angle(a.pose.theta + u * sim::wrap_angle(b.pose.theta - a.pose.theta));
  p.v = a.v + u * (b.v - a.v);
  p.w = a.w + u * (b.w - a.w);
  return p;
}

}  // namespace socnav::agents
