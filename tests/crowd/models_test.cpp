// Crowd models: head-on passing under each model, RVO2's Circle under ORCA, the single-agent
// entry point robot policies use, and parameter validation.
#include <gtest/gtest.h>

#include <limits>

#include "agents/crowd/crowd_model.h"
#include "agents/crowd/neighbour_grid.h"
#include "crowd_test_util.h"

namespace socnav {
namespace {

using crowd_test::dist;
using crowd_test::run;
using crowd_test::scenario_yaml;

scenarios::Component model_spec(const std::string& yaml) {
  // Parse a model block through a whole scenario so locations are real.
  auto s = scenarios::load_scenario_text(
      scenario_yaml("  model: " + yaml + "\n"), "model.yaml");
  return s.crowd.model;
}

std::string head_on(const std::string& model) {
  return scenario_yaml("  model: " + model +
                       "\n  attributes: {radius: 0.25, preferred_speed: 1.2}\n"
                       "  people:\n"
                       "    - {start: [0, 0.2], behaviour: {type: waypoints, waypoints: [[12, 0.2]]}}\n"
                       "    - {start: [12, -0.2], behaviour: {type: waypoints, waypoints: [[0, -0.2]]}}\n",
                       "[-15, -15, 0]", "[-14, -15]", 14);
}

class HeadOn : public ::testing::TestWithParam<std::string> {};

TEST_P(HeadOn, TwoPeoplePassWithoutContact) {
  auto result = run(head_on(GetParam()));
  // Their paths are 0.4 m apart, less than a body width: they must step aside to pass.
  double closest = std::numeric_limits<double>::infinity(), sidestep = 0;
  for (const auto& step : result.log.steps) {
    closest = std::min(closest, dist(step.people[0].position, step.people[1].position));
    sidestep = std::max(sidestep, step.people[0].position.y() - 0.2);
  }
  EXPECT_GT(sidestep, 0.05) << "nobody made way";
  const auto& last = result.log.steps.back();
  EXPECT_GE(closest, 0.5) << "bodies (radius 0.25 each) touched";
  EXPECT_LT(closest, 2.0) << "they should actually meet";
  // Both got past each other and close to their goals.
  EXPECT_GT(last.people[0].position.x(), 10.0);
  EXPECT_LT(last.people[1].position.x(), 2.0);
}

// Not "simple": the foundation's placeholder model lets such a pair brush (2 cm) before parting.
INSTANTIATE_TEST_SUITE_P(Models, HeadOn, ::testing::Values("sfm", "orca"));

// RVO2's examples/Circle.cc: n agents on a circle, each heading for the antipode. `jitter`
// (rad) displaces agent i by i * jitter along the circle to break perfect symmetry (in exact
// symmetry ORCA can deadlock, in stock float RVO2 too: docs/crowd.md).
struct CircleRun {
  int steps = 0;
  bool all_arrived = false;
  int arrived = 0;
  double closest = std::numeric_limits<double>::infinity();  // m, centre distance, all steps
};

CircleRun run_circle(int n, double circle_radius, double jitter, int max_steps) {
  auto spec = model_spec(
      "{type: orca, neighbor_dist: 15, max_neighbors: 10, time_horizon: 10, "
      "time_horizon_obst: 10, radius: 1.5, max_speed: 2, kinematic: true}");
  auto model = agents::make_crowd_model(spec, sim::StaticMap{});
  EXPECT_TRUE(model->kinematic());
  std::vector<agents::CrowdAgent> agents(static_cast<size_t>(n));
  std::vector<sim::Vec2> goals;
  for (size_t i = 0; i < agents.size(); ++i) {
    const double a = static_cast<double>(i) * (2.0 * M_PI / n + jitter);
    agents[i].position = circle_radius * sim::Vec2(std::cos(a), std::sin(a));
    agents[i].radius = 1.5;
    agents[i].max_speed = 2.0;
    goals.push_back(-agents[i].position);
  }
  const double dt = 0.25;
  std::vector<sim::Vec2> v;
  CircleRun run;
  agents::NeighbourGrid grid;
  for (; run.steps < max_steps && !run.all_arrived; ++run.steps) {
    for (size_t i = 0; i < agents.size(); ++i) {  // RVO2 setPreferredVelocities
      sim::Vec2 g = goals[i] - agents[i].position;
      if (g.squaredNorm() > 1.0) g.normalize();
      agents[i].preferred_velocity = g;
    }
    model->compute(agents, dt, v);
    run.arrived = 0;
    for (size_t i = 0; i < agents.size(); ++i) {  // RVO2 Agent::update
      agents[i].velocity = v[i];
      agents[i].position += v[i] * dt;
      run.arrived += (agents[i].position - goals[i]).squaredNorm() <= 1.5 * 1.5;
    }
    run.all_arrived = run.arrived == n;
    grid.build(agents, 3.0);
    for (size_t i = 0; i < agents.size(); ++i) {
      grid.for_each_near(agents[i].position, 3.0, [&](size_t j) {
        if (j > i) run.closest = std::min(run.closest, dist(agents[i].position, agents[j].position));
      });
    }
  }
  std::printf("circle n=%d R=%.0f: %d steps, %d arrived, closest pair %.4f m (contact at 3.0)\n",
              n, circle_radius, run.steps, run.arrived, run.closest);
  return run;
}

TEST(Orca, SmallCircleKeepsEveryPairSeparated) {
  // 12 agents on a 30 m circle, slightly irregular: room to get round each other, no pair
  // overlaps (in a perfectly regular ring ORCA deadlocks, as stock RVO2 does on its circle).
  CircleRun r = run_circle(12, 30, 0.03, 2000);
  EXPECT_TRUE(r.all_arrived);
  EXPECT_GE(r.closest, 3.0 - 0.01) << "within 1 cm (the LP's fallback on rounding)";
}

TEST(Orca, Rvo2CircleKeepsPairsApartThroughTheJam) {
  // RVO2's own setup (250 agents, 200 m circle). In the central jam, with only the 10 nearest
  // neighbours considered, the 3D fallback LP trades small overlaps for progress: bounded here.
  CircleRun r = run_circle(250, 200, 0, 4000);
  EXPECT_GE(r.arrived, 240) << "the central jam dissolves";
  EXPECT_GE(r.closest, 2.25) << "no pair overlaps by more than a quarter of a diameter";
}

TEST(Orca, StaticWallIsNeverCrossed) {
  // One agent driven straight at a wall segment stops in front of it (RVO2 obstacle lines).
  sim::StaticMap map;
  map.walls.push_back({{{2, -5}, {2, 5}}});
  auto model = agents::make_crowd_model(model_spec("{type: orca, kinematic: true}"), map);
  std::vector<agents::CrowdAgent> agents(1);
  agents[0].radius = 0.3;
  agents[0].max_speed = 1.5;
  std::vector<sim::Vec2> v;
  for (int k = 0; k < 200; ++k) {
    agents[0].preferred_velocity = {1.2, 0};
    model->compute(agents, 0.1, v);
    agents[0].velocity = v[0];
    agents[0].position += 0.1 * v[0];
  }
  EXPECT_LE(agents[0].position.x(), 2.0 - 0.3 + 1e-6);
  EXPECT_GT(agents[0].position.x(), 1.0);
}

TEST(Models, VelocityForMatchesCompute) {
  // A robot policy asks for one agent (here the robot, index 0) given everyone.
  for (const char* name : {"sfm", "orca", "simple"}) {
    auto model = agents::make_crowd_model(model_spec(name), sim::StaticMap{});
    std::vector<agents::CrowdAgent> agents(5);
    for (size_t i = 0; i < agents.size(); ++i) {
      agents[i].position = {static_cast<double>(i) * 0.9, 0.2 * static_cast<double>(i % 2)};
      agents[i].preferred_velocity = {i % 2 ? -1.0 : 1.0, 0.1};
      agents[i].velocity = agents[i].preferred_velocity * 0.5;
    }
    std::vector<sim::Vec2> all;
    model->compute(agents, 0.05, all);
    for (size_t i = 0; i < agents.size(); ++i) {
      sim::Vec2 one = model->velocity_for(agents, i, 0.05);
      EXPECT_DOUBLE_EQ(one.x(), all[i].x()) << name << " agent " << i;
      EXPECT_DOUBLE_EQ(one.y(), all[i].y()) << name << " agent " << i;
    }
    // The robot entry is never moved by compute(), but velocity_for gives its velocity.
    agents[0].is_robot = true;
    model->compute(agents, 0.05, all);
    EXPECT_EQ(all[0], sim::Vec2(0, 0)) << name;
    EXPECT_GT(model->velocity_for(agents, 0, 0.05).norm(), 0.1) << name;
  }
}

TEST(Models, EveryParameterIsReadFromYaml) {
  // A changed SFM parameter changes the result (the parameter is not silently ignored).
  std::vector<agents::CrowdAgent> agents(2);
  agents[0].preferred_velocity = {1, 0};
  agents[0].velocity = {0.9, 0.1};
  agents[1].position = {1.0, 0.3};
  agents[1].preferred_velocity = {-1, 0};
  agents[1].velocity = {-0.8, 0.05};
  auto v0 = agents::make_crowd_model(model_spec("sfm"), {})->velocity_for(agents, 0, 0.05);
  for (const char* p : {"social_force_factor: 5", "lambda: 0.5", "gamma: 0.8", "n: 1",
                        "n_prime: 1", "relaxation_time: 1.5", "desired_force_factor: 1"}) {
    auto v = agents::make_crowd_model(model_spec(std::string("{type: sfm, ") + p + "}"), {})
                 ->velocity_for(agents, 0, 0.05);
    EXPECT_GT((v - v0).norm(), 1e-6) << p;
  }
}

void expect_input_error(const std::string& yaml, int line, const std::string& needle) {
  try {
    auto s = scenarios::load_scenario_text(yaml, "bad.yaml");
    agents::Crowd crowd(s, 0);
    FAIL() << "expected an InputError mentioning " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.where().line, line) << e.what();
    }
    EXPECT_EQ(e.where().file, "bad.yaml");
  }
}

