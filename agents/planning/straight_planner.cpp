#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agents/planning/planner.h"

namespace socnav::agents {
namespace {

double clearance_ahead(const PlanRequest& r, const sim::Vec2& from, const sim::Vec2& dir,
                       double length) {
  // Distance along `dir` to the first wall or predicted person closer than the robot radius.
  const double step = 0.05;
  double speed = speed_value(r.action.speed == Speed::kNone ? Speed::kModerate : r.action.speed,
                             r.limits.max_speed);
  for (double s = 0; s <= length; s += step) {
    sim::Vec2 p = from + s * dir;
    double time = speed > 0 ? s / speed : 0;
    if (r.map && sim::distance_to_map(p, *r.map) < r.robot.radius + 0.05) return s;
    for (const auto& person : r.people) {
      sim::Vec2 q = person.position + time * person.velocity;
      if ((p - q).norm() < r.robot.radius + person.radius + 0.2) return s;
    }
  }
  return length;
}

class StraightPlanner : public Planner {
 public:
  std::string name() const override { return "straight"; }
  Plan plan(const PlanRequest& r) override {
    Plan out;
    const Action& a = r.action;
    if (a.maneuver == Maneuver::kStop || a.maneuver == Maneuver::kYield) {
      out.trajectory = hold_trajectory(r);
      out.status = PlanStatus::kHold;
      return out;
    }
    sim::Vec2 start = r.robot.pose.position();
    sim::Vec2 target = action_subgoal(r);
    sim::Vec2 delta = target - start;
    double dist = delta.norm();
    if (dist < 1e-6) {
      out.trajectory = hold_trajectory(r);
      out.status = PlanStatus::kHold;
      return out;
    }
    sim::Vec2 dir = delta / dist;
    double speed = speed_value(a.speed == Speed::kNone ? Speed::kModerate : a.speed,
                               r.limits.max_speed);
    double reach = std::min(dist, speed * r.horizon);
    double free = clearance_ahead(r, start, dir, reach);
    double heading = std::atan2(dir.y(), dir.x());
    bool backing = a.maneuver == Maneuver::kBackUp;
    if (backing) heading = r.robot.pose.theta;
    double length = std::max(0.0, free - 0.1);
    const int n = 16;
    for (int i = 0; i <= n; ++i) {
      double u = static_cast<double>(i) / n;
      TrajectoryPoint p;
      p.t = r.t + u * r.horizon;
      double s = std::min(length, speed * u * r.horizon);
      p.pose = {start.x() + s * dir.x(), start.y() + s * dir.y(), heading};
      p.v = (s < length ? speed : 0.0) * (backing ? -1.0 : 1.0);
      out.trajectory.points.push_back(p);
    }
    out.status = free < reach ? PlanStatus::kApproximate : PlanStatus::kExact;
    return out;
  }
};

}  // namespace

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kExact: return "exact";
    case PlanStatus::kApproximate: return "approximate";
    case PlanStatus::kHold: return "hold";
    case PlanStatus::kTimeoutStop: return "timeout_stop";
    case PlanStatus::kFailedStop: return "failed_stop";
  }
  return "failed_stop";
}

Trajectory hold_trajectory(const PlanRequest& r) {
  Trajectory t;
  for (double dt : {0.0, r.horizon}) t.points.push_back({r.t + dt, r.robot.pose, 0.0, 0.0});
  return t;
}

sim::Vec2 action_subgoal(const PlanRequest& r) {
  sim::Vec2 pos = r.robot.pose.position();
  sim::Vec2 to_goal = r.goal - pos;
  double base = to_goal.norm() > 1e-6 ? std::atan2(to_goal.y(), to_goal.x()) : r.robot.pose.theta;
  double reach = 3.0;  // m, how far a sideways maneuver aims
  auto at = [&](double angle, double d) {
    return sim::Vec2(pos.x() + d * std::cos(angle), pos.y() + d * std::sin(angle));
  };
  switch (r.action.maneuver) {
    case Maneuver::kTurnLeft: return at(r.robot.pose.theta + M_PI / 2.5, reach);
    case Maneuver::kTurnRight: return at(r.robot.pose.theta - M_PI / 2.5, reach);
    case Maneuver::kVeerLeft: return at(base + M_PI / 7, reach);
    case Maneuver::kVeerRight: return at(base - M_PI / 7, reach);
    case Maneuver::kBackUp: return at(r.robot.pose.theta + M_PI, 1.0);
    default: return r.goal;
  }
}

std::unique_ptr<Planner> make_planner(const std::string& name) {
  if (name == "straight") return std::make_unique<StraightPlanner>();
  std::string known;
  for (const auto& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown planner '" + name + "' (known: " + known + ")");
}

std::vector<std::string> planner_names() { return {"straight"}; }

}  // namespace socnav::agents
