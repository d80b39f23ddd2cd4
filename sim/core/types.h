#pragma once
// Plain state types shared by every folder. Units are SI: metres, seconds, radians; angles are
// counter-clockwise from the world x axis. Nothing here owns simulation logic.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace socnav::sim {

using Vec2 = Eigen::Vector2d;

struct Pose2 {
  double x = 0, y = 0;  // m
  double theta = 0;     // rad
  Vec2 position() const { return {x, y}; }
};

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

// Time (s) until two discs with combined radius `radius` touch, moving with constant relative
// velocity; 0 when already touching, +inf when they never meet. d = other - self position,
// r = other - self velocity.
double time_to_contact(const Vec2& d, const Vec2& r, double radius);

struct Rgb {
  std::uint8_t r = 128, g = 128, b = 128;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

// What a person looks like and how they walk; fixed for an episode, sampled from the scenario's
// seeded distributions. Used by the crowd, the renderer and the language annotator.
struct PersonAttributes {
  double radius = 0.25;           // m, body disc
  double height = 1.70;           // m
  double preferred_speed = 1.2;   // m/s
  Rgb shirt{40, 90, 170};
  Rgb trousers{50, 50, 60};
  bool hat = false;
  Rgb hat_colour{20, 20, 20};
  bool bag = false;
  std::string shirt_name = "blue";     // colour word used in language
  std::string trousers_name = "dark";  // colour word used in language
  std::string reaction = "regular";    // to the robot (agents/crowd/reactions.h); for metrics
};

struct PersonState {
  int id = 0;              // stable, creation order
  Vec2 position{0, 0};     // m
  Vec2 velocity{0, 0};     // m/s
  double heading = 0;      // rad, facing direction
  double gait_phase = 0;   // rad, advances with distance walked (for the walking animation)
  int group = -1;          // group index, -1 when alone
  bool active = true;      // false once removed by a sink / before spawned by a source
};

struct RobotState {
  Pose2 pose;
  double v = 0;  // m/s, forward speed
  double w = 0;  // rad/s, yaw rate
  double radius = 0.3;  // m
};

// One instant of the world, as the renderer and policies see it. `people` and `attributes` are
// parallel arrays indexed by person id.
struct Snapshot {
  double t = 0;  // s
  RobotState robot;
  std::vector<PersonState> people;
  std::vector<PersonAttributes> attributes;
};

}  // namespace socnav::sim
