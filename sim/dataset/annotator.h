#pragma once
// The language annotator: privileged simulator state -> the five-turn SNEI-style dialog that
// E-SocialNav trains on (perception, prediction, reasoning, action, explanation). It describes
// only the people that are visible in the robot's frame (see visibility.h), in robot-frame
// compass words (north = straight ahead, west = left), and words each answer with a seeded
// choice among equivalent phrasings so a model learns meaning rather than one template.
// The action answer is always the canonical sentence of the action language
// (agents::format_action), so AA through agents::parse_action is exact on the labels.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "agents/action.h"
#include "agents/perception/visibility.h"
#include "scenarios/scenario.h"
#include "sim/core/types.h"

namespace socnav::sim::dataset {

// The visible sets live with the policies that also use them (agents/perception/visibility.h).
using agents::visible_by_geometry;
using agents::visible_from_pixel_counts;
using agents::VisibilityOptions;
using agents::VisiblePerson;

// The five questions, in dialog order. Q1, Q2 and Q4 are the paper's wording; Q3 and Q5 (not
// public in the paper) are ours.
inline constexpr std::array<const char*, 5> kQuestions = {
    "What do you perceive from the image?",
    "What do you predict these humans will do next?",
    "How do these humans affect the robot's path?",
    "What should the robot do?",
    "Why should the robot take this action?",
};
inline constexpr int kActionTurn = 3;  // index of "What should the robot do?"
inline constexpr const char* kCategories[5] = {"perception", "prediction", "reasoning", "action",
                                                "explanation"};

// What a person will do over the prediction horizon, from constant-velocity extrapolation.
enum class Intent {
  kStanding,        // not moving
  kCrossLeftRight,  // crosses in front of the robot from its left to its right
  kCrossRightLeft,
  kApproach,        // comes close to the robot (within kCloseDistance)
  kPassLeft,        // walks toward the robot and passes on its left
  kPassRight,
  kWalkAway,        // moves away from the robot
  kContinue,        // keeps walking without meeting the robot
};

// Facts about one visible person, robot frame (x ahead, y left), SI units.
struct PersonFacts {
  int id = 0;
  double distance = 0;       // m, centre to robot centre
  double bearing = 0;        // rad, + = left
  sim::Vec2 rel_position{0, 0};  // m, robot frame
  sim::Vec2 rel_velocity{0, 0};  // m/s, ground velocity rotated into the robot frame
  double speed = 0;          // m/s
  std::string side;          // "left", "right", "ahead"
  std::string distance_word; // "close", "moderate", "far"
  std::string speed_word;    // "slow", "moderate", "fast"; "" when standing
  std::string from_compass;  // position now, e.g. "northwest"
  std::string to_compass;    // position after the horizon
  std::string heading_compass;  // direction of motion
  bool moving = false;
  Intent intent = Intent::kStanding;
  bool in_path = false;      // inside the robot's corridor ahead within kPathLength
  std::string shirt;         // colour word of the shirt
  std::string hat;           // colour word of the hat; "" without a hat
  bool bag = false;
  std::string reference;     // "the person in the red shirt"
};

struct SceneFacts {
  std::string setting;        // "on a sidewalk", "in an indoor hallway", ...
  bool robot_moving = false;
  std::string density;        // "very low", "low", "medium", "high"
  std::vector<PersonFacts> people;  // visible people, nearest first
  int blocker = -1;           // index into people of the nearest person in the robot's path
  bool left_free = true;      // room to move to the left (people and walls)
  bool right_free = true;
};

struct Turn {
  std::string question;
  std::string answer;
};

struct Dialog {
  std::array<Turn, 5> turns;
  agents::Action action;
  SceneFacts facts;
};

struct AnnotatorOptions {
  double prediction_horizon = 3.0;  // s, constant-velocity extrapolation for Q1/Q2
  int max_described = 4;            // people described individually (nearest first)
  bool vary_wording = true;         // false: always the first phrasing (tests, debugging)
};

inline constexpr double kCloseDistance = 2.0;     // m, "close" below this
inline constexpr double kModerateDistance = 5.0;  // m, "moderate" below this, "far" beyond
inline constexpr double kPathLength = 4.0;        // m, how far ahead "in the robot's path" looks
inline constexpr double kStandingSpeed = 0.15;    // m/s, below: standing still

// Robot-frame compass word for a robot-frame angle (rad, 0 = ahead, + = left): north = ahead,
// west = left, south = behind, east = right.
std::string compass_word(double angle);
std::string crowd_density_word(int visible_count);
std::string speed_word(double speed);           // person speeds: slow < 0.7 <= moderate < 1.3
std::string distance_word(double distance);
// Name of the nearest palette colour ("red", "black", ...), for hats which carry no name.
std::string colour_name(const sim::Rgb& rgb);

// Extracts the facts of a decision frame from the true state and the visible set.
SceneFacts scene_facts(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                       const std::vector<VisiblePerson>& visible, const AnnotatorOptions& options);

// The five-turn dialog for a frame whose teacher action is `action`. `wording_seed` picks the
// phrasings; the same inputs and seed give the same text.
Dialog annotate(const SceneFacts& facts, const agents::Action& action, std::uint64_t wording_seed,
                const AnnotatorOptions& options = {});

}  // namespace socnav::sim::dataset
