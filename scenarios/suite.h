#pragma once
// Suites: which scenarios, variations, seeds and policies a sweep runs. A suite expands into a
// flat, ordered list of EpisodeSpecs; the order and every field are deterministic, so shards,
// resumes and thread counts all see the same list.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "scenarios/value.h"

namespace socnav::scenarios {

// s; the cap on a scenario's time_limit (scenarios/loader.cpp), and so on every --max-time.
inline constexpr double kMaxEpisodeTime = 36000;

// Most episodes one suite may expand to: a 150-byte suite (seeds: 1000000 x 6 policies x a
// folder) would otherwise allocate gigabytes before anything runs. Split bigger sweeps into
// suites (or shards of one: --shard I/N runs a slice of the same list).
inline constexpr size_t kMaxSuiteEpisodes = 1000000;

struct EpisodeSpec {
  std::string scenario_file;   // path as resolved from the suite file
  std::string scenario_name;
  std::string variation;       // "" or a label such as "crowd_density=0.4,speed=1.2"
  // map key path -> value, applied by path (scenarios/vary.h); null = none. Shared by the
  // episodes of one variation (its policies x seeds), so a suite of 100,000 variations x 10
  // seeds holds each variation's values once.
  std::shared_ptr<const Value> overrides;
  const Value& override_values() const;  // *overrides, or a null Value
  std::uint64_t seed = 0;
  std::string policy;
  // scenario|variation|seed|policy: unique within a suite, because load_suite refuses what
  // would repeat one (a file listed twice, two files of one name, a repeated seed, policy or
  // vary value) and variation labels quote values that could read as another label.
  std::string key() const;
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
// Episodes are ordered scenario file, variation, policy, seed. Throws InputError (FILE:LINE:COL
// of the later of the two sources) when two episodes would share a key.
Suite load_suite(const std::string& path);

// "" when every episode's key is unique; else one line naming the first two that collide.
std::string first_duplicate_key(const Suite& suite);

// The scenario of one episode: the file loaded with the episode's overrides applied.
Scenario materialise(const EpisodeSpec& episode);

// A stable hash of everything that determines an episode's result (resolved scenario document,
// overrides, seed, policy), hex-encoded; stored with results so a changed scenario is detected.
std::string config_hash(const EpisodeSpec& episode, const Scenario& scenario);

}  // namespace socnav::scenarios
