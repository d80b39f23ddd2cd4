// Person attributes sampled per episode from seeded distributions (radius, height, speed,
// clothing colours, hat, bag). Colours are named so the annotator can say "a person in a red
// shirt".
#include <array>

#include "agents/crowd/crowd.h"

namespace socnav::agents {
namespace {

struct NamedColour {
  const char* name;
  sim::Rgb rgb;
};

constexpr std::array<NamedColour, 10> kPalette{{
    {"red", {200, 30, 30}},     {"blue", {30, 70, 200}},   {"green", {30, 150, 50}},
    {"yellow", {230, 200, 30}}, {"white", {235, 235, 235}}, {"black", {25, 25, 25}},
    {"grey", {130, 130, 130}},  {"orange", {240, 130, 20}}, {"purple", {120, 40, 160}},
    {"brown", {110, 70, 35}},
}};

const NamedColour* find_colour(const std::string& name) {
  for (const auto& c : kPalette)
    if (name == c.name) return &c;
  return nullptr;
}

const NamedColour& colour_value(const scenarios::Value& v) {
  const NamedColour* c = find_colour(v.as_string());
  if (!c) {
    std::string known;
    for (const auto& k : kPalette) known += (known.empty() ? "" : ", ") + std::string(k.name);
    v.fail("unknown colour '" + v.scalar + "' (known: " + known + ")");
  }
  return *c;
}

// A number or a uniform range [lo, hi].
double draw(const scenarios::Value* v, double fallback, double min, double max, Rng& rng) {
  if (!v) return fallback;
  if (v->is_list()) {
    auto r = v->as_numbers();
    if (r.size() != 2 || r[0] > r[1] || r[0] < min || r[1] > max) {
      v->fail("expected a range [lo, hi] within [" + std::to_string(min) + ", " +
              std::to_string(max) + "]");
    }
    return rng.uniform(r[0], r[1]);
  }
  return v->as_number(min, max);
}

const NamedColour& draw_colour(const scenarios::Value* list, Rng& rng, size_t fallback) {
  if (!list) return kPalette[fallback % kPalette.size()];
  if (list->is_scalar()) return colour_value(*list);
  if (!list->is_list() || list->list.empty()) list->fail("expected a colour or a list of colours");
  return colour_value(list->list[rng.below(list->list.size())]);
}

}  // namespace

sim::PersonAttributes sample_attributes(const scenarios::Value& dist,
                                        const scenarios::Value& overrides, Rng& rng) {
  static const std::vector<std::string> kKeys = {
      "radius", "height", "preferred_speed", "shirt", "trousers", "hat", "bag",
      "hat_probability", "bag_probability",
      "fov", "vision_range"};  // the last two: perception (reactions.h), not drawn here
  if (!dist.is_null()) dist.check_keys(kKeys);
  if (!overrides.is_null()) overrides.check_keys(kKeys);
  // Draw every value from the distribution first (fixed number of draws per person, so an
  // override never shifts the random stream of later people), then apply overrides.
  auto pick = [&](const char* key) -> const scenarios::Value* {
    if (const scenarios::Value* o = overrides.find(key)) return o;
    return dist.find(key);
  };
  sim::PersonAttributes a;
  double radius = draw(dist.find("radius"), 0.25, 0.1, 0.6, rng);
  double height = draw(dist.find("height"), rng.uniform(1.55, 1.9), 0.5, 2.5, rng);
  double speed = draw(dist.find("preferred_speed"), rng.uniform(1.0, 1.4), 0.0, 3.0, rng);
  size_t shirt_index = rng.below(kPalette.size()), trousers_index = rng.below(4) + 5;
  const NamedColour& shirt = draw_colour(dist.find("shirt"), rng, shirt_index);
  const NamedColour& trousers = draw_colour(dist.find("trousers"), rng, trousers_index);
  double hat_p = dist.number("hat_probability", 0.3, 0, 1);
  double bag_p = dist.number("bag_probability", 0.3, 0, 1);
  bool hat = rng.bernoulli(hat_p), bag = rng.bernoulli(bag_p);
  size_t hat_index = rng.below(kPalette.size());

  a.radius = overrides.has("radius") ? draw(overrides.find("radius"), radius, 0.1, 0.6, rng) : radius;
  a.height = overrides.has("height") ? draw(overrides.find("height"), height, 0.5, 2.5, rng) : height;
  a.preferred_speed = overrides.has("preferred_speed")
                          ? draw(overrides.find("preferred_speed"), speed, 0.0, 3.0, rng)
                          : speed;
  const NamedColour& s = overrides.has("shirt") ? colour_value(*pick("shirt")) : shirt;
  const NamedColour& t = overrides.has("trousers") ? colour_value(*pick("trousers")) : trousers;
  a.shirt = s.rgb;
  a.shirt_name = s.name;
  a.trousers = t.rgb;
  a.trousers_name = t.name;
  a.hat = overrides.has("hat") ? overrides.find("hat")->as_bool() : hat;
  a.bag = overrides.has("bag") ? overrides.find("bag")->as_bool() : bag;
  a.hat_colour = kPalette[hat_index].rgb;
  return a;
}

}  // namespace socnav::agents
