// Closed-loop tests of every behaviour, group formation, spawn block, source and sink.
#include <gtest/gtest.h>

#include <limits>

#include "crowd_test_util.h"

namespace socnav {
namespace {

using crowd_test::dist;
using crowd_test::run;
using crowd_test::scenario_yaml;

const std::string kFixed = "  attributes: {radius: 0.25, preferred_speed: 1.2}\n";

TEST(Behaviour, WaypointsOnceEndsAtTheLastPoint) {
  auto r = run(scenario_yaml("  model: sfm\n" + kFixed +
                             "  people:\n    - {start: [0, 0], behaviour: {type: waypoints, "
                             "waypoints: [[4, 0], [4, 4]]}}\n"));
  EXPECT_LT(dist(r.log.steps.back().people[0].position, {4, 4}), 0.35);
  EXPECT_LT(r.log.steps.back().people[0].velocity.norm(), 0.1);
}

TEST(Behaviour, WaypointsLoopComesBack) {
  auto r = run(scenario_yaml("  model: orca\n" + kFixed +
                             "  people:\n    - {start: [0, 0], behaviour: {type: waypoints, "
                             "waypoints: [[3, 0], [0, 0]], loop: true}}\n"));
  int visits_far = 0, visits_home = 0;
  bool far = false;
  for (const auto& s : r.log.steps) {
    double x = s.people[0].position.x();
    if (!far && x > 2.7) { far = true; ++visits_far; }
    if (far && x < 0.3) { far = false; ++visits_home; }
  }
  EXPECT_GE(visits_far, 2);
  EXPECT_GE(visits_home, 1);
}

TEST(Behaviour, StandStaysPutFacingItsHeading) {
  auto r = run(scenario_yaml("  model: sfm\n" + kFixed +
                             "  people:\n    - {start: [1, 1], behaviour: {type: stand, heading: 1.0}}\n"));
  EXPECT_LT(dist(r.log.steps.back().people[0].position, {1, 1}), 1e-3);
  EXPECT_NEAR(r.log.steps.back().people[0].heading, 1.0, 1e-9);
}

TEST(Behaviour, WanderMovesAroundInsideItsRegion) {
  auto r = run(scenario_yaml("  model: orca\n" + kFixed +
                             "  people:\n    - {start: [1, 1], behaviour: {type: wander, region: "
                             "[[0, 0], [4, 0], [4, 3], [0, 3]], pause: [0, 0.5]}}\n",
                             "[-15, -15, 0]", "[-14, -15]", 20));
  double path = 0;
  for (size_t k = 1; k < r.log.steps.size(); ++k) {
    const auto& p = r.log.steps[k].people[0].position;
    path += dist(p, r.log.steps[k - 1].people[0].position);
    EXPECT_GE(p.x(), -0.05);
    EXPECT_LE(p.x(), 4.05);
    EXPECT_GE(p.y(), -0.05);
    EXPECT_LE(p.y(), 3.05);
  }
  EXPECT_GT(path, 8.0) << "a wanderer keeps picking new goals";
}

TEST(Behaviour, QueueServesInOrderAndOthersStepForward) {
  const std::string q = "{type: queue, head: [5, 0], direction: [-1, 0], spacing: 0.8, "
                        "service_time: 2, exit: [5, 4]}";
  auto r = run(scenario_yaml("  model: orca\n" + kFixed + "  people:\n"
                             "    - {start: [2, 0], behaviour: " + q + "}\n"
                             "    - {start: [1, 0], behaviour: " + q + "}\n"
                             "    - {start: [0, 0], behaviour: " + q + "}\n",
                             "[-15, -15, 0]", "[-14, -15]", 16));
  // At t = 4 s everyone stands in line: 5.0, 4.2, 3.4 (the first is being served till ~6 s).
  const auto& early = r.log.steps[static_cast<size_t>(4.0 / 0.05)];
  EXPECT_LT(dist(early.people[0].position, {5.0, 0}), 0.35);
  EXPECT_LT(dist(early.people[1].position, {4.2, 0}), 0.35);
  EXPECT_LT(dist(early.people[2].position, {3.4, 0}), 0.35);
  // Each is served for 2 s and leaves for the exit; in the end all three have gone there.
  const auto& last = r.log.steps.back();
  for (int i = 0; i < 3; ++i) EXPECT_LT(dist(last.people[i].position, {5, 4}), 1.5) << i;
  // The first left before the second, the second before the third.
  auto left_at = [&](int i) {
    for (const auto& s : r.log.steps)
      if (s.people[i].position.y() > 1.0) return s.t;
    return 1e9;
  };
  EXPECT_LT(left_at(0), left_at(1));
  EXPECT_LT(left_at(1), left_at(2));
}

TEST(Group, WalkKeepsSideBySideFormation) {
  auto r = run(scenario_yaml("  model: sfm\n" + kFixed +
                             "  people:\n"
                             "    - {start: [0, -0.8], group: 0}\n"
                             "    - {start: [0, 0], group: 0}\n"
                             "    - {start: [0, 0.8], group: 0}\n"
                             "  groups:\n    - {formation: walk, waypoints: [[12, 0]]}\n",
                             "[-15, -15, 0]", "[-14, -15]", 10));
  for (const auto& s : r.log.steps) {
    if (s.t < 1.0 || s.people[1].position.x() > 10) continue;
    // Side by side: along the direction of travel (x) they stay level; across it, spaced.
    double xmin = 1e9, xmax = -1e9;
    for (const auto& p : s.people) {
      xmin = std::min(xmin, p.position.x());
      xmax = std::max(xmax, p.position.x());
    }
    EXPECT_LT(xmax - xmin, 0.5) << "t=" << s.t;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) {
        double d = dist(s.people[a].position, s.people[b].position);
        EXPECT_GT(d, 0.5) << "t=" << s.t;
        EXPECT_LT(d, 2.0) << "t=" << s.t;
      }
  }
  EXPECT_GT(r.log.steps.back().people[1].position.x(), 9.0) << "the group walked on";
}

class Conversation : public ::testing::TestWithParam<std::string> {};

TEST_P(Conversation, PassersByKeepOutOfTheOSpace) {
  auto r = run(scenario_yaml("  model: " + GetParam() + "\n" + kFixed +
                             "  people:\n"
                             "    - {start: [5, 0.7], group: 0}\n"
                             "    - {start: [4.4, -0.35], group: 0}\n"
                             "    - {start: [5.6, -0.35], group: 0}\n"
                             "    - {start: [0, 0.3], behaviour: {type: waypoints, waypoints: [[10, 0.3]]}}\n"
                             "  groups:\n    - {formation: conversation, centre: [5, 0], radius: 0.7}\n",
                             "[-15, -15, 0]", "[-14, -15]", 14));
  double closest = 1e9;
  for (const auto& s : r.log.steps) {
    closest = std::min(closest, dist(s.people[3].position, {5, 0}));
    for (int m = 0; m < 3; ++m) {
      // Members hold their places on the circle and face the centre.
      EXPECT_NEAR(dist(s.people[m].position, {5, 0}), 0.7, 0.2) << "member " << m << " t=" << s.t;
    }
  }
  const auto& last = r.log.steps.back();
  for (int m = 0; m < 3; ++m) {
    sim::Vec2 to = sim::Vec2(5, 0) - last.people[m].position;
    EXPECT_NEAR(sim::wrap_angle(last.people[m].heading - std::atan2(to.y(), to.x())), 0, 0.05);
  }
  // Passers-by go round the whole formation: the members stand 0.7 m from the centre.
  EXPECT_GT(closest, 0.7 + 0.25) << "the passer cut through the conversation";
  EXPECT_GT(last.people[3].position.x(), 8.0) << "the passer got around";
}

INSTANTIATE_TEST_SUITE_P(Models, Conversation, ::testing::Values("sfm", "orca"));

TEST(Spawn, CountPlacesEveryoneFreeAndInside) {
  auto r = run(scenario_yaml("  model: orca\n" + kFixed +
                             "  spawns:\n    - {region: [[0, 0], [6, 0], [6, 4], [0, 4]], count: 20, "
                             "behaviour: stand}\n",
                             "[3, 2, 0]", "[3.5, 2]", 1,
                             "  walls:\n    - [[0, 2], [2, 2]]\n"));
  const auto& first = r.log.steps.front().people;
  ASSERT_EQ(first.size(), 20u);
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_TRUE(sim::point_in_polygon(first[i].position, {{0, 0}, {6, 0}, {6, 4}, {0, 4}}));
    EXPECT_GE(sim::distance_to_segment(first[i].position, {{0, 2}, {2, 2}}), 0.25 - 0.02);
    EXPECT_GE(dist(first[i].position, {3, 2}), 0.55 - 0.05) << "overlaps the robot";
    for (size_t j = i + 1; j < first.size(); ++j)
      EXPECT_GE(dist(first[i].position, first[j].position), 0.5 - 0.02);
  }
}

