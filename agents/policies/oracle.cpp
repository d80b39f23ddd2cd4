#include "agents/policies/oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agents/perception/visibility.h"
#include "agents/planning/maneuver.h"
#include "agents/planning/route.h"
#include "agents/planning/social_cost.h"
#include "agents/robot/unicycle.h"

namespace socnav::agents {
namespace {

struct Candidate {
  Action action;
  double prior;  // cost units (about metres of progress): the preference order, made numeric
};

// Preference order (earlier wins near-ties): keep going at moderate speed, then slow, then pass
// on the right (the pedestrian convention), then left, sharper turns, follow, stop, back up.
const std::vector<Candidate>& candidates() {
  static const std::vector<Candidate> kCandidates = {
      {{Maneuver::kContinueForward, Speed::kModerate, ""}, 0.0},
      {{Maneuver::kContinueForward, Speed::kSlow, ""}, 0.05},
      {{Maneuver::kVeerRight, Speed::kModerate, ""}, 0.15},
      {{Maneuver::kVeerLeft, Speed::kModerate, ""}, 0.2},
      {{Maneuver::kVeerRight, Speed::kSlow, ""}, 0.2},
      {{Maneuver::kVeerLeft, Speed::kSlow, ""}, 0.25},
      {{Maneuver::kFollow, Speed::kModerate, ""}, 0.3},
      {{Maneuver::kTurnRight, Speed::kSlow, ""}, 0.35},
      {{Maneuver::kTurnLeft, Speed::kSlow, ""}, 0.4},
      {{Maneuver::kStop, Speed::kNone, ""}, 0.5},
      {{Maneuver::kBackUp, Speed::kSlow, ""}, 0.8},
  };
  return kCandidates;
}

// People-aware route (docs/planning.md, "Oracle"; standing_blockers in route.h).
constexpr double kDetourLook = 1.5;     // m, look-ahead of a detour round a blocker

// Pursuit speed at heading error `err`: like the planner's paths, which turn on the spot
// before leaving at a sharp angle (kTurnOnSpot), the rollout does not drive while badly aimed.
constexpr double kTurnOnSpot = 0.6;  // rad
double drive_speed(double speed, double err) {
  return std::abs(err) > kTurnOnSpot ? 0.0 : speed * std::cos(err);
}

struct Person {
  sim::Vec2 position, velocity;
  double radius;
  PersonalSpace space;
  bool standing;
};

}  // namespace

struct OracleScorer::Impl {
  OracleConfig config;
  std::unique_ptr<RouteField> route;
  const sim::StaticMap* route_map = nullptr;
  sim::Vec2 route_goal{0, 0};
  double route_clearance = -1;

  const RouteField& route_for(const scenarios::Scenario& s, double radius) {
    double clearance = radius + 0.05;
    if (!route || route_map != &s.map || route_goal != s.robot.goal || route_clearance != clearance) {
      route = std::make_unique<RouteField>(s.map, s.robot.goal, clearance,
                                           std::vector<sim::Vec2>{s.robot.start.position()});
      route_map = &s.map;
      route_goal = s.robot.goal;
      route_clearance = clearance;
    }
    return *route;
  }

