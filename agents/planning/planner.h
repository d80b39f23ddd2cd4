#pragma once
// Planning: an Action plus the robot's state, goal, static map and the people's predicted motion
// becomes a time-parameterised Trajectory. Every call has a hard time budget (OMPL's
// PlannerTerminationCondition habit); a plan that fails or runs out of time comes back as a safe
// stop with its status, never as an exception. docs/planning.md describes the planners.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agents/action.h"
#include "agents/robot/trajectory.h"
#include "agents/robot/unicycle.h"
#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct PredictedPerson {
  sim::Vec2 position{0, 0};  // m, at request time
  sim::Vec2 velocity{0, 0};  // m/s, assumed constant over the horizon
  double radius = 0.25;      // m
  int id = -1;               // person id in the snapshot (-1: unknown)
  // Words that describe the person for action targets ("blue shirt dark trousers hat").
  std::string description;
  sim::Vec2 at(double dt) const { return position + dt * velocity; }  // m, dt s after request
};

struct PlanRequest {
  double t = 0;  // s, episode time the plan starts at
  sim::RobotState robot;
  sim::Vec2 goal{0, 0};
  double goal_radius = 0.3;
  Action action;
  const sim::StaticMap* map = nullptr;  // must outlive the planner (it may cache map geometry)
  std::vector<PredictedPerson> people;
  RobotLimits limits;
  double horizon = 3.0;            // s of trajectory to produce (at least)
  double budget_ms = 20.0;         // hard planning-time budget (wall clock)
  std::uint64_t seed = 0;          // for sampling planners
};

enum class PlanStatus { kExact, kApproximate, kHold, kTimeoutStop, kFailedStop };
const char* to_string(PlanStatus s);

struct Plan {
  Trajectory trajectory;
  PlanStatus status = PlanStatus::kHold;
  double planning_ms = 0;  // wall time (diagnostic only, never part of the results)
  double cost = 0;         // planner's objective value of the path (0 for hold / straight)
  int iterations = 0;      // termination-condition checks the search used (0 without search)
  std::string note;        // why a fallback happened, what target was followed, ...
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual Plan plan(const PlanRequest& request) = 0;
  virtual std::string name() const = 0;
};

// Registry: "straight" (the foundation planner: drive the straight line to the action's sub-goal,
// stop short of walls and people; kept for tests), "ompl" (the default: OMPL RRT* in a Dubins
// space with the proxemic objective, docs/planning.md), and "ompl-rrtstar", "ompl-bitstar",
// "ompl-prmstar" naming the OMPL algorithm explicitly (compared by `socnav bench plan`).
// Unknown names throw std::invalid_argument listing the known ones.
std::unique_ptr<Planner> make_planner(const std::string& name);
std::vector<std::string> planner_names();
// The planner episodes use when none is named.
inline constexpr const char* kDefaultPlanner = "ompl";

// A safe stop: brakes along the current heading at the robot's deceleration limit, then holds
// (used for stop, and as the fallback of every planner). Lasts at least the request's horizon.
Trajectory hold_trajectory(const PlanRequest& request);
// Where an action points the robot, without a route (straight toward the goal): the goal for
// forward motion, offsets to the side for turn and veer, behind the robot for back up (m, world
// frame). Planners with a route use shape_maneuver() (agents/planning/maneuver.h) instead.
sim::Vec2 action_subgoal(const PlanRequest& request);

}  // namespace socnav::agents
