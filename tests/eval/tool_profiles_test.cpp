// The crowdnav and socnavbench profiles against values worked out by hand from the tools' own
// code (CrowdNav 20d6780 crowd_sim.py step() / explorer.py run_k_episodes(); SocNavBench 2724ea8
// metrics_sim_utils.py, agents/agent_base.py), on small hand-built logs.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/metrics.h"
#include "log_builder.h"

namespace socnav::eval {
namespace {

using sim::Vec2;

using test_logs::LogBuilder;
using test_logs::m;

// Robot creeping +x at 0.4 m/s (0.1 m per 0.25 s step) into a still person at (1.2, 0):
// r_r + r_k = 0.55, so the closest approach of step i is 1.2 - 0.1 (i + 1) - 0.55:
// 0.55 0.45 0.35 0.25 0.15 0.05 -0.05 -> Danger at steps 4 and 5, Collision at step 6.
LogBuilder crowdnav_collision_episode() {
  LogBuilder b(0.25);
  for (int i = 1; i <= 7; ++i) b.robot(0.1 * i);
  b.person_path([](size_t) { return Vec2(1.2, 0); });
  b.info.goal = {5, 0};
  b.info.time_limit = 25;
  b.contact(1.75, 0);
  b.log.outcome = sim::Outcome::kCollision;
  return b;
}

TEST(CrowdNavProfile, CollisionEpisodeLeavesTheCollisionStepOutOfDanger) {
  LogBuilder b = crowdnav_collision_episode();
  MetricValues c = b.metrics("crowdnav");
  EXPECT_EQ(m(c, "success"), 0);
  EXPECT_EQ(m(c, "collision"), 1);
  EXPECT_EQ(m(c, "timeout"), 0);
  EXPECT_TRUE(std::isnan(m(c, "navigation_time")));
  // too_close = 2 over num_step = global_time / dt = 1.75 / 0.25 = 7.
  EXPECT_NEAR(m(c, "danger_frequency"), 2.0 / 7.0, 1e-12);
  EXPECT_NEAR(m(c, "min_separation_in_danger"), (0.15 + 0.05) / 2, 1e-9);
  // Rewards: (0.15 - 0.2) 0.5 0.25, (0.05 - 0.2) 0.5 0.25, -0.25; discount 0.9^(t 0.25 1).
  double reward =
      -0.00625 * std::pow(0.9, 1.0) - 0.01875 * std::pow(0.9, 1.25) - 0.25 * std::pow(0.9, 1.5);
  EXPECT_NEAR(m(c, "total_reward"), reward, 1e-9);
  // socnav's own danger metrics count every step closer than 0.2 m, the contact step too.
  MetricValues s = b.metrics("socnav");
  EXPECT_NEAR(m(s, "danger_frequency"), 3.0 / 7.0, 1e-12);
  EXPECT_NEAR(m(s, "danger_mean_separation"), (0.15 + 0.05 - 0.05) / 3, 1e-9);
}

TEST(CrowdNavProfile, DangerIsTheClosestApproachAlongTheStep) {
  // A person crossing 0.7 m from a still robot at 2 m/s: the end-of-step samples (x = -1.5,
  // -0.5, 0.5, 1.5) stay at d_s = hypot(0.5, 0.7) - 0.55 = 0.31 m, but step 2 sweeps past at
  // 0.7 m (d_s = 0.15 m) from its start-of-step state.
  LogBuilder b(0.5);
  for (int i = 0; i < 4; ++i) b.robot(0);
  b.person_path([](size_t i) { return Vec2(-1.5 + static_cast<double>(i), 0.7); }, {2, 0});
  b.info.goal = {5, 0};
  MetricValues c = b.metrics("crowdnav");
  EXPECT_NEAR(m(c, "danger_frequency"), 1.0 / 4.0, 1e-12);  // no terminal step: 4 steps
  EXPECT_NEAR(m(c, "min_separation_in_danger"), 0.15, 1e-9);
  EXPECT_NEAR(m(c, "total_reward"), std::pow(0.9, 2 * 0.5) * (0.15 - 0.2) * 0.5 * 0.5, 1e-9);
  EXPECT_EQ(m(b.metrics("socnav"), "danger_frequency"), 0);
}

TEST(CrowdNavProfile, TimesOutOneSecondBeforeTheLimit) {
  // Goal reached on the step that starts at t = 1.0 s.
  LogBuilder b(0.5);
  b.robot(0.5).robot(1.0).robot(2.0);
  b.info.goal = {2, 0};
  b.info.time_limit = 2;  // step() times out once global_time >= 2 - 1
  MetricValues c = b.metrics("crowdnav");
  EXPECT_EQ(m(c, "success"), 0);
  EXPECT_EQ(m(c, "timeout"), 1);
  EXPECT_EQ(m(c, "total_reward"), 0);
  b.info.time_limit = 3;
  c = b.metrics("crowdnav");
  EXPECT_EQ(m(c, "success"), 1);
  EXPECT_EQ(m(c, "timeout"), 0);
  EXPECT_NEAR(m(c, "navigation_time"), 1.5, 1e-12);
  EXPECT_NEAR(m(c, "total_reward"), std::pow(0.9, 2 * 0.5 * 1.0), 1e-12);
}

TEST(SocNavBenchProfile, TwoPeopleTouchedWithinOneSecondAreTwoCollisions) {
  LogBuilder b(0.25);
  for (int i = 0; i < 12; ++i) b.robot(0);
  b.person_path([](size_t) { return Vec2(3, 0); }).person_path([](size_t) { return Vec2(0, 3); });
  b.info.goal = {5, 0};
  b.contact(0.5, 0).contact(1.0, 1);  // 0.5 s apart, two people
  b.contact(1.25, 0);                 // person 0 again, inside its own 1 s window
  MetricValues s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "pedestrian_collisions"), 2);
  EXPECT_EQ(m(s, "termination_cause_pedestrian_collision"), 0);  // none at the last step
  EXPECT_EQ(m(s, "termination_cause_timeout"), 1);
  EXPECT_EQ(m(b.metrics("socnav"), "collisions_person"), 3);  // socnav: no cool-down
}

