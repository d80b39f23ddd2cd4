#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agents/planning/maneuver.h"
#include "agents/planning/ompl_planner.h"
#include "agents/planning/planner.h"
#include "common/utf8.h"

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
  const sim::Pose2& p = r.robot.pose;
  double v0 = r.robot.v;
  double a = std::max(1e-3, r.limits.max_acceleration);
  double stop_time = std::abs(v0) / a;
  if (stop_time > 1e-6) {
    // Brake along the current heading at the deceleration limit.
    double sign = v0 > 0 ? 1.0 : -1.0;
    const int steps = std::max(2, static_cast<int>(std::ceil(stop_time / 0.1)));
    for (int i = 0; i <= steps; ++i) {
      double dt = stop_time * i / steps;
      double s = v0 * dt - sign * 0.5 * a * dt * dt;
      t.points.push_back({r.t + dt, {p.x + s * std::cos(p.theta), p.y + s * std::sin(p.theta), p.theta},
                          v0 - sign * a * dt, 0.0});
    }
    t.points.back().v = 0;
  } else {
    t.points.push_back({r.t, p, 0.0, 0.0});
  }
  TrajectoryPoint last = t.points.back();
  last.t = std::max(last.t + 1e-3, r.t + r.horizon);
  t.points.push_back(last);
  return t;
}

sim::Vec2 action_subgoal(const PlanRequest& r) {
  ManeuverGoal g = shape_maneuver(r, nullptr);
  if (g.kind == ManeuverGoal::Kind::kDrive || g.kind == ManeuverGoal::Kind::kReverse)
    return g.subgoal;
  if (g.kind == ManeuverGoal::Kind::kRotate)
    return r.robot.pose.position() + sim::Vec2(std::cos(g.heading), std::sin(g.heading));
  return r.robot.pose.position();
}

std::unique_ptr<Planner> make_planner(const std::string& name) {
  if (name == "straight") return std::make_unique<StraightPlanner>();
  OmplPlannerConfig config;
  if (name == "ompl" || name == "ompl-rrtstar") return make_ompl_planner(config);
  if (name == "ompl-bitstar") {
    config.algorithm = "bitstar";
    return make_ompl_planner(config);
  }
  if (name == "ompl-prmstar") {
    config.algorithm = "prmstar";
    return make_ompl_planner(config);
  }
  std::string known;
  for (const auto& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument(
      escape_for_message("unknown planner '" + name + "' (known: " + known + ")"));
}

std::vector<std::string> planner_names() {
  return {"ompl", "ompl-bitstar", "ompl-prmstar", "ompl-rrtstar", "straight"};
}

}  // namespace socnav::agents
