#pragma once
// Behaviours give each pedestrian an Intent every step: the preferred velocity (where they want
// to go and how fast), optionally a heading to face, or, for trajectory replay, a position to be
// at. The crowd model then resolves interactions. Names (YAML `behaviour.type`): stand,
// waypoints, wander, queue, replay; group formations (walk, conversation) are made by the Crowd
// from `crowd.groups` (docs/crowd.md).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/crowd/tracks.h"
#include "scenarios/scenario.h"
#include "sim/core/episode_log.h"
#include "sim/core/map.h"
#include "common/rng.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct BehaviourContext {
  const sim::Snapshot& snapshot;  // everyone's state at the start of this step
  const sim::StaticMap& map;
  double dt = 0.05;  // s
  Rng& rng;     // the crowd's own stream
  size_t self = 0;   // index of the person being asked
};

struct Intent {
  sim::Vec2 velocity{0, 0};           // m/s, preferred velocity handed to the crowd model
  std::optional<double> heading;      // rad, face this way (standing, talking, queueing)
  std::optional<sim::Vec2> teleport;  // m, be exactly here (replay); bypasses the crowd model
  bool active = true;                 // false: not in the world (replay outside its track)
  // Replay: where the recording puts the person at the end of this step (for the drift
  // metric), also after the person has switched to the crowd model; nullopt outside the track.
  std::optional<sim::RecordedPosition> recorded;
};

class Behaviour {
 public:
  virtual ~Behaviour() = default;
  virtual Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attributes,
                        const BehaviourContext& context) = 0;
};

// What a behaviour may need beyond its own YAML block.
struct BehaviourSetup {
  std::vector<sim::Vec2> default_region;  // wander without `region` (spawn blocks): this one
  std::string base_dir;                   // relative replay files are resolved against it
  double person_radius = 0.25;            // m, for picking free points
  // Shared state between people with the same behaviour (queues); owned by the Crowd.
  std::map<std::string, std::shared_ptr<void>>* shared = nullptr;
  std::map<std::string, std::shared_ptr<const Tracks>>* track_cache = nullptr;
};

// Throws InputError at the YAML location for unknown names and bad parameters.
std::unique_ptr<Behaviour> make_behaviour(const scenarios::Component& spec,
                                          const BehaviourSetup& setup);
std::vector<std::string> behaviour_names();

// Where a behaviour starts a person when its spec says so (replay: the track's first point);
// nullopt: the spec's own start. `active` tells whether the person is present at t = 0.
struct StartState {
  sim::Vec2 position{0, 0};
  bool active = true;
};
std::optional<StartState> behaviour_start(const scenarios::Component& spec,
                                          const BehaviourSetup& setup);

// The replay behaviour's keys other than `id` (a `type: replay` spawn takes the same ones), and
// its track file, read once per file through `setup.track_cache`; throws InputError where
// `file` is written or at the bad row.
const std::vector<std::string>& replay_keys();
std::shared_ptr<const Tracks> replay_tracks(const scenarios::Value& file,
                                            const BehaviourSetup& setup);

// A uniformly random free point of `polygon` (inside it, outside solid obstacles, at least
// `radius` from every collider and clear of `others` discs); nullopt after `tries` misses.
struct Disc {
  sim::Vec2 centre{0, 0};
  double radius = 0;
};
std::optional<sim::Vec2> sample_free_point(const std::vector<sim::Vec2>& polygon, double radius,
                                           const sim::StaticMap& map,
                                           const std::vector<Disc>& others, Rng& rng,
                                           int tries = 200);
double polygon_area(const std::vector<sim::Vec2>& polygon);

}  // namespace socnav::agents
