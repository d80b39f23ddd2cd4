#pragma once
// How an Action shapes a planning problem (docs/planning.md, "Maneuvers"): where to go, how
// fast, or whether to hold. Shared by the OMPL planner and the oracle's rollouts so that both
// read an action the same way.
#include <string>

#include "agents/planning/planner.h"
#include "agents/planning/route.h"

namespace socnav::agents {

struct ManeuverGoal {
  enum class Kind {
    kHold,     // stop / yield: brake and hold
    kDrive,    // drive forward to `subgoal`
    kReverse,  // back up straight to `subgoal`
    kRotate,   // turn in place to `heading` (a turn with no room to drive)
  };
  Kind kind = Kind::kHold;
  sim::Vec2 subgoal{0, 0};  // m, world frame
  double heading = 0;       // rad, the route direction at the sub-goal (or the rotate target)
  double speed = 0;         // m/s, cruise speed within the robot's limits
  double tolerance = 0.25;  // m, how close to the sub-goal counts as arrived
  int target = -1;          // index into PlanRequest::people for follow / yield, -1 none
  std::string note;         // e.g. "no person to follow"
};

// Tunables of the shaping; defaults are the documented values.
struct ManeuverConfig {
  double veer_offset = 1.0;       // m, sideways shift of the route point for veer
  double veer_reach = 2.5;        // m along the route to the shifted point (at most the lookahead)
  double turn_angle = 1.0472;     // rad (60 degrees) off the route direction for turn
  double turn_reach = 2.5;        // m, how far a turn aims
  double back_up_distance = 0.6;  // m
  double follow_gap = 1.2;        // m, surface gap kept behind a followed person
  double min_lookahead = 1.5;     // m, forward sub-goal at least this far (unless the goal is)
  double max_lookahead = 6.0;     // m
  double wall_margin = 0.1;       // m, sub-goals keep the robot radius plus this from walls
};

// The cruise speed of an action (m/s): its speed word, else moderate; slow down / speed up
// without a word change the current speed by 0.3 m/s (at least 0.15, at most the limit).
double action_speed(const Action& action, const sim::RobotState& robot, const RobotLimits& limits);

// `route` may be null (then the route is the straight line to the goal).
ManeuverGoal shape_maneuver(const PlanRequest& request, const RouteField* route,
                            const ManeuverConfig& config = {});

// Which person an action's target names ("the person on the left", "the man in the red shirt",
// "the person ahead"); empty target: the most relevant person for the maneuver (follow: the
// nearest person ahead moving away; yield: the nearest person approaching). -1 when none.
int resolve_target(const std::string& target, Maneuver maneuver, const PlanRequest& request,
                   sim::Vec2 route_direction);

}  // namespace socnav::agents
