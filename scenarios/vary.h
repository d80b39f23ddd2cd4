#pragma once
// `vary:` — sweep parameters of a scenario or a suite, expanded into a deterministic list of
// variations. Each variation is a set of key-path overrides ("robot.max_speed",
// "crowd.people[0].attributes.preferred_speed") applied to the resolved scenario document.
//
//   vary:
//     robot.max_speed: [0.5, 1.0]                   # grid axis: one variation per value
//     crowd.model: [sfm, orca]                      # grid axes multiply (cartesian product)
//     crowd.attributes.preferred_speed: {uniform: [0.8, 1.6]}   # random axis
//     robot.goal_radius: {choice: [0.2, 0.3, 0.5]}              # random axis
//     samples: 4     # random draws per grid point (required when a random axis exists)
//     seed: 0        # seed of the random draws (default 0)
//
// Random distributions: {uniform: [lo, hi]}, {uniform: [[lo_x, lo_y], [hi_x, hi_y]]} (a point),
// {integer: [lo, hi]} (inclusive),
// {normal: [mean, sd], clip: [lo, hi]} (clip optional), {choice: [a, b, ...]}.
// Order: grid axes in file order, the last one varying fastest, then the sample index.
// Random values are written with 6 significant digits, so the label is the exact value used.
#include <cstddef>
#include <string>
#include <vector>

#include "scenarios/value.h"

namespace socnav::scenarios {

// Most variations one vary: expansion may give. Each is validated as a whole scenario before
// anything runs (about 40 us), so this bounds `validate` and `sweep` start-up at a few seconds
// and a few hundred MB; 1,000,000 took 43 s and 2 GB. Bigger studies: split the grid.
inline constexpr size_t kMaxVariations = 100000;

struct Variation {
  std::string label;  // "robot.max_speed=0.5,crowd.model=orca"; "" for the base scenario
  Value overrides;    // a map: key path -> value (each value keeps its YAML location)
};

// Expands a scenario-level and a suite-level `vary:` block (either may be null). Suite axes
// replace scenario axes of the same key path; suite `samples`/`seed` replace the scenario's.
// Returns {""} (one empty variation) when nothing varies. Throws InputError on a malformed block.
std::vector<Variation> expand_vary(const Value& scenario_vary, const Value& suite_vary);

// Checks a scenario's own vary: block as expand_vary would (axes, paths, distributions, the
// variation count) without expanding it: cheap, so every load of the scenario may call it.
void check_vary(const Value& scenario_vary);

// Sets `value` at `key_path` inside `doc` (a map): creates missing map keys, requires list
// indices to exist. Throws InputError at `value`'s location on a bad path.
void set_path(Value& doc, const std::string& key_path, const Value& value);

// `doc` with every override of `overrides` (a key-path map, as in Variation) applied in order.
Value apply_overrides(const Value& doc, const Value& overrides);

}  // namespace socnav::scenarios
