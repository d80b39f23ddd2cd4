#include "sim/core/episode_log.h"

namespace socnav::sim {

const char* to_string(EventKind kind) {
  switch (kind) {
    case EventKind::kCollisionPerson: return "collision_person";
    case EventKind::kCollisionWall: return "collision_wall";
    case EventKind::kGoalReached: return "goal_reached";
    case EventKind::kTimeout: return "timeout";
  }
  return "unknown";
}

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess: return "success";
    case Outcome::kCollision: return "collision";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kRunning: return "running";
  }
  return "unknown";
}

}  // namespace socnav::sim
