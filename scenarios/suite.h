#pragma once
// Suites: which scenarios, variations, seeds and policies a sweep runs. A suite expands into a
// flat, ordered list of EpisodeSpecs; the order and every field are deterministic, so shards,
// resumes and thread counts all see the same list.
#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "scenarios/value.h"

namespace socnav::scenarios {

struct EpisodeSpec {
  std::string scenario_file;   // path as resolved from the suite file
  std::string scenario_name;
  std::string variation;       // "" or a label such as "crowd_density=0.4,speed=1.2"
  Value overrides;             // map key path -> value, applied by path (scenarios/vary.h)
  std::uint64_t seed = 0;
  std::string policy;
  std::string key() const;     // unique id: scenario|variation|seed|policy
};

struct Suite {
  std::string name;
  std::string description;
  std::string source_file;
  std::vector<EpisodeSpec> episodes;
};

// Suite file format (socnav/suite@1):
//   format: socnav/suite@1
//   name: canonical
//   scenarios: [../canonical/frontal_approach.yaml, ...]   # files or folders, relative to here
//   seeds: 10            # a count (0..N-1) or a list [3, 7, 11]
//   policies: [goal-straight, stop]
//   vary: {robot.max_speed: [0.5, 1.0]}   # optional; crossed with each scenario's own vary:
// Episodes are ordered scenario file, variation, policy, seed.
Suite load_suite(const std::string& path);

// The scenario of one episode: the file loaded with the episode's overrides applied.
Scenario materialise(const EpisodeSpec& episode);

// A stable hash of everything that determines an episode's result (resolved scenario document,
// overrides, seed, policy), hex-encoded; stored with results so a changed scenario is detected.
std::string config_hash(const EpisodeSpec& episode, const Scenario& scenario);

}  // namespace socnav::scenarios
