#pragma once
// What an episode leaves behind: one StepRecord per physics step, the events and the decisions.
// Metrics (eval/) are computed from this log alone, so a log is all a user needs to rescore an
// episode under another tool's metric definitions.
#include <map>
#include <string>
#include <vector>

#include "sim/core/types.h"

namespace socnav::sim {

// Where a recording (the replay behaviour) puts a replayed person at a step's time.
struct RecordedPosition {
  int person = -1;        // person id
  Vec2 position{0, 0};    // m
  bool replaying = true;  // false once the person has switched to the crowd model
};

struct StepRecord {
  double t = 0;                     // s, time at the end of the step
  RobotState robot;                 // pose, v, w
  std::vector<PersonState> people;  // (n_people) positions, velocities, headings
  // Replayed people whose recording covers t (empty without replay): the drift metric's input.
  std::vector<RecordedPosition> recorded;
};

enum class EventKind { kCollisionPerson, kCollisionWall, kGoalReached, kTimeout };
const char* to_string(EventKind kind);

struct Event {
  double t = 0;
  EventKind kind = EventKind::kTimeout;
  int other = -1;  // person id for person collisions
  // Fault for person collisions, HuNavSim style: true when the robot moved into the person.
  bool robot_at_fault = false;
};

// One decision of the policy: what it said, what the robot does, and how long each part took.
struct DecisionRecord {
  double t = 0;        // s, when the frame was taken and the policy asked
  double age = 0;      // s from t until the robot acted on it (policy.latency; 0 without)
  std::string text;    // the policy's answer in words
  std::string action;  // canonical action sentence after parsing
  std::string status;  // "ok", or why not (unparseable, planner timeout -> stop, ...);
                       // kDroppedDecision when one was still pending (never asked)
  std::string plan_status;
  // A velocity-commanding policy's (v, w) (Decision::direct_velocity; plan_status "direct"), so
  // that the episode can be replayed command for command (socnav.Env.step((v, w))).
  bool direct = false;
  double v = 0, w = 0;                       // m/s, rad/s, before the robot's limits
  std::map<std::string, double> timings_ms;  // stage -> ms (not part of the deterministic log)
};

inline constexpr const char* kDroppedDecision = "dropped";

enum class Outcome { kSuccess, kCollision, kTimeout, kRunning };
const char* to_string(Outcome outcome);

struct EpisodeLog {
  std::vector<StepRecord> steps;
  std::vector<Event> events;
  std::vector<DecisionRecord> decisions;
  std::vector<PersonAttributes> attributes;  // (n_people), fixed for the episode
  Outcome outcome = Outcome::kRunning;
  double dt = 0.05;  // s, physics step
  // robot.safety: whether the safety layer ran, and on how many physics steps it replaced the
  // tracker's command.
  bool safety_layer = false;
  int safety_overrides = 0;
};

}  // namespace socnav::sim
