// Trajectory replay from CSV (ETH/UCY / TrajNet layout) and its loader's errors.
#include <gtest/gtest.h>

#include "agents/crowd/tracks.h"
#include "crowd_test_util.h"

namespace socnav {
namespace {

using crowd_test::dist;
using crowd_test::run;
using crowd_test::scenario_yaml;

TEST(Tracks, ParsesCommaTabAndSpaceLayouts) {
  auto a = agents::parse_tracks("frame,id,x,y\n0,1,0.0,0.0\n10,1,1.0,0.5\n0,2,5,5\n", "a.csv");
  ASSERT_EQ(a.by_id.size(), 2u);
  EXPECT_EQ(a.by_id.at(1).size(), 2u);
  EXPECT_DOUBLE_EQ(a.by_id.at(1)[1].position.y(), 0.5);
  auto b = agents::parse_tracks("# ETH\n780.0\t1.0\t8.46\t3.59\n790.0\t1.0\t9.57\t3.79\n", "b.txt");
  EXPECT_DOUBLE_EQ(b.first_time, 780.0);
  auto c = agents::parse_tracks("0 7 1 2\n1 7 2 2\n", "c.txt");
  sim::Vec2 p, v;
  ASSERT_TRUE(agents::track_state(c.by_id.at(7), 0.5, 0.4, p, v));
  EXPECT_DOUBLE_EQ(p.x(), 1.5);
  EXPECT_DOUBLE_EQ(v.x(), 2.5);  // 1 m per 0.4 s
  EXPECT_FALSE(agents::track_state(c.by_id.at(7), 1.5, 0.4, p, v));
}

void expect_error(const std::string& text, int line, int column, const std::string& needle) {
  try {
    agents::parse_tracks(text, "broken.csv");
    FAIL() << "expected an error about " << needle;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "broken.csv");
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, column) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Tracks, BrokenFilesNameLineAndColumn) {
  expect_error("t,id,x,y\n0,1,2\n", 2, 6, "expected 4 fields");
  expect_error("0,1,2,3,4\n", 1, 9, "expected 4 fields");
  expect_error("0,1,2,3\n1,1,abc,3\n", 2, 5, "for x");
  expect_error("0,1,2,3\n1,1.5,2,3\n", 2, 3, "whole-number id");
  expect_error("0,1,2,3\n0,1,2,4\n", 2, 1, "does not come after");
  expect_error("0 1 2 nan\n", 1, 7, "for y");
  expect_error("# only a comment\n", 1, 1, "no track rows");
}

TEST(Tracks, MissingFileIsAnInputError) {
  auto yaml = scenario_yaml("  people:\n    - {behaviour: {type: replay, file: nope.csv, id: 1}}\n");
  try {
    auto s = scenarios::load_scenario_text(yaml, SOCNAV_SOURCE_DIR "/tests/data/crowd/x.yaml");
    agents::Crowd crowd(s, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such track file"), std::string::npos) << e.what();
  }
}

TEST(Tracks, BrokenFileThroughAScenarioExitsWithItsLocation) {
  auto yaml = scenario_yaml("  people:\n    - {behaviour: {type: replay, file: broken_tracks.csv, id: 1}}\n");
  try {
    auto s = scenarios::load_scenario_text(yaml, SOCNAV_SOURCE_DIR "/tests/data/crowd/x.yaml");
    agents::Crowd crowd(s, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.where().file.find("broken_tracks.csv"), std::string::npos);
    EXPECT_EQ(e.where().line, 3);
  }
}

// tests/data/crowd/tracks.csv: id 1 walks (0,0) -> (8,0) over frames 0..200 (0.04 s per frame,
// 8 s); id 2 appears at frame 50 and leaves at frame 150.
std::string replay_yaml(const std::string& extra, const std::string& robot = "[-15, -15, 0]") {
  return scenario_yaml("  model: orca\n  people:\n"
                       "    - {behaviour: {type: replay, file: tracks.csv, id: 1, frame_period: 0.04" +
                           extra + "}}\n"
                       "    - {behaviour: {type: replay, file: tracks.csv, id: 2, frame_period: 0.04}}\n",
                       robot, robot == "[-15, -15, 0]" ? "[-14, -15]" : "[4.6, 0.8]", 9);
}

TEST(Replay, FollowsTheRecordedTracks) {
  auto r = run(replay_yaml(""));
  for (const auto& s : r.log.steps) {
    if (s.t <= 8.0 + 1e-9) {
      EXPECT_NEAR(s.people[0].position.x(), s.t, 1e-9) << "t=" << s.t;
      EXPECT_NEAR(s.people[0].position.y(), 0.0, 1e-9);
    }
    const bool present = s.t >= 2.0 - 1e-9 && s.t <= 6.0 + 1e-9;
    EXPECT_EQ(s.people[1].active, present) << "t=" << s.t;
  }
  EXPECT_FALSE(r.log.steps.back().people[0].active) << "gone after its track ends";
}

TEST(Replay, SwitchesToTheCrowdModelWhenTheRobotComesClose) {
  // The robot stands on the track at x = 4: the replayed person hands over and walks around it.
  auto r = run(replay_yaml(", switch_distance: 2.0", "[4, 0, 3.14]"));
  double closest = 1e9;
  bool left_track = false;
  for (const auto& s : r.log.steps) {
    closest = std::min(closest, dist(s.people[0].position, {4, 0}));
    left_track = left_track || std::abs(s.people[0].position.y()) > 0.05;
  }
  EXPECT_TRUE(left_track);
  EXPECT_GT(closest, 0.5);
}

}  // namespace
}  // namespace socnav
