#pragma once
// Behaviours give each pedestrian a preferred velocity: where they want to go and how fast.
// The crowd model then resolves interactions.
#include <memory>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/core/map.h"
#include "sim/core/rng.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct BehaviourContext {
  const sim::Snapshot& snapshot;  // everyone's state at the start of this step
  const sim::StaticMap& map;
  double dt = 0.05;               // s
  sim::Rng& rng;                  // the crowd's own stream
};

class Behaviour {
 public:
  virtual ~Behaviour() = default;
  virtual sim::Vec2 preferred_velocity(const sim::PersonState& self,
                                       const sim::PersonAttributes& attributes,
                                       const BehaviourContext& context) = 0;
};

std::unique_ptr<Behaviour> make_behaviour(const scenarios::PersonSpec& person);
std::vector<std::string> behaviour_names();

}  // namespace socnav::agents
