#pragma once
// The robot's own state in words: the sentences E-SocialNav reads beside its frame when a model
// was trained with them (docs/dataset.md, "Observation"). The teacher's turns and veers are
// relative to the route to the goal, which one camera frame does not show, so the dataset and
// the esocialnav policy both write the same sentences from the same route field:
//
//   route: "The goal is 12 m away along the route, which leads 30 degrees to the left."
//   route_around_people: the same sentence, measured on the route round the standing people
//            and standing groups the camera shows (the oracle's people-aware route, from what
//            the robot sees): where a group blocks the way, "the route" leads round it.
//            Instead of `route`, not beside it.
//   speed: "The robot is moving at 0.6 m/s."
//   people: "A person 3 m ahead on the left is walking toward the robot. A person 5 m ahead is
//            standing."  (the nearest kMaxPeopleSaid people the camera shows, and how they move:
//            the motion one frame cannot show; "Nobody is in view." when there is none)
//
// Angles are rounded to 10 degrees and distances to metres, so the words stay a small
// vocabulary. Deterministic: same route and state, same text.
#include <optional>
#include <string>
#include <vector>

#include "agents/planning/route.h"
#include "scenarios/scenario.h"
#include "sim/core/types.h"

namespace socnav::agents {

inline constexpr const char* kObservationRoute = "route";
inline constexpr const char* kObservationRouteAroundPeople = "route_around_people";
inline constexpr const char* kObservationSpeed = "speed";
inline constexpr const char* kObservationPeople = "people";
inline constexpr int kMaxPeopleSaid = 3;

// Every known observation kind, in the order their sentences are written.
const std::vector<std::string>& observation_kinds();
// Throws std::invalid_argument naming the known kinds for an unknown or repeated kind, or for
// both route kinds at once.
void check_observation_kinds(const std::vector<std::string>& kinds);
// A policy's `observation: [kinds]` key, checked (an InputError at the key otherwise); nullopt
// when the policy block has no such key.
std::optional<std::vector<std::string>> observation_key(const scenarios::Value& params);

// The route field the sentences are measured on (the oracle's: clearance = radius + 5 cm).
RouteField robot_route_field(const scenarios::Scenario& scenario, double robot_radius);

std::string route_sentence(const RouteField& route, const sim::Pose2& pose);
std::string speed_sentence(double v);
// The visible people (agents/perception/visibility.h, by geometry, so that the dataset and the
// policy see the same set) with their velocities, as a tracker over two frames would give them.
std::string people_sentence(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario);
// The sentences of `kinds`, in the order of observation_kinds(), joined by spaces.
std::string observation_text(const std::vector<std::string>& kinds, const RouteField& route,
                             const sim::Snapshot& snapshot, const scenarios::Scenario& scenario);

}  // namespace socnav::agents
