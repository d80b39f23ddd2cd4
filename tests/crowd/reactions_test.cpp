// Closed-loop tests of the HuNavSim-style reactions, the field of view and line of sight.
#include <gtest/gtest.h>

#include <limits>

#include "agents/crowd/reactions.h"
#include "crowd_test_util.h"

namespace socnav {
namespace {

using crowd_test::dist;
using crowd_test::run;
using crowd_test::scenario_yaml;

// The robot drives from (0, 0) toward (10, 0) with goal-straight; one person with `reaction`.
sim::EpisodeResult encounter(const std::string& person, const std::string& model = "orca",
                             const std::string& policy = "goal-straight", double time = 10,
                             const std::string& map = "") {
  // A parked robot ("stop") gets a goal next to it, so the time limit never has to cover a trip.
  const std::string goal = policy == "stop" ? "[0.6, 0]" : "[10, 0]";
  return run(scenario_yaml("  model: " + model +
                               "\n  attributes: {radius: 0.25, preferred_speed: 1.2}\n  people:\n    - " +
                               person + "\n",
                           "[0, 0, 0]", goal, time, map),
             policy);
}

double min_robot_distance(const sim::EpisodeResult& r) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : r.log.steps) d = std::min(d, dist(s.people[0].position, s.robot.pose.position()));
  return d;
}

double path_length(const sim::EpisodeResult& r) {
  double l = 0;
  for (size_t k = 1; k < r.log.steps.size(); ++k)
    l += dist(r.log.steps[k].people[0].position, r.log.steps[k - 1].people[0].position);
  return l;
}

TEST(Reaction, ImpassiveIgnoresTheRobotRegularMakesWay) {
  // A person standing on the robot's line: a regular one steps aside (ORCA), an impassive one
  // does not move at all (Box2D still keeps bodies apart; the contact is the robot's fault).
  auto regular = encounter("{start: [4, 0.1], behaviour: stand, reaction: regular}", "orca",
                           "goal-straight", 12);
  auto impassive = encounter("{start: [4, 0.1], behaviour: stand, reaction: impassive}", "orca",
                             "goal-straight", 12);
  EXPECT_GT(path_length(regular), 0.1);
  double before_contact = 0;
  for (size_t k = 1; k < impassive.log.steps.size(); ++k) {
    const auto& s = impassive.log.steps[k];
    if (dist(s.people[0].position, s.robot.pose.position()) < 0.6) break;
    before_contact += dist(s.people[0].position, impassive.log.steps[k - 1].people[0].position);
  }
  EXPECT_LT(before_contact, 1e-6);
}

TEST(Reaction, SurprisedStopsAndLooksAtTheRobot) {
  // Walks toward the robot, sees it, stands still for a while facing it, then walks on.
  auto r = encounter("{start: [8, 1.5], behaviour: {type: waypoints, waypoints: [[-4, 1.5]]}, "
                     "reaction: surprised}", "orca", "stop");
  double stopped_for = 0;
  bool looked = false;
  for (const auto& s : r.log.steps) {
    const auto& p = s.people[0];
    if (s.t > 0.3 && p.velocity.norm() < 0.05) {
      stopped_for += 0.05;
      sim::Vec2 to = s.robot.pose.position() - p.position;
      looked = looked || std::abs(sim::wrap_angle(p.heading - std::atan2(to.y(), to.x()))) < 0.05;
    }
  }
  EXPECT_GT(stopped_for, 1.5);
  EXPECT_TRUE(looked);
  EXPECT_LT(r.log.steps.back().people[0].position.x(), 2.0) << "walks on afterwards";
}

