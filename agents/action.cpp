#include "agents/action.h"

#include <algorithm>
#include <cctype>

namespace socnav::agents {
namespace {

std::string normalise(const std::string& text) {
  std::string out;
  for (char c : text) {
    unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) out += static_cast<char>(std::tolower(u));
    else if (!out.empty() && out.back() != ' ') out += ' ';
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return " " + out + " ";
}

bool has(const std::string& s, const char* phrase) {
  return s.find(std::string(" ") + phrase + " ") != std::string::npos;
}

bool has_speed(Maneuver m) { return m != Maneuver::kStop && m != Maneuver::kYield; }

}  // namespace

const char* to_string(Maneuver m) {
  switch (m) {
    case Maneuver::kContinueForward: return "continue_forward";
    case Maneuver::kStop: return "stop";
    case Maneuver::kSlowDown: return "slow_down";
    case Maneuver::kSpeedUp: return "speed_up";
    case Maneuver::kTurnLeft: return "turn_left";
    case Maneuver::kTurnRight: return "turn_right";
    case Maneuver::kVeerLeft: return "veer_left";
    case Maneuver::kVeerRight: return "veer_right";
    case Maneuver::kYield: return "yield";
    case Maneuver::kFollow: return "follow";
    case Maneuver::kBackUp: return "back_up";
  }
  return "stop";
}

const char* to_string(Speed s) {
  switch (s) {
    case Speed::kNone: return "none";
    case Speed::kSlow: return "slow";
    case Speed::kModerate: return "moderate";
    case Speed::kFast: return "fast";
  }
  return "none";
}

std::vector<Action> all_actions() {
  std::vector<Action> out;
  for (int m = 0; m <= static_cast<int>(Maneuver::kBackUp); ++m) {
    auto man = static_cast<Maneuver>(m);
    if (!has_speed(man)) {
      out.push_back({man, Speed::kNone, ""});
      continue;
    }
    for (Speed s : {Speed::kSlow, Speed::kModerate, Speed::kFast}) out.push_back({man, s, ""});
  }
  return out;
}

double speed_value(Speed s, double max_speed) {
  double v = 0;
  switch (s) {
    case Speed::kNone: v = 0; break;
    case Speed::kSlow: v = 0.3; break;
    case Speed::kModerate: v = 0.6; break;
    case Speed::kFast: v = 1.0; break;
  }
  return std::min(v, max_speed);
}

std::string format_action(const Action& a) {
  std::string body;
  switch (a.maneuver) {
    case Maneuver::kContinueForward: body = "continue moving forward"; break;
    case Maneuver::kStop: body = "stop, wait for clear path"; break;
    case Maneuver::kSlowDown: body = "slow down"; break;
    case Maneuver::kSpeedUp: body = "speed up"; break;
    case Maneuver::kTurnLeft: body = "turn left"; break;
    case Maneuver::kTurnRight: body = "turn right"; break;
    case Maneuver::kVeerLeft: body = "move slightly to the left"; break;
    case Maneuver::kVeerRight: body = "move slightly to the right"; break;
    case Maneuver::kYield: body = "yield to the person"; break;
    case Maneuver::kFollow: body = "follow the person"; break;
    case Maneuver::kBackUp: body = "back up"; break;
  }
  if (!a.target.empty() && (a.maneuver == Maneuver::kYield || a.maneuver == Maneuver::kFollow)) {
    body = a.maneuver == Maneuver::kYield ? "yield to " + a.target : "follow " + a.target;
  }
  if (has_speed(a.maneuver) && a.speed != Speed::kNone) {
    body += std::string(" at a ") + to_string(a.speed) + " speed";
  }
  return "The robot should " + body + ".";
}

ParseResult parse_action(const std::string& text) {
  ParseResult r;
  std::string s = normalise(text);
  Action a;
  bool found = true;
  bool left = has(s, "left"), right = has(s, "right");
  bool slight = has(s, "slightly") || has(s, "veer") || has(s, "a little") || has(s, "shift");
  if (has(s, "back up") || has(s, "reverse") || has(s, "move back") || has(s, "backward") ||
      has(s, "backwards")) {
    a.maneuver = Maneuver::kBackUp;
  } else if (has(s, "yield")) {
    a.maneuver = Maneuver::kYield;
  } else if (has(s, "follow")) {
    a.maneuver = Maneuver::kFollow;
  } else if (has(s, "stop") || has(s, "wait") || has(s, "halt") || has(s, "stay")) {
    a.maneuver = Maneuver::kStop;
  } else if (left != right && slight) {
    a.maneuver = left ? Maneuver::kVeerLeft : Maneuver::kVeerRight;
  } else if (left != right) {
    a.maneuver = left ? Maneuver::kTurnLeft : Maneuver::kTurnRight;
  } else if (has(s, "slow down") || has(s, "decelerate") || has(s, "reduce speed")) {
    a.maneuver = Maneuver::kSlowDown;
  } else if (has(s, "speed up") || has(s, "accelerate") || has(s, "increase speed")) {
    a.maneuver = Maneuver::kSpeedUp;
  } else if (has(s, "forward") || has(s, "straight") || has(s, "continue") || has(s, "proceed") ||
             has(s, "ahead") || has(s, "go")) {
    a.maneuver = Maneuver::kContinueForward;
  } else {
    found = false;
  }
  if (!found) {
    r.status = "unparseable: no maneuver word in '" + text + "'";
    return r;
  }
  if (has_speed(a.maneuver)) {
    if (has(s, "slow speed") || has(s, "slowly") || has(s, "low speed")) a.speed = Speed::kSlow;
    else if (has(s, "moderate speed") || has(s, "medium speed") || has(s, "normal speed"))
      a.speed = Speed::kModerate;
    else if (has(s, "fast speed") || has(s, "quickly") || has(s, "high speed") || has(s, "fast"))
      a.speed = Speed::kFast;
  }
  r.ok = true;
  r.action = a;
  r.confidence = normalise(format_action(a)) == s ? 1.0 : 0.8;
  r.status = "ok";
  return r;
}

}  // namespace socnav::agents
