#pragma once
// The OMPL planner (docs/planning.md): an Action is shaped into a sub-goal (maneuver.h); OMPL
// searches the plane (a 2-D position space: the unicycle turns on the spot, so heading is not
// a planning dimension; a Dubins space was measured 5-10x slower, see docs/planning.md) for a
// path whose cost is its length plus a proxemic integral (SocNavBench's asymmetric Gaussian
// around each person's constant-velocity prediction) plus a turn cost for leaving the start at
// an angle to the robot's heading; states are valid when they keep the robot's clearance from
// walls and from people inflated by a personal margin, at the time the robot could reach them.
// The path is shortcut, its corners rounded with the turning radius of the action's speed,
// time-parameterised within the robot's limits, and checked once more against the predictions
// with its real timing.
//
// Determinism: every random draw comes from a sampler seeded by PlanRequest::seed and the
// planner's own RNG is seeded the same way (RNG::setLocalSeed), so plans do not depend on OMPL's
// per-process seed or on thread scheduling. The work per plan is capped by an iteration count
// (deterministic); the wall-clock budget is a hard stop on top, and a plan that hits it returns
// a safe stop with status timeout_stop (so a timeout shows in the log instead of silently
// changing a trajectory).
#include <memory>
#include <string>

#include "agents/planning/maneuver.h"
#include "agents/planning/planner.h"

namespace socnav::agents {

struct OmplPlannerConfig {
  std::string algorithm = "rrtstar";  // rrtstar | bitstar | prmstar
  int max_iterations = 200;           // termination-condition checks per plan (deterministic cap)
  // false (default): running out of wall-clock budget is a safe stop (timeout_stop). true: the
  // budget, counted in this thread's CPU time so that a loaded machine compares fairly, ends
  // an anytime search and the best path so far is used (for comparing algorithms at equal
  // time in `socnav bench plan`; not deterministic).
  bool anytime = false;
  double proxemic_weight = 3.0;       // extra cost per m of path per unit of Gaussian
  double personal_margin = 0.25;      // m, hard gap kept beyond both body radii
  // A standing person (slower than standing_speed) has no prediction error to allow for, and a
  // corridor may leave no more room beside them (pedestrian_obstruction: 0.25 m left a 5 cm band).
  double standing_margin = 0.10;      // m, the same gap for a standing person
  double standing_speed = 0.3;        // m/s
  double wall_margin = 0.05;          // m, hard gap kept beyond the robot radius from walls
  double window_margin = 1.5;         // m, sampling box around the start and the sub-goal
  double range = 1.2;                 // m, longest tree edge (RRT*)
  double resolution = 0.05;           // m, collision-check step along motions
  double min_turning_radius = 0.15;   // m, smallest corner arc before a turn on the spot
  double start_turn_weight = 0.5;     // m of cost per rad of turn at the start, per m/s (+0.2)
  double yaw_fraction = 0.7;          // share of the yaw-rate limit a path's curvature may need
  double goal_bias = 0.1;             // RRT* share of samples drawn at the sub-goal
  double contact_margin = 0.05;       // m, final timed check: gap kept to every prediction
  ManeuverConfig maneuver;
};

std::unique_ptr<Planner> make_ompl_planner(const OmplPlannerConfig& config);

}  // namespace socnav::agents
