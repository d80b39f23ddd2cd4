#pragma once
// Classical baseline policies. Each writes its action in the same sentences the model uses.
#include <memory>

#include "agents/policies/policy.h"

namespace socnav::agents {

std::unique_ptr<Policy> make_stop_policy();
std::unique_ptr<Policy> make_goal_straight_policy(const scenarios::PolicySpec& spec);

}  // namespace socnav::agents
