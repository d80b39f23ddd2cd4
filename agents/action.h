#pragma once
// The action language: what a policy tells the robot to do, as a structured Action and as the
// canonical SNEI-style sentence ("The robot should turn left at a slow speed."). parse_action()
// defines the AA (action accuracy) metric; its grammar, synonyms, negation and hedge rules are
// documented in docs/actions.md. Unparseable text is a status in the result, never an exception.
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
  kYield,       // yield to a person (wait until they pass)
  kFollow,      // follow a person
  kBackUp,
};
inline constexpr int kManeuverCount = static_cast<int>(Maneuver::kBackUp) + 1;

enum class Speed { kNone, kSlow, kModerate, kFast };

struct Action {
  Maneuver maneuver = Maneuver::kStop;
  Speed speed = Speed::kNone;  // kNone: no speed said (always kNone for stop and yield)
  // Optional, only for yield and follow: who, as a lowercase noun phrase ("the person on the
  // left"). Empty means "the person" (the planner picks the most relevant one).
  std::string target;
  bool operator==(const Action& o) const {
    return maneuver == o.maneuver && speed == o.speed && target == o.target;
  }
  bool operator!=(const Action& o) const { return !(*this == o); }
};

enum class ParseStatus {
  kOk,
  kEmpty,        // no words at all
  kNoAction,     // words, but no maneuver phrase
  kNegatedOnly,  // only negated maneuvers ("do not turn left"): says what not to do
};
const char* to_string(ParseStatus s);

struct ParseResult {
  bool ok = false;
  ParseStatus code = ParseStatus::kNoAction;
  Action action;          // meaningful only when ok
  double confidence = 0;  // 1 for a canonical sentence, lower for looser phrasings (0 if !ok)
  std::string status;     // "ok" or why the text could not be parsed
  std::vector<std::string> notes;  // how the parse was reached (synonym, hedge, negation, ...)
};

ParseResult parse_action(const std::string& text);
// The canonical sentence; parse_action(format_action(a)).action == a for every action whose
// target is empty or already lowercase words.
std::string format_action(const Action& action);

// AA: the maneuver and the speed must both match exactly; the target is free text and is not
// compared (docs/actions.md).
bool actions_match(const Action& predicted, const Action& truth);

const char* to_string(Maneuver m);
const char* to_string(Speed s);
// Inverse of to_string; false when the name is unknown.
bool maneuver_from_string(const std::string& name, Maneuver& out);
bool speed_from_string(const std::string& name, Speed& out);
// Whether a maneuver carries a speed word (everything but stop and yield).
bool has_speed(Maneuver m);
// Every (maneuver, speed) combination without target, for round-trip tests and confusion
// matrices: stop and yield once, every other maneuver with no speed and with each speed word.
std::vector<Action> all_actions();
// Speed in m/s for an action word, capped by the robot's limit (slow 0.3, moderate 0.6, fast 1.0;
// kNone 0).
double speed_value(Speed s, double max_speed);

}  // namespace socnav::agents
