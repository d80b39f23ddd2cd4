#pragma once
// Policies decide, at each decision step, what the robot should do, in words and as an Action.
// Every policy (the E-SocialNav model, the oracle, the classical baselines) writes its action as
// the same sentences, so they are all compared on the same terms.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/action.h"
#include "scenarios/scenario.h"
#include "common/image.h"
#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct Observation {
  // The state as the robot perceives it (robot.perception, agents/perception/perception.h): the
  // true state unless the scenario sets a sensor model, then the detected people only, with
  // noise and track ids. Baselines and the oracle read this.
  const sim::Snapshot& snapshot;
  const scenarios::Scenario& scenario;    // map, goal, limits
  const Image* image = nullptr;      // egocentric frame, when the policy asked for one
  // PRIVILEGED: the true state, whatever the perception setting (null: same as `snapshot`). A
  // policy that reads it uses what no real robot knows.
  const sim::Snapshot* privileged = nullptr;
};

struct Decision {
  std::string text;    // what the policy said
  Action action;       // what the robot will do
  std::string status = "ok";                 // "ok" or why the action is a fallback
  std::map<std::string, double> timings_ms;  // diagnostic only, never in deterministic output
  // Optional direct velocity (m/s, rad/s) for reactive baselines that bypass the planner.
  bool direct_velocity = false;
  double v = 0, w = 0;
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  virtual bool needs_image() const { return false; }
  virtual Decision decide(const Observation& observation) = 0;
};

// Which model the model-backed policies load and where the API policy sends its requests: given
// once on the command line (--model, --endpoint, --api-model) and carried as one value through
// SweepOptions -> RunOptions -> PolicyOptions. Empty fields leave the scenario's or the
// embedded default's in place.
struct ModelSettings {
  std::string model_dir;  // esocialnav: checkpoint folder; empty = the embedded default
  std::string endpoint;   // openai-compatible: chat-completions URL (overrides the YAML)
  std::string api_model;  // openai-compatible: the request's model name (overrides the YAML)
};

struct PolicyOptions {
  ModelSettings model;
  std::uint64_t seed = 0;  // episode seed (sampling, planner)
};

// Registry keyed by the name used on the command line and in YAML; an unknown name throws
// std::invalid_argument listing the known ones.
std::unique_ptr<Policy> make_policy(const std::string& name, const scenarios::PolicySpec& spec,
                                    const scenarios::Scenario& scenario,
                                    const PolicyOptions& options);
std::vector<std::string> policy_names();

// Policies added at run time by an embedding program (a Python function inside a sweep,
// python/): make_policy finds them by name like the built-in ones. A name already known throws
// std::invalid_argument; unregister_policy forgets one (unknown names are ignored). Thread-safe.
using PolicyFactory = std::function<std::unique_ptr<Policy>(
    const scenarios::PolicySpec&, const scenarios::Scenario&, const PolicyOptions&)>;
void register_policy(const std::string& name, PolicyFactory factory);
void unregister_policy(const std::string& name);

// Model-backed policies (esocialnav) need libtorch. Their code is the agents_model target,
// linked only into programs that carry the model (socnav-model, the Python module, the tests);
// its static initialiser hands the factory to the registry here. Elsewhere (the `socnav` CLI)
// the names stay known but making one throws: the CLI checks is_model_policy() first and hands
// the whole command to socnav-model (sim/cli/model_handoff.h).
bool is_model_policy(const std::string& name);
// Built-in policies that look at camera frames (needs_image()): the renderer that draws them is
// linked where the model is, so the `socnav` CLI hands these to socnav-model too.
bool is_camera_policy(const std::string& name);
bool model_policies_linked();
using ModelPolicyMaker = std::unique_ptr<Policy> (*)(const scenarios::PolicySpec&,
                                                     const PolicyOptions&);
void set_model_policy_maker(ModelPolicyMaker maker);

}  // namespace socnav::agents
