#pragma once
// Classical baseline policies. Each writes its action in the same sentences the model uses.
#include <memory>

#include "agents/policies/policy.h"

namespace socnav::agents {

std::unique_ptr<Policy> make_stop_policy();
std::unique_ptr<Policy> make_goal_straight_policy(const scenarios::PolicySpec& spec);
// The robot as an agent of a crowd model ("sfm" for `social-force`, "orca" for `orca`): every
// decision, the model computes the robot's velocity toward the route to the goal among the
// people (seen with their true velocities, assumed constant) over one decision period; the
// unicycle command that reaches that displacement is sent directly (Decision.direct_velocity).
// Params: `speed` (slow | moderate | fast, the preferred speed) and `model` (a map of the crowd
// model's own parameters, docs/crowd.md).
std::unique_ptr<Policy> make_crowd_model_policy(const std::string& policy_name,
                                                const std::string& model_type,
                                                const scenarios::PolicySpec& spec,
                                                const scenarios::Scenario& scenario);

// The action a velocity command held for `period` s expresses, in the action language:
// stop when (nearly) still, back up when reversing, turn / veer by the heading change over the
// period (> 0.5 rad / > 0.15 rad), else continue forward; speed word from |v| (< 0.45 slow,
// < 0.8 moderate, else fast).
Action action_from_velocity(double v, double w, double period);

}  // namespace socnav::agents
