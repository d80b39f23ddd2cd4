#pragma once
// Factories behind make_crowd_model (crowd_model.cpp); one per model file.
#include <memory>

#include "agents/crowd/crowd_model.h"

namespace socnav::agents {

std::unique_ptr<CrowdModel> make_simple_model(const scenarios::Component& spec,
                                              const sim::StaticMap& map);
std::unique_ptr<CrowdModel> make_sfm_model(const scenarios::Component& spec,
                                           const sim::StaticMap& map);
std::unique_ptr<CrowdModel> make_orca_model(const scenarios::Component& spec,
                                            const sim::StaticMap& map);

}  // namespace socnav::agents
