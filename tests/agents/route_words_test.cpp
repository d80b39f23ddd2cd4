// The observation sentences (agents/planning/route_words.h): the route's length and direction
// relative to the robot's heading, and its speed, in the words the dataset and the esocialnav
// policy both write.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/planning/route_words.h"
#include "model/train/train_config.h"

namespace socnav::agents {
namespace {

// An L-shaped corridor, 2 m wide: 20 m east along y = 0, then north along x = 20 to y = 10.
sim::StaticMap l_corridor() {
  sim::StaticMap m;
  auto wall = [&](double x0, double y0, double x1, double y1) {
    sim::Wall w;
    w.segment = {{x0, y0}, {x1, y1}};
    m.walls.push_back(w);
  };
  wall(-1, -1, 21, -1);
  wall(21, -1, 21, 11);
  wall(-1, 1, 19, 1);
  wall(19, 1, 19, 11);
  wall(-1, -1, -1, 1);
  wall(19, 11, 21, 11);
  return m;
}

RouteField l_route(const sim::StaticMap& map) { return RouteField(map, {20, 10}, 0.35, {{0, 0}}); }

std::string metres(const RouteField& route, sim::Vec2 p) {
  return std::to_string(std::lround(route.cost_to_go(p))) + " m away";
}

TEST(RouteWords, DirectionIsRelativeToTheRobotsHeading) {
  sim::StaticMap hall;  // open floor: the route to a goal 12 m east is the straight line
  const RouteField route(hall, {12, 0}, 0.35, {{0, 0}});
  const std::string start = "The goal is 12 m away along the route, which leads ";
  EXPECT_EQ(route_sentence(route, {0, 0, 0}), start + "straight ahead.");
  EXPECT_EQ(route_sentence(route, {0, 0, M_PI / 2}), start + "90 degrees to the right.");
  EXPECT_EQ(route_sentence(route, {0, 0, -M_PI / 6}), start + "30 degrees to the left.");
  EXPECT_EQ(route_sentence(route, {0, 0, M_PI}), start + "straight behind.");
  EXPECT_EQ(route_sentence(route, {11.8, 0, 0}),
            "The goal is less than 1 m away along the route, which leads straight ahead.");
}

TEST(RouteWords, LengthAndDirectionFollowTheRouteNotTheStraightLine) {
  const sim::StaticMap map = l_corridor();
  const RouteField route = l_route(map);
  // The route is the corridor's length (about 30 m), not the 22 m straight line.
  EXPECT_GT(route.cost_to_go({0, 0}), 28.0);
  EXPECT_LT(route.cost_to_go({0, 0}), 30.5);
  EXPECT_EQ(route_sentence(route, {0, 0, 0}).rfind("The goal is " + metres(route, {0, 0}), 0), 0u);
  // At the corner facing east, the route turns left (north), though the goal's straight line
  // would say about the same.
  const std::string corner = route_sentence(route, {20, 0, 0});
  EXPECT_NE(corner.find("degrees to the left"), std::string::npos) << corner;
  const std::string wrong_way = route_sentence(route, {20, 0, M_PI});
  EXPECT_NE(wrong_way.find("degrees to the right"), std::string::npos) << wrong_way;
}

TEST(RouteWords, SpeedAndKinds) {
  EXPECT_EQ(speed_sentence(0.63), "The robot is moving at 0.6 m/s.");
  EXPECT_EQ(speed_sentence(0.01), "The robot is standing still.");
  EXPECT_EQ(speed_sentence(-0.3), "The robot is backing up at 0.3 m/s.");
  scenarios::Scenario scenario;
  scenario.map = l_corridor();
  const RouteField route = l_route(scenario.map);
  sim::Snapshot snap;
  snap.robot.pose = {0, 0, 0};
  snap.robot.v = 0.5;
  EXPECT_EQ(observation_text({"speed", "route"}, route, snap, scenario),
            route_sentence(route, snap.robot.pose) + " The robot is moving at 0.5 m/s.");
  EXPECT_EQ(observation_text({"speed"}, route, snap, scenario), "The robot is moving at 0.5 m/s.");
  EXPECT_EQ(observation_text({}, route, snap, scenario), "");
  EXPECT_EQ(observation_text({"people"}, route, snap, scenario), "Nobody is in view.");
  EXPECT_THROW(check_observation_kinds({"route", "smell"}), std::invalid_argument);
  EXPECT_THROW(check_observation_kinds({"route", "route"}), std::invalid_argument);
  EXPECT_THROW(check_observation_kinds({"route", "route_around_people"}), std::invalid_argument);
  EXPECT_NO_THROW(check_observation_kinds({"route", "speed", "people"}));
  EXPECT_NO_THROW(check_observation_kinds({"route_around_people", "speed", "people"}));
  // The trainer's copy of the list (model/ cannot include agents/) is the same.
  EXPECT_EQ(observation_kinds(), std::vector<std::string>(std::begin(model::train::kTrainObservationKinds),
                                                          std::end(model::train::kTrainObservationKinds)));
}

sim::PersonState walker(int id, sim::Vec2 at, sim::Vec2 velocity) {
  sim::PersonState p;
  p.id = id;
  p.position = at;
  p.velocity = velocity;
  return p;
}

// The people sentence: the nearest people the camera shows, nearest first, where they are and
// how they walk relative to the robot; people out of view (behind, or round the corner) are not
// said, and at most kMaxPeopleSaid are.
TEST(RouteWords, PeopleSayWhereTheVisiblePeopleAreAndHowTheyMove) {
  scenarios::Scenario scenario;
  scenario.map = l_corridor();
  sim::Snapshot snap;
  snap.robot.pose = {2, 0, 0};
  auto add = [&](sim::Vec2 at, sim::Vec2 v) {
    snap.people.push_back(walker(static_cast<int>(snap.people.size()), at, v));
    snap.attributes.push_back({});
  };
  add({8, 0.2}, {-1.0, 0.0});   // 6 m ahead, walking at the robot
  add({5, 0.9}, {0.0, 0.0});    // 3 m ahead on the left (17 degrees), standing
  add({0, 0}, {1.0, 0.0});      // behind: not seen
  add({20, 8}, {0.0, -1.0});    // round the corner: not seen
  EXPECT_EQ(people_sentence(snap, scenario),
            "A person 3 m ahead on the left is standing. A person 6 m ahead is walking toward the "
            "robot.");
  snap.people[1].velocity = {0.0, -0.8};  // now crossing the robot's path to its right
  snap.people[0].velocity = {1.2, 0.0};   // and walking away
  EXPECT_EQ(people_sentence(snap, scenario),
            "A person 3 m ahead on the left is crossing to the right. A person 6 m ahead is "
            "walking away.");
  for (int i = 0; i < 4; ++i) add({10.0 + i, -0.5}, {0.0, 0.0});
  const std::string many = people_sentence(snap, scenario);
  size_t said = 0;
  for (size_t at = many.find("A person"); at != std::string::npos; at = many.find("A person", at + 1)) ++said;
  EXPECT_EQ(said, static_cast<size_t>(kMaxPeopleSaid)) << many;
}

// route_around_people: the route sentence measured round the standing group the camera shows.
// With the group in view the route leads round it; out of view (the robot facing away), or
// walking on, the sentence is the plain route's.
TEST(RouteWords, RouteAroundPeopleLeadsRoundAStandingGroupInView) {
  scenarios::Scenario scenario;  // open floor, goal 8 m east, a group of three standing on the way
  scenario.robot.goal = {8, 0};
  const RouteField route(scenario.map, scenario.robot.goal, 0.35, {{0, 0}});
  sim::Snapshot snap;
  snap.robot.pose = {0, 0, 0};
  snap.robot.radius = 0.3;
  for (sim::Vec2 at : {sim::Vec2{4, 0.8}, sim::Vec2{4, -0.8}, sim::Vec2{5.2, 0}}) {
    snap.people.push_back(walker(static_cast<int>(snap.people.size()), at, {0, 0}));
    snap.people.back().group = 0;
    snap.attributes.push_back({});
  }
  const std::string plain = observation_text({"route"}, route, snap, scenario);
  const std::string around = observation_text({"route_around_people"}, route, snap, scenario);
  EXPECT_EQ(plain, "The goal is 8 m away along the route, which leads straight ahead.");
  EXPECT_NE(around.find("degrees to the"), std::string::npos) << around;

  snap.robot.pose = {0, 0, M_PI};  // facing away: the group is out of view
  EXPECT_EQ(observation_text({"route_around_people"}, route, snap, scenario),
            observation_text({"route"}, route, snap, scenario));
  snap.robot.pose = {0, 0, 0};
  for (auto& p : snap.people) p.velocity = {0, 1.0};  // walking on: nothing to go round
  EXPECT_EQ(observation_text({"route_around_people"}, route, snap, scenario), plain);
}

}  // namespace
}  // namespace socnav::agents
