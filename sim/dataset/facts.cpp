#include "sim/dataset/facts.h"

namespace socnav::sim::dataset {
namespace {

const char* const kSides[] = {"left", "ahead", "right"};
const char* const kBands[] = {"close", "moderate", "far"};

}  // namespace

const std::vector<std::string>& fact_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> n;
    for (const char* side : kSides)
      for (const char* band : kBands) n.push_back(std::string("person_") + side + "_" + band);
    for (const char* f : {"blocker_in_path", "blocker_close", "left_free", "right_free",
                          "person_approaching", "person_crossing_left_to_right",
                          "person_crossing_right_to_left", "person_walking_away",
                          "person_standing"})
      n.push_back(f);
    return n;
  }();
  return kNames;
}

std::vector<int> frame_facts(const SceneFacts& f) {
  std::vector<int> out;
  for (const char* side : kSides)
    for (const char* band : kBands) {
      int any = 0;
      for (const auto& p : f.people) any |= p.side == side && p.distance_word == band;
      out.push_back(any);
    }
  const bool blocker = f.blocker >= 0 && f.blocker < static_cast<int>(f.people.size());
  out.push_back(blocker);
  out.push_back(blocker && f.people[static_cast<size_t>(f.blocker)].distance < kCloseDistance);
  out.push_back(f.left_free);
  out.push_back(f.right_free);
  auto any_intent = [&](std::initializer_list<Intent> intents) {
    for (const auto& p : f.people)
      for (Intent i : intents)
        if (p.intent == i) return 1;
    return 0;
  };
  out.push_back(any_intent({Intent::kApproach, Intent::kPassLeft, Intent::kPassRight}));
  out.push_back(any_intent({Intent::kCrossLeftRight}));
  out.push_back(any_intent({Intent::kCrossRightLeft}));
  out.push_back(any_intent({Intent::kWalkAway}));
  out.push_back(any_intent({Intent::kStanding}));
  return out;
}

}  // namespace socnav::sim::dataset
