#include "agents/planning/maneuver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace socnav::agents {
namespace {

sim::Vec2 unit(sim::Vec2 v, sim::Vec2 fallback) {
  double n = v.norm();
  return n > 1e-9 ? sim::Vec2(v / n) : fallback;
}

sim::Vec2 heading_vector(double theta) { return {std::cos(theta), std::sin(theta)}; }

// Wall queries through the route when there is one, else on the raw map.
struct WallQuery {
  const RouteField* route;
  const sim::StaticMap* map;
  bool point_free(sim::Vec2 p, double radius) const {
    if (route) return route->disc_free(p, radius);
    if (!map) return true;
    return sim::distance_to_map(p, *map) >= radius && !sim::inside_obstacle(p, *map);
  }
  double distance(sim::Vec2 p) const {
    if (route) return route->wall_distance(p);
    return map ? sim::distance_to_map(p, *map) : std::numeric_limits<double>::infinity();
  }
  bool segment_free(sim::Vec2 a, sim::Vec2 b, double radius) const {
    if (route) return route->segment_free(a, b, radius);
    double len = (b - a).norm();
    int n = std::max(1, static_cast<int>(std::ceil(len / 0.05)));
    for (int i = 0; i <= n; ++i)
      if (!point_free(a + (b - a) * (static_cast<double>(i) / n), radius)) return false;
    return true;
  }
};

std::vector<std::string> words_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

double action_speed(const Action& a, const sim::RobotState& robot, const RobotLimits& limits) {
  double vmax = limits.max_speed;
  if (a.maneuver == Maneuver::kBackUp) {
    double v = speed_value(a.speed == Speed::kNone ? Speed::kSlow : a.speed, vmax);
    return std::min(v, 0.5 * vmax);  // reverse is limited to half speed
  }
  if (a.speed != Speed::kNone) return speed_value(a.speed, vmax);
  double now = std::abs(robot.v);
  if (a.maneuver == Maneuver::kSlowDown) return std::clamp(now - 0.3, std::min(0.15, vmax), vmax);
  if (a.maneuver == Maneuver::kSpeedUp) return std::clamp(now + 0.3, std::min(0.3, vmax), vmax);
  return speed_value(Speed::kModerate, vmax);
}

int resolve_target(const std::string& target, Maneuver maneuver, const PlanRequest& r,
                   sim::Vec2 route_direction) {
  if (r.people.empty()) return -1;
  sim::Vec2 pos = r.robot.pose.position();
  sim::Vec2 fwd = heading_vector(r.robot.pose.theta);
  auto words = words_of(target);
  auto has = [&](const char* w) { return std::find(words.begin(), words.end(), w) != words.end(); };
  bool left = has("left"), right = has("right");
  bool ahead = has("ahead") || has("front"), behind = has("behind");
  static const std::set<std::string> kStop = {
      "the", "a", "an", "person", "pedestrian", "man", "woman", "people", "human", "on", "in",
      "of", "to", "at", "with", "wearing", "who", "is", "walking", "side", "left", "right",
      "ahead", "front", "behind", "closest", "nearest", "group", "one", "other", "and"};
  int best = -1;
  double best_score = 0;
  for (size_t i = 0; i < r.people.size(); ++i) {
    const PredictedPerson& p = r.people[i];
    sim::Vec2 rel = p.position - pos;
    double x = rel.dot(fwd), y = fwd.x() * rel.y() - fwd.y() * rel.x();  // y > 0: left
    double score = rel.norm();
    if (left && y <= 0) score += 100;
    if (right && y >= 0) score += 100;
    if (ahead && x <= 0) score += 100;
    if (behind && x >= 0) score += 100;
    auto desc = words_of(p.description);
    for (const auto& w : words)
      if (!kStop.count(w) && std::find(desc.begin(), desc.end(), w) != desc.end()) score -= 50;
    if (maneuver == Maneuver::kFollow) {
      // The person to follow: ahead along the route, walking the same way. Nobody is followed
      // from in front (unless "behind" is said): with only people behind, follow drives on
      // slowly, as with nobody (it used to pick them and hold at the "follow spot" behind the
      // robot, short of the goal until the time limit).
      if (!behind && rel.dot(route_direction) <= 0) continue;
      if (p.velocity.dot(route_direction) < 0.1) score += 20;
    } else if (maneuver == Maneuver::kYield) {
      // The person to yield to: the one closing in.
      if (-p.velocity.dot(unit(rel, fwd)) <= 0.05) score += 20;
    }
    if (best < 0 || score < best_score) {
      best = static_cast<int>(i);
      best_score = score;
    }
  }
  return best;
}

ManeuverGoal shape_maneuver(const PlanRequest& r, const RouteField* route,
                            const ManeuverConfig& cfg) {
  ManeuverGoal g;
  const sim::Vec2 pos = r.robot.pose.position();
  const double radius = r.robot.radius;
  const WallQuery walls{route, r.map};
  const double keep = radius + cfg.wall_margin;
  g.speed = action_speed(r.action, r.robot, r.limits);

  sim::Vec2 to_goal = r.goal - pos;
  sim::Vec2 dir = route ? route->direction(pos) : unit(to_goal, heading_vector(r.robot.pose.theta));
  double look = std::clamp(g.speed * r.horizon + 1.0, cfg.min_lookahead, cfg.max_lookahead);
  sim::Vec2 ahead = route ? route->lookahead(pos, look)
                          : (to_goal.norm() <= look ? r.goal : sim::Vec2(pos + look * dir));
  bool ahead_is_goal = (ahead - r.goal).norm() < 1e-9;
  auto drive_to = [&](sim::Vec2 p, double heading, double tolerance) {
    g.kind = ManeuverGoal::Kind::kDrive;
    g.subgoal = p;
    g.heading = heading;
    g.tolerance = tolerance;
  };
  // A sub-goal the robot can drive straight to: it keeps the wall margin, and so does the way
  // there, except where the robot already stands closer (then it may not get closer still).
  // Bare radius left no room for the tracker: a reverse that ended 2 cm from a wall, or whose
  // way grazed a corner at 0.30 m, touched it (narrow_hallway, robot_crowding).
  const double way_clearance = std::clamp(walls.distance(pos) - 0.01, radius, keep);
  auto reachable = [&](sim::Vec2 c) {
    return walls.point_free(c, keep) && walls.segment_free(pos, c, way_clearance);
  };
  double dir_angle = std::atan2(dir.y(), dir.x());
  double goal_tol = ahead_is_goal ? std::max(0.05, 0.5 * r.goal_radius) : 0.25;

  switch (r.action.maneuver) {
    case Maneuver::kStop:
      g.kind = ManeuverGoal::Kind::kHold;
      g.speed = 0;
      break;
    case Maneuver::kYield:
      g.kind = ManeuverGoal::Kind::kHold;
      g.speed = 0;
      g.target = resolve_target(r.action.target, r.action.maneuver, r, dir);
      break;
    case Maneuver::kContinueForward:
    case Maneuver::kSlowDown:
    case Maneuver::kSpeedUp: {
      sim::Vec2 d = ahead - pos;
      drive_to(ahead, d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : dir_angle, goal_tol);
      break;
    }
    case Maneuver::kVeerLeft:
    case Maneuver::kVeerRight: {
      double side = r.action.maneuver == Maneuver::kVeerLeft ? 1.0 : -1.0;
      sim::Vec2 normal(-dir.y(), dir.x());
      const double reach = std::min(look, cfg.veer_reach);
      sim::Vec2 base = route ? route->lookahead(pos, reach)
                             : (to_goal.norm() <= reach ? r.goal : sim::Vec2(pos + reach * dir));
      sim::Vec2 pick = base;
      // The shift keeps the veer's angle (about 22 degrees at the full reach) when the route
      // point is nearer, as it is at the goal: a fixed 1 m beside a goal 0.5 m away made every
      // veer circle round the goal instead of reaching it.
      const double offset = cfg.veer_offset * std::min(1.0, (base - pos).norm() / reach);
      for (double f : {1.0, 0.75, 0.5, 0.25}) {
        sim::Vec2 c = base + side * f * offset * normal;
        if (walls.point_free(c, keep)) {
          pick = c;
          break;
        }
      }
      drive_to(pick, dir_angle, 0.25);
      break;
    }
    case Maneuver::kTurnLeft:
    case Maneuver::kTurnRight: {
      double side = r.action.maneuver == Maneuver::kTurnLeft ? 1.0 : -1.0;
      double angle = sim::wrap_angle(dir_angle + side * cfg.turn_angle);
      g.kind = ManeuverGoal::Kind::kRotate;
      g.heading = angle;
      g.note = "no room to turn: rotate in place";
      for (double reach : {cfg.turn_reach, 2.0, 1.5, 1.0}) {
        sim::Vec2 c = pos + reach * heading_vector(angle);
        if (reachable(c)) {
          drive_to(c, angle, 0.25);
          g.note.clear();
          break;
        }
      }
      break;
    }
    case Maneuver::kBackUp: {
      sim::Vec2 back = -heading_vector(r.robot.pose.theta);
      g.kind = ManeuverGoal::Kind::kHold;
      g.note = "no room to back up";
      for (double d : {cfg.back_up_distance, 0.45, 0.3, 0.15}) {
        sim::Vec2 c = pos + d * back;
        bool clear = reachable(c);
        double t = d / std::max(g.speed, 0.05);
        for (const auto& p : r.people)
          if ((p.at(t) - c).norm() < radius + p.radius + 0.1) clear = false;
        if (clear) {
          g.kind = ManeuverGoal::Kind::kReverse;
          g.subgoal = c;
          g.heading = r.robot.pose.theta;
          g.tolerance = 0.05;
          g.note.clear();
          break;
        }
      }
      break;
    }
    case Maneuver::kFollow: {
      g.target = resolve_target(r.action.target, r.action.maneuver, r, dir);
      if (g.target < 0) {
        g.note = "no person to follow";
        sim::Vec2 d = ahead - pos;
        g.speed = std::min(g.speed, speed_value(Speed::kSlow, r.limits.max_speed));
        drive_to(ahead, d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : dir_angle, goal_tol);
        break;
      }
      const PredictedPerson& p = r.people[g.target];
      sim::Vec2 q = p.at(std::min(r.horizon, 2.0));
      double gap = cfg.follow_gap + radius + p.radius;
      sim::Vec2 back = p.velocity.norm() > 0.1 ? sim::Vec2(-p.velocity.normalized())
                                               : unit(pos - q, -dir);
      sim::Vec2 spot = q + gap * back;
      // Keep the spot off the walls: slide it toward the person's track.
      for (int k = 0; k < 5 && !walls.point_free(spot, keep); ++k) spot = q + (spot - q) * 0.8;
      if ((spot - pos).norm() < 0.2 || (spot - pos).dot(dir) < -0.2) {
        g.kind = ManeuverGoal::Kind::kHold;  // already at (or past) the follow spot
        g.note = "at follow distance";
        g.speed = 0;
        break;
      }
      drive_to(spot, std::atan2(-back.y(), -back.x()), 0.25);
      break;
    }
  }
  return g;
}

}  // namespace socnav::agents
