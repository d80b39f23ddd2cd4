#pragma once
// The action language: what a policy tells the robot to do, as a structured Action and as the
// canonical SNEI-style sentence ("The robot should turn left at a slow speed."). parse() defines
// the AA (action accuracy) metric; its grammar and synonyms are documented in docs/actions.md.
#include <string>
#include <vector>

namespace socnav::agents {

enum class Maneuver {
  kContinueForward,
  kStop,        // stop and wait for a clear path
  kSlowDown,
  kSpeedUp,
  kTurnLeft,
  kTurnRight,
  kVeerLeft,    // move slightly to the left
  kVeerRight,   // move slightly to the right
  kYield,       // yield to a person
  kFollow,      // follow a person
  kBackUp,
};

enum class Speed { kNone, kSlow, kModerate, kFast };

struct Action {
  Maneuver maneuver = Maneuver::kStop;
  Speed speed = Speed::kNone;  // kNone for maneuvers without a speed (stop, yield)
  std::string target;          // optional, e.g. "the person on the left"
  bool operator==(const Action& o) const {
    return maneuver == o.maneuver && speed == o.speed && target == o.target;
  }
  bool operator!=(const Action& o) const { return !(*this == o); }
};

struct ParseResult {
  bool ok = false;
  Action action;
  double confidence = 0;  // 1 for a canonical sentence, lower for looser phrasings
  std::string status;     // "ok" or why the text could not be parsed
};

ParseResult parse_action(const std::string& text);
std::string format_action(const Action& action);

const char* to_string(Maneuver m);
const char* to_string(Speed s);
// Every (maneuver, speed) combination that format_action can write, for round-trip tests and
// confusion matrices.
std::vector<Action> all_actions();
// Speed in m/s for an action word, capped by the robot's limit.
double speed_value(Speed s, double max_speed);

}  // namespace socnav::agents