TEST(Spawn, DensityGivesPeoplePerSquareMetre) {
  auto s = scenarios::load_scenario_text(
      scenario_yaml("  model: sfm\n" + kFixed +
                    "  spawns:\n    - {region: [[0, 0], [10, 0], [10, 5], [0, 5]], density: 0.3, "
                    "behaviour: {type: wander}}\n"),
      "t.yaml");
  agents::Crowd crowd(s, 3);
  EXPECT_EQ(crowd.initial_people().size(), 15u);
}

TEST(Spawn, TooCrowdedRegionIsAnInputError) {
  auto s = scenarios::load_scenario_text(
      scenario_yaml("  spawns:\n    - {region: [[0, 0], [1, 0], [1, 1], [0, 1]], count: 30}\n"),
      "t.yaml");
  try {
    agents::Crowd crowd(s, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too small or too crowded"), std::string::npos) << e.what();
    EXPECT_GT(e.where().line, 0);
  }
}

TEST(Source, SpawnsOverTimeAndTheSinkRemovesThem) {
  auto r = run(scenario_yaml("  model: orca\n" + kFixed +
                             "  spawns:\n    - {type: source, region: [[0, -1], [1, -1], [1, 1], [0, 1]], "
                             "rate: 1.0, max: 4, sink: [[8, -1], [9, -1], [9, 1], [8, 1]]}\n",
                             "[-15, -15, 0]", "[-14, -15]", 30));
  ASSERT_EQ(r.log.steps.front().people.size(), 4u);
  size_t most = 0, reached_sink = 0;
  std::vector<bool> was(4, false);
  int activations = 0;
  for (const auto& s : r.log.steps) {
    size_t active = 0;
    for (size_t i = 0; i < 4; ++i) {
      const auto& p = s.people[i];
      if (p.active) ++active;
      if (p.active && !was[i]) {
        ++activations;
        EXPECT_LT(p.position.x(), 1.01) << "appears in the source region";
      }
      if (!p.active && was[i]) {
        ++reached_sink;
        EXPECT_GT(p.position.x(), 7.5) << "removed only at the sink";
      }
      was[i] = p.active;
    }
    most = std::max(most, active);
  }
  EXPECT_LE(most, 4u);
  EXPECT_GE(reached_sink, 4u);
  EXPECT_GT(activations, 4) << "freed slots are reused";
}

}  // namespace
}  // namespace socnav