TEST(Reaction, ScaredKeepsAwayFromTheRobot) {
  // Walking past a parked robot 1 m off: a regular person walks straight by, a scared one
  // swerves well away from it.
  const std::string walk = "{start: [-4, 1.0], heading: 0, behaviour: {type: waypoints, "
                           "waypoints: [[6, 1.0]]}, reaction: ";
  auto regular = encounter(walk + "regular}", "orca", "stop", 10);
  auto scared = encounter(walk + "scared}", "orca", "stop", 10);
  EXPECT_LT(min_robot_distance(regular), 1.1);
  EXPECT_GT(min_robot_distance(scared), min_robot_distance(regular) + 0.4);
  EXPECT_GT(min_robot_distance(scared), 1.5);
  EXPECT_GT(scared.log.steps.back().people[0].position.x(), 4.0) << "and still gets past";
}

TEST(Reaction, CuriousApproachesAndStopsNear) {
  auto r = encounter("{start: [5, 2], heading: 3.5, behaviour: stand, reaction: curious}", "orca",
                     "stop", 8);
  const auto& last = r.log.steps.back();
  double d = dist(last.people[0].position, last.robot.pose.position());
  EXPECT_GT(d, agents::kCuriousDistance - 0.3);
  EXPECT_LT(d, agents::kCuriousDistance + 0.3);
  EXPECT_LT(last.people[0].velocity.norm(), 0.1);
}

TEST(Reaction, ThreateningBlocksTheRobotsPath) {
  // The robot stands facing +x; the person comes round to stand right in front of it.
  auto r = encounter("{start: [2, 3], heading: -2.0, behaviour: stand, reaction: threatening}",
                     "orca", "stop", 8);
  const auto& last = r.log.steps.back();
  const sim::Vec2 block(0.3 + 0.25 + agents::kThreatDistance, 0);
  EXPECT_LT(dist(last.people[0].position, block), 0.35);
  EXPECT_NEAR(sim::wrap_angle(last.people[0].heading - M_PI), 0, 0.2) << "faces the robot";
}

TEST(Reaction, OnlyWhatThePersonCanSee) {
  // Facing away: the robot is outside the 120 degree field of view, no reaction.
  auto away = encounter("{start: [5, 2], heading: 0.5, behaviour: stand, reaction: curious}",
                        "orca", "stop", 5);
  EXPECT_LT(path_length(away), 1e-6);
  // Facing the robot but behind a wall: no line of sight, no reaction.
  auto walled = encounter("{start: [5, 2], heading: 3.5, behaviour: stand, reaction: curious}",
                          "orca", "stop", 5, "  walls:\n    - [[3, -1], [3, 4]]\n");
  EXPECT_LT(path_length(walled), 1e-6);
  // Beyond the vision range: none either.
  auto far = encounter("{start: [5, 2], heading: 3.5, behaviour: stand, reaction: curious, "
                       "attributes: {vision_range: 3}}", "orca", "stop", 5);
  EXPECT_LT(path_length(far), 1e-6);
}

TEST(Reaction, FieldOfViewGeometry) {
  agents::Perception p;  // 120 degrees, 6 m
  sim::StaticMap map;
  EXPECT_TRUE(agents::sees({0, 0}, 0, {3, 1}, p, map));
  EXPECT_FALSE(agents::sees({0, 0}, 0, {-3, 0}, p, map));
  EXPECT_FALSE(agents::sees({0, 0}, 0, {1, 2}, p, map));  // 63 degrees off the heading
  EXPECT_FALSE(agents::sees({0, 0}, 0, {7, 0}, p, map));
  map.walls.push_back({{{1, -1}, {1, 1}}});
  EXPECT_FALSE(agents::sees({0, 0}, 0, {3, 0}, p, map));
}

TEST(Reaction, UnknownReactionListsKnownOnes) {
  try {
    auto s = scenarios::load_scenario_text(
        scenario_yaml("  people:\n    - {start: [1, 1], reaction: angry}\n"), "bad.yaml");
    agents::Crowd crowd(s, 0);
    FAIL();
  } catch (const InputError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("angry"), std::string::npos) << what;
    EXPECT_NE(what.find("threatening"), std::string::npos) << what;
    EXPECT_EQ(e.where().line, 10);
  }
}

}  // namespace
}  // namespace socnav
