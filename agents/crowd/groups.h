#pragma once
// Group formations from `crowd.groups`: side-by-side walking groups (`formation: walk`) and
// standing conversation groups (`formation: conversation`, an F-formation around `centre` whose
// o-space — the circle the members face — everyone else avoids).
#include <memory>
#include <optional>
#include <vector>

#include "agents/crowd/behaviour.h"

namespace socnav::agents {

struct GroupPlan {
  std::vector<std::unique_ptr<Behaviour>> behaviours;  // one per member, in member order
  std::vector<double> headings;                        // rad, initial heading per member
  std::optional<Disc> o_space;                         // conversation: the circle the members face
};

// `members` are person indices; `starts` their start positions. Throws InputError at the
// group's YAML location for unknown formations and bad parameters.
GroupPlan make_group(const scenarios::Value& group, const std::vector<size_t>& members,
                     const std::vector<sim::Vec2>& starts);
std::vector<std::string> formation_names();

}  // namespace socnav::agents
