#pragma once
// The robot's last-moment safety layer (robot.safety: evade, docs/planning.md "Safety layer").
// Planners stop when no safe path exists, and policies may say "stop" or "back up", but people
// keep walking: lightsfm's pedestrians barely turn for a body standing head-on in their way, so
// most collisions in crowds are people walking into a robot that has stopped. Every physics
// step, the robot's path (its plan, or the wanted command held) is checked against the people's
// constant-velocity prediction; when it would touch someone within the horizon, the candidate
// command that keeps the most room (never touching a wall, closest to the wanted command among
// those that keep enough) replaces the tracker's command for that step.
#include <optional>
#include <vector>

#include "agents/planning/planner.h"
#include "agents/robot/trajectory.h"
#include "agents/robot/unicycle.h"
#include "sim/core/map.h"

namespace socnav::agents {

struct SafetyConfig {
  double horizon = 1.5;  // s of look-ahead
  double margin = 0.05;  // m, a predicted surface gap below this counts as contact
  double room = 0.3;     // m, a candidate keeping this much is as good as any other
};

// What the layer sees at one physics step (people as the planner sees them, at time 0 now).
struct SafetyScene {
  sim::RobotState robot;  // pose, v, w, radius
  RobotLimits limits;
  const std::vector<PredictedPerson>* people = nullptr;
  const std::vector<sim::Segment>* walls = nullptr;
  // The trajectory the tracker follows (null for policies that command velocities), and now.
  const Trajectory* plan = nullptr;
  double t = 0;  // s, episode time
};

// Smallest predicted surface gap to any person (m) while holding `command` for the horizon
// (the robot accelerates toward it within its limits); -inf when a wall would be touched.
double predicted_clearance(const SafetyConfig& config, const SafetyScene& scene,
                           const VelocityCommand& command);
// The same along the scene's plan from now on (the tracker keeps the robot on it).
double predicted_clearance_of_plan(const SafetyConfig& config, const SafetyScene& scene);

// The command to drive instead of `wanted`, or nothing when `wanted` is predicted safe.
std::optional<VelocityCommand> evasive_command(const SafetyConfig& config,
                                               const SafetyScene& scene,
                                               const VelocityCommand& wanted);

}  // namespace socnav::agents
