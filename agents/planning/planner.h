#pragma once
// Planning: an Action plus the robot's state, goal, static map and the people's predicted motion
// becomes a time-parameterised Trajectory. Every call has a hard time budget (OMPL's
// PlannerTerminationCondition habit); a plan that fails or runs out of time comes back as a safe
// stop with its status, never as an exception.
#include <chrono>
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
};

struct PlanRequest {
  double t = 0;  // s, episode time the plan starts at
  sim::RobotState robot;
  sim::Vec2 goal{0, 0};
  double goal_radius = 0.3;
  Action action;
  const sim::StaticMap* map = nullptr;
  std::vector<PredictedPerson> people;
  RobotLimits limits;
  double horizon = 3.0;            // s of trajectory to produce
  double budget_ms = 20.0;         // hard planning-time budget
  std::uint64_t seed = 0;          // for sampling planners
};

enum class PlanStatus { kExact, kApproximate, kHold, kTimeoutStop, kFailedStop };
const char* to_string(PlanStatus s);

struct Plan {
  Trajectory trajectory;
  PlanStatus status = PlanStatus::kHold;
  double planning_ms = 0;  // wall time (diagnostic only, never part of the results)
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual Plan plan(const PlanRequest& request) = 0;
  virtual std::string name() const = 0;
};

// "straight": drives along the straight line to the action's sub-goal at the action's speed and
// stops short of walls and people. The foundation planner; OMPL planners are registered beside it.
std::unique_ptr<Planner> make_planner(const std::string& name);
std::vector<std::string> planner_names();

// A trajectory that holds the current pose (used for stop, and as the fallback of every planner).
Trajectory hold_trajectory(const PlanRequest& request);
// Where an action points the robot: the goal for forward motion, offsets to the side for turn
// and veer, behind the robot for back up (m, world frame).
sim::Vec2 action_subgoal(const PlanRequest& request);

}  // namespace socnav::agents
