#pragma once
// The immutable Scenario of DESIGN.md §4 (the "model" half of model/data): map, robot, crowd
// spec, timing and policy, fully resolved after `extends:` and defaults. Nothing in it changes
// during an episode; EpisodeState (sim/) holds everything that does.
#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/value.h"
#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::scenarios {

inline constexpr const char* kFormatV1 = "socnav/scenario@1";

struct CameraSpec {
  double mount_height = 1.0;     // m above the ground
  double pitch = -0.05;          // rad, negative looks down
  double hfov = 1.5708;          // rad, horizontal field of view (90 degrees)
  int image_width = 384;         // px (SigLIP input size)
  int image_height = 384;        // px
  bool noise = false;            // seeded sensor noise and exposure jitter
};

// What the robot's people detector hands to policies and the planner (robot.perception,
// docs/perception.md). Privileged (the default) passes the true state through unchanged.
struct PerceptionSpec {
  bool privileged = true;
  double field_of_view = 0;    // rad; 0: the camera's hfov; 2*pi: all round
  double range = 12;           // m
  bool occlusion = true;       // walls and nearer bodies hide people
  double miss_rate = 0;        // chance a person in view goes undetected, per decision
  double position_noise = 0;   // m, standard deviation per axis
  double velocity_noise = 0;   // m/s, standard deviation per axis
  double id_switch_rate = 0;   // chance a detected person's track id changes, per decision
};

// robot.safety (docs/planning.md, "Safety layer"): none (the default), or evade: a last-moment
// layer that overrides the tracker's command when it would lead into a person.
struct SafetySpec {
  bool evade = false;
  double horizon = 1.5;  // s of constant-velocity look-ahead
  double margin = 0.05;  // m, a predicted gap below this counts as contact
};

struct RobotSpec {
  sim::Pose2 start;
  sim::Vec2 goal{0, 0};
  double goal_radius = 0.3;               // m
  double radius = 0.3;                    // m
  double max_speed = 1.0;                 // m/s
  double max_angular_speed = 1.5;         // rad/s
  double max_acceleration = 1.0;          // m/s^2
  double max_angular_acceleration = 3.0;  // rad/s^2
  CameraSpec camera;
  PerceptionSpec perception;
  SafetySpec safety;
};

// A behaviour or model block as written in YAML; its own module (agents/) interprets and
// validates `params` against its parameter list, reporting errors at their YAML location.
struct Component {
  std::string type;
  Value params;  // a map (possibly empty)
  SourceLocation where;
};

struct PersonSpec {
  sim::Vec2 start{0, 0};
  double heading = 0;         // rad; NaN-free, defaults to facing the first waypoint
  bool heading_given = false;
  Component behaviour;        // e.g. waypoints, wander, stand
  std::string reaction = "regular";  // how the person reacts to the robot (HuNavSim style)
  Value attributes;           // per-person overrides of the crowd attribute distributions
  int group = -1;             // index into CrowdSpec::groups, -1 when alone (YAML: omit `group`)
  SourceLocation where;
};

struct CrowdSpec {
  Component model;                 // crowd model (velocity update), e.g. simple, sfm, orca
  std::vector<PersonSpec> people;  // people placed by hand
  Value groups;                    // group definitions (interpreted by agents/)
  Value spawns;                    // spawn regions, sources and sinks (interpreted by agents/)
  Value attributes;                // attribute distributions for the whole crowd
};

// How long a decision takes on the simulation clock (docs/scenario-format.md, policy.latency):
// the robot acts on it that long after the frame it was made from, following its previous plan
// meanwhile; a decision due while one is pending is dropped.
struct LatencySpec {
  enum class Kind { kNone, kFixed, kCostModel, kMeasured };
  Kind kind = Kind::kNone;
  double seconds = 0;              // kFixed
  double per_image = 0;            // s per camera frame the policy looked at (kCostModel)
  double per_prompt_token = 0;     // s per prompt token prefilled (kCostModel)
  double per_generated_token = 0;  // s per generated token (kCostModel)
};

struct PolicySpec {
  std::string name = "goal-straight";
  Value params;
  LatencySpec latency;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_file;
  sim::StaticMap map;
  RobotSpec robot;
  CrowdSpec crowd;
  PolicySpec policy;
  double time_limit = 60.0;       // s
  double physics_dt = 0.05;       // s
  double decision_period = 1.0;   // s
  bool stop_on_collision = true;  // end the episode at the first robot collision (CrowdNav)
  Value vary;                     // sweep parameters (expanded by scenarios/vary.h)
  Value resolved;                 // the whole document after extends:, for `scenarios show`
};

// Loads, resolves `extends:` and validates a scenario file. Throws InputError on bad input.
Scenario load_scenario(const std::string& path);
// Same, from YAML text (tests write inline scenarios); `name_for_errors` stands in for the path.
Scenario load_scenario_text(const std::string& yaml, const std::string& name_for_errors);
// Builds a Scenario from an already-resolved document (after extends: and vary: overrides).
Scenario scenario_from_value(const Value& doc);
// The scenario as a complete document with every default written out (`socnav scenarios
// show`); loading it again gives the same Scenario. Crowd blocks (model parameters, behaviours,
// groups, spawns, attribute distributions) are shown as written: their defaults belong to
// agents/crowd (docs/crowd.md).
Value scenario_to_value(const Scenario& scenario);

}  // namespace socnav::scenarios
