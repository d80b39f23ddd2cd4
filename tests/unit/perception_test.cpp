// robot.perception: the detector between the true state and the policies/planner. Privileged
// changes nothing; the sensor model hides people out of view, misses, adds seeded noise and
// switches track ids at the rates asked; policies and the planner act on what it reports; bad
// values are located errors.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "agents/perception/perception.h"
#include "scenarios/scenario.h"
#include "common/input_error.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "tests/unit/canonical_text.h"

namespace socnav {
namespace {

// A scenario with `perception: VALUE` in its robot block (empty: none written).
std::string with_perception(const std::string& file, const std::string& perception) {
  return testing_support::canonical_with(file, "robot",
                                         perception.empty() ? "" : "perception: " + perception);
}

scenarios::Scenario scenario(const std::string& perception,
                             const std::string& file = "frontal_approach") {
  return scenarios::load_scenario_text(with_perception(file, perception), "perc.yaml");
}

// Open floor, no walls: only the detector's own limits hide anyone.
scenarios::Scenario open_floor(const std::string& perception) {
  return scenarios::load_scenario_text(R"(format: socnav/scenario@1
name: open
robot:
  start: [0, 0, 0]
  goal: [10, 0]
  perception: )" + perception + R"(
crowd:
  model: simple
)",
                                       "open.yaml");
}

// Four people round a robot at the origin facing +x: ahead at 4 m, behind, far ahead (20 m),
// and ahead at 6 m straight behind the first (hidden by their body).
sim::Snapshot ring() {
  sim::Snapshot s;
  s.robot.pose = {0, 0, 0};
  const sim::Vec2 at[] = {{4, 0}, {-3, 0}, {20, 0.5}, {6, 0.02}};
  for (int i = 0; i < 4; ++i) {
    sim::PersonState p;
    p.id = i;
    p.position = at[i];
    p.velocity = {0.5, 0};
    s.people.push_back(p);
    s.attributes.push_back({});
  }
  return s;
}

std::vector<int> ids(const sim::Snapshot& s) {
  std::vector<int> out;
  for (const auto& p : s.people) out.push_back(p.id);
  return out;
}

TEST(Perception, PrivilegedPassesTheTruthAndChangesNoEpisode) {
  scenarios::Scenario plain = scenario(""), privileged = scenario("privileged");
  EXPECT_TRUE(privileged.robot.perception.privileged);
  agents::PeopleDetector p(privileged.robot.perception, 1);
  const sim::Snapshot truth = ring();
  EXPECT_EQ(ids(p.perceive(truth, privileged, 0)), ids(truth));
  sim::RunOptions o;
  o.policy = "oracle";
  o.seed = 2;
  o.max_time = 6;
  EXPECT_EQ(sim::trajectory_csv(sim::run_episode(plain, o).log),
            sim::trajectory_csv(sim::run_episode(privileged, o).log));
}

TEST(Perception, FieldOfViewRangeAndOcclusion) {
  const sim::Snapshot truth = ring();
  scenarios::Scenario camera = open_floor("{}");  // the camera's 90 degrees, 12 m, occlusion
  EXPECT_FALSE(camera.robot.perception.privileged);
  agents::PeopleDetector p(camera.robot.perception, 1);
  // Only the person 4 m ahead: the one behind is out of view, the far one out of range, the
  // one behind the first hidden. The first is track 0.
  sim::Snapshot seen = p.perceive(truth, camera, 0);
  ASSERT_EQ(seen.people.size(), 1u);
  EXPECT_EQ(seen.people[0].id, 0);
  EXPECT_EQ(seen.people[0].position, truth.people[0].position);
  ASSERT_EQ(seen.attributes.size(), 1u);
  scenarios::Scenario all_round = open_floor("{field_of_view: 6.28, range: 30, occlusion: false}");
  agents::PeopleDetector q(all_round.robot.perception, 1);
  EXPECT_EQ(q.perceive(truth, all_round, 0).people.size(), 4u);
}

TEST(Perception, MissesNoiseAndIdSwitchesAtTheirRates) {
  const sim::Snapshot truth = ring();
  scenarios::Scenario s = open_floor(
      "{field_of_view: 6.28, range: 30, occlusion: false, miss_rate: 0.25, position_noise: 0.2, "
      "velocity_noise: 0.1, id_switch_rate: 0.1}");
  agents::PeopleDetector p(s.robot.perception, 7);
  const int n = 4000;
  long detected = 0, switches = 0;
  double sum = 0, sum2 = 0, vsum2 = 0;
  std::vector<int> last(4, -1);
  for (int step = 0; step < n; ++step) {
    sim::Snapshot seen = p.perceive(truth, s, step);
    detected += static_cast<long>(seen.people.size());
    for (size_t k = 0; k < seen.people.size(); ++k) {
      // Which true person: the nearest true position (noise is small next to the spacing).
      int who = 0;
      for (int i = 1; i < 4; ++i)
        if ((truth.people[i].position - seen.people[k].position).norm() <
            (truth.people[who].position - seen.people[k].position).norm())
          who = i;
      const double dx = seen.people[k].position.x() - truth.people[who].position.x();
      sum += dx;
      sum2 += dx * dx;
      const double dvx = seen.people[k].velocity.x() - truth.people[who].velocity.x();
      vsum2 += dvx * dvx;
      if (last[who] >= 0 && seen.people[k].id != last[who]) ++switches;
      last[who] = seen.people[k].id;
    }
  }
  const double rate = static_cast<double>(detected) / (4.0 * n);
  EXPECT_NEAR(rate, 0.75, 0.02);
  EXPECT_NEAR(sum / detected, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / detected), 0.2, 0.01);
  EXPECT_NEAR(std::sqrt(vsum2 / detected), 0.1, 0.005);
  EXPECT_NEAR(static_cast<double>(switches) / detected, 0.1, 0.02);
  // Seeded: the same seed and step give the same detections; another seed others.
  agents::PeopleDetector a(s.robot.perception, 3), b(s.robot.perception, 3),
      c(s.robot.perception, 4);
  EXPECT_EQ(sim::Snapshot(a.perceive(truth, s, 5)).people.size(),
            b.perceive(truth, s, 5).people.size());
  EXPECT_EQ(a.perceive(truth, s, 6).people[0].position, b.perceive(truth, s, 6).people[0].position);
  EXPECT_NE(a.perceive(truth, s, 7).people[0].position, c.perceive(truth, s, 7).people[0].position);
}