TEST(SocNavBenchProfile, ContactIsRecountedEachSecondAndOncePerStep) {
  // Person 0 overlaps the robot (d_c = 0.4 < 0.55) for 10 steps of 0.25 s: SocNavBench counts
  // it at 0.25, 1.25 and 2.25 s. Person 1 overlaps only at the first step, together with
  // person 0: the robot's check returns at the first person, so that step counts once.
  LogBuilder b(0.25);
  for (int i = 0; i < 10; ++i) b.robot(0);
  b.person_path([](size_t) { return Vec2(0.4, 0); });
  b.person_path([](size_t i) { return i == 0 ? Vec2(-0.4, 0) : Vec2(-3, 0); });
  b.info.goal = {5, 0};
  MetricValues s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "pedestrian_collisions"), 3);
  EXPECT_EQ(m(s, "termination_cause_pedestrian_collision"), 0);  // last count at 2.25 s
  // Three more steps in contact, to 3.25 s = 1 s after the last count: the final step counts.
  for (int i = 0; i < 3; ++i) {
    b.robot(0);
    b.log.steps.back().people = b.log.steps[b.log.steps.size() - 2].people;
  }
  s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "pedestrian_collisions"), 4);
  EXPECT_EQ(m(s, "termination_cause_pedestrian_collision"), 1);
  EXPECT_EQ(m(s, "termination_cause_timeout"), 0);
}

TEST(SocNavBenchProfile, ArrivalAfterAPedestrianCollisionIsASuccess) {
  LogBuilder b(0.5);
  b.robot(0.5).robot(1.0).robot(1.9);
  b.person_path([](size_t) { return Vec2(3, 3); });
  b.info.goal = {2, 0};
  b.contact(0.5, 0);
  MetricValues s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "success"), 1);  // keep_episode_running: 0.1 m < 0.3 m at 1.5 s
  EXPECT_EQ(m(s, "pedestrian_collisions"), 1);
  EXPECT_EQ(m(s, "termination_cause_pedestrian_collision"), 0);
  EXPECT_EQ(m(s, "termination_cause_timeout"), 0);
  // A wall contact before arrival still ends it.
  b.log.events.push_back({1.0, sim::EventKind::kCollisionWall, -1, true});
  s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "success"), 0);
  EXPECT_EQ(m(s, "termination_cause_obstacle_collision"), 1);
  // CrowdNav's episode ends at the collision.
  EXPECT_EQ(m(b.metrics("crowdnav"), "success"), 0);
}