TEST(BadInput, UnknownModelListsKnownOnes) {
  expect_input_error(scenario_yaml("  model: {type: rvo3}\n"), 0, "known: orca, sfm, simple");
}

TEST(BadInput, NonPhysicalModelParameters) {
  // Line 9 is the model line of scenario_yaml's layout.
  expect_input_error(scenario_yaml("  model: {type: orca, radius: -0.3}\n"), 9, "radius");
  expect_input_error(scenario_yaml("  model: {type: orca, max_speed: 0}\n"), 9, "max_speed");
  expect_input_error(scenario_yaml("  model: {type: sfm, relaxation_time: .nan}\n"), 9, "finite");
  expect_input_error(scenario_yaml("  model: {type: sfm, gamma: -1}\n"), 9, "gamma");
  expect_input_error(scenario_yaml("  model: {type: orca, neighbour_dist: 3}\n"), 9,
                     "unknown key 'neighbour_dist'");
  expect_input_error(scenario_yaml("  model: orca\n  attributes: {radius: -0.2}\n"), 10, "radius");
}

TEST(BadInput, UnknownBehaviourListsKnownOnes) {
  expect_input_error(scenario_yaml("  people:\n    - {start: [0, 0], behaviour: {type: dance}}\n"),
                     0, "known: queue, replay, stand, waypoints, wander");
}

}  // namespace
}  // namespace socnav