// Policies and the planner act on the detections: goal-straight stops behind the person who
// stands in pedestrian_obstruction's corridor, and drives into them when every detection is
// missed (the planner does not see them either).
TEST(Perception, PoliciesAndThePlannerActOnWhatIsPerceived) {
  sim::RunOptions o;
  o.policy = "goal-straight";
  o.seed = 0;
  auto collided = [&](const scenarios::Scenario& s) {
    for (const auto& e : sim::run_episode(s, o).log.events)
      if (e.kind == sim::EventKind::kCollisionPerson) return true;
    return false;
  };
  EXPECT_FALSE(collided(scenario("", "pedestrian_obstruction")));
  EXPECT_TRUE(collided(scenario("{miss_rate: 1}", "pedestrian_obstruction")));
}

// Same seed, same bytes, on any thread (the detector draws per step, not per call order).
TEST(Perception, DeterministicAcrossThreads) {
  scenarios::Scenario s =
      scenario("{miss_rate: 0.2, position_noise: 0.1, velocity_noise: 0.1, id_switch_rate: 0.05}",
               "crowd_navigation");
  sim::RunOptions o;
  o.policy = "social-force";
  o.seed = 4;
  o.max_time = 10;
  const std::string here = sim::trajectory_csv(sim::run_episode(s, o).log);
  std::string there;
  std::thread t([&] { there = sim::trajectory_csv(sim::run_episode(s, o).log); });
  t.join();
  EXPECT_EQ(here, there);
  o.seed = 5;
  EXPECT_NE(sim::trajectory_csv(sim::run_episode(s, o).log), here);
}

TEST(Perception, BadValuesAreLocatedErrors) {
  auto error_of = [](const std::string& perception) -> std::string {
    try {
      scenario(perception);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("{miss_rate: 1.5}").find("perc.yaml:"), std::string::npos)
      << error_of("{miss_rate: 1.5}");
  EXPECT_NE(error_of("{miss_rate: 1.5}").find("miss_rate"), std::string::npos);
  EXPECT_NE(error_of("{position_noise: -0.1}").find("position_noise"), std::string::npos);
  EXPECT_NE(error_of("{noise: 1}").find("noise"), std::string::npos);
  EXPECT_NE(error_of("perfect").find("expected 'privileged'"), std::string::npos)
      << error_of("perfect");
}

}  // namespace
}  // namespace socnav
