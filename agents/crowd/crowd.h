#pragma once
// The crowd of one episode: attributes, behaviours, reactions, groups, spawns, sources and sinks
// and the crowd model behind one object that the episode runner steps. Built from the immutable
// Scenario and the episode seed; all of its randomness comes from its own seeded streams.
//
// People, in index order: those placed by hand (`crowd.people`), then those of `crowd.spawns` in
// list order: count/density blocks, `type: replay` blocks (one person per track id, in id order;
// present while their track is) and the pre-allocated pools of `type: source` blocks (inactive
// until a source activates them; a sink deactivates them and frees the slot).
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "agents/crowd/behaviour.h"
#include "agents/crowd/crowd_model.h"
#include "agents/crowd/reactions.h"
#include "scenarios/scenario.h"
#include "common/rng.h"
#include "sim/core/types.h"

namespace socnav::agents {

// What the crowd wants the physics to do this step, one entry per person.
struct CrowdCommand {
  std::vector<sim::Vec2> velocity;                 // m/s
  std::vector<bool> active;                        // present in the world
  std::vector<std::optional<sim::Vec2>> teleport;  // set position directly (kinematic, spawn)
  std::vector<std::optional<double>> heading;      // rad, face this way (else: along velocity)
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
  // Where the recordings put the replayed people at the end of the last step (empty without
  // replay); the episode logs it for the drift metric.
  const std::vector<sim::RecordedPosition>& recorded() const { return recorded_; }

 private:
  struct Source;
  struct Person;
  void add_person(const scenarios::Component& behaviour, const std::string& reaction,
                  const SourceLocation& where, const scenarios::Value& attribute_overrides,
                  sim::Vec2 start, std::optional<double> heading, int group,
                  Rng& attribute_rng, const sim::PersonAttributes* drawn = nullptr);
  void add_spawns(std::uint64_t seed, Rng& attribute_rng);
  void add_replay_spawn(const scenarios::Value& spawn, Rng& attribute_rng);
  BehaviourSetup behaviour_setup(double person_radius);
  void run_sources(const sim::Snapshot& snapshot, CrowdCommand& cmd, std::vector<bool>& fresh);

  const scenarios::Scenario& scenario_;
  Rng rng_;
  std::vector<sim::PersonAttributes> attributes_;
  std::vector<sim::PersonState> initial_;
  std::vector<Person> people_;
  std::vector<Source> sources_;
  std::vector<CrowdAgent> zones_;       // conversation o-spaces
  std::vector<size_t> standing_group_;  // members of conversation groups
  std::map<std::string, std::shared_ptr<void>> shared_;
  std::map<std::string, std::shared_ptr<const Tracks>> tracks_;
  std::unique_ptr<CrowdModel> model_;
  std::vector<CrowdAgent> agents_;  // scratch, reused every step
  std::vector<sim::Vec2> velocities_;
  std::vector<sim::RecordedPosition> recorded_;
};

// Samples one person's attributes from the crowd's distributions and the person's overrides.
sim::PersonAttributes sample_attributes(const scenarios::Value& crowd_distributions,
                                        const scenarios::Value& overrides, Rng& rng);

// A behaviour block written as a bare name or a map with `type` (scenarios' own rule).
scenarios::Component component_from(const scenarios::Value& v, const std::string& default_type);

}  // namespace socnav::agents
