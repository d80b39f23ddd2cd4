// Annotator, visibility and DPO pair tests: what the dialog says must follow from the true state,
// only visible people are described, wording varies with the seed but never the facts.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "agents/action.h"
#include "scenarios/scenario.h"
#include "sim/dataset/annotator.h"
#include "sim/dataset/dpo.h"
#include "agents/perception/visibility.h"

namespace socnav::sim::dataset {
namespace {

// A 20 m x 6 m sidewalk with one wall across at x = 10, robot at the origin facing +x.
scenarios::Scenario corridor() {
  return scenarios::load_scenario_text(R"(
format: socnav/scenario@1
name: annotator_test
map:
  surface: sidewalk
  walls:
    - [[10, -3], [10, 3]]
robot:
  start: [0, 0, 0]
  goal: [9, 0]
crowd:
  model: simple
  people: []
)", "annotator_test.yaml");
}

PersonAttributes attrs(const char* shirt, bool hat = false) {
  PersonAttributes a;
  a.shirt_name = shirt;
  a.hat = hat;
  a.hat_colour = {25, 25, 25};  // black
  return a;
}

Snapshot snapshot_with(std::vector<std::pair<Vec2, Vec2>> people, std::vector<PersonAttributes> a) {
  Snapshot s;
  s.robot.pose = {0, 0, 0};
  s.robot.v = 0.6;
  for (size_t i = 0; i < people.size(); ++i) {
    PersonState p;
    p.id = static_cast<int>(i);
    p.position = people[i].first;
    p.velocity = people[i].second;
    s.people.push_back(p);
  }
  s.attributes = std::move(a);
  return s;
}

std::vector<int> ids(const std::vector<VisiblePerson>& v) {
  std::vector<int> out;
  for (const auto& p : v) out.push_back(p.id);
  return out;
}

TEST(Annotator, CompassWordsAreRobotFrame) {
  EXPECT_EQ(compass_word(0), "north");
  EXPECT_EQ(compass_word(M_PI / 2), "west");
  EXPECT_EQ(compass_word(-M_PI / 2), "east");
  EXPECT_EQ(compass_word(M_PI), "south");
  EXPECT_EQ(compass_word(M_PI / 4), "northwest");
  EXPECT_EQ(compass_word(-3 * M_PI / 4), "southeast");
  EXPECT_EQ(crowd_density_word(0), "very low");
  EXPECT_EQ(crowd_density_word(3), "low");
  EXPECT_EQ(crowd_density_word(5), "medium");
  EXPECT_EQ(crowd_density_word(9), "high");
  EXPECT_EQ(distance_word(1.0), "close");
  EXPECT_EQ(distance_word(3.0), "moderate");
  EXPECT_EQ(distance_word(8.0), "far");
  EXPECT_EQ(colour_name({20, 20, 20}), "black");
  EXPECT_EQ(colour_name({210, 40, 35}), "red");
}

TEST(Visibility, FieldOfViewWallsAndOcclusion) {
  auto scenario = corridor();
  // 0 ahead, 1 behind, 2 beyond the wall, 3 far to the side (outside 90 deg FOV),
  // 4 hidden behind 0, 5 ahead-left in view.
  auto snap = snapshot_with({{{3, 0}, {0, 0}},
                             {{-3, 0}, {0, 0}},
                             {{12, 0}, {0, 0}},
                             {{1, 2.5}, {0, 0}},
                             {{6, 0.05}, {0, 0}},
                             {{4, 2}, {0, 0}}},
                            std::vector<PersonAttributes>(6, attrs("red")));
  EXPECT_EQ(ids(visible_by_geometry(snap, scenario)), (std::vector<int>{0, 5}));
  snap.people[0].active = false;  // the occluder leaves: person 4 shows
  EXPECT_EQ(ids(visible_by_geometry(snap, scenario)), (std::vector<int>{4, 5}));
  // From an id image: pixel counts decide (a sliver below min_pixels is not visible).
  snap.people[0].active = true;
  EXPECT_EQ(ids(visible_from_pixel_counts(snap, {500, 0, 0, 10, 0, 120})), (std::vector<int>{0, 5}));
}

TEST(Annotator, FactsFollowTheState) {
  auto scenario = corridor();
  // 0: close ahead, walking toward the robot (blocks the path). 1: far left, walking left->right
  // across the robot's path. 2: behind the robot (not visible, must not be described).
  auto snap = snapshot_with({{{1.8, 0.1}, {-1.0, 0}}, {{5, 3}, {0, -2.0}}, {{-2, 0}, {0, 0}}},
                            {attrs("red", true), attrs("green"), attrs("purple")});
  auto visible = visible_by_geometry(snap, scenario);
  ASSERT_EQ(ids(visible), (std::vector<int>{0, 1}));
  SceneFacts f = scene_facts(snap, scenario, visible, {});
  EXPECT_EQ(f.setting, "on a sidewalk");
  EXPECT_TRUE(f.robot_moving);
  EXPECT_EQ(f.density, "low");
  ASSERT_EQ(f.people.size(), 2u);
  const PersonFacts& near = f.people[0];
  EXPECT_EQ(near.id, 0);
  EXPECT_EQ(near.side, "ahead");
  EXPECT_EQ(near.distance_word, "close");
  EXPECT_EQ(near.heading_compass, "south");
  EXPECT_EQ(near.speed_word, "moderate");
  EXPECT_EQ(near.hat, "black");
  EXPECT_TRUE(near.in_path);
  EXPECT_EQ(f.blocker, 0);
  const PersonFacts& far = f.people[1];
  EXPECT_EQ(far.side, "left");
  EXPECT_EQ(far.distance_word, "far");
  EXPECT_EQ(far.speed_word, "fast");
  EXPECT_EQ(far.from_compass, "northwest");
  EXPECT_EQ(far.to_compass, "northeast");
  EXPECT_EQ(far.intent, Intent::kCrossLeftRight);

  agents::Action stop{agents::Maneuver::kStop, agents::Speed::kNone, ""};
  AnnotatorOptions fixed;
  fixed.vary_wording = false;
  Dialog d = annotate(f, stop, 1, fixed);
  EXPECT_EQ(d.turns[0].question, "What do you perceive from the image?");
  EXPECT_EQ(d.turns[3].question, "What should the robot do?");
  EXPECT_EQ(d.turns[0].answer,
            "The robot is moving forward on a sidewalk with a low crowd density. There are two "
            "humans: a person wearing a red shirt and a black hat, close straight ahead, moving "
            "from the north to the south at a moderate speed; and a person wearing a green shirt, far on the "
            "left, moving from the northwest to the northeast at a fast speed.");
  EXPECT_NE(d.turns[1].answer.find("cross in front of the robot from left to right"), std::string::npos);
  EXPECT_NE(d.turns[2].answer.find("so the path ahead is blocked"), std::string::npos);
  EXPECT_EQ(d.turns[3].answer, "The robot should stop, wait for clear path.");
  EXPECT_EQ(agents::parse_action(d.turns[3].answer).action, stop);
  for (const Turn& t : d.turns) EXPECT_EQ(t.answer.find("purple"), std::string::npos) << t.answer;
}

TEST(Annotator, WordingVariesWithSeedButNotFacts) {
  auto scenario = corridor();
  auto snap = snapshot_with({{{3, -1}, {0, 0.8}}}, {attrs("blue")});
  SceneFacts f = scene_facts(snap, scenario, visible_by_geometry(snap, scenario), {});
  agents::Action go{agents::Maneuver::kContinueForward, agents::Speed::kModerate, ""};
  std::set<std::string> perceptions;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    Dialog d = annotate(f, go, seed);
    perceptions.insert(d.turns[0].answer);
    EXPECT_NE(d.turns[0].answer.find("blue shirt"), std::string::npos);
    EXPECT_NE(d.turns[0].answer.find("one human"), std::string::npos);
    EXPECT_EQ(d.turns[3].answer, "The robot should continue moving forward at a moderate speed.");
    // Same seed, same text.
    EXPECT_EQ(annotate(f, go, seed).turns[4].answer, d.turns[4].answer);
  }
  EXPECT_GE(perceptions.size(), 3u);
}

TEST(Annotator, EmptySceneSaysSo) {
  auto scenario = corridor();
  auto snap = snapshot_with({}, {});
  snap.robot.v = 0;
  AnnotatorOptions fixed;
  fixed.vary_wording = false;
  Dialog d = annotate(scene_facts(snap, scenario, {}, fixed),
                      {agents::Maneuver::kContinueForward, agents::Speed::kFast, ""}, 0, fixed);
  EXPECT_EQ(d.turns[0].answer,
            "The robot is stopped on a sidewalk with a very low crowd density. There are no "
            "humans in view.");
  EXPECT_NE(d.turns[4].answer.find("fast speed"), std::string::npos);
}

TEST(Dpo, SwappedActionsAreLocalOpposites) {
  using agents::Maneuver;
  using agents::Speed;
  Rng rng(3);
  EXPECT_EQ(swapped_action({Maneuver::kStop, Speed::kNone, ""}, rng).maneuver, Maneuver::kContinueForward);
  EXPECT_EQ(swapped_action({Maneuver::kTurnLeft, Speed::kSlow, ""}, rng),
            (agents::Action{Maneuver::kTurnRight, Speed::kSlow, ""}));
  EXPECT_EQ(swapped_action({Maneuver::kVeerRight, Speed::kModerate, ""}, rng).maneuver, Maneuver::kVeerLeft);
  std::set<std::string> forward_rejections;
  for (int i = 0; i < 40; ++i) {
    agents::Action chosen{Maneuver::kContinueForward, Speed::kSlow, ""};
    agents::Action r = swapped_action(chosen, rng);
    EXPECT_NE(r, chosen);
    forward_rejections.insert(agents::format_action(r));
  }
  // Forward motion is rejected either as "stop" or with the opposite speed.
  EXPECT_EQ(forward_rejections, (std::set<std::string>{
                                    "The robot should stop, wait for clear path.",
                                    "The robot should continue moving forward at a fast speed."}));
  for (const agents::Action& a : agents::all_actions()) {
    agents::Action r = swapped_action(a, rng);
    EXPECT_NE(agents::parse_action(agents::format_action(r)).action, a) << agents::format_action(a);
  }
}

TEST(Dpo, OneFactSwappedInText) {
  Rng rng(1);
  auto r = swap_one_fact("There is one human, close on the left.", rng);
  ASSERT_TRUE(r);
  EXPECT_NE(*r, "There is one human, close on the left.");
  std::set<std::string> seen;
  for (int i = 0; i < 60; ++i) seen.insert(*swap_one_fact("There is one human, close on the left.", rng));
  EXPECT_EQ(seen, (std::set<std::string>{"There are two humans, close on the left.",
                                         "There is one human, far on the left.",
                                         "There is one human, close on the right."}));
  EXPECT_EQ(*swap_one_fact("Left side.", rng), "Right side.");  // keeps the capital
  EXPECT_EQ(*swap_one_fact("toward the northwest", rng), "toward the northeast");
  const std::string count = *swap_one_fact("There are three humans", rng);
  EXPECT_TRUE(count == "There are two humans" || count == "There are four humans") << count;
  EXPECT_FALSE(swap_one_fact("The robot should yield to the person.", rng));
  EXPECT_FALSE(swap_one_fact("", rng));
}

TEST(Dpo, TurnsForActionOrAllQuestions) {
  auto scenario = corridor();
  auto snap = snapshot_with({{{2.5, 0.5}, {0, 0}}}, {attrs("yellow")});
  SceneFacts f = scene_facts(snap, scenario, visible_by_geometry(snap, scenario), {});
  Dialog d = annotate(f, {agents::Maneuver::kVeerLeft, agents::Speed::kSlow, ""}, 5);
  auto action_only = dpo_turns(d, DpoScope::kAction, 9);
  ASSERT_EQ(action_only.size(), 1u);
  EXPECT_EQ(action_only[0].human, "<image>\nWhat should the robot do?");
  EXPECT_EQ(action_only[0].chosen, "The robot should move slightly to the left at a slow speed.");
  EXPECT_EQ(action_only[0].rejected, "The robot should move slightly to the right at a slow speed.");
  auto all = dpo_turns(d, DpoScope::kAll, 9);
  ASSERT_GE(all.size(), 4u);
  EXPECT_EQ(all[0].human.rfind("<image>\n", 0), 0u);
  for (size_t i = 1; i < all.size(); ++i) EXPECT_EQ(all[i].human.find("<image>"), std::string::npos);
  for (const auto& t : all) EXPECT_NE(t.chosen, t.rejected);
}

}  // namespace
}  // namespace socnav::sim::dataset