  // Score of one maneuver's rollout (lower is better).
  // `look`: the candidate's route look-ahead (m), for following the route past its sub-goal.
  // `route`: the static route (as the planner shapes actions with it); `aware`: the per-decision
  // people-aware route (standing people blocked), on which progress is measured and along which
  // the rollout goes round a blocker that stands between the robot and its sub-goal.
  double rollout(ManeuverGoal g, const sim::RobotState& robot, const RobotLimits& lim, double look,
                 const std::vector<Person>& people, const RouteField& route,
                 const RouteField& aware, bool detours,
                 const std::vector<RouteField::Disc>& blockers) const {
    const OracleConfig& c = config;
    sim::Pose2 pose = robot.pose;
    double v = robot.v, w = robot.w;
    const double a = lim.max_acceleration, alpha = lim.max_angular_acceleration;
    const int steps = static_cast<int>(std::lround(c.horizon / c.dt));
    double safety = 0, prox = 0, collision = 0, reversed = 0;
    bool reached = false;
    const bool final_goal = (g.subgoal - route.goal()).norm() < 1e-9;
    // A forward candidate's sub-goal is the route point ahead. Past it, the next decisions would
    // keep following the route, so the rollout re-aims along the route every `replan` s. (Carrying
    // on along the sub-goal's heading instead ran "forward" into the door jamb whenever the route
    // turned right behind a short sub-goal, e.g. at entering_room's door, so the oracle froze.)
    const bool along_route = g.kind == ManeuverGoal::Kind::kDrive && !final_goal &&
                             (g.subgoal - route.lookahead(robot.pose.position(), look)).norm() < 1e-6;
    const int replan = std::max(1, static_cast<int>(std::lround(c.replan / c.dt)));
    int since_aim = 0;
    bool detour = false;
    sim::Vec2 detour_aim = g.subgoal;
    // The planner goes round a blocker only to a sub-goal it may reach: one outside every
    // standing person's hard disc (its personal margin); else it creeps straight at it.
    bool subgoal_clear = true;
    for (const auto& b : blockers)
      if ((g.subgoal - b.centre).norm() < b.radius) subgoal_clear = false;
    for (int k = 1; k <= steps; ++k) {
      double v_des = 0, w_des = 0;
      sim::Vec2 pos = pose.position();
      if (along_route && (reached || since_aim > 0) && since_aim++ % replan == 0) {
        g.subgoal = aware.lookahead(pos, look);
        reached = (g.subgoal - route.goal()).norm() < 1e-9 && (g.subgoal - pos).norm() <= g.tolerance;
      }
      switch (g.kind) {
        case ManeuverGoal::Kind::kHold: break;
        case ManeuverGoal::Kind::kRotate:
          w_des = std::clamp(2.5 * sim::wrap_angle(g.heading - pose.theta), -lim.max_angular_speed,
                             lim.max_angular_speed);
          break;
        case ManeuverGoal::Kind::kDrive: {
          sim::Vec2 to = g.subgoal - pos;
          double dist = to.norm();
          if (dist <= g.tolerance) reached = true;
          if (detours && !reached && !(along_route && since_aim > 0) && subgoal_clear) {
            // A standing person between the robot and its sub-goal: the planner plans round
            // them, so the rollout heads for the people-aware route's point ahead meanwhile
            // (re-checked every `replan` s).
            if (k % replan == 1 || replan == 1)
              detour = !aware.segment_free(pos, g.subgoal, 0.0);
            if (detour) {
              detour_aim = (k % replan == 1 || replan == 1) ? aware.lookahead(pos, kDetourLook) : detour_aim;
              sim::Vec2 d = detour_aim - pos;
              double err = sim::wrap_angle(std::atan2(d.y(), d.x()) - pose.theta);
              w_des = std::clamp(2.5 * err, -lim.max_angular_speed, lim.max_angular_speed);
              v_des = drive_speed(g.speed, err);
              break;
            }
          }
          if (along_route && since_aim > 0) {
            // Following the route: pursue the re-aimed point, braking only at the goal.
            if ((g.subgoal - route.goal()).norm() < 1e-9 && dist <= g.tolerance) break;
            double err = sim::wrap_angle(std::atan2(to.y(), to.x()) - pose.theta);
            w_des = std::clamp(2.5 * err, -lim.max_angular_speed, lim.max_angular_speed);
            v_des = drive_speed(g.speed, err);
            if ((g.subgoal - route.goal()).norm() < 1e-9)
              v_des = std::min(v_des, std::sqrt(2.0 * a * std::max(0.0, dist - g.tolerance)));
          } else if (reached && !final_goal) {
            // Past a sub-goal that is not the goal: carry on along its heading (the next
            // decision would plan on from there).
            w_des = std::clamp(2.5 * sim::wrap_angle(g.heading - pose.theta),
                               -lim.max_angular_speed, lim.max_angular_speed);
            v_des = g.speed;
          } else if (!reached) {
            double err = sim::wrap_angle(std::atan2(to.y(), to.x()) - pose.theta);
            w_des = std::clamp(2.5 * err, -lim.max_angular_speed, lim.max_angular_speed);
            v_des = drive_speed(g.speed, err);
            v_des = std::min(v_des, std::sqrt(2.0 * a * (dist - g.tolerance)));
          }
          break;
        }
        case ManeuverGoal::Kind::kReverse:
          if (reversed < (g.subgoal - robot.pose.position()).norm()) v_des = -g.speed;
          break;
      }
      v += std::clamp(v_des - v, -a * c.dt, a * c.dt);
      w += std::clamp(w_des - w, -alpha * c.dt, alpha * c.dt);
      pose = integrate_unicycle(pose, v, w, c.dt);
      reversed += v < 0 ? -v * c.dt : 0.0;

      double t = k * c.dt;
      sim::Vec2 p = pose.position();
      bool hit = route.wall_distance(p) < robot.radius;
      for (const auto& person : people) {
        sim::Vec2 q = person.position + t * person.velocity;
        double gap = (p - q).norm() - robot.radius - person.radius;
        if (gap < 0) hit = true;
        double keep = person.standing ? c.standing_gap : c.safe_gap;
        if (gap >= 0 && gap < keep) safety += (keep - gap) * (keep - gap) * c.dt;
        prox += person.space.cost(p - q) * c.dt;
      }
      if (hit) {
        collision = c.collision * (1.0 + (c.horizon - t));
        break;
      }
    }
    double before = aware.cost_to_go(robot.pose.position());
    double after = aware.cost_to_go(pose.position());
    double progress = std::isfinite(before) && std::isfinite(after)
                          ? before - after
                          : (route.goal() - robot.pose.position()).norm() -
                                (route.goal() - pose.position()).norm();
    progress = std::min(progress, speed_value(Speed::kModerate, lim.max_speed) * c.horizon);
    return collision + c.safety * safety + c.proxemics * prox - c.progress * progress;
  }
};

OracleScorer::OracleScorer(OracleConfig config) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
}
OracleScorer::~OracleScorer() = default;

