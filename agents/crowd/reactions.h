#pragma once
// HuNavSim-style reactions to the robot, layered on top of a person's behaviour: regular (the
// robot is one more agent to avoid), impassive (ignores it), surprised (stops and looks at it),
// scared (keeps away from it), curious (approaches it and stops near), threatening (steps into
// its path). A person reacts only to a robot they have seen: inside their field of view, within
// their vision range and in line of sight (walls block it); they stay aware for a moment after
// losing sight of it.
#include <string>
#include <vector>

#include "agents/crowd/behaviour.h"
#include "common/input_error.h"

namespace socnav::agents {

enum class ReactionKind { kRegular, kImpassive, kSurprised, kScared, kCurious, kThreatening };

// Throws InputError at `where` for an unknown name, listing the known ones.
ReactionKind parse_reaction(const std::string& name, const SourceLocation& where);
std::vector<std::string> reaction_names();

struct Perception {
  double fov = 2.0 * M_PI / 3.0;  // rad, full field-of-view angle (120 degrees, HuNavSim)
  double vision_range = 6.0;      // m
};

// Reads `fov` and `vision_range` from the crowd's attribute block and a person's overrides.
Perception perception_from(const scenarios::Value& crowd_attributes,
                           const scenarios::Value& overrides);

// True when a person at `self` facing `heading` sees point `target`.
bool sees(const sim::Vec2& self, double heading, const sim::Vec2& target, const Perception& p,
          const sim::StaticMap& map);

// Documented constants of the reactions (docs/crowd.md).
inline constexpr double kAwarenessMemory = 2.0;    // s aware after losing sight of the robot
inline constexpr double kSurpriseDuration = 2.0;   // s standing still when surprised
inline constexpr double kScaredDistance = 3.0;     // m kept from the robot (centre to centre)
inline constexpr double kScaredSpeedFactor = 1.5;  // x preferred speed while fleeing
inline constexpr double kCuriousDistance = 1.5;    // m, curious people stop this close (centres)
inline constexpr double kThreatDistance = 0.8;     // m ahead of the robot's front (surfaces)

class Reaction {
 public:
  Reaction(ReactionKind kind, Perception perception) : kind_(kind), perception_(perception) {}

  ReactionKind kind() const { return kind_; }
  bool ignores_robot() const { return kind_ == ReactionKind::kImpassive; }
  // Adjusts the behaviour's intent (preferred velocity, heading) to the robot.
  void apply(const sim::PersonState& self, const sim::PersonAttributes& attributes,
             const sim::RobotState& robot, const sim::StaticMap& map, double t, Intent& intent);

 private:
  ReactionKind kind_;
  Perception perception_;
  double aware_until_ = -1;      // s
  double surprised_until_ = -1;  // s
  bool surprise_spent_ = false;  // one surprise per encounter
};

}  // namespace socnav::agents