TEST(SocNavBenchProfile, TheRecordEndsAtTheFirstStepWithinTheGoalMargin) {
  // Scenario goal radius 0.1 m: socnav's episode goes on past x = 1.75 (0.25 m < 0.3 m from
  // the goal at 1.5 s), where SocNavBench's robot stops. Its record: x = 0, 0.5, 1.0, 1.75;
  // displacement velocities 1, 1, 1.5 m/s. The contact at 2.0 s is after the end.
  LogBuilder b(0.5);
  b.robot(0.5).robot(1.0).robot(1.75).robot(2.0).robot(2.05);
  b.person_path([](size_t) { return Vec2(3, 3); });
  b.info.goal = {2, 0};
  b.info.goal_radius = 0.1;
  b.info.time_limit = 10;
  b.contact(2.0, 0);
  MetricValues s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "success"), 1);
  EXPECT_NEAR(m(s, "total_sim_time_taken"), 1.5, 1e-12);
  EXPECT_NEAR(m(s, "path_length"), 1.75, 1e-12);
  EXPECT_NEAR(m(s, "robot_speed_avg"), 3.5 / 3, 1e-12);
  EXPECT_NEAR(m(s, "robot_motion_energy"), 1 + 1 + 2.25, 1e-12);
  EXPECT_NEAR(m(s, "goal_traversal_ratio"), 0.25 / 2, 1e-12);
  EXPECT_EQ(m(s, "pedestrian_collisions"), 0);
  EXPECT_NEAR(m(b.metrics("socnav"), "path_length"), 2.05, 1e-12);  // socnav: the whole log
  // A wall contact at 1.0 s (an episode that does not stop on collision) ends it there.
  b.event(1.0, sim::EventKind::kCollisionWall, -1, true);
  s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "success"), 0);
  EXPECT_EQ(m(s, "termination_cause_obstacle_collision"), 1);
  EXPECT_EQ(m(s, "obstacle_collisions"), 1);
  EXPECT_NEAR(m(s, "total_sim_time_taken"), 1.0, 1e-12);
  EXPECT_NEAR(m(s, "path_length"), 1.0, 1e-12);
}

TEST(SocNavBenchProfile, TimeToCollisionFromFiniteDifferences) {
  // Robot x = 0.5, 1.0, 1.25 (displacement velocities 1, 1, 0.5 m/s); person x = 4, 3.5, 3
  // (-1 m/s by differences, logged velocity 0, which SocNavBench never reads).
  // Step 0: person velocity 0 (first sample), robot velocity index -1 = 0.5: 3.2 / 0.5 = 6.4.
  // Step 1: robot 1 (lagged), person -1: (2.5 - 0.3) / 2 = 1.1.
  // Step 2: robot 1 (lagged; 0.5 unlagged), person -1: (1.75 - 0.3) / 2 = 0.725.
  LogBuilder b(0.5);
  b.robot(0.5).robot(1.0).robot(1.25);
  b.person_path([](size_t i) { return Vec2(4.0 - 0.5 * static_cast<double>(i), 0); });
  b.info.goal = {5, 0};
  MetricValues s = b.metrics("socnavbench");
  EXPECT_NEAR(m(s, "time_to_collision_min"), 0.725, 1e-12);
  EXPECT_NEAR(m(s, "path_length_ratio"), (1.25 + 1e-5) / 5, 1e-12);
}

TEST(SocNavBenchProfile, PathIrregularityAsCodedMeasuresAgainstThePositionVector) {
  // Samples (1, 0) and (1, 1), heading 0, goal (1, 2) not reached: the shipped formula takes
  // the angle between g - x and x: pi/2 and pi/4; the intent (ray to the goal vs heading) is
  // pi/2 at both.
  LogBuilder b(0.5);
  b.robot(1, 1);
  b.info.start = {1, 0};
  b.info.goal = {1, 2};
  MetricValues s = b.metrics("socnavbench");
  EXPECT_NEAR(m(s, "path_irregularity_as_coded"), (M_PI / 2 + M_PI / 4) / 2, 1e-9);
  EXPECT_NEAR(m(s, "path_irregularity"), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace socnav::eval
