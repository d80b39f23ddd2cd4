#pragma once
// The oracle: a privileged social planner that sees the true state (positions and velocities
// of everyone) and, at each decision, picks the action whose predicted outcome scores best on
// safety, proxemics and progress. It is also the teacher that labels the E-SocialNav dataset,
// so its choice is a memoryless, deterministic function of the scene (same snapshot, same
// action), expressed in the action language.
//
// Scoring (docs/planning.md, "Oracle"): each candidate action is shaped into a maneuver goal
// exactly as the planner shapes it (maneuver.h), and its outcome is a kinematic rollout of the
// unicycle (pursuit of the sub-goal at the action's speed within the robot's limits) against
// constant-velocity predictions of the people over `horizon`. Cost = collision (robot disc
// touching a person or wall, earlier is worse) + safety (squared intrusion below `safe_gap`) +
// proxemics (SocNavBench's asymmetric Gaussian, time-integrated) - progress along the route
// (capped at what moderate speed achieves) + a small per-candidate prior that encodes
// preferences (moderate over slow, right over left, forward over sideways). Among candidates
// within `tie_margin` of the best the earliest in the preference order wins, so near-ties do
// not flicker. A forward candidate's rollout keeps following the route past its sub-goal.
// People-aware route: per decision, standing (< 0.3 m/s) people within 6 m, and the o-space of a
// standing group, are blocked discs in a copy of the route field re-solved in a 12 m square
// round the robot (RouteField's people-aware constructor); progress is measured on it, forward
// rollouts follow it, and a rollout whose straight way to a reachable sub-goal crosses a blocker
// heads along it instead (the planner plans round them); pursuit turns on the spot when aimed
// more than 0.6 rad off, as the planner's paths do.
//
// What it can and cannot do (canonical suite, 25 x 10 seeds: success 0.928, collision 0.044,
// was 0.816 / 0.036; docs/planning.md, "Oracle", per scenario): it passes, crosses, follows,
// enters doors and lifts, turns blind corners, leaves a group and gets past a person standing in
// a corridor; it still cannot get out of a ring of curious people quickly (3/10:
// constant-velocity predictions read their approach as a collision course, so it backs off),
// and crowd_navigation's wandering people walk into it while it stands (2/10).
#include <memory>

#include "agents/policies/policy.h"

namespace socnav::agents {

struct OracleConfig {
  double horizon = 4.0;        // s, rollout length
  double dt = 0.1;             // s, rollout step
  double replan = 0.5;         // s, how often a forward rollout re-aims along the route
  double collision = 100.0;    // cost of a contact, plus the same per s of remaining horizon
  double safety = 30.0;        // cost per m^2 of gap below safe_gap, per s
  double safe_gap = 0.4;       // m, surface distance to people below which safety costs start
  double standing_gap = 0.2;   // m, the same for a standing person (they do not walk into us)
  double proxemics = 1.5;      // cost per unit of Gaussian, per s
  double progress = 1.0;       // reward per m along the route
  double tie_margin = 0.05;
  // true: react only to the people the camera shows (agents/perception/visibility.h: field of
  // view, range, walls, occlusion), with their velocities (observable across frames while in
  // view). The privileged default sees everyone, also behind the robot and round corners.
  bool observable = false;
};

// observable: the "oracle-observable" policy (OracleConfig::observable), also the `observable`
// parameter of "oracle".
std::unique_ptr<Policy> make_oracle_policy(const scenarios::PolicySpec& spec,
                                           bool observable = false);

// The oracle's choice for one scene, with the score of every candidate (for tests and for the
// data engine's explanations). Lower score is better.
struct OracleChoice {
  Action action;
  std::vector<std::pair<Action, double>> scores;  // in preference order
};

class OracleScorer {
 public:
  explicit OracleScorer(OracleConfig config = {});
  ~OracleScorer();
  OracleChoice choose(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::agents
