#include "agents/perception/perception.h"

#include <cmath>

#include "agents/perception/visibility.h"
#include "common/rng.h"

namespace socnav::agents {

PeopleDetector::PeopleDetector(const scenarios::PerceptionSpec& spec, std::uint64_t seed)
    : spec_(spec), seed_(derive_seed(seed, "perception")) {}

sim::Snapshot PeopleDetector::perceive(const sim::Snapshot& truth,
                                       const scenarios::Scenario& scenario, long step) {
  if (spec_.privileged) return truth;
  if (track_.size() < truth.people.size()) track_.resize(truth.people.size(), -1);
  VisibilityOptions view;
  view.max_range = spec_.range;
  view.field_of_view = spec_.field_of_view;
  view.occlusion = spec_.occlusion;
  const std::vector<bool> in_view = visible_mask(truth, scenario, view);

  sim::Snapshot out = truth;
  out.people.clear();
  out.attributes.clear();
  // One generator per decision, and a fixed number of draws per person, so one person's
  // detection never shifts another's noise.
  Rng rng(seed_ + static_cast<std::uint64_t>(step) * 0x9e3779b97f4a7c15ULL);
  for (size_t i = 0; i < truth.people.size(); ++i) {
    const double miss = rng.uniform(), switch_draw = rng.uniform();
    const double nx = rng.normal(), ny = rng.normal(), nvx = rng.normal(), nvy = rng.normal();
    if (!truth.people[i].active || !in_view[i] || miss < spec_.miss_rate) continue;
    if (track_[i] < 0 || switch_draw < spec_.id_switch_rate) track_[i] = next_track_++;
    sim::PersonState p = truth.people[i];
    p.id = track_[i];
    p.position += sim::Vec2(nx, ny) * spec_.position_noise;
    p.velocity += sim::Vec2(nvx, nvy) * spec_.velocity_noise;
    out.people.push_back(p);
    out.attributes.push_back(i < truth.attributes.size() ? truth.attributes[i]
                                                         : sim::PersonAttributes{});
  }
  return out;
}

}  // namespace socnav::agents
