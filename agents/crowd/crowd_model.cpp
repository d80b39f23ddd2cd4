// The crowd-model registry: YAML name -> factory.
#include <utility>

#include "agents/crowd/models.h"

namespace socnav::agents {
namespace {

using Factory = std::unique_ptr<CrowdModel> (*)(const scenarios::Component&,
                                                const sim::StaticMap&);

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> kModels = {
      {"orca", &make_orca_model}, {"sfm", &make_sfm_model}, {"simple", &make_simple_model}};
  return kModels;
}

}  // namespace

std::vector<std::string> crowd_model_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<CrowdModel> make_crowd_model(const scenarios::Component& given,
                                             const sim::StaticMap& map) {
  scenarios::Component spec = given;
  if (spec.params.is_null()) {  // a bare name: no parameters
    spec.params = scenarios::Value::empty_map();
    spec.params.where = spec.where;
  }
  for (const auto& [name, factory] : registry())
    if (spec.type == name) return factory(spec, map);
  std::string known;
  for (const auto& n : crowd_model_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(spec.where, "unknown crowd model '" + spec.type + "' (known: " + known + ")");
}

}  // namespace socnav::agents
