// The policy registry: one line per policy, keyed by the name used on the command line and in
// YAML. Parameters in the scenario's policy block belong to the policy named there; another
// policy chosen on the command line starts from its defaults.
#include <functional>
#include <mutex>
#include <stdexcept>

#include "agents/policies/baselines.h"
#include "agents/policies/openai_policy.h"
#include "agents/policies/oracle.h"
#include "common/input_error.h"
#include "common/utf8.h"

namespace socnav::agents {
namespace {

constexpr const char* kEsocialnav = "esocialnav";
constexpr const char* kOpenaiCompatible = "openai-compatible";
// Set before main() by agents_model's static initialiser (constant-initialised: no order issue).
ModelPolicyMaker model_maker = nullptr;

using Factory = std::function<std::unique_ptr<Policy>(
    const scenarios::PolicySpec&, const scenarios::Scenario&, const PolicyOptions&)>;

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> kFactories = {
      {"goal-straight", [](const auto& spec, const auto&, const auto&) {
         return make_goal_straight_policy(spec);
       }},
      {"stop", [](const auto&, const auto&, const auto&) { return make_stop_policy(); }},
      {kOpenaiCompatible, [](const auto& spec, const auto&, const auto& options) {
         return make_openai_policy(spec, options);
       }},
      {kEsocialnav, [](const auto& spec, const auto&, const auto& options) {
         if (!model_maker) {
           throw std::invalid_argument(std::string("policy '") + kEsocialnav +
                                       "' needs the model, which this program does not link "
                                       "(socnav hands such commands to socnav-model)");
         }
         return model_maker(spec, options);
       }},
      {"oracle", [](const auto& spec, const auto&, const auto&) {
         return make_oracle_policy(spec);
       }},
      {"oracle-observable", [](const auto& spec, const auto&, const auto&) {
         return make_oracle_policy(spec, /*observable=*/true);
       }},
      {"social-force", [](const auto& spec, const auto& scenario, const auto&) {
         return make_crowd_model_policy("social-force", "sfm", spec, scenario);
       }},
      {"orca", [](const auto& spec, const auto& scenario, const auto&) {
         return make_crowd_model_policy("orca", "orca", spec, scenario);
       }},
  };
  return kFactories;
}

// Run-time registrations (register_policy), after the built-in ones in policy_names().
std::mutex& added_mutex() {
  static std::mutex m;
  return m;
}
std::vector<std::pair<std::string, Factory>>& added() {
  static std::vector<std::pair<std::string, Factory>> kAdded;
  return kAdded;
}

}  // namespace

bool is_model_policy(const std::string& name) { return name == kEsocialnav; }
bool is_camera_policy(const std::string& name) {
  return name == kEsocialnav || name == kOpenaiCompatible;
}
bool model_policies_linked() { return model_maker != nullptr; }
void set_model_policy_maker(ModelPolicyMaker maker) { model_maker = maker; }

std::vector<std::string> policy_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories()) names.push_back(name);
  std::lock_guard<std::mutex> lock(added_mutex());
  for (const auto& [name, factory] : added()) names.push_back(name);
  return names;
}

void register_policy(const std::string& name, PolicyFactory factory) {
  if (name.empty() || !factory) throw std::invalid_argument("register_policy: empty name or factory");
  for (const auto& n : policy_names())
    if (n == name)
      throw std::invalid_argument(escape_for_message("policy '" + name + "' already exists"));
  std::lock_guard<std::mutex> lock(added_mutex());
  added().emplace_back(name, std::move(factory));
}

void unregister_policy(const std::string& name) {
  std::lock_guard<std::mutex> lock(added_mutex());
  auto& a = added();
  for (auto it = a.begin(); it != a.end(); ++it)
    if (it->first == name) {
      a.erase(it);
      return;
    }
}

std::unique_ptr<Policy> make_policy(const std::string& name, const scenarios::PolicySpec& spec,
                                    const scenarios::Scenario& scenario,
                                    const PolicyOptions& options) {
  scenarios::PolicySpec own = spec;
  // A scenario without a policy block has no parameter map at all: start from the defaults.
  if (spec.name != name || !spec.params.is_map()) own.params = scenarios::Value::empty_map();
  for (const auto& [n, factory] : factories())
    if (n == name) return factory(own, scenario, options);
  Factory found;
  {
    std::lock_guard<std::mutex> lock(added_mutex());
    for (const auto& [n, factory] : added())
      if (n == name) found = factory;
  }
  if (found) return found(own, scenario, options);
  std::string known;
  for (const auto& n : policy_names()) known += (known.empty() ? "" : ", ") + n;
  const std::string message = "unknown policy '" + name + "' (known: " + known + ")";
  // The scenario's own policy: say where it is written. A --policy name: one escaped line.
  if (spec.name == name && !spec.params.where.file.empty()) {
    throw InputError(spec.params.where,
                     (spec.params.path.empty() ? "policy" : spec.params.path) + ": " + message);
  }
  throw std::invalid_argument(escape_for_message(message));
}

}  // namespace socnav::agents
