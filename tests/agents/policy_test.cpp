// Policies: the oracle's choices on hand-made scenes, the oracle in closed loop on the canonical
// frontal-approach, robot-overtaking and crossing (intersection) scenarios over 20 seeds, the
// reactive baselines, parameter errors, and determinism of every policy (same seed, same
// trajectory bytes, also with two episodes running on two threads).
#include <gtest/gtest.h>

#include <thread>

#include "agents/policies/baselines.h"
#include "agents/planning/route.h"
#include "agents/policies/oracle.h"
#include "scenarios/scenario.h"
#include "sim/episode.h"
#include "sim/episode_output.h"

namespace socnav::agents {
namespace {

std::string canonical(const std::string& name) {
  return std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/" + name + ".yaml";
}

const char* kCorridor = R"(
format: socnav/scenario@1
name: corridor
map:
  walls:
    - [[0, -1.5], [14, -1.5], [14, 1.5], [0, 1.5], [0, -1.5]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [13.0, 0.0]
crowd:
  model: simple
time_limit: 30
decision_period: 0.5
policy:
  name: oracle
)";

sim::Snapshot scene(const scenarios::Scenario& s, std::vector<sim::PersonState> people) {
  sim::Snapshot snap;
  snap.robot.pose = s.robot.start;
  snap.robot.radius = s.robot.radius;
  snap.robot.v = 0.6;
  for (size_t i = 0; i < people.size(); ++i) {
    people[i].id = static_cast<int>(i);
    snap.people.push_back(people[i]);
    snap.attributes.push_back({});
  }
  return snap;
}

sim::PersonState person(double x, double y, double vx, double vy) {
  sim::PersonState p;
  p.position = {x, y};
  p.velocity = {vx, vy};
  p.heading = std::atan2(vy, vx);
  return p;
}

TEST(Oracle, ChoosesSensibleActionsOnHandMadeScenes) {
  auto s = scenarios::load_scenario_text(kCorridor, "corridor.yaml");
  OracleScorer oracle;
  // Nobody around: keep going at moderate speed.
  EXPECT_EQ(oracle.choose(scene(s, {}), s).action,
            (Action{Maneuver::kContinueForward, Speed::kModerate, ""}));
  // Someone walking straight at the robot, 7 m away: get out of the way early, by the right.
  Action headon = oracle.choose(scene(s, {person(8.0, 0.0, -1.2, 0.0)}), s).action;
  EXPECT_TRUE(headon.maneuver == Maneuver::kVeerRight || headon.maneuver == Maneuver::kTurnRight)
      << format_action(headon);
  // Someone about to cross right in front: slow down, yield or stop, not carry on at speed.
  Action crossing = oracle.choose(scene(s, {person(2.2, -1.2, 0.0, 1.2)}), s).action;
  EXPECT_NE(crossing, (Action{Maneuver::kContinueForward, Speed::kModerate, ""}))
      << format_action(crossing);
  EXPECT_NE(crossing.speed, Speed::kModerate) << format_action(crossing);
  // The choice is a function of the scene: the same scene, the same answer, every time.
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(OracleScorer().choose(scene(s, {person(8.0, 0.0, -1.2, 0.0)}), s).action, headon);
  // Scores are reported for every candidate, in preference order.
  auto choice = oracle.choose(scene(s, {}), s);
  EXPECT_GE(choice.scores.size(), 10u);
  EXPECT_EQ(choice.scores.front().first, choice.action);
}

struct Outcome {
  sim::Outcome outcome;
  bool collided = false;
};

Outcome run(const scenarios::Scenario& s, const std::string& policy, std::uint64_t seed,
            const std::string& planner = kDefaultPlanner) {
  sim::RunOptions o;
  o.policy = policy;
  o.seed = seed;
  o.planner = planner;
  auto result = sim::run_episode(s, o);
  Outcome out{result.log.outcome};
  for (const auto& e : result.log.events)
    if (e.kind == sim::EventKind::kCollisionPerson || e.kind == sim::EventKind::kCollisionWall)
      out.collided = true;
  return out;
}

// The oracle reaches the goal without any contact on each of `seeds` of canonical `name`.
void expect_oracle_succeeds(const std::string& name, const std::vector<std::uint64_t>& seeds) {
  auto s = scenarios::load_scenario(canonical(name));
  for (std::uint64_t seed : seeds) {
    Outcome o = run(s, "oracle", seed);
    EXPECT_FALSE(o.collided) << name << " seed " << seed;
    EXPECT_EQ(o.outcome, sim::Outcome::kSuccess) << name << " seed " << seed;
  }
}

TEST(Oracle, SucceedsOnCanonicalScenariosOver20Seeds) {
  for (const char* name : {"frontal_approach", "robot_overtaking", "intersection_no_gesture"}) {
    auto s = scenarios::load_scenario(canonical(name));
    int success = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      Outcome o = run(s, "oracle", seed);
      EXPECT_FALSE(o.collided) << name << " seed " << seed;
      if (o.outcome == sim::Outcome::kSuccess) ++success;
    }
    EXPECT_EQ(success, 20) << name;
  }
}

// The route turns through a 1 m door right behind a short forward sub-goal: the oracle used to
// roll "forward" on along the sub-goal's heading into the jamb, score every move as a collision
// and freeze at the door (0/10 on the canonical seeds).
TEST(Oracle, EntersTheRoomThroughTheDoor) { expect_oracle_succeeds("entering_room", {0, 1, 2}); }

// The oracle's people-aware route: a standing person (a blocked disc) in the corridor makes the
// way round longer and blocks the straight line; the base field stays as it was.
TEST(Oracle, PeopleAwareRouteGoesRoundAStandingPerson) {
  auto s = scenarios::load_scenario(canonical("pedestrian_obstruction"));
  RouteField base(s.map, s.robot.goal, 0.35, {s.robot.start.position()});
  const double before = base.cost_to_go({6, 0});
  RouteField aware(base, {{{8, 0}, 0.65}}, {6, 0}, 6.0);
  EXPECT_DOUBLE_EQ(base.cost_to_go({6, 0}), before);
  EXPECT_GT(aware.cost_to_go({6, 0}), before + 0.1);
  EXPECT_LT(aware.cost_to_go({6, 0}), before + 1.5);  // round, not blocked
  EXPECT_TRUE(base.segment_free({6, 0}, {10, 0}, 0.3));
  EXPECT_FALSE(aware.segment_free({6, 0}, {10, 0}, 0.3));
  EXPECT_DOUBLE_EQ(aware.cost_to_go({14, 0}), base.cost_to_go({14, 0}));  // outside the window
  sim::Vec2 ahead = aware.lookahead({6, 0}, 2.0);
  EXPECT_GT(std::abs(ahead.y()), 0.3);  // the route point ahead leaves the centre line
}

// Leaving the F-formation: with progress on the people-aware route, rollouts that go round the
// members and a 0.2 m safety gap to standing people, the oracle leaves the group (2/10 on seeds
// 0-9 with the 0.4 m gap, which made every way out cost more than holding; 10/10 now).
TEST(Oracle, LeavesTheGroup) { expect_oracle_succeeds("leave_group", {0, 1, 2, 3}); }

// A person stands in the middle of a 2.4 m corridor: the planner keeps 0.10 m (not 0.25 m) from a
// standing person, so a way past exists (1/10 before, 10/10 now on seeds 0-9).
TEST(Oracle, GetsPastAPersonStandingInTheCorridor) {
  expect_oracle_succeeds("pedestrian_obstruction", {0, 3, 4});
}

// Hard by the inner corner of an L-shaped corridor every straight line to the route ahead cuts
// the corner; the look-ahead used to stay in the robot's own cell, so "forward" was a hold until
// the time limit (blind_corner seeds 1-4 timed out).
TEST(Route, LookAheadLeavesAnInnerCorner) {
  auto s = scenarios::load_scenario(canonical("blind_corner"));
  RouteField route(s.map, s.robot.goal, 0.35, {s.robot.start.position()});
  const sim::Vec2 at_corner{8.05, 0.60};
  sim::Vec2 ahead = route.lookahead(at_corner, 2.0);
  EXPECT_GT((ahead - at_corner).norm(), 0.5);
  EXPECT_LT(route.cost_to_go(ahead), route.cost_to_go(at_corner) - 0.4);
  expect_oracle_succeeds("blind_corner", {1, 2});
}

// oracle-observable reacts only to the people the camera shows: a fast person overtaking from
// behind changes the privileged oracle's choice but not the observable one's, and a person in
// view gets the same answer from both.
TEST(Oracle, ObservableOracleIgnoresPeopleOutOfView) {
  auto s = scenarios::load_scenario_text(kCorridor, "corridor.yaml");
  OracleConfig observable;
  observable.observable = true;
  // Beside the robot (85 degrees left; the camera sees 45 either way), about to cross its path.
  auto beside = scene(s, {person(5.7, 1.2, 0.0, -1.2)});
  beside.robot.pose = {5.5, 0.0, 0.0};
  const Action forward{Maneuver::kContinueForward, Speed::kModerate, ""};
  EXPECT_NE(OracleScorer().choose(beside, s).action, forward)
      << format_action(OracleScorer().choose(beside, s).action);
  EXPECT_EQ(OracleScorer(observable).choose(beside, s).action, forward);
  auto ahead = scene(s, {person(8.0, 0.0, -1.2, 0.0)});
  EXPECT_EQ(OracleScorer(observable).choose(ahead, s).action, OracleScorer().choose(ahead, s).action);
  EXPECT_EQ(make_policy("oracle-observable", {}, s, {})->name(), "oracle-observable");
}

TEST(Policies, BaselinesReachTheGoalOfAnEmptyCorridor) {
  auto s = scenarios::load_scenario_text(kCorridor, "corridor.yaml");
  for (const char* p : {"goal-straight", "social-force", "orca", "oracle"})
    EXPECT_EQ(run(s, p, 0).outcome, sim::Outcome::kSuccess) << p;
}

std::string csv(const scenarios::Scenario& s, const std::string& policy, std::uint64_t seed) {
  sim::RunOptions o;
  o.policy = policy;
  o.seed = seed;
  o.max_time = 12;
  return sim::trajectory_csv(sim::run_episode(s, o).log);
}

TEST(Policies, DeterministicForAnySeedAndThreadCount) {
  auto s = scenarios::load_scenario(canonical("frontal_approach"));
  for (const std::string p : {"goal-straight", "stop", "oracle", "social-force", "orca"}) {
    std::string first = csv(s, p, 3);
    EXPECT_EQ(first, csv(s, p, 3)) << p;
    std::string a, b;
    std::thread ta([&] { a = csv(s, p, 3); });
    std::thread tb([&] { b = csv(s, p, 3); });
    ta.join();
    tb.join();
    EXPECT_EQ(first, a) << p;
    EXPECT_EQ(first, b) << p;
  }
}

TEST(Policies, DecisionsAreCanonicalSentences) {
  auto s = scenarios::load_scenario(canonical("frontal_approach"));
  for (const char* p : {"oracle", "social-force", "orca", "goal-straight"}) {
    sim::RunOptions o;
    o.policy = p;
    o.max_time = 6;
    auto log = sim::run_episode(s, o).log;
    ASSERT_FALSE(log.decisions.empty());
    for (const auto& d : log.decisions) {
      ParseResult r = parse_action(d.text);
      EXPECT_TRUE(r.ok) << p << ": " << d.text;
      EXPECT_EQ(r.confidence, 1.0) << p << ": " << d.text;
    }
  }
}

TEST(Policies, BadParametersAreInputErrors) {
  auto s = scenarios::load_scenario_text(kCorridor, "corridor.yaml");
  auto with = [&](const std::string& name, const std::string& params) {
    std::string yaml = kCorridor;
    yaml.replace(yaml.find("  name: oracle"), 14, "  name: " + name + "\n  " + params);
    return scenarios::load_scenario_text(yaml, "bad.yaml");
  };
  for (auto [name, params] : std::vector<std::pair<std::string, std::string>>{
           {"oracle", "horizon: -1"}, {"oracle", "colour: red"},
           {"social-force", "speed: warp"}, {"orca", "model: {time_horizon: -3}"}}) {
    auto bad = with(name, params);
    EXPECT_THROW(make_policy(name, bad.policy, bad, {}), InputError) << name << " " << params;
  }
}

TEST(Policies, VelocityMapsToNearestAction) {
  EXPECT_EQ(action_from_velocity(0.0, 0.0, 0.5).maneuver, Maneuver::kStop);
  EXPECT_EQ(action_from_velocity(0.6, 0.0, 0.5), (Action{Maneuver::kContinueForward, Speed::kModerate, ""}));
  EXPECT_EQ(action_from_velocity(0.3, 0.5, 0.5), (Action{Maneuver::kVeerLeft, Speed::kSlow, ""}));
  EXPECT_EQ(action_from_velocity(0.9, -1.5, 0.5), (Action{Maneuver::kTurnRight, Speed::kFast, ""}));
  EXPECT_EQ(action_from_velocity(-0.2, 0.0, 0.5).maneuver, Maneuver::kBackUp);
}

}  // namespace
}  // namespace socnav::agents
