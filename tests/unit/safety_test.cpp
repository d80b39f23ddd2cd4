// robot.safety: evade. The layer alone (a person walking at a stopped robot, walls, people
// moving off), in an episode (the stop policy in frontal_approach is walked into without it and
// not with it), its metric, and the YAML forms and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "agents/planning/safety.h"
#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "tests/unit/canonical_text.h"

namespace socnav {
namespace {

using agents::PredictedPerson;
using agents::SafetyConfig;
using agents::SafetyScene;
using agents::VelocityCommand;

// A stopped robot at the origin facing +x, with the given people and walls.
struct Layer {
  std::vector<PredictedPerson> people;
  std::vector<sim::Segment> walls;
  SafetyScene scene() const {
    SafetyScene s;
    s.robot.radius = 0.3;
    s.people = &people;
    s.walls = &walls;
    return s;
  }
};

PredictedPerson walker(sim::Vec2 at, sim::Vec2 velocity) {
  PredictedPerson p;
  p.position = at;
  p.velocity = velocity;
  p.radius = 0.25;
  return p;
}

TEST(SafetyLayer, StepsOutOfTheWayOfSomeoneWalkingIn) {
  Layer l;
  l.people = {walker({1.5, 0.05}, {-1.0, 0.0})};
  SafetyConfig config;
  const VelocityCommand hold{0, 0};
  const double held = agents::predicted_clearance(config, l.scene(), hold);
  EXPECT_LT(held, 0.0);  // standing still, the person walks into the robot within 1.5 s
  std::optional<VelocityCommand> evade = agents::evasive_command(config, l.scene(), hold);
  ASSERT_TRUE(evade.has_value());
  EXPECT_GE(agents::predicted_clearance(config, l.scene(), *evade), config.margin);
}

TEST(SafetyLayer, LeavesTheCommandAloneWhenNobodyComesClose) {
  Layer l;
  SafetyConfig config;
  EXPECT_FALSE(agents::evasive_command(config, l.scene(), {0.5, 0}).has_value());  // nobody
  l.people = {walker({3.0, 2.0}, {1.0, 0.0})};                                  // passing far
  EXPECT_FALSE(agents::evasive_command(config, l.scene(), {0.5, 0}).has_value());
  l.people = {walker({-0.6, 0.0}, {-1.0, 0.0})};  // already close, walking off
  EXPECT_FALSE(agents::evasive_command(config, l.scene(), {0, 0}).has_value());
}

TEST(SafetyLayer, NeverEscapesIntoAWall) {
  Layer l;
  l.people = {walker({1.5, 0.0}, {-1.0, 0.0})};
  // A dead end: walls 0.45 m to either side and 0.4 m behind the robot's centre.
  l.walls = {{{-0.4, -0.45}, {3, -0.45}}, {{-0.4, 0.45}, {3, 0.45}}, {{-0.4, -0.45}, {-0.4, 0.45}}};
  SafetyConfig config;
  std::optional<VelocityCommand> evade = agents::evasive_command(config, l.scene(), {0, 0});
  if (evade) EXPECT_GT(agents::predicted_clearance(config, l.scene(), *evade), -1e9);
  // Every candidate that moves sideways or back touches a wall: the room kept is bounded by
  // what holding keeps, so no wall-touching command is ever chosen.
  EXPECT_EQ(agents::predicted_clearance(config, l.scene(), {-0.5, 0}),
            -std::numeric_limits<double>::infinity());
}

// frontal_approach: one person walks straight at the robot down a corridor.
std::string frontal_with_safety(const std::string& safety) {
  return testing_support::canonical_with("frontal_approach", "robot",
                                         safety.empty() ? "" : "safety: " + safety);
}

struct StopRun {
  sim::EpisodeResult result;
  eval::MetricValues metrics;
};

StopRun run_stop(const std::string& safety) {
  scenarios::Scenario s = scenarios::load_scenario_text(frontal_with_safety(safety), "safe.yaml");
  sim::RunOptions o;
  o.policy = "stop";
  o.seed = 0;
  o.max_time = 20;
  StopRun r;
  r.result = sim::run_episode(s, o);
  r.metrics = eval::compute_metrics(r.result.log, sim::episode_info(s), "socnav");
  return r;
}

TEST(SafetyLayer, AStoppedRobotIsNotWalkedInto) {
  StopRun none = run_stop(""), evade = run_stop("evade");
  EXPECT_EQ(none.result.log.outcome, sim::Outcome::kCollision);
  EXPECT_NE(evade.result.log.outcome, sim::Outcome::kCollision);
  EXPECT_TRUE(std::isnan(eval::metric(none.metrics, "safety_override_time")));
  EXPECT_GT(eval::metric(evade.metrics, "safety_override_time"), 0.0);
  // `none` written out is the same scenario as no key at all.
  EXPECT_EQ(sim::trajectory_csv(run_stop("none").result.log), sim::trajectory_csv(none.result.log));
}

TEST(SafetyLayer, YamlFormsAndLocatedErrors) {
  scenarios::Scenario s = scenarios::load_scenario_text(
      frontal_with_safety("{type: evade, horizon: 2.5, margin: 0.1}"), "safe.yaml");
  EXPECT_TRUE(s.robot.safety.evade);
  EXPECT_EQ(s.robot.safety.horizon, 2.5);
  scenarios::Scenario again = scenarios::scenario_from_value(scenarios::scenario_to_value(s));
  EXPECT_TRUE(again.robot.safety.evade);
  EXPECT_EQ(again.robot.safety.margin, 0.1);
  auto error_of = [](const std::string& safety) -> std::string {
    try {
      scenarios::load_scenario_text(frontal_with_safety(safety), "safe.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("dodge").find("safe.yaml:"), std::string::npos) << error_of("dodge");
  EXPECT_NE(error_of("dodge").find("expected 'none' or 'evade'"), std::string::npos);
  EXPECT_NE(error_of("{type: evade, horizon: -1}").find("horizon"), std::string::npos);
  EXPECT_NE(error_of("{type: evade, radius: 1}").find("radius"), std::string::npos);
  EXPECT_NE(error_of("{horizon: 1}").find("type"), std::string::npos);
}

}  // namespace
}  // namespace socnav
