#pragma once
// DPO preference pairs, as the paper builds them: chosen = the annotated answer, rejected = the
// same answer with one fact changed locally (stop <-> continue, left <-> right, slow <-> fast,
// a compass direction or a count swapped), so the pair differs only in what matters.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agents/action.h"
#include "common/rng.h"
#include "sim/dataset/annotator.h"

namespace socnav::sim::dataset {

enum class DpoScope {
  kAction,  // one pair per frame, on "What should the robot do?" (the released data's choice)
  kAll,     // a pair for every question whose answer has a swappable fact
};

struct DpoTurn {
  std::string human;     // the question, "<image>\n" before it when it opens the sample
  std::string chosen;
  std::string rejected;
};

// The action a rejected answer says instead: stop <-> continue forward, left <-> right (turn,
// veer), slow <-> fast (a speed swap is one of the choices for forward motion), slow down <->
// speed up; yield / follow / back up become their opposite in motion. Never equal to `action`.
agents::Action swapped_action(const agents::Action& action, Rng& rng);

// One fact word (or number) of a free-text answer swapped at one place chosen by rng:
// left/right, east/west compass words, slow/fast, close/far, free/blocked, clear/blocked,
// moving/stopped, standing/walking, and counts ("one human" <-> "two humans", n <-> n +- 1).
// Returns nullopt when the text has no swappable fact.
std::optional<std::string> swap_one_fact(const std::string& text, Rng& rng);

std::vector<DpoTurn> dpo_turns(const Dialog& dialog, DpoScope scope, std::uint64_t seed);

}  // namespace socnav::sim::dataset
