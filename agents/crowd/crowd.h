#pragma once
// The crowd of one episode: attributes, behaviours and the crowd model behind one object that
// the episode runner steps. Built from the immutable Scenario and the episode seed; all of its
// randomness comes from its own seeded stream.
#include <memory>
#include <optional>
#include <vector>

#include "agents/crowd/behaviour.h"
#include "agents/crowd/crowd_model.h"
#include "scenarios/scenario.h"
#include "sim/core/rng.h"
#include "sim/core/types.h"

namespace socnav::agents {

// What the crowd wants the physics to do this step, one entry per person.
struct CrowdCommand {
  std::vector<sim::Vec2> velocity;                 // m/s
  std::vector<bool> active;                        // present in the world
  std::vector<std::optional<sim::Vec2>> teleport;  // set position directly (kinematic, spawn)
};

class Crowd {
 public:
  // Throws InputError (with the YAML location) for unknown models/behaviours or bad parameters.
  Crowd(const scenarios::Scenario& scenario, std::uint64_t seed);
  ~Crowd();

  const std::vector<sim::PersonAttributes>& attributes() const { return attributes_; }
  const std::vector<sim::PersonState>& initial_people() const { return initial_; }
  bool kinematic() const;

  // Phase one of the two-phase update: reads only `snapshot`.
  CrowdCommand step(const sim::Snapshot& snapshot, double dt);

 private:
  const scenarios::Scenario& scenario_;
  sim::Rng rng_;
  std::vector<sim::PersonAttributes> attributes_;
  std::vector<sim::PersonState> initial_;
  std::vector<std::unique_ptr<Behaviour>> behaviours_;
  std::unique_ptr<CrowdModel> model_;
};

// Samples one person's attributes from the crowd's distributions and the person's overrides.
sim::PersonAttributes sample_attributes(const scenarios::Value& crowd_distributions,
                                        const scenarios::Value& overrides, sim::Rng& rng);

}  // namespace socnav::agents