OracleChoice OracleScorer::choose(const sim::Snapshot& snap, const scenarios::Scenario& s) {
  const RouteField& route = impl_->route_for(s, snap.robot.radius);
  RobotLimits lim{s.robot.max_speed, s.robot.max_angular_speed, s.robot.max_acceleration,
                  s.robot.max_angular_acceleration};
  PlanRequest req;
  req.t = snap.t;
  req.robot = snap.robot;
  req.goal = s.robot.goal;
  req.goal_radius = s.robot.goal_radius;
  req.map = &s.map;
  req.limits = lim;
  req.horizon = impl_->config.horizon;
  // The people the oracle reacts to: everyone, or (observable) those the camera shows.
  const std::vector<bool> seen = impl_->config.observable
                                      ? visible_mask(snap, s)
                                      : std::vector<bool>(snap.people.size(), true);
  std::vector<Person> people;
  for (size_t i = 0; i < snap.people.size(); ++i) {
    const auto& p = snap.people[i];
    if (!p.active || !seen[i]) continue;
    double radius = i < snap.attributes.size() ? snap.attributes[i].radius : 0.25;
    req.people.push_back({p.position, p.velocity, radius, p.id, ""});
    // A standing person's personal space faces their heading (the way they last walked).
    people.push_back({p.position, p.velocity, radius, PersonalSpace(p.velocity, p.heading),
                      p.velocity.norm() < kStandingSpeed});
  }

  // The people-aware route: standing (slow) people near the robot, and the o-space of a group
  // of them, are blocked discs, so "progress" goes round them.
  const RouteBlockers blockers = standing_blockers(snap, seen);
  std::unique_ptr<RouteField> aware_owned =
      people_aware_route(route, blockers, snap.robot.pose.position());
  const RouteField& aware = aware_owned ? *aware_owned : route;

  OracleChoice out;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& cand : candidates()) {
    req.action = cand.action;
    ManeuverGoal g = shape_maneuver(req, &route);
    double look = std::clamp(g.speed * req.horizon + 1.0, 1.5, 6.0);  // as shape_maneuver's
    double score = impl_->rollout(g, snap.robot, lim, look, people, route, aware,
                                  aware_owned != nullptr, blockers.hard) + cand.prior;
    out.scores.push_back({cand.action, score});
    best = std::min(best, score);
  }
  for (const auto& [action, score] : out.scores) {
    if (score <= best + impl_->config.tie_margin) {
      out.action = action;
      break;
    }
  }
  return out;
}

namespace {

class OraclePolicy : public Policy {
 public:
  explicit OraclePolicy(OracleConfig config)
      : scorer_(config), name_(config.observable ? "oracle-observable" : "oracle") {}
  std::string name() const override { return name_; }
  Decision decide(const Observation& obs) override {
    Decision d;
    d.action = scorer_.choose(obs.snapshot, obs.scenario).action;
    d.text = format_action(d.action);
    return d;
  }

 private:
  OracleScorer scorer_;
  std::string name_;
};

}  // namespace

std::unique_ptr<Policy> make_oracle_policy(const scenarios::PolicySpec& spec, bool observable) {
  const auto& p = spec.params;
  p.check_keys({"horizon", "safe_gap", "standing_gap", "safety", "proxemics", "progress",
                "collision", "tie_margin", "observable"});
  OracleConfig c;
  c.horizon = p.number("horizon", c.horizon, 0.5, 10.0);
  c.safe_gap = p.number("safe_gap", c.safe_gap, 0.0, 3.0);
  c.standing_gap = p.number("standing_gap", c.standing_gap, 0.0, 3.0);
  c.safety = p.number("safety", c.safety, 0.0, 1e4);
  c.proxemics = p.number("proxemics", c.proxemics, 0.0, 1e4);
  c.progress = p.number("progress", c.progress, 0.0, 1e4);
  c.collision = p.number("collision", c.collision, 0.0, 1e6);
  c.tie_margin = p.number("tie_margin", c.tie_margin, 0.0, 10.0);
  c.observable = observable || p.boolean("observable", false);
  return std::make_unique<OraclePolicy>(c);
}

}  // namespace socnav::agents
